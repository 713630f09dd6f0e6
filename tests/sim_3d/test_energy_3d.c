/* The cable's energy balance through the product's integrators: a ship
 * speeding up or turning in a cross current, the tip held at a fixed offset
 * (CS_TIP_HELD), at a fixed scope and paying out. The work done by the tow
 * point and the tip, integrated along the run, must equal the cable's change in
 * energy plus what drag and the hinge dampers dissipated plus the payout's
 * terms (cable_energy.h), to the integrator's error: first order for the
 * semi-implicit step, second for its extrapolation (the default). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "cablesim/cable_energy.h"
#include "cablesim/sys_parts.h"
#include "cablesim/system.h"

static char err[256];

/* The held point: accelerates with the tow point, no compliance. */
static void held_accel(void *ctx, const double lambda_n[3], double acc[3], double dacc_dlambda[9])
{
    (void)lambda_n;
    memcpy(acc, ctx, 3 * sizeof(double));
    memset(dacc_dlambda, 0, 9 * sizeof(double));
}

typedef struct {
    double E_j, P_w;     /* the cable's energy and the sum of the powers */
    double tow_w, tip_w; /* the boundaries' */
    double loss_w;       /* drag's dissipation + the dampers' (>= 0) */
    double current_w;    /* the current's work through the drag */
    double payout_w;     /* Eq. 26 + the payout's mass and stretch terms */
} balance_now_t;

/* E and the powers at the system's current state, for the plain equations:
 * lambda from the held tip's stabilized constraint at this state, as the ODE
 * has it (not the implicit step's). */
static void balance_now(cs_system_t *s, const double offset[3], cs_cable_work_t *w, double *qdd,
                        balance_now_t *b)
{
    const cs_system_model_t *m = cs_system_model(s);
    cs_system_tip_t tip;
    cs_system_tip_state(s, &tip);
    cs_cable_state_t cs = *cs_system_cable_state(s);
    double G[3], H[9], P[3], vP[3];
    assert_int_equal(cs_cable_aba(&m->cable, &cs, &tip.env, w, G, H), 0);
    cs_cable_work_tip(w, P, vP);
    double kterm[3];
    for (int i = 0; i < 3; i++) {
        const double e = P[i] - tip.env.tow_pos_m[i] - offset[i], ed = vP[i] - tip.env.tow_vel_mps[i];
        kterm[i] = m->constraint.k1 * ed + m->constraint.k2 * e + m->constraint.k3 * tip.eint[i];
    }
    double lambda[3] = {0.0, 0.0, 0.0};
    cs_lambda_result_t lr;
    cs_constraint_model_t c = m->constraint;
    c.solver = CS_LAMBDA_NEWTON;
    assert_int_equal(cs_lambda_solve(&c, G, H, kterm, held_accel, tip.env.tow_acc_mps2, lambda, &lr), 0);
    cs_cable_aba_qdd(&m->cable, w, lambda, qdd);
    cs_cable_power_t p;
    assert_int_equal(cs_cable_power(&m->cable, &cs, &tip.env, qdd, lambda, &p), 0);
    cs_cable_energy_t e;
    assert_int_equal(cs_cable_energy_parts(&m->cable, &cs, &tip.env, &e), 0);
    b->E_j = e.total_j;
    b->P_w = p.total_w;
    b->tow_w = p.tow_w;
    b->tip_w = p.tip_w;
    b->loss_w = p.drag_dissipation_w - p.damper_w;
    b->current_w = p.current_w;
    b->payout_w = p.flux_force_w + p.payout_mass_w + p.payout_stretch_w;
}

typedef struct {
    double residual_j; /* max |E - E0 - W| along the run */
    double tow_j, tip_j, loss_j, current_j, payout_j, dE_j;
    double heading_end_rad;
    double turn_residual_j; /* max |R(t) - R(t_turn)| once the ship turns (R = E - E0 - W) */
    double turn_start_s;
} balance_run_t;

/* payout: 0.5 m/s commanded; turn: the ship at a steady 1.5 m/s is told to
 * turn 90 deg to port (it turns where the held tip was, README "Turns"), the
 * tow point swinging round on the hull's lever arm; else it speeds up from 1
 * to 2 m/s. */
static void run(int integrator, double dt, int payout, int turn, balance_run_t *out)
{
    const int n = 10;
    const double S = 100.0, V0 = turn ? 1.5 : 1.0, duration = turn ? 150.0 : 60.0;
    cs_system_model_t m;
    cs_system_model_default(&m, n);
    m.constraint.tip_mode = CS_TIP_HELD;
    m.integrator = integrator;
    m.dt_s = dt;
    /* a sharp turn (the default limit is a towing turn's 0.2 deg/s): the test
     * is of the tow point's kinematics on the hull, not of operations */
    m.ship.max_turn_rate_rps = 2.0 * 3.14159265358979323846 / 180.0;
    /* start: the still-water steady tow at V0 */
    double dir[3 * 10];
    cs_steady_req_t rq = {
        .ship_speed_mps = V0, .depth_m = 30.0, .scope_m = S, .tension_n = 150.0, .n_rods = n, .rod_dir = dir};
    cs_steady_result_t r;
    assert_int_equal(cs_steady_solve(&m, &rq, &r), 0);
    assert_true(r.exists);
    /* then a current across and along the track */
    m.current.n_points = 1;
    m.current.vel_mps[0][0] = 0.2;
    m.current.vel_mps[0][1] = 0.3;
    cs_system_t *s = cs_system_new(&m, err, sizeof err);
    assert_non_null(s);
    assert_int_equal(cs_system_init_shape(s, S, V0, dir), 0);
    cs_system_cmd_t cmd = {.ship_speed_cmd_mps = turn ? V0 : 2.0,
                           .payout_rate_cmd_mps = payout ? 0.5 : 0.0,
                           .vehicle_speed_cmd_mps = V0,
                           .vehicle_depth_cmd_m = 30.0,
                           .ship_heading_cmd_rad = turn ? 0.5 * 3.14159265358979323846 : 0.0};
    cs_system_set_cmd(s, &cmd);
    cs_system_obs_t o;
    cs_system_observe(s, &o);
    double offset[3];
    for (int i = 0; i < 3; i++)
        offset[i] = o.node_pos_m[3 * n + i] - o.ship_pos_m[i] - m.ship.tow_point_m[i];
    cs_cable_work_t *w = cs_cable_work_new(&m.cable);
    assert_non_null(w);
    double qdd[20];
    balance_now_t b0, b = {0}, prev;
    balance_now(s, offset, w, qdd, &b0);
    prev = b0;
    memset(out, 0, sizeof *out);
    double W = 0.0, R_turn = 0.0;
    int turning = 0;
    const int steps = (int)lround(duration / dt);
    for (int k = 1; k <= steps; k++) {
        if (cs_system_step(s, err, sizeof err) != 0)
            fail_msg("step %d: %s", k, err);
        balance_now(s, offset, w, qdd, &b);
        /* trapezoid: O(dt^2), the extrapolated step's order */
        W += 0.5 * dt * (prev.P_w + b.P_w);
        out->tow_j += 0.5 * dt * (prev.tow_w + b.tow_w);
        out->tip_j += 0.5 * dt * (prev.tip_w + b.tip_w);
        out->loss_j += 0.5 * dt * (prev.loss_w + b.loss_w);
        out->current_j += 0.5 * dt * (prev.current_w + b.current_w);
        out->payout_j += 0.5 * dt * (prev.payout_w + b.payout_w);
        const double R = b.E_j - b0.E_j - W;
        out->residual_j = fmax(out->residual_j, fabs(R));
        if (turn) {
            cs_system_observe(s, &o);
            if (turning == 0 && fabs(o.ship_yaw_rate_rps) > 0.0) {
                turning = 1;
                R_turn = R;
                out->turn_start_s = k * dt;
            }
            if (turning)
                out->turn_residual_j = fmax(out->turn_residual_j, fabs(R - R_turn));
        }
        prev = b;
    }
    out->dE_j = b.E_j - b0.E_j;
    cs_system_observe(s, &o);
    out->heading_end_rad = o.ship_heading_rad;
    cs_cable_work_free(w);
    cs_system_free(s);
}

/* Tolerance, from the integrators' orders: the residual must fall by 2^p per
 * halving of dt (asserted within a factor 1.35 of it: order p +- 0.45) over
 * 25, 12.5 and 6.25 ms, and be below 1e-4 of the energy dissipated at every
 * step. Measured: first order 4.0e-2, 2.1e-2, 1.1e-2 J (ratios 1.92, 1.93) of
 * 2385 J lost; extrapolated 1.05e-2, 3.0e-3, 7.8e-4 J (3.51, 3.85), paying out
 * 1.06e-2, 3.1e-3, 8.0e-4 J (3.46, 3.82), through the 90 deg turn (the tow
 * point swinging on the lever arm; a wrong centripetal or tangential term in
 * its acceleration would leave a residual that does not shrink) 1.9e-2,
 * 5.3e-3, 1.4e-3 J (3.58, 3.88) of 25.4 kJ lost, of which from the turn's
 * start on 6.1e-3, 1.2e-3, 2.2e-4 J (5.1, 5.4). At the product's 0.1 s tick the
 * balance closes to 6.3e-5 (first order) and 3.4e-5 (extrapolated) of the
 * loss, but the extrapolated step is not yet in its asymptotic range there
 * (ratio 2.5 from 0.1 to 0.05 s), hence the finer steps for the order. */
#ifdef __SANITIZE_ADDRESS__
/* The sanitized build checks memory and UB: the two coarser steps run the same
 * code (4/7 less time) and one ratio is asserted; the plain build runs all three. */
#define N_DT 2
#else
#define N_DT 3
#endif
static void check(int integrator, int payout, int turn, int order)
{
    const double dts[3] = {0.025, 0.0125, 0.00625};
    balance_run_t b[3];
    for (int i = 0; i < N_DT; i++)
        run(integrator, dts[i], payout, turn, &b[i]);
    const balance_run_t *x = &b[N_DT - 1];
    printf(
        "  %s, %s%s, %s: tow work %.1f J, tip %.1f J, current %.1f J, lost %.1f J, payout terms %.1f J, dE "
        "%.1f J\n",
        cs_integrator_name(integrator), payout ? "paying out" : "fixed scope", turn ? ", 90 deg turn" : "",
        turn ? "150 s" : "60 s", x->tow_j, x->tip_j, x->current_j, x->loss_j, x->payout_j, x->dE_j);
    for (int i = 0; i < N_DT; i++)
        printf("    dt %.5f s: max |E - E0 - W| %.4e J (%.2e of the loss)\n", dts[i], b[i].residual_j,
               b[i].residual_j / x->loss_j);
    const double want = (double)(1 << order);
    for (int i = 0; i < N_DT - 1; i++) {
        const double ratio = b[i].residual_j / b[i + 1].residual_j;
        printf("    ratio %.2f (order %d: %.0f)\n", ratio, order, want);
        assert_true(ratio > want / 1.35 && ratio < want * 1.35);
    }
    for (int i = 0; i < N_DT; i++)
        assert_true(b[i].residual_j < 1e-4 * x->loss_j);
    assert_true(x->loss_j > 10.0 && fabs(x->tow_j) > 10.0 && fabs(x->tip_j) > 10.0);
    if (payout)
        assert_true(fabs(x->payout_j) > 10.0);
    if (turn) {
        printf("    heading at the end %.1f deg; from the turn's start (%.1f s) on:",
               x->heading_end_rad * 180.0 / 3.14159265358979323846, x->turn_start_s);
        for (int i = 0; i < N_DT; i++)
            printf(" %.3e J", b[i].turn_residual_j);
        printf("\n");
        assert_true(x->heading_end_rad > 1.4); /* it did turn */
        for (int i = 0; i < N_DT - 1; i++) {
            const double ratio = b[i].turn_residual_j / b[i + 1].turn_residual_j;
            printf("    ratio through the turn %.2f\n", ratio);
            /* at least second order; measured 5.1, 5.4 here and 4.1 from 6.25
             * to 3.125 ms: the asymptotic 4 approached from above */
            assert_true(ratio > 3.0 && ratio < 6.5);
        }
    }
}

static void test_energy_semi_implicit_fixed(void **st)
{
    (void)st;
    check(CS_INTEGRATOR_SEMI_IMPLICIT, 0, 0, 1);
}

static void test_energy_extrapolated_fixed(void **st)
{
    (void)st;
    check(CS_INTEGRATOR_EXTRAPOLATED, 0, 0, 2);
}

static void test_energy_extrapolated_payout(void **st)
{
    (void)st;
    check(CS_INTEGRATOR_EXTRAPOLATED, 1, 0, 2);
}

static void test_energy_extrapolated_turn(void **st)
{
    (void)st;
    check(CS_INTEGRATOR_EXTRAPOLATED, 0, 1, 2);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_energy_semi_implicit_fixed),
        cmocka_unit_test(test_energy_extrapolated_fixed),
        cmocka_unit_test(test_energy_extrapolated_payout),
        cmocka_unit_test(test_energy_extrapolated_turn),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
