/* The ideal tension-regulating winch (cablesim/winch_ideal.h), the floor of
 * the comparisons at sea: in rate mode it pays out its command within one
 * step; in tension mode its drum is a pure torque source, M L'' = T_line -
 * T_set, and on a tow of the elastic tether it holds the sheave's tension at
 * the set-point (the boundary condition on the cable's top end) from a start
 * away from it, paying out what that takes. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "cablesim/sys_part.h"

static int ideal_index(void)
{
    for (int i = 0; cs_part_of_role(CS_PART_WINCH, i); i++)
        if (strcmp(cs_part_of_role(CS_PART_WINCH, i)->name, "ideal") == 0)
            return i;
    fail_msg("no winch part named ideal");
    return -1;
}

/* The law itself: (T - T_set) / M in tension mode, (c - r) / dt otherwise. */
static void test_accel(void **st)
{
    (void)st;
    const cs_winch_ideal_model_t w = {.drum_mass_kg = 5.0};
    assert_true(cs_winch_ideal_accel(&w, 1, 300.0, 290.0, 0.7, -9.0, 0.01) == 2.0);
    assert_true(cs_winch_ideal_accel(&w, 0, 300.0, 290.0, 0.25, 0.5, 0.01) == 25.0);
}

/* Rate mode through the semi-implicit step: the rate is the command after
 * one step, to round-off (r + h (c - r) / h). */
static void test_rate_mode_in_one_step(void **st)
{
    (void)st;
    cs_system_model_t m;
    cs_system_model_default(&m, 5);
    m.part_model[CS_PART_WINCH] = ideal_index();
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
    cs_system_obs_t o;
    for (int k = 1; k <= 10; k++) {
        assert_int_equal(cs_system_step(s, err, sizeof err), 0);
        cs_system_observe(s, &o);
        assert_true(fabs(o.payout_rate_mps - 0.25) < 1e-15);
    }
    cs_system_free(s);
}

/* A steady tow of the operating point (1600 ft at 70 lb, 6 ft/s, 50 m deep)
 * on the elastic tether (EA 1 MN, c_a 1e4 N s), n = 20, the default step at
 * 10 ms; the set-point 30 N below the sheave's tension at the start. The
 * vehicle then keeps pulling harder than the sheave holds, so the drum pays
 * out until the cable's shape carries the lower tension; the sheave's tension
 * (the first rod's axial force) must sit at the set-point once the start's
 * transient has passed: within 0.5 % of it after 5 s (measured: 0.12 N, the
 * drum's M L'' of a payout that settles), and the winch must have paid out
 * more than the stretch the 30 N takes off (30 N x 487.68 m / EA = 15 mm;
 * measured 0.20 m, the catenary's sag): the tension is held by paying out. */
static void test_tension_held_on_a_tow(void **st)
{
    (void)st;
    cs_system_model_t m;
    cs_system_model_default(&m, 20);
    m.part_model[CS_PART_WINCH] = ideal_index();
    m.cable.ea_n = 1.0e6;
    m.cable.axial_damping_ns = 1.0e4;
    m.dt_s = 0.01;
    char err[256] = "";
    cs_system_t *s = cs_system_new(&m, err, sizeof err);
    assert_non_null(s);
    const double speed = 1.8288, depth = 50.0;
    int rc = cs_system_init_steady(s, 487.68, speed, depth, 311.38, err, sizeof err);
    if (rc != 0)
        fprintf(stderr, "init_steady: %s\n", err);
    assert_int_equal(rc, 0);
    cs_system_obs_t o;
    cs_system_observe(s, &o);
    const double t_set = o.tow_tension_n - 30.0, l0 = o.scope_m;
    const cs_system_cmd_t cmd = {.ship_speed_cmd_mps = speed,
                                 .vehicle_speed_cmd_mps = speed,
                                 .vehicle_depth_cmd_m = depth,
                                 .sheave_tension_cmd_n = t_set,
                                 .drive_tension_mode = 1};
    cs_system_set_cmd(s, &cmd);
    double e_max = 0.0, first = NAN;
    for (int k = 1; k <= 3000; k++) {
        rc = cs_system_step(s, err, sizeof err);
        if (rc != 0)
            fprintf(stderr, "step %d: %s\n", k, err);
        assert_int_equal(rc, 0);
        cs_system_observe(s, &o);
        if (k == 1)
            first = o.tow_tension_n;
        if (k >= 500)
            e_max = fmax(e_max, fabs(o.tow_tension_n - t_set));
    }
    printf(
        "sheave tension %.2f N at the first step, within %.3g N of the set-point %.2f N over 5..30 s; paid "
        "out %.2f m\n",
        first, e_max, t_set, o.scope_m - l0);
    assert_true(fabs(first - t_set) > 10.0); /* the start was away from it */
    assert_true(e_max < 5e-3 * t_set);
    assert_true(o.scope_m - l0 > 0.1);
    cs_system_free(s);
}

static void test_bad_values_refused(void **st)
{
    (void)st;
    cs_system_model_t m;
    cs_system_model_default(&m, 5);
    char err[256] = "";
    m.winch_ideal.drum_mass_kg = 0.0;
    assert_null(cs_system_new(&m, err, sizeof err));
    assert_non_null(strstr(err, "winch_ideal.drum_mass_kg"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_accel),
        cmocka_unit_test(test_rate_mode_in_one_step),
        cmocka_unit_test(test_tension_held_on_a_tow),
        cmocka_unit_test(test_bad_values_refused),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
