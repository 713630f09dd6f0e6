/* The default integrator (extrapolated semi-implicit, 0.1 s: one step per
 * control tick) against RK4 at a small step, with the real controller in the
 * loop (each run its own firmware core), both from one initial state, on
 * shortened paper cases at n = 50:
 * - the deployment's first 60 s (payout and the tension's answer) against
 *   RK4 at 20 ms: the accuracy targets of sim/src/system/README.md, tension
 *   RMS difference <= 0.5 % of 311.38 N, stand-off within 0.05 % over the
 *   run, the scope within 1 cm;
 * - station keeping's first 20 s, from its straight start across the flow
 *   through its settling, at the scenario's step (5 ms: the violent start
 *   needs it) against RK4 at 2.5 ms: the same targets and the same settle
 *   tick; and at 0.1 s the measured misses asserted as bounds (why the
 *   scenario does not use one step per tick; README.md);
 * - a tension limit cycle (tests/sim_app/data/limit_cycle.ini: n = 20, a 1 s
 *   winch) whose vehicle saturates its thrust and releases it every few
 *   ticks, on both stiff-stable steps at 0.1 s against RK4 at 10 ms: the
 *   lambda solve converges at every step (it failed at 5.6 s when the
 *   implicit step decided the thrust limiter at the step's start), the
 *   constraint holds, the tension follows RK4's.
 * The references are RK4 at the largest step whose own error is far below
 * the tolerance (the reference step sets most of this test's cost): measured
 * against RK4 at half or less of it over the same spans, RK4 at 2.5 ms is
 * within 9.3e-7 N RMS of RK4 at 1 ms on station keeping, RK4 at 20 ms within
 * 1.3e-4 N RMS of RK4 at 10 ms on the deployment, both with the same settle
 * tick, stand-off and scope to 1e-10: 10^4 times and more below the 1.56 N
 * tolerance, so the differences asserted are the integrator's, as they were
 * against RK4 at 1 ms and 10 ms (the same 0.083 N and 0.035 N RMS).
 * The full cases are measured by `make bench-accuracy`. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cablesim/link_inproc.h"
#include "cablesim/quantize.h"
#include "scenario_ctrl.h"
#include "summary.h"
#include "cablesim/system.h"

#define TICK_S 0.1

typedef struct {
    cs_system_t *sys;
    cs_link_t *link;
    cs_summary_t sum;
    long steps_per_tick;
} run_t;

static cs_scenario_t sc;
static cm_params_t params;
static char err[512];

/* A run of the given integrator from the start in from. */
static void open_run(run_t *r, const cs_system_t *from, int integrator, double dt_s)
{
    cs_system_model_t m = sc.model;
    m.integrator = integrator;
    m.dt_s = dt_s;
    r->sys = cs_system_new(&m, err, sizeof err);
    if (!r->sys)
        fail_msg("%s", err);
    assert_int_equal(cs_system_copy_state(r->sys, from), 0);
    r->steps_per_tick = lround(TICK_S / dt_s);
    r->link = cs_link_inproc_open(&params, err, sizeof err);
    if (!r->link)
        fail_msg("%s", err);
    cs_summary_init(&r->sum, sc.transient_s);
}

/* One control tick: sensors out, command in, held over the tick's steps. */
static void tick(run_t *r, uint32_t k, const cm_operator_t *op, cs_system_obs_t *obs)
{
    cs_system_observe(r->sys, obs);
    cm_sensor_t sensor;
    cm_command_t cmd;
    assert_int_equal(cs_quantize_sensor(obs, k, &sensor, err, sizeof err), 0);
    if (r->link->exchange(r->link->ctx, &sensor, op, &cmd, err, sizeof err) != 0)
        fail_msg("%s", err);
    cs_command_si_t si;
    cs_command_to_si(&cmd, &si);
    const cs_system_cmd_t c = {.ship_speed_cmd_mps = sc.ship_speed_cmd_mps,
                               .payout_rate_cmd_mps = si.payout_rate_cmd_mps,
                               .vehicle_speed_cmd_mps = si.vehicle_speed_cmd_mps,
                               .vehicle_depth_cmd_m = sc.vehicle_depth_cmd_m};
    cs_system_set_cmd(r->sys, &c);
    cs_summary_add(&r->sum, obs->t_s, obs->scope_m, si.scope_goal_m, obs->tension_n, si.tension_goal_n,
                   obs->constraint_error_m, obs->lambda_iterations, obs->lambda_failures);
    /* the goals in force are the operator's (both overridden, as given) */
    cs_summary_add_controller(&r->sum, cmd.mode, cmd.status, 1, NULL);
    for (long i = 0; i < r->steps_per_tick; i++)
        if (cs_system_step(r->sys, err, sizeof err) != 0)
            fail_msg("t = %.1f s: %s", obs->t_s, err);
}

typedef struct {
    double tension_rms_n, tension_moved_n, tension_min_n, tension_max_n, final_scope_m, dscope_m,
        settle_ref_s, settle_s, standoff_max, constraint_max_m;
    int failures;
    long stiff_steps;
} diff_t;

/* The scenario's first t_end_s, its operator command of t = 0 applied, on
 * RK4 at ref_dt_s and on integrator at dt_s, from one start. */
static void run_case_on(const char *path, double t_end_s, double ref_dt_s, int integrator, double dt_s,
                        diff_t *d)
{
    if (cs_scenario_load_all(path, &sc, &params, err, sizeof err) != 0)
        fail_msg("%s", err);
    cs_system_t *start = cs_system_new(&sc.model, err, sizeof err);
    if (!start)
        fail_msg("%s", err);
    if (sc.initial == CS_INITIAL_STRAIGHT)
        assert_int_equal(
            cs_system_init_straight(start, sc.initial_scope_m, sc.ship_speed_cmd_mps, sc.initial_dir), 0);
    else if (cs_system_init_steady(start, sc.initial_scope_m, sc.ship_speed_cmd_mps, sc.vehicle_depth_cmd_m,
                                   sc.initial_tension_n, err, sizeof err) != 0)
        fail_msg("%s", err);
    run_t ref, run;
    open_run(&ref, start, CS_INTEGRATOR_RK4, ref_dt_s);
    /* the scenario's integrator: the default */
    assert_int_equal(sc.model.integrator, CS_INTEGRATOR_EXTRAPOLATED);
    open_run(&run, start, integrator, dt_s);
    cs_system_free(start);
    const cs_op_event_t *ev = &sc.events[0];
    assert_true(ev->t_s == 0.0 && ev->scope_override && ev->tension_override);
    cm_operator_t op;
    memset(&op, 0, sizeof op);
    op.mode_request = (uint8_t)ev->mode;
    op.override_scope = 1;
    op.scope_goal_mm = (int32_t)lround(ev->scope_goal_m * 1e3);
    op.override_tension = 1;
    op.tension_goal_cn = (int32_t)lround(ev->tension_goal_n * 1e2);
    op.op_seq = 1;
    const double tow_x = sc.model.ship.tow_point_m[0];
    double sum_dt2 = 0.0;
    long ticks = 0;
    cs_system_obs_t a, b;
    memset(&a, 0, sizeof a);
    memset(&b, 0, sizeof b);
    memset(d, 0, sizeof *d);
    d->tension_min_n = INFINITY;
    for (uint32_t k = 0; k * TICK_S <= t_end_s + 1e-9; k++) {
        tick(&ref, k, &op, &a);
        tick(&run, k, &op, &b);
        const double sa = a.uuv_pos_m[0] - (a.ship_pos_m[0] + tow_x);
        const double sb = b.uuv_pos_m[0] - (b.ship_pos_m[0] + tow_x);
        sum_dt2 += (a.tension_n - b.tension_n) * (a.tension_n - b.tension_n);
        d->standoff_max = fmax(d->standoff_max, fabs(sb - sa) / fabs(sa));
        d->tension_moved_n = fmax(d->tension_moved_n, fabs(a.tension_n - sc.initial_tension_n));
        d->tension_min_n = fmin(d->tension_min_n, a.tension_n);
        d->tension_max_n = fmax(d->tension_max_n, a.tension_n);
        d->constraint_max_m = fmax(d->constraint_max_m, b.constraint_error_m);
        ticks++;
    }
    d->tension_rms_n = sqrt(sum_dt2 / ticks);
    d->final_scope_m = a.scope_m;
    d->dscope_m = fabs(a.scope_m - b.scope_m);
    d->settle_ref_s = cs_summary_settling_time(&ref.sum);
    d->settle_s = cs_summary_settling_time(&run.sum);
    d->failures = b.lambda_failures;
    d->stiff_steps = b.stiff_steps;
    printf(
        "%s, %.0f s, %s %g s vs RK4 %g ms: tension RMS %.3f N (%.3f %% of 311.38 N; the tension "
        "moved up to %.1f N), scope %.3f m, final difference %.2f mm, settled at %.1f s vs %.1f s (-1: not "
        "yet), stand-off max %.2e, |e| max %.2e m\n",
        path, t_end_s, cs_integrator_name(integrator), dt_s, 1e3 * ref_dt_s, d->tension_rms_n,
        100 * d->tension_rms_n / 311.38, d->tension_moved_n, b.scope_m, 1e3 * d->dscope_m, d->settle_s,
        d->settle_ref_s, d->standoff_max, d->constraint_max_m);
    for (int i = 0; i < 2; i++) {
        run_t *r = i ? &run : &ref;
        r->link->close(r->link->ctx);
        cs_system_free(r->sys);
    }
}

static void run_case(const char *path, double t_end_s, double ref_dt_s, double dt_s, diff_t *d)
{
    run_case_on(path, t_end_s, ref_dt_s, CS_INTEGRATOR_EXTRAPOLATED, dt_s, d);
    assert_int_equal(sc.model.cable.n, 50);
}

static void assert_accurate(const diff_t *d)
{
    assert_true(d->tension_moved_n > 5.0); /* a transient, not a steady state */
    assert_true(d->tension_rms_n <= 0.005 * 311.38);
    assert_true(d->standoff_max <= 5e-4);
    assert_int_equal(d->failures, 0);
    assert_int_equal(d->stiff_steps, 0);
}

/* The deployment's first 60 s: the payout starts and the tension answers
 * (it does not settle before t = 630 s). */
static void test_deploy_start(void **state)
{
    (void)state;
    diff_t d;
    run_case("sim/scenarios/deploy.ini", 60.0, 0.02, 0.1, &d);
    assert_accurate(&d);
    assert_true(d.final_scope_m > 495.0); /* it paid out */
    assert_true(d.dscope_m <= 0.01);
    assert_true(d.settle_s < 0 && d.settle_ref_s < 0);
}

/* Station keeping's first 20 s, settling at 13.7 s. */
static void test_stationkeep_start(void **state)
{
    (void)state;
    diff_t d;
    /* the scenario's own step: the targets against RK4 at 2.5 ms */
    if (cs_scenario_load_all("sim/scenarios/stationkeep.ini", &sc, &params, err, sizeof err) != 0)
        fail_msg("%s", err);
    const double dt_s = sc.model.dt_s;
    assert_true(fabs(dt_s - 0.005) < 1e-12);
    run_case("sim/scenarios/stationkeep.ini", 20.0, 0.0025, dt_s, &d);
    assert_accurate(&d); /* measured 0.083 N RMS (0.027 %) over these 20 s */
    assert_true(d.dscope_m <= 0.01);
    assert_true(d.settle_ref_s > 13.0 && d.settle_ref_s < 15.0);
    assert_true(fabs(d.settle_s - d.settle_ref_s) <= 0.01 * d.settle_ref_s); /* the same tick */
#ifndef __SANITIZE_ADDRESS__ /* the sanitized build checks memory; the numbers once are enough */
    /* one step per tick misses here: tension RMS over these 20 s and the
     * settle time are bounded by what was measured (README.md) */
    run_case("sim/scenarios/stationkeep.ini", 20.0, 0.0025, 0.1, &d);
    assert_true(d.tension_moved_n > 5.0);
    assert_true(d.tension_rms_n > 0.005 * 311.38); /* a miss: measured 2.9 % over these 20 s */
    assert_true(d.tension_rms_n <= 0.04 * 311.38);
    assert_true(d.settle_ref_s > 0.0 && d.settle_s > 0.0);
    assert_true(fabs(d.settle_s - d.settle_ref_s) <= 0.1 * d.settle_ref_s); /* measured 8.8 % */
    assert_true(d.dscope_m <= 0.01);
    assert_true(d.standoff_max <= 5e-4);
#endif
}

/* The limit cycle's first 10 s (RK4's tension swings over about 287..396 N,
 * the thrust limiter switching within steps) on both stiff-stable steps at
 * 0.1 s. Each step's lambda solve must converge (tick() fails the test on a
 * failed step). Bounds: |e| below 1 mm (measured 1.8e-6 m); the tension RMS
 * difference from RK4 at 10 ms within 1 % of the 311.38 N goal on the
 * second-order step (measured 1.04 N, 0.34 %) and 3 % on the first-order step
 * (measured 6.95 N, 2.2 %), against a swing of more than 80 N, so that a
 * cycle of another amplitude or phase fails. */
static void test_limit_cycle_start(void **state)
{
    (void)state;
    static const struct {
        int integrator;
        double rms_bound;
    } cases[] = {{CS_INTEGRATOR_EXTRAPOLATED, 0.01}, {CS_INTEGRATOR_SEMI_IMPLICIT, 0.03}};
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        diff_t d;
        run_case_on("tests/sim_app/data/limit_cycle.ini", 10.0, 0.01, cases[i].integrator, 0.1, &d);
        assert_int_equal(sc.model.cable.n, 20);
        assert_int_equal(d.failures, 0);
        assert_true(d.tension_max_n - d.tension_min_n > 80.0); /* the cycle */
        assert_true(d.constraint_max_m < 1e-3);
        assert_true(d.tension_rms_n <= cases[i].rms_bound * 311.38);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_deploy_start),
        cmocka_unit_test(test_stationkeep_start),
        cmocka_unit_test(test_limit_cycle_start),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
