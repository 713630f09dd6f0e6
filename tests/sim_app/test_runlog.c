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

#include <errno.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>

#include "cablemgr/cm_io.h"
#include "cablemgr/cm_status.h"
#include "outdir.h"
#include "runlog.h"
#include "summary.h"

/* The contract, typed out independently of runlog.h. */
static const char *const CONTRACT_HEADER = "t_s,scope_m,scope_cmd_m,tension_n,tension_cmd_n,payout_rate_mps,"
                                           "payout_rate_cmd_mps,ship_x_m,ship_speed_mps,"
                                           "uuv_x_m,uuv_y_m,uuv_z_m,uuv_speed_mps,vehicle_speed_cmd_mps,"
                                           "constraint_error_m,lambda_iterations,mode,status,"
                                           "ship_y_m,ship_heading_deg,uuv_heading_deg,cross_track_m,"
                                           "tow_x_m,tow_y_m,tow_z_m,wave_elevation_m,tow_tension_n";

static char dir[64];

/* One tick with the controller in AUTO on the given goals, no status bit. */
static void add_auto(cs_summary_t *s, double t_s, double scope_m, double scope_goal_m, double tension_n,
                     double tension_goal_n, double constraint_error_m, int lambda_iterations,
                     int lambda_failures)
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
    r.ship_heading_deg = 90.0;
    r.tow_z_m = -0.25;
    r.tow_tension_n = 2.0 / 3.0;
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
    snprintf(
        expect, sizeof expect,
        "%s\n0.1,487.680001,0,0.333333333,0,0,0,0,0,0,0,0,0,0,0,3,1,65535,0,90,0,0,0,0,-0.25,0,0.666666667\n",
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
     * the largest divisor of 0.1 s below that which prints exactly (so the parser accepts it) is 12.5 ms */
    add_auto(&s, 1.0, 100, 100, 70, 70, 0, 1, 0);
    cs_summary_add_stiffness(&s, 0.02, 4.0, 3);
    add_auto(&s, 1.1, 100, 100, 70, 70, 0, 1, 0);
    cs_summary_add_stiffness(&s, 0.02, 2.0, 3);
    cs_summary_format(&s, &m, text, sizeof text);
    if (!strstr(text,
                "WARNING: 3 steps exceeded explicit RK4's drag-stiffness limit (peak drag rate 200.0 /s") ||
        !strstr(text, "use integrator = extrapolated (stable at any step), or RK4 with dt_s = 0.0125 s."))
        fail_msg("%s", text);
    /* beyond any accepted RK4 step, only the other integrator is advised */
    cs_summary_add(&s, 1.2, 100, 100, 70, 70, 0, 1, 0);
    cs_summary_add_stiffness(&s, 0.02, 2.785 * 0.02 / 5e-5, 4);
    cs_summary_format(&s, &m, text, sizeof text);
    if (!strstr(text, "no RK4 step from 0.0001 s up is stable"))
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
        !strstr(text, "drag rate 200.0 /s") || !strstr(text, "RK4 with dt_s = 0.0125 s.") ||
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

static long file_size(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 ? (long)st.st_size : -1;
}

static void slurp(const char *path, char *buf, size_t len)
{
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    size_t n = fread(buf, 1, len - 1, f);
    buf[n] = '\0';
    fclose(f);
}

/* A full disk (here a file-size limit: the same partial write, then EFBIG
 * instead of ENOSPC) mid-row: the row is cut off, the file ends with the last
 * whole row, and the error names the file and the errno text. Before, the
 * file kept the partial row. */
static void test_rows_whole_when_the_disk_fills(void **state)
{
    (void)state;
    strcpy(dir, "/tmp/test_runlog_XXXXXX");
    assert_non_null(mkdtemp(dir));
    cs_runlog_t log;
    char err[512], ts[128], sh[128];
    assert_int_equal(cs_runlog_open(&log, dir, err, sizeof err), 0);
    snprintf(ts, sizeof ts, "%s/timeseries.csv", dir);
    snprintf(sh, sizeof sh, "%s/shapes.csv", dir);
    cs_row_t r;
    memset(&r, 0, sizeof r);
    r.scope_m = 487.680001234;
    assert_int_equal(cs_runlog_row(&log, &r), 0);
    const long row_len = file_size(ts) - (long)strlen(CS_TIMESERIES_HEADER "\n");
    assert_true(row_len > 20);
    const double nodes[9] = {0, 0, 0, 1.5, -2, -1e-10, 3, -4, -0.5};
    assert_int_equal(cs_runlog_shape(&log, 0, 3, nodes), 0);
    const long snap_len = file_size(sh) - (long)strlen(CS_SHAPES_HEADER "\n");

    struct rlimit old, lim;
    assert_int_equal(getrlimit(RLIMIT_FSIZE, &old), 0);
    void (*prev)(int) = signal(SIGXFSZ, SIG_IGN);
    lim = old;
    lim.rlim_cur = (rlim_t)(file_size(ts) + 2 * row_len + row_len / 2); /* room for 2.5 rows */
    assert_int_equal(setrlimit(RLIMIT_FSIZE, &lim), 0);
    int rc[4];
    for (int i = 0; i < 4; i++) {
        r.scope_m = 487.680001234 + i; /* the same length as the first row */
        rc[i] = cs_runlog_row(&log, &r);
    }
    const int e = errno;
    char row_err[sizeof log.err];
    strcpy(row_err, log.err);
    /* a snapshot is one write too: whole or absent */
    const long sh_before = file_size(sh);
    lim.rlim_cur = (rlim_t)(sh_before + snap_len / 2); /* half a snapshot */
    assert_int_equal(setrlimit(RLIMIT_FSIZE, &lim), 0);
    int shape_rc = cs_runlog_shape(&log, 10, 3, nodes);
    assert_int_equal(setrlimit(RLIMIT_FSIZE, &old), 0);
    signal(SIGXFSZ, prev);

    assert_int_equal(rc[0], 0);
    assert_int_equal(rc[1], 0);
    assert_int_equal(rc[2], -1);
    assert_int_equal(rc[3], -1);
    assert_int_equal(e, EFBIG);
    char want[256];
    snprintf(want, sizeof want, "%s: cannot write: %s", ts, strerror(EFBIG));
    assert_string_equal(row_err, want);
    snprintf(want, sizeof want, "%s: cannot write: %s", sh, strerror(EFBIG));
    assert_string_equal(log.err, want);
    assert_int_equal(file_size(ts), (long)strlen(CS_TIMESERIES_HEADER "\n") + 3 * row_len);
    assert_int_equal(shape_rc, -1);
    assert_int_equal(file_size(sh), sh_before); /* no row of the cut snapshot */
    assert_int_equal(cs_runlog_close(&log), 0);
    char buf[4096];
    slurp(ts, buf, sizeof buf);
    size_t n = strlen(buf);
    assert_true(n > 0 && buf[n - 1] == '\n');
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    assert_int_equal(system(cmd), 0);
}

/* The output folder: new or empty is used, non-empty refused, --force
 * removes an earlier run's files (and only from a run's folder). */
static void test_output_folder(void **state)
{
    (void)state;
    strcpy(dir, "/tmp/test_runlog_XXXXXX");
    assert_non_null(mkdtemp(dir));
    char err[512], p[160], cmd[400];
    assert_int_equal(cs_outdir_prepare(dir, 0, err, sizeof err), 0); /* empty */
    snprintf(p, sizeof p, "%s/new/run", dir);
    assert_int_equal(cs_outdir_prepare(p, 0, err, sizeof err), 0); /* created */
    snprintf(p, sizeof p, "%s/new/run/notes.txt", dir);
    FILE *f = fopen(p, "w");
    assert_non_null(f);
    fclose(f);
    snprintf(p, sizeof p, "%s/new/run", dir);
    assert_int_equal(cs_outdir_prepare(p, 0, err, sizeof err), -1);
    assert_non_null(strstr(err, "the output folder is not empty (it holds 'notes.txt')"));
    assert_int_equal(cs_outdir_prepare(p, 1, err, sizeof err), -1);
    assert_non_null(strstr(err, "not removing it"));
    snprintf(cmd, sizeof cmd,
             "mkdir -p '%s/new/run/figs' && touch '%s/new/run/figs/a.png' '%s/new/run/summary.txt'", dir, dir,
             dir);
    assert_int_equal(system(cmd), 0);
    assert_int_equal(cs_outdir_prepare(p, 1, err, sizeof err), 0);
    assert_int_equal(cs_outdir_prepare(p, 0, err, sizeof err), 0); /* now empty */

    /* the summary files: both written, then renamed; none when one cannot be */
    cs_summary_files_t sf;
    assert_int_equal(cs_summary_files_open(&sf, p, err, sizeof err), 0);
    snprintf(cmd, sizeof cmd, "%s/summary.txt.tmp", p);
    assert_int_equal(file_size(cmd), CS_SUMMARY_TXT_RESERVE); /* reserved from the start */
    assert_int_equal(cs_summary_files_commit(&sf, "the text\n", "{}\n", err, sizeof err), 0);
    char buf[64];
    snprintf(cmd, sizeof cmd, "%s/summary.txt", p);
    slurp(cmd, buf, sizeof buf);
    assert_string_equal(buf, "the text\n");
    snprintf(cmd, sizeof cmd, "%s/summary.json", p);
    slurp(cmd, buf, sizeof buf);
    assert_string_equal(buf, "{}\n");
    snprintf(cmd, sizeof cmd, "%s/summary.txt.tmp", p);
    assert_int_equal(file_size(cmd), -1);

    assert_int_equal(cs_outdir_prepare(p, 1, err, sizeof err), 0);
    assert_int_equal(cs_summary_files_open(&sf, p, err, sizeof err), 0);
    snprintf(cmd, sizeof cmd, "mkdir -p '%s/summary.txt/x'", p);
    assert_int_equal(system(cmd), 0);
    assert_int_equal(cs_summary_files_commit(&sf, "t\n", "{}\n", err, sizeof err), -1);
    assert_non_null(strstr(err, "summary.txt: cannot rename summary.txt.tmp to it"));
    cs_summary_files_discard(&sf);
    snprintf(cmd, sizeof cmd, "%s/summary.json", p);
    assert_int_equal(file_size(cmd), -1);
    snprintf(cmd, sizeof cmd, "%s/summary.json.tmp", p);
    assert_int_equal(file_size(cmd), -1);
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    assert_int_equal(system(cmd), 0);
}

/* The verdict follows the controller: a rejected command, never AUTO, a
 * fault at the end and being off the given goal are never "settled", however
 * well the cable sits in the bands; the events carry their times. */
static void test_verdicts(void **state)
{
    (void)state;
    const cs_summary_meta_t m = {"x.ini", 10, 1.0, 0.5, 0.1, 0, NULL, 0};
    char text[8192], json[16384];
    cs_summary_t s;
    /* in the bands all along, the command rejected: the controller stays OFF */
    cs_summary_init(&s, 0);
    for (int k = 0; k < 50; k++) {
        cs_summary_add(&s, 0.1 * k, 487.68, 487.68, 311.38, 311.38, 0, 1, 0);
        cs_summary_add_controller(&s, CM_MODE_OFF, CM_ST_OP_REJECTED, 1,
                                  "of line 40 (t = 0 s: scope_goal_m=822.96)");
    }
    assert_int_equal(cs_summary_verdict(&s, &m), CS_VERDICT_COMMAND_REJECTED);
    cs_summary_format(&s, &m, text, sizeof text);
    if (!strstr(text, "Verdict: command_rejected") || strstr(text, "Settled (") ||
        !strstr(text, "t = 0.0 s command_rejected: the controller rejected the operator command of line 40"))
        fail_msg("%s", text);
    assert_true(cs_summary_json(&s, &m, 0, json, sizeof json) < sizeof json);
    if (!strstr(json, "\"verdict\": \"command_rejected\"") || !strstr(json, "\"settled\": false") ||
        !strstr(json, "\"settle_time_s\": null") || !strstr(json, "\"kind\": \"command_rejected\""))
        fail_msg("%s", json);
    /* never AUTO */
    cs_summary_init(&s, 0);
    for (int k = 0; k < 50; k++) {
        cs_summary_add(&s, 0.1 * k, 487.68, 487.68, 311.38, 311.38, 0, 1, 0);
        cs_summary_add_controller(&s, CM_MODE_MANUAL, 0, 1, NULL);
    }
    assert_int_equal(cs_summary_verdict(&s, &m), CS_VERDICT_NEVER_AUTO);
    /* AUTO, then a safe hold from a stale tension at t = 3 s: fault, with the events' times */
    cs_summary_init(&s, 0);
    for (int k = 0; k < 50; k++) {
        cs_summary_add(&s, 0.1 * k, 487.68, 487.68, 311.38, 311.38, 0, 1, 0);
        unsigned st = k >= 30 ? CM_ST_TENSION_STALE | CM_ST_SAFE_HOLD : 0;
        cs_summary_add_controller(&s, CM_MODE_AUTO, st, 1, NULL);
    }
    assert_int_equal(cs_summary_verdict(&s, &m), CS_VERDICT_FAULT);
    cs_summary_format(&s, &m, text, sizeof text);
    if (!strstr(text, "Verdict: fault (at the end: TENSION_STALE, SAFE_HOLD, in AUTO)") ||
        !strstr(text, "t = 3.0 s fault: TENSION_STALE set; t = 3.0 s safe_hold: SAFE_HOLD set"))
        fail_msg("%s", text);
    /* a render that clears: settled after it, with both events */
    cs_summary_init(&s, 0);
    for (int k = 0; k < 50; k++) {
        cs_summary_add(&s, 0.1 * k, 487.68, 487.68, 311.38, 311.38, 0, 1, 0);
        cs_summary_add_controller(&s, CM_MODE_AUTO, k >= 10 && k < 20 ? CM_ST_RENDER : 0, 1, NULL);
    }
    assert_int_equal(cs_summary_verdict(&s, &m), CS_VERDICT_SETTLED);
    assert_true(fabs(cs_summary_settling_time(&s) - 2.0) < 1e-9);
    cs_summary_format(&s, &m, text, sizeof text);
    if (!strstr(text, "t = 1.0 s render: RENDER set; t = 2.0 s render_cleared: RENDER cleared"))
        fail_msg("%s", text);
    /* in AUTO but not on the goal given (an override not in force): not settled */
    cs_summary_init(&s, 0);
    for (int k = 0; k < 50; k++) {
        cs_summary_add(&s, 0.1 * k, 487.68, 487.68, 311.38, 311.38, 0, 1, 0);
        cs_summary_add_controller(&s, CM_MODE_AUTO, 0, k < 40, NULL);
    }
    assert_int_equal(cs_summary_verdict(&s, &m), CS_VERDICT_NOT_SETTLED);
    assert_int_equal(cs_verdict_parse("fault"), CS_VERDICT_FAULT);
    assert_int_equal(cs_verdict_parse("Settled"), -1);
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
        cmocka_unit_test(test_rows_whole_when_the_disk_fills),
        cmocka_unit_test(test_output_folder),
        cmocka_unit_test(test_verdicts),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
