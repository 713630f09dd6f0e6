/* The controller's built-in goal table against the physics: every entry is a
 * feasible steady tow of the default model (cs_steady_solve, the solver of the
 * steady start and of `cablesim envelope`), and the table is what the envelope
 * command's recorded policy gives (cm_params.h: --tension-cap 311.38, 13 %
 * thrust margin, scope 1600 ft). The goals a scenario commands in AUTO are
 * checked at load with the same solver: explicit and table goals, infeasible
 * ones named with the limit and the numbers. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>

#include "cablemgr/cablemgr.h"
#include "envelope.h"
#include "goal_check.h"
#include "scenario_ctrl.h"
#include "cablesim/sys_parts.h"
#include "feasible.h"

static void test_builtin_table_feasible(void **st)
{
    (void)st;
    cm_params_t p;
    cm_params_default(&p);
    const cm_goal_table_t *g = &p.goal;
    cs_system_model_t m;
    cs_system_model_default(&m, 50);
    double worst_thrust = 0.0, worst_angle = 90.0;
    for (unsigned i = 0; i < g->n_speed; i++)
        for (unsigned j = 0; j < g->n_depth; j++) {
            unsigned k = i * g->n_depth + j; /* n_lateral = 1 */
            cs_steady_req_t rq = {.ship_speed_mps = g->speed_mmps[i] * 1e-3,
                                  .depth_m = g->depth_cm[j] * 1e-2,
                                  .scope_m = g->scope_mm[k] * 1e-3,
                                  .tension_n = g->tension_cn[k] * 1e-2};
            cs_steady_result_t r;
            assert_int_equal(cs_steady_solve(&m, &rq, &r), 0);
            if (!r.feasible)
                fail_msg("entry %u (%.3f m/s, %.1f m, %.3f m, %.2f N): %s", k, rq.ship_speed_mps, rq.depth_m,
                         rq.scope_m, rq.tension_n, r.reason);
            worst_thrust = fmax(worst_thrust, r.thrust_n / m.uuv.max_thrust_n);
            worst_angle = fmin(worst_angle, r.ship_depression_deg);
        }
    printf("built-in table: %u entries feasible; at most %.1f %% of the thrust, the cable at least %.2f deg "
           "below "
           "the horizontal at the tow point\n",
           (unsigned)(g->n_speed * g->n_depth), 100.0 * worst_thrust, worst_angle);
}

static void test_builtin_table_is_the_envelope(void **st)
{
    (void)st;
    cm_params_t p;
    cm_params_default(&p);
    const cm_goal_table_t *g = &p.goal;
    cs_system_model_t m;
    cs_system_model_default(&m, 50);
    const cs_envelope_policy_t pol = {.thrust_margin = 0.13,
                                      .tension_cap_n = 311.38,
                                      .fixed_scope = 1,
                                      .scope_m = 487.68,
                                      .min_ship_angle_deg = CS_STEADY_MIN_SHIP_ANGLE_DEG,
                                      .tension_max_n = (p.render_cn - p.render_hyst_cn - 1) * 0.01};
    /* a cross-section of the grid (the whole grid is the command's job) */
    const unsigned pick[][2] = {{0, 0}, {0, 4}, {4, 0}, {4, 2}, {5, 1}, {6, 4}};
    for (size_t q = 0; q < sizeof pick / sizeof pick[0]; q++) {
        unsigned i = pick[q][0], j = pick[q][1], k = i * g->n_depth + j;
        cs_envelope_point_t pt;
        cs_envelope_point(&m, &pol, g->speed_mmps[i] * 1e-3, g->depth_cm[j] * 1e-2, &pt);
        assert_true(pt.feasible);
        assert_int_equal(g->scope_mm[k], (int32_t)lround(pt.scope_goal_m * 1e3));
        /* the range edges are bisected to 0.4 %: the table's value is the command's to that */
        if (fabs(g->tension_cn[k] - pt.tension_goal_n * 100.0) > 0.004 * g->tension_cn[k])
            fail_msg("entry %u: table %.2f N, envelope %.2f N", k, g->tension_cn[k] * 0.01,
                     pt.tension_goal_n);
    }
}

static const char *write_scenario(const char *commands)
{
    static char path[64];
    strcpy(path, "/tmp/test_goal_table_XXXXXX");
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    FILE *f = fdopen(fd, "w");
    fprintf(f,
            "[run]\nn = 10\nduration_s = 200\ninitial = steady\ninitial_scope_m = 487.68\n"
            "initial_tension_n = 311.38\n[ship]\nspeed_cmd_mps = 1.8288\n[uuv]\ndepth_cmd_m = 50\n"
            "[commands]\n%s",
            commands);
    fclose(f);
    return path;
}

static int check(const char *commands, char *out, size_t len)
{
    static cs_scenario_t sc;
    cm_params_t p;
    char err[512];
    const char *path = write_scenario(commands);
    assert_int_equal(cs_scenario_load_all(path, &sc, &p, err, sizeof err), 0);
    FILE *f = fmemopen(out, len, "w");
    int bad = cs_goals_check(path, &sc, &p, f, "");
    fclose(f);
    unlink(path);
    return bad;
}

static void test_goals_checked_at_load(void **st)
{
    (void)st;
    char out[4096];
    /* the paper's cases: explicit goals, all feasible */
    assert_int_equal(check("at = 0 mode=auto scope_goal_m=670.56 tension_goal_n=311.38\n", out, sizeof out),
                     0);
    /* 70 lb at 8 ft/s: more thrust than the vehicle has */
    assert_int_equal(check("at = 0 mode=auto scope_goal_m=487.68 tension_goal_n=311.38\n"
                           "at = 60 ship_speed_mps=2.4384\n",
                           out, sizeof out),
                     1);
    printf("%s", out);
    assert_non_null(strstr(out, ":13: goal 487.68 m")); /* the line of the speed change */
    assert_non_null(strstr(out, "311.38 N (70.00 lb) at 2.438 m/s (8.00 ft/s)"));
    assert_non_null(strstr(out, "needs 513."));
    assert_non_null(strstr(out, "the vehicle has 489.1 N"));
    /* 90 lb at 6 ft/s */
    assert_int_equal(check("at = 0 mode=auto scope_goal_m=487.68 tension_goal_n=400.34\n", out, sizeof out),
                     1);
    assert_non_null(strstr(out, "thrust"));
    /* table goals at every commanded speed and depth: the built-in table holds */
    assert_int_equal(check("at = 0 mode=auto\nat = 50 ship_speed_mps=2.4384\nat = 90 vehicle_depth_m=90\n"
                           "at = 120 ship_speed_mps=0.6096 vehicle_depth_m=10\n",
                           out, sizeof out),
                     0);
    /* not AUTO: not checked */
    assert_int_equal(check("at = 0 mode=manual scope_goal_m=487.68 tension_goal_n=400.34\n", out, sizeof out),
                     0);
    /* too deep for the scope */
    assert_int_equal(
        check("at = 0 mode=auto scope_goal_m=300 tension_goal_n=311.38\nat = 1 vehicle_depth_m=400\n", out,
              sizeof out),
        1);
    assert_non_null(strstr(out, "cannot reach"));
    /* each infeasible goal is followed by what would work */
    assert_int_equal(check("at = 0 mode=auto scope_goal_m=487.68 tension_goal_n=400.34\n", out, sizeof out),
                     1);
    assert_non_null(
        strstr(out, ":12: what would work at 1.829 m/s (6.00 ft/s), 50.0 m deep: a tension goal of"));
    assert_non_null(strstr(out, "a ship speed of at most"));
    assert_non_null(strstr(out, "or a vehicle with "));
}

/* One steady tow of the default model at n = 50 rods' continuum. */
static int holds(const cs_system_model_t *m, cs_steady_req_t rq, double thrust_limit_n)
{
    cs_steady_result_t r;
    assert_int_equal(cs_steady_solve(m, &rq, &r), 0);
    return r.feasible && r.thrust_n <= thrust_limit_n;
}

/* The answers are edges of the feasible set, checked against the solver
 * itself: each answer holds, and 0.5 % past it (toward the goal) does not. */
static void test_what_would_work_is_the_edge(void **st)
{
    (void)st;
    cs_system_model_t m;
    cs_system_model_default(&m, 50);
    cm_params_t p;
    cm_params_default(&p);
    cs_feasible_limits_t lim;
    cs_feasible_limits_from(&p, &lim);
    const double max_thrust = m.uuv.max_thrust_n;
    /* 90 lb at 6 ft/s on 1600 ft, 50 m deep: more thrust than the vehicle has */
    const cs_steady_req_t g = {
        .ship_speed_mps = 1.8288, .depth_m = 50, .scope_m = 487.68, .tension_n = 400.34};
    cs_feasible_answer_t a;
    assert_int_equal(cs_feasible_nearest(&m, &g, &lim, &a), 0);
    assert_false(a.feasible);
    assert_true(a.have_thrust && a.have_tension && a.have_speed);
    printf("90 lb at 6 ft/s: tensions %.2f..%.2f N, speed <= %.4f m/s, thrust needed %.1f N\n",
           a.tension_lo_n, a.tension_hi_n, a.speed_max_mps, a.thrust_needed_n);
    assert_true(a.thrust_needed_n > max_thrust);
    cs_steady_req_t q = g;
    q.tension_n = a.tension_hi_n;
    assert_true(holds(&m, q, max_thrust));
    q.tension_n = a.tension_hi_n * 1.005;
    assert_false(holds(&m, q, max_thrust));
    q.tension_n = a.tension_lo_n;
    assert_true(holds(&m, q, max_thrust));
    if (a.tension_lo_n > 1.0) {
        q.tension_n = a.tension_lo_n * 0.995;
        assert_false(holds(&m, q, max_thrust));
    }
    q = g;
    q.ship_speed_mps = a.speed_max_mps;
    assert_true(holds(&m, q, max_thrust));
    q.ship_speed_mps = a.speed_max_mps * 1.005;
    assert_false(holds(&m, q, max_thrust));
    /* with the thrust it needs, the goal holds */
    m.uuv.max_thrust_n = a.thrust_needed_n + 0.1;
    assert_true(holds(&m, g, m.uuv.max_thrust_n));
    m.uuv.max_thrust_n = max_thrust;

    /* 200 m deep on 1600 ft at 6 ft/s and 70 lb: the cable does not reach; a longer one does */
    const cs_steady_req_t d = {
        .ship_speed_mps = 1.8288, .depth_m = 200, .scope_m = 487.68, .tension_n = 311.38};
    assert_int_equal(cs_feasible_nearest(&m, &d, &lim, &a), 0);
    assert_false(a.feasible);
    assert_true(a.have_scope);
    printf("200 m at 6 ft/s, 70 lb: shortest scope %.2f m\n", a.scope_m);
    assert_true(a.scope_m > d.scope_m);
    q = d;
    q.scope_m = a.scope_m;
    assert_true(holds(&m, q, max_thrust));
    q.scope_m = a.scope_m * 0.995;
    assert_false(holds(&m, q, max_thrust));
    char line[768];
    cs_feasible_format(&a, &d, line, sizeof line);
    assert_non_null(strstr(line, "a scope of at least"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_builtin_table_feasible),
        cmocka_unit_test(test_builtin_table_is_the_envelope),
        cmocka_unit_test(test_goals_checked_at_load),
        cmocka_unit_test(test_what_would_work_is_the_edge),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
