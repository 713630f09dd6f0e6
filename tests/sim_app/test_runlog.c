/* Run output: the CSV headers are exactly the shared contract, rows are
 * complete and "%.9g", and the summary's settling/overshoot/constraint
 * figures follow their definitions. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cablesim/runlog.h"
#include "cablesim/summary.h"

/* The contract, typed out independently of runlog.h. */
static const char *const CONTRACT_HEADER = "t_s,scope_m,scope_cmd_m,tension_n,tension_cmd_n,payout_rate_mps,"
                                           "payout_rate_cmd_mps,ship_x_m,ship_speed_mps,"
                                           "uuv_x_m,uuv_y_m,uuv_z_m,uuv_speed_mps,vehicle_speed_cmd_mps,"
                                           "constraint_error_m,lambda_iterations,mode,status";

static char dir[64];

/* One tick with the controller in AUTO on the given goals, no status bit. */
static void add_auto(cs_summary_t *s, double t_s, double scope_m, double scope_goal_m, double tension_n,
                     double tension_goal_n, double constraint_error_m, int lambda_iterations, int lambda_failures)
{
    cs_summary_add(s, t_s, scope_m, scope_goal_m, tension_n, tension_goal_n, constraint_error_m,
                   lambda_iterations, lambda_failures);
    cs_summary_add_controller(s, 1, 0, 1, NULL);
}

static void read_file(const char *name, char *buf, size_t len)
{
    char p[128];
    snprintf(p, sizeof p, "%s/%s", dir, name);
    FILE *f = fopen(p, "r");
    assert_non_null(f);
    size_t n = fread(buf, 1, len - 1, f);
    buf[n] = '\0';
    fclose(f);
    unlink(p);
}

static void test_files(void **state)
{
    (void)state;
    strcpy(dir, "/tmp/test_runlog_XXXXXX");
    assert_non_null(mkdtemp(dir));
    char sub[96];
    snprintf(sub, sizeof sub, "%s/a/b", dir);
    char err[256];
    cs_runlog_t log;
    assert_int_equal(cs_runlog_open(&log, sub, err, sizeof err), 0); /* parents are created */
    cs_row_t r;
    memset(&r, 0, sizeof r);
    r.t_s = 0.1;
    r.scope_m = 487.680001234;
    r.tension_n = 1.0 / 3.0;
    r.lambda_iterations = 3;
    r.mode = 1;
    r.status = 65535;
    assert_int_equal(cs_runlog_row(&log, &r), 0);
    const double nodes[6] = {0, 0, 0, 1.5, -2, -1e-10};
    assert_int_equal(cs_runlog_shape(&log, 10, 2, nodes), 0);
    assert_int_equal(cs_runlog_close(&log), 0);

    char buf[4096];
    char saved[sizeof dir];
    strcpy(saved, dir);
    strcpy(dir, sub);
    read_file("timeseries.csv", buf, sizeof buf);
    char expect[1024];
    snprintf(expect, sizeof expect, "%s\n0.1,487.680001,0,0.333333333,0,0,0,0,0,0,0,0,0,0,0,3,1,65535\n",
             CONTRACT_HEADER);
    assert_string_equal(buf, expect);
    read_file("shapes.csv", buf, sizeof buf);
    assert_string_equal(buf, "t_s,node,x_m,y_m,z_m\n10,0,0,0,0\n10,1,1.5,-2,-1e-10\n");
    rmdir(sub);
    strcpy(dir, saved);
    snprintf(sub, sizeof sub, "%s/a", dir);
    rmdir(sub);
    rmdir(dir);
}

static void test_unwritable_dir(void **state)
{
    (void)state;
    cs_runlog_t log;
    char err[256];
    assert_int_equal(cs_runlog_open(&log, "/proc/no/such/dir", err, sizeof err), -1);
    assert_non_null(strstr(err, "/proc/no/such/dir"));
}

static void test_summary_settling(void **state)
{
    (void)state;
    cs_summary_t s;
    cs_summary_init(&s, 5.0);
    /* scope ramps 100 -> 111 (goal 110, i.e. overshoot 1 m), then back to 110.2 */
    for (int k = 0; k <= 300; k++) {
        double t = 0.1 * k;
        double scope = k <= 110 ? 100 + 0.1 * k : (k <= 150 ? 111 - 0.02 * (k - 110) : 110.2);
        double tension = k < 200 ? 50 : 70; /* in the 5 % band from t = 20 s */
        double cerr = t < 5 ? 0.5 : (k == 120 ? 0.004 : 0.001);
        add_auto(&s, t, scope, 110, tension, 70, cerr, 2, 0);
    }
    assert_true(s.overshoot_m > 0.999 && s.overshoot_m < 1.001);
    double ts = cs_summary_settling_time(&s);
    assert_true(ts > 19.99 && ts < 20.01);
    assert_true(s.peak_constraint_error_m == 0.004);
    assert_int_equal(s.lambda_iterations, 602);
    char text[2048];
    const cs_summary_meta_t m = {"x.ini", 30, 0.3, 0.2, 0.1, 2, NULL, 0};
    cs_summary_format(&s, &m, text, sizeof text);
    assert_non_null(strstr(text, "INTERRUPTED by SIGINT"));
    assert_non_null(strstr(text, "at t = 20.0 s"));
    assert_non_null(strstr(text, "real-time factor 100.0x (150.0x on CPU time)"));
}

static void test_summary_not_settled(void **state)
{
    (void)state;
    cs_summary_t s;
    cs_summary_init(&s, 0);
    for (int k = 0; k < 10; k++)
        add_auto(&s, 0.1 * k, 100, 200, 70, 70, 0, 1, 0);
    assert_true(cs_summary_settling_time(&s) < 0);
}

static void test_summary_stiffness_warning(void **state)
{
    (void)state;
    cs_summary_t s;
    cs_summary_init(&s, 0);
    const cs_summary_meta_t m = {"x.ini", 1, 1.0, 0.5, 0.1, 0, NULL, 0};
    char text[4096];
    for (int k = 0; k < 10; k++) {
        add_auto(&s, 0.1 * k, 100, 100, 70, 70, 0, 1, 0);
        cs_summary_add_stiffness(&s, 0.02, 1.6, 0); /* within RK4's limit: no warning */
    }
    cs_summary_format(&s, &m, text, sizeof text);
    assert_null(strstr(text, "WARNING"));
    /* a drag rate of 200 /s at dt = 20 ms is 4.0 > 2.785: dt must be <= 2.785 / 200 = 13.9 ms, and
     * the largest divisor of 0.1 s below that is 12.5 ms */
    add_auto(&s, 1.0, 100, 100, 70, 70, 0, 1, 0);
    cs_summary_add_stiffness(&s, 0.02, 4.0, 3);
    add_auto(&s, 1.1, 100, 100, 70, 70, 0, 1, 0);
    cs_summary_add_stiffness(&s, 0.02, 2.0, 3);
    cs_summary_format(&s, &m, text, sizeof text);
    if (!strstr(text,
                "WARNING: 3 steps exceeded explicit RK4's drag-stiffness limit (peak drag rate 200.0 /s") ||
        !strstr(text, "use dt_s <= 0.0139 s (e.g. 0.0125 s"))
        fail_msg("%s", text);
}

/* A run that went past RK4's limit and then stopped by an error diverged: no
 * final values, dt advice from the rates before the blow-up, and no
 * real-time factor from a wall time of about 0. */
static void test_summary_diverged(void **state)
{
    (void)state;
    cs_summary_t s;
    cs_summary_init(&s, 0);
    const cs_summary_meta_t m = {"x.ini", 10, 1e-4, 1e-4, 0.1, 0, "state became non-finite", 0};
    char text[4096];
    double tension_n = 70;
    for (int k = 0; k < 10; k++) {
        add_auto(&s, 0.1 * k, 100, 100, tension_n, 70, 0, 1, 0);
        /* 200 /s x 20 ms = 4.0 from tick 5 on, then the blow-up (rate x dt 40, 400, ...) */
        const double rate_dt = k < 5 ? 1.6 : k < 7 ? 4.0 : 4.0 * pow(10, k - 6);
        cs_summary_add_stiffness(&s, 0.02, rate_dt, k < 5 ? 0 : 5 * (k - 4));
        tension_n = k < 7 ? 70 : tension_n * 1e6;
    }
    assert_true(cs_summary_diverged(&s, &m));
    cs_summary_format(&s, &m, text, sizeof text);
    if (!strstr(text, "DIVERGED: explicit RK4 went past its drag-stiffness limit at t = 0.5 s") ||
        !strstr(text, "drag rate 200.0 /s") || !strstr(text, "use dt_s <= 0.0139 s (e.g. 0.0125 s") ||
        strstr(text, "Final scope") || strstr(text, "on CPU time") ||
        !strstr(text, "too short to measure a real-time factor"))
        fail_msg("%s", text);
    /* the same ticks without an error: not diverged, the peak is the peak */
    const cs_summary_meta_t ok = {"x.ini", 10, 1.0, 1.0, 0.1, 0, NULL, 0};
    assert_false(cs_summary_diverged(&s, &ok));
    cs_summary_format(&s, &ok, text, sizeof text);
    if (!strstr(text, "Final scope") || !strstr(text, "real-time factor 0.9x"))
        fail_msg("%s", text);
}

static void test_summary_goal_step(void **state)
{
    (void)state;
    cs_summary_t s;
    cs_summary_init(&s, 0);
    /* holds 100 m, the goal steps to 50 m at t = 10 s, scope undershoots to 49 m */
    for (int k = 0; k <= 600; k++) {
        double t = 0.1 * k, goal = t < 10 ? 100 : 50;
        double scope = t < 10 ? 100 : (t < 30 ? 100 - 2.55 * (t - 10) : (t < 40 ? 49 + 0.1 * (t - 30) : 50));
        add_auto(&s, t, scope, goal, 70, 70, 0, 1, 0);
    }
    assert_true(s.step_t_s > 9.99 && s.step_t_s < 10.01);
    assert_true(fabs(s.overshoot_m - 1.0) < 1e-9); /* past the goal in the direction of travel */
    double ts = cs_summary_settling_time(&s);
    assert_true(ts > 37.4 && ts < 37.6); /* within 0.25 m of 50 m from t = 37.5 s */
    char text[2048];
    const cs_summary_meta_t m = {"x.ini", 60, 1.0, 0.5, 0.1, 0, NULL, 0};
    cs_summary_format(&s, &m, text, sizeof text);
    if (!strstr(text, "s after the scope goal changed at t = 10.0 s") ||
        !strstr(text, "2.00 % of the 50.0 m step"))
        fail_msg("%s", text);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_files),
        cmocka_unit_test(test_unwritable_dir),
        cmocka_unit_test(test_summary_settling),
        cmocka_unit_test(test_summary_not_settled),
        cmocka_unit_test(test_summary_goal_step),
        cmocka_unit_test(test_summary_stiffness_warning),
        cmocka_unit_test(test_summary_diverged),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
