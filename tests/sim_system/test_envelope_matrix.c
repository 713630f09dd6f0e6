/* The operating envelope as a test matrix (short runs): rod count, step,
 * ship speed, vehicle depth, tension, cross current and scope, in a covering
 * design rather than the full product: every value of every axis appears at
 * least once, the all-low and all-high corners included. Each case either
 * starts (cs_system_init_steady), runs a few simulated seconds of the whole
 * model at the steady commands and keeps the tip constraint error below 1 mm
 * with no lambda failure, the tension at the start and at the end within
 * 0.2 % of the one asked and the vehicle where the continuum steady tow puts it; or is refused
 * before any stepping, with the continuum solver's physical reason. The
 * vehicle holds its track (its sway channel): the start is the steady tow in
 * the whole current, the cable bowed across, the vehicle on its track
 * (init.c), and the continuum is asked the same.
 * The verdict (start or refuse) comes from the continuum solve, the
 * checks from the discrete model: the two are different computations. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "cablesim/sys_parts.h"

#define FT_M 0.3048
#define LBF_N 4.448222

typedef struct {
    int n;
    double dt_s, speed_ftps, depth_m, tension_lb, cross_mps, scope_m, run_s;
} case_t;

/* n {1, 10, 50, 200, 1000}, dt {0.005, 0.02, 0.1}, speed {2, 4, 6, 8} ft/s,
 * depth {10, 50, 100, 150} m, tension {30, 50, 70, 90} lb, cross current
 * {0, 0.25, 0.5} m/s, scope {250, 487.68, 800} m. */
static const case_t CASES[] = {
    {1, 0.005, 2, 10, 30, 0.0, 250, 2},   /* all-low corner */
    {1000, 0.1, 8, 150, 90, 0.5, 800, 3}, /* all-high corner */
    {10, 0.02, 4, 50, 50, 0.25, 487.68, 3},
    {50, 0.1, 6, 50, 70, 0.0, 487.68, 5},  /* the paper's operating point */
    {50, 0.1, 6, 150, 70, 0.0, 487.68, 5}, /* deep: the cable returns from behind */
    {200, 0.02, 6, 100, 70, 0.5, 487.68, 3},
    {200, 0.1, 8, 50, 70, 0.0, 487.68, 3}, /* 70 lb at 8 ft/s: beyond the thrust */
    {1000, 0.02, 2, 150, 30, 0.0, 800, 1},
    {1000, 0.005, 4, 10, 50, 0.0, 487.68, 0.5},
    {10, 0.1, 2, 100, 90, 0.5, 800, 5},
    {50, 0.005, 8, 10, 30, 0.25, 250, 2},
    {1, 0.1, 6, 50, 70, 0.0, 487.68, 5},
    {2, 0.1, 6, 150, 70, 0.0, 487.68, 5},
    {10, 0.005, 6, 150, 90, 0.0, 250, 2},
    {200, 0.1, 4, 150, 50, 0.25, 800, 3},
    {50, 0.02, 2, 50, 90, 0.5, 250, 3},
    {1000, 0.1, 6, 50, 70, 0.3, 487.68, 3},
};

static void run_case(const case_t *c, int *started, int *refused)
{
    cs_system_model_t m;
    cs_system_model_default(&m, c->n);
    m.dt_s = c->dt_s;
    if (c->cross_mps != 0.0) {
        m.current.n_points = 1;
        m.current.vel_mps[0][1] = c->cross_mps;
    }
    const double V = c->speed_ftps * FT_M, T = c->tension_lb * LBF_N;
    cs_steady_req_t rq = {.ship_speed_mps = V, .depth_m = c->depth_m, .scope_m = c->scope_m, .tension_n = T};
    cs_steady_result_t r;
    assert_int_equal(cs_steady_solve(&m, &rq, &r), 0);
    char err[512] = "";
    cs_system_t *s = cs_system_new(&m, err, sizeof err);
    assert_non_null(s);
    int rc = cs_system_init_steady(s, c->scope_m, V, c->depth_m, T, err, sizeof err);
    fflush(stdout);
    printf("n %4d dt %.3f %.0f ft/s %5.1f m %2.0f lb cross %.2f m/s scope %6.2f m: ", c->n, c->dt_s,
           c->speed_ftps, c->depth_m, c->tension_lb, c->cross_mps, c->scope_m);
    if (!r.exists) {
        /* refused before any stepping, for the physical reason */
        printf("refused: %s\n", err);
        assert_int_equal(rc, -1);
        assert_non_null(strstr(err, r.reason));
        (*refused)++;
        cs_system_free(s);
        return;
    }
    /* rods whose drag across them passes half the tension (init.c states it) */
    const double qn = 0.5 * 1025.0 * 0.004 * 1.2 * V * V;
    if (rc != 0 && c->n < 2.0 * c->scope_m * qn / T && strstr(err, "use n >= ")) {
        /* the known limit: a few long rods far from the operating point (README) */
        printf("refused (coarse rods): %s\n", err);
        (*refused)++;
        cs_system_free(s);
        return;
    }
    if (rc != 0)
        fail_msg("a steady tow exists (%s) but the start failed: %s", r.feasible ? "feasible" : r.reason,
                 err);
    cs_system_obs_t o;
    cs_system_observe(s, &o);
    const double T0 = o.tension_n;
    if (!(fabs(T0 - T) < 2e-3 * T))
        fail_msg("tension at the start %.2f N, asked %.2f N", T0, T);
    const int nn = o.n_nodes - 1;
    const double *tip = o.node_pos_m + 3 * nn, *tow = o.node_pos_m;
    /* the continuum's vehicle position, to the rods' discretization */
    double dx = tip[0] - tow[0] - r.standoff_m, dy = tip[1] - tow[1] - r.lateral_m;
    double tol = 0.01 * c->scope_m + 2.0 * c->scope_m / c->n;
    if (!(hypot(dx, dy) < tol))
        fail_msg("vehicle %.2f m from the continuum's (stand-off %.2f, lateral %.2f m; tolerance %.2f m)",
                 hypot(dx, dy), r.standoff_m, r.lateral_m, tol);
    double emax = 0.0;
    const long steps = lround(c->run_s / c->dt_s);
    for (long k = 0; k < steps; k++) {
        if (cs_system_step(s, err, sizeof err) != 0)
            fail_msg("step %ld: %s", k, err);
        cs_system_observe(s, &o);
        emax = fmax(emax, o.constraint_error_m);
    }
    printf("started, stand-off %.1f m (continuum %.1f m), cross-track at the end %.3f m; %.1f s: max |e| "
           "%.2e m, tension %.2f "
           "-> %.2f N\n",
           tip[0] - tow[0], r.standoff_m, o.cross_track_m, c->run_s, emax, T0, o.tension_n);
    assert_int_equal(o.lambda_failures, 0);
    /* the cross current no longer a step load at t = 0 (it was: 3.14 mm at
     * 200 rods, 800 m, 0.25 m/s, 0.1 s, with the along-track start) */
    assert_true(emax < 1e-3);
    /* and the start is at rest under its own commands, with or without the
     * cross current: the tension after the run's seconds is the start's */
    if (!(fabs(o.tension_n - T) < 2e-3 * T))
        fail_msg("tension %.2f N after %.1f s, asked %.2f N", o.tension_n, c->run_s, T);
    (*started)++;
    cs_system_free(s);
}

/* One rod in a cross current used to be refused with advice (its rest
 * shape drifting with the current); the vehicle now holds its track, and one
 * and two rods start at the operating point with and without it. The coarse-rod
 * refusal stays covered by the matrix (2 rods, 150 m deep). */
static void test_coarse_rods_in_a_cross_current(void **st)
{
    (void)st;
    cs_system_model_t m;
    cs_system_model_default(&m, 1);
    m.dt_s = 0.1;
    m.current.n_points = 1;
    m.current.vel_mps[0][1] = 0.25;
    char err[512] = "";
    cs_system_t *s = cs_system_new(&m, err, sizeof err);
    assert_int_equal(cs_system_init_steady(s, 487.68, 6 * FT_M, 50.0, 70 * LBF_N, err, sizeof err), 0);
    cs_system_free(s);
    for (int n = 1; n <= 2; n++) {
        cs_system_model_default(&m, n);
        m.dt_s = 0.1;
        s = cs_system_new(&m, err, sizeof err);
        assert_int_equal(cs_system_init_steady(s, 487.68, 6 * FT_M, 50.0, 70 * LBF_N, err, sizeof err), 0);
        cs_system_free(s);
    }
}

static void test_envelope_matrix(void **st)
{
    (void)st;
    int started = 0, refused = 0;
    for (size_t i = 0; i < sizeof CASES / sizeof CASES[0]; i++)
        run_case(&CASES[i], &started, &refused);
    printf("%d started, %d refused\n", started, refused);
    /* the design holds both kinds */
    assert_true(started >= 12);
    assert_true(refused >= 2);
}

/* A straight start like stationkeep.ini's (1600 ft straight ahead and down,
 * 6 ft/s, the cable at rest in a 6 ft/s flow, the winch reeling in at its
 * hardest) on the default step, 0.1 s, at n = 100, 200 and 1000, inextensible
 * and elastic (EA 1 MN, c_a 1e4 N s): each runs its first 4 s (the tension
 * rises from 0 to ~450-500 N) with no failed step or lambda solve, the tip
 * constraint error below 1 cm and the tension below 2 kN. Without the
 * controller this start does not reach the scenario's divergence (it passes
 * with the step's two fixes removed, too); tests/py/test_elastic_runs.py runs
 * the scenario itself, which diverged at 1.0-3.3 s before them. */
static void test_straight_starts_at_the_control_step(void **st)
{
    (void)st;
    static const int ns[3] = {100, 200, 1000};
    for (int elastic = 0; elastic < 2; elastic++)
        for (int k = 0; k < 3; k++) {
            cs_system_model_t m;
            cs_system_model_default(&m, ns[k]);
            m.dt_s = 0.1;
            m.winch.time_constant_s = 5.0;
            if (elastic) {
                m.cable.ea_n = 1.0e6;
                m.cable.axial_damping_ns = 1.0e4;
            }
            char err[512] = "";
            cs_system_t *s = cs_system_new(&m, err, sizeof err);
            assert_non_null(s);
            const double dir[3] = {1.0, 0.0, -0.1};
            assert_int_equal(cs_system_init_straight(s, 487.68, 6 * FT_M, dir), 0);
            /* the scenario's controller reels in hard while the tension is low
             * (its payout command reaches -0.7 m/s in the first second) */
            const cs_system_cmd_t cmd = {.ship_speed_cmd_mps = 6 * FT_M,
                                         .payout_rate_cmd_mps = -0.7,
                                         .vehicle_speed_cmd_mps = 6 * FT_M,
                                         .vehicle_depth_cmd_m = 50.0};
            cs_system_set_cmd(s, &cmd);
            double emax = 0.0, tmax = 0.0;
            cs_system_obs_t o;
            for (int i = 0; i < 40; i++) {
                if (cs_system_step(s, err, sizeof err) != 0)
                    fail_msg("n = %d %s: step %d: %s", ns[k], elastic ? "elastic" : "inextensible", i, err);
                cs_system_observe(s, &o);
                emax = fmax(emax, o.constraint_error_m);
                tmax = fmax(tmax, o.tension_n);
            }
            printf(
                "straight start n = %4d %-12s at 0.1 s: 4 s, max |e| %.2e m, max tension %.1f N, stretched "
                "%.3f m\n",
                ns[k], elastic ? "elastic" : "inextensible", emax, tmax, o.stretched_length_m);
            assert_int_equal(o.lambda_failures, 0);
            assert_true(emax < 1e-2);
            assert_true(tmax < 2000.0);
            cs_system_free(s);
        }
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_envelope_matrix),
                                       cmocka_unit_test(test_coarse_rods_in_a_cross_current),
                                       cmocka_unit_test(test_straight_starts_at_the_control_step)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
