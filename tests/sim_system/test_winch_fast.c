/* The fast electric winch (cablesim/winch_fast.h) against the analytic
 * response of a first-order lag: the step inside the limits, the
 * acceleration-limited ramp and its exponential tail, the rate limit, the
 * power limit (T v = P) and the rate limit falling with tension; and the
 * part in the system: chosen by the model's part_model, its payout rate
 * through the semi-implicit step equal to that step's exact discrete lag;
 * and in a towed run under each integrator, its discrete lag exactly. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "cablesim/sys_part.h"

static cs_winch_fast_model_t fast(void)
{
    cs_system_model_t m;
    cs_system_model_default(&m, 1);
    return m.winch_fast;
}

/* RK4 on r' = a(r) (the rate under a constant command and tension). */
static double run(const cs_winch_fast_model_t *w, double r, double cmd, double tension, double t_s, double h)
{
    const long steps = lround(t_s / h);
    for (long i = 0; i < steps; i++) {
        const double k1 = cs_winch_fast_accel(w, r, cmd, tension);
        const double k2 = cs_winch_fast_accel(w, r + 0.5 * h * k1, cmd, tension);
        const double k3 = cs_winch_fast_accel(w, r + 0.5 * h * k2, cmd, tension);
        const double k4 = cs_winch_fast_accel(w, r + h * k3, cmd, tension);
        r += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    return r;
}

/* Inside the limits (a step of 0.2 m/s: 0.2 / tau = 1.33 m/s^2 below the
 * acceleration limit) the rate is c (1 - exp(-t / tau)). RK4 at 1 ms on
 * tau = 0.15 s is exact to (h / tau)^4 / 120 ~ 1e-11 of c. */
static void test_step_inside_limits(void **st)
{
    (void)st;
    const cs_winch_fast_model_t w = fast();
    assert_true(w.time_constant_s >= 0.1 && w.time_constant_s <= 0.2);
    const double c = 0.2;
    assert_true(c / w.time_constant_s < w.max_accel_mps2);
    for (double t = 0.05; t <= 1.0; t += 0.05) {
        const double r = run(&w, 0.0, c, 0.0, t, 1e-3);
        assert_true(fabs(r - c * (1.0 - exp(-t / w.time_constant_s))) < 1e-9 * c);
    }
}

/* A step to the rate limit from rest: the lag's demand (c - r) / tau starts
 * above the acceleration limit a, so r = a t up to r1 = c - a tau (at t1 =
 * r1 / a), then c - a tau exp(-(t - t1) / tau). Never above c. The kink at
 * t1 costs RK4 its order there: 1e-7 of c at 0.1 ms. */
static void test_acceleration_then_lag(void **st)
{
    (void)st;
    const cs_winch_fast_model_t w = fast();
    const double c = w.max_rate_mps, a = w.max_accel_mps2, tau = w.time_constant_s;
    const double r1 = c - a * tau, t1 = r1 / a;
    assert_true(r1 > 0.0);
    for (double t = 0.1; t <= 3.0; t += 0.1) {
        const double want = t <= t1 ? a * t : c - a * tau * exp(-(t - t1) / tau);
        const double r = run(&w, 0.0, 10.0 * c, 0.0, t, 1e-4);
        assert_true(fabs(r - want) < 1e-7 * c);
        assert_true(r <= c * (1.0 + 1e-12));
    }
    /* the acceleration itself never beyond the limit, either way */
    assert_true(fabs(cs_winch_fast_accel(&w, 0.0, 100.0, 0.0) - a) < 1e-12);
    assert_true(fabs(cs_winch_fast_accel(&w, 0.0, -100.0, 0.0) + a) < 1e-12);
}

/* The rate limit is max_rate up to P / max_rate of tension, P / T above: the
 * power T v at the limit never passes P, and equals it above the corner. */
static void test_power_limit(void **st)
{
    (void)st;
    const cs_winch_fast_model_t w = fast();
    const double corner = w.max_power_w / w.max_rate_mps;
    assert_true(fabs(cs_winch_fast_rate_limit(&w, 0.0) - w.max_rate_mps) < 1e-12);
    assert_true(fabs(cs_winch_fast_rate_limit(&w, 0.5 * corner) - w.max_rate_mps) < 1e-12);
    double prev = w.max_rate_mps;
    for (double T = corner; T < 20.0 * corner; T *= 1.25) {
        const double lim = cs_winch_fast_rate_limit(&w, T);
        assert_true(fabs(T * lim - w.max_power_w) < 1e-9 * w.max_power_w);
        assert_true(lim <= prev);
        prev = lim;
        /* the tension's sign does not matter (its magnitude is the load) */
        assert_true(cs_winch_fast_rate_limit(&w, -T) == lim);
    }
    /* commanded full speed at 3 corners of tension: it settles on P / T, the
     * lag's tail from there on the exact exponential (RK4 at 1 ms) */
    const double T = 3.0 * corner, lim = w.max_power_w / T;
    const double r = run(&w, 0.0, w.max_rate_mps, T, 3.0, 1e-3);
    assert_true(fabs(r - lim) < 1e-6 * lim);
    assert_true(r * T <= w.max_power_w * (1.0 + 1e-9));
    /* paying out faster than the limit the tension allows now: the lag
     * brings it down at no more than the acceleration limit */
    assert_true(cs_winch_fast_accel(&w, w.max_rate_mps, w.max_rate_mps, T) == -w.max_accel_mps2);
}

/* The part in the system: the paper's winch by default, the fast one when
 * chosen; through the semi-implicit step (the winch explicit in it: rate +=
 * h a) a free hanging cable's payout rate after k steps of h is exactly the
 * discrete lag c (1 - (1 - h / tau)^k), to round-off. */
static void test_part_in_the_system(void **st)
{
    (void)st;
    cs_system_model_t m;
    cs_system_model_default(&m, 5);
    assert_ptr_equal(cs_part_of(&m, CS_PART_WINCH), &cs_part_winch);
    assert_ptr_equal(cs_part_of_role(CS_PART_WINCH, 1), &cs_part_winch_fast);
    assert_string_equal(cs_part_winch_fast.name, "fast");
    assert_non_null(cs_part_of_role(CS_PART_WINCH, 2)); /* the ideal winch */
    assert_null(cs_part_of_role(CS_PART_WINCH, 3));
    m.part_model[CS_PART_WINCH] = 1;
    m.constraint.tip_mode = CS_TIP_FREE;
    m.integrator = CS_INTEGRATOR_SEMI_IMPLICIT;
    m.dt_s = 0.01;
    char err[256] = "";
    cs_system_t *s = cs_system_new(&m, err, sizeof err);
    assert_non_null(s);
    const double down[3] = {0.0, 0.0, -1.0};
    assert_int_equal(cs_system_init_straight(s, 100.0, 0.0, down), 0);
    cs_system_cmd_t cmd = {.payout_rate_cmd_mps = 0.25, .vehicle_depth_cmd_m = 100.0};
    cs_system_set_cmd(s, &cmd);
    const double tau = m.winch_fast.time_constant_s, h = m.dt_s;
    for (int k = 1; k <= 100; k++) {
        assert_int_equal(cs_system_step(s, err, sizeof err), 0);
        cs_system_obs_t o;
        cs_system_observe(s, &o);
        assert_true(fabs(o.payout_rate_mps - 0.25 * (1.0 - pow(1.0 - h / tau, k))) < 1e-13);
    }
    cs_system_free(s);
    /* a model naming no registered winch is refused by name */
    m.part_model[CS_PART_WINCH] = 7;
    assert_null(cs_system_new(&m, err, sizeof err));
    assert_non_null(strstr(err, "part_model[2]"));
}

/* The drive's tension mode: its rate command is k (T_line - T_set), through
 * the same lag and limits, and the rate mode's command is ignored. A cable
 * hanging still from the winch (tension T0 at the top), the set-point 0.5 N
 * below T0: one semi-implicit step of h from rest gives the discrete lag's
 * first step, rate = c h / tau with c = k (T0 - T_set) (inside the
 * acceleration limit), to round-off. (A closed loop on this hanging line
 * would be unstable, as its tension grows with payout; on a tow the
 * sheave's tension falls with payout.) */
static void test_tension_mode_commands_k_times_the_error(void **st)
{
    (void)st;
    cs_system_model_t m;
    cs_system_model_default(&m, 5);
    m.part_model[CS_PART_WINCH] = 1;
    m.constraint.tip_mode = CS_TIP_FREE;
    m.integrator = CS_INTEGRATOR_SEMI_IMPLICIT;
    m.dt_s = 0.01;
    char err[256] = "";
    cs_system_t *s = cs_system_new(&m, err, sizeof err);
    assert_non_null(s);
    const double down[3] = {0.0, 0.0, -1.0};
    assert_int_equal(cs_system_init_straight(s, 100.0, 0.0, down), 0);
    cs_system_cmd_t hold = {.vehicle_depth_cmd_m = 100.0};
    cs_system_set_cmd(s, &hold);
    cs_system_obs_t o;
    for (int k = 0; k < 100; k++) /* let it hang still */
        assert_int_equal(cs_system_step(s, err, sizeof err), 0);
    cs_system_observe(s, &o);
    assert_true(fabs(o.payout_rate_mps) < 1e-12);
    const double t0 = o.tow_tension_n;
    assert_true(t0 > 1.0); /* 3.4 N: the cable's wet weight */
    const cs_winch_fast_model_t *w = &m.winch_fast;
    const double c = w->tension_gain_mps_per_n * 0.5;
    assert_true(c / w->time_constant_s < w->max_accel_mps2);
    cs_system_cmd_t cmd = {.payout_rate_cmd_mps = -0.25, /* ignored in tension mode */
                           .vehicle_depth_cmd_m = 100.0,
                           .sheave_tension_cmd_n = t0 - 0.5,
                           .drive_tension_mode = 1};
    cs_system_set_cmd(s, &cmd);
    assert_int_equal(cs_system_step(s, err, sizeof err), 0);
    cs_system_observe(s, &o);
    assert_true(fabs(o.payout_rate_mps - c * m.dt_s / w->time_constant_s) < 1e-12);
    /* rate mode again: the rate command acts, the set-point does not */
    cmd.drive_tension_mode = 0;
    cs_system_set_cmd(s, &cmd);
    const double r1 = o.payout_rate_mps;
    assert_int_equal(cs_system_step(s, err, sizeof err), 0);
    cs_system_observe(s, &o);
    assert_true(fabs(o.payout_rate_mps - (r1 + (-0.25 - r1) * m.dt_s / w->time_constant_s)) < 1e-12);
    cs_system_free(s);
}

/* A towed run (the vehicle's tip constrained, the steady tow of the
 * paper's operating point on the inextensible cable) with the rate command
 * held: the cable's tension answers the drum (hauling in pulls the vehicle),
 * but inside the limits nothing of the towed path may touch the rate. Its
 * error to the command then decays by each integrator's stability function
 * R(z), z = h / tau, per step, to round-off: the payout rate after k steps is
 * c (1 - R(z)^k), within the integrator's error of the analytic
 * c (1 - exp(-t / tau)), and the scope within its error of
 * L0 + c (t - tau (1 - exp(-t / tau))). (A closed loop with the paper's
 * tension law around this drive limit-cycles on this cable, sim/PARAMETERS.md
 * "The fast winch": that is the loop's, not the winch's; here no loop.) */
static double stability(int integrator, double z)
{
    if (integrator == CS_INTEGRATOR_SEMI_IMPLICIT) /* the winch explicit in the step */
        return 1.0 - z;
    if (integrator == CS_INTEGRATOR_EXTRAPOLATED) /* 2 (1 - z/2)^2 - (1 - z) */
        return 1.0 - z + 0.5 * z * z;
    return 1.0 - z + z * z / 2.0 - z * z * z / 6.0 + z * z * z * z / 24.0;
}

static void test_towed_run_follows_the_rate_command(void **st)
{
    (void)st;
    static const struct {
        int integrator;
        const char *name;
        double rate_tol, scope_tol_m; /* of |c| against the analytic lag; metres */
    } cases[] = {
        {CS_INTEGRATOR_SEMI_IMPLICIT, "semi-implicit", 0.02, 2e-3},
        {CS_INTEGRATOR_EXTRAPOLATED, "extrapolated", 1e-3, 2e-4},
        {CS_INTEGRATOR_RK4, "rk4", 1e-6, 1e-6},
    };
    const double scope0 = 487.68, speed = 1.8288, depth = 50.0, tension = 311.38;
    const double c = -0.1; /* hauling in; |c| / tau = 0.67 m/s^2, inside the acceleration limit */
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        cs_system_model_t m;
        cs_system_model_default(&m, 20);
        m.part_model[CS_PART_WINCH] = 1;
        m.integrator = cases[i].integrator;
        m.dt_s = 0.01;
        const cs_winch_fast_model_t *w = &m.winch_fast;
        assert_true(fabs(c) / w->time_constant_s < w->max_accel_mps2);
        char err[256] = "";
        cs_system_t *s = cs_system_new(&m, err, sizeof err);
        assert_non_null(s);
        int rc = cs_system_init_steady(s, scope0, speed, depth, tension, err, sizeof err);
        if (rc != 0)
            fprintf(stderr, "init_steady: %s\n", err);
        assert_int_equal(rc, 0);
        cs_system_obs_t o;
        cs_system_observe(s, &o);
        const double l0 = o.scope_m, t_start = o.tow_tension_n;
        assert_true(fabs(o.payout_rate_mps) < 1e-12);
        const cs_system_cmd_t cmd = {.ship_speed_cmd_mps = speed,
                                     .payout_rate_cmd_mps = c,
                                     .vehicle_speed_cmd_mps = speed,
                                     .vehicle_depth_cmd_m = depth};
        cs_system_set_cmd(s, &cmd);
        const double tau = w->time_constant_s, h = m.dt_s, r = stability(m.integrator, h / tau);
        double t_max = 0.0, e_max = 0.0;
        for (int k = 1; k <= 300; k++) {
            rc = cs_system_step(s, err, sizeof err);
            if (rc != 0)
                fprintf(stderr, "step %d: %s\n", k, err);
            assert_int_equal(rc, 0);
            cs_system_observe(s, &o);
            const double t = k * h, lag = exp(-t / tau);
            e_max = fmax(e_max, fabs(o.payout_rate_mps - c * (1.0 - lag)));
            assert_true(fabs(o.payout_rate_mps - c * (1.0 - pow(r, k))) < 1e-12);
            assert_true(fabs(o.scope_m - (l0 + c * (t - tau * (1.0 - lag)))) < cases[i].scope_tol_m);
            t_max = fmax(t_max, o.tow_tension_n);
            /* below the power limit's corner: the rate limit is max_rate, far above |c| */
            assert_true(o.tow_tension_n * w->max_rate_mps < w->max_power_w);
        }
        printf("%s: rate within %.3g of |c| of the analytic lag, tow tension %.1f -> max %.1f N\n",
               cases[i].name, e_max / fabs(c), t_start, t_max);
        assert_true(e_max < cases[i].rate_tol * fabs(c));
        /* the towed path: the vehicle felt the drum's pull */
        assert_true(t_max > t_start + 50.0);
        cs_system_free(s);
    }
}

static void test_bad_values_refused(void **st)
{
    (void)st;
    cs_system_model_t m;
    cs_system_model_default(&m, 5);
    char err[256] = "";
    m.winch_fast.max_power_w = 0.0;
    assert_null(cs_system_new(&m, err, sizeof err));
    assert_non_null(strstr(err, "winch_fast.max_power_w"));
    cs_system_model_default(&m, 5);
    m.winch_fast.time_constant_s = NAN;
    assert_null(cs_system_new(&m, err, sizeof err));
    assert_non_null(strstr(err, "winch_fast.time_constant_s"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_step_inside_limits),
        cmocka_unit_test(test_acceleration_then_lag),
        cmocka_unit_test(test_power_limit),
        cmocka_unit_test(test_part_in_the_system),
        cmocka_unit_test(test_tension_mode_commands_k_times_the_error),
        cmocka_unit_test(test_towed_run_follows_the_rate_command),
        cmocka_unit_test(test_bad_values_refused),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
