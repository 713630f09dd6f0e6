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
#include "outcome.h"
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
    assert_int_equal(cs_runlog_open(&log, sub, 0, err, sizeof err), 0); /* parents are created */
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

/* With the drive's columns (a run whose controller has its tension mode):
 * the contract's header and row, then the set-point, the drive's mode and
 * status_ext; without them the bytes of test_files. */
static void test_drive_columns(void **state)
{
    (void)state;
    strcpy(dir, "/tmp/test_runlog_XXXXXX");
    assert_non_null(mkdtemp(dir));
    char err[256];
    cs_runlog_t log;
    assert_int_equal(cs_runlog_open(&log, dir, CS_RUNLOG_COLS_DRIVE, err, sizeof err), 0);
    cs_row_t r;
    memset(&r, 0, sizeof r);
    r.t_s = 0.1;
    r.mode = 1;
    r.sheave_tension_cmd_n = 281.9;
    r.drive_tension_mode = 1;
    r.status_ext = 96;
    assert_int_equal(cs_runlog_row(&log, &r), 0);
    assert_int_equal(cs_runlog_close(&log), 0);
    char buf[4096], expect[1024];
    read_file("timeseries.csv", buf, sizeof buf);
    snprintf(expect, sizeof expect,
             "%s,sheave_tension_cmd_n,drive_tension_mode,status_ext\n"
             "0.1,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,1,0,0,0,0,0,0,0,0,0,0,281.9,1,96\n",
             CONTRACT_HEADER);
    assert_string_equal(buf, expect);
    read_file("shapes.csv", buf, sizeof buf);
    rmdir(dir);
}

static void test_unwritable_dir(void **state)
{
    (void)state;
    cs_runlog_t log;
    char err[256];
    assert_int_equal(cs_runlog_open(&log, "/proc/no/such/dir", 0, err, sizeof err), -1);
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
        cs_summary_add_stiffness(&s, 0.02, 1.6, 0, 0); /* within RK4's limit: no warning */
    }
    cs_summary_format(&s, &m, text, sizeof text);
    assert_null(strstr(text, "WARNING"));
    /* a drag rate of 200 /s at dt = 20 ms is 4.0 > 2.785: dt must be <= 2.785 / 200 = 13.9 ms, and
     * the largest divisor of 0.1 s below that which prints exactly (so the parser accepts it) is 12.5 ms */
    add_auto(&s, 1.0, 100, 100, 70, 70, 0, 1, 0);
    cs_summary_add_stiffness(&s, 0.02, 4.0, 0, 3);
    add_auto(&s, 1.1, 100, 100, 70, 70, 0, 1, 0);
    cs_summary_add_stiffness(&s, 0.02, 2.0, 0, 3);
    cs_summary_format(&s, &m, text, sizeof text);
    if (!strstr(text,
                "WARNING: 3 steps exceeded explicit RK4's drag-stiffness limit (peak drag rate 200.0 /s") ||
        !strstr(text, "use integrator = extrapolated (stable at any step), or RK4 with dt_s = 0.0125 s."))
        fail_msg("%s", text);
    /* beyond any accepted RK4 step, only the other integrator is advised */
    cs_summary_add(&s, 1.2, 100, 100, 70, 70, 0, 1, 0);
    cs_summary_add_stiffness(&s, 0.02, 2.785 * 0.02 / 5e-5, 0, 4);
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
        cs_summary_add_stiffness(&s, 0.02, rate_dt, 0, k < 5 ? 0 : 5 * (k - 4));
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
    assert_int_equal(cs_runlog_open(&log, dir, 0, err, sizeof err), 0);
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

/* The dwell rule's time constant from the law's gains and the winch: at the
 * paper's gains the scope loop's 1/K_V = 100 s is the slowest (K_T/K_I is
 * 0.1/0.005 = 20 s, the winch 5 s); a sea state adds 30 peak periods. */
static void test_dwell_rule_from_the_gains(void **state)
{
    (void)state;
    cs_system_model_t model;
    memset(&model, 0, sizeof model);
    model.winch.time_constant_s = 5;
    cm_params_t p = CM_PARAMS_DEFAULT;
    cs_summary_rule_t r;
    cs_outcome_rule(&model, &p, 900, &r);
    assert_true(fabs(r.dwell_s - 100.0) < 1e-9 && fabs(r.slowest_s - 100.0) < 1e-9);
    assert_string_equal(r.slowest_what, "the scope loop's 1/K_V");
    assert_true(fabs(r.judge_from_t_s - 800.0) < 1e-9 && !r.sea);
    p.kv_uhz = 100000; /* 0.1 /s: now the integral time, 20 s, is the slowest */
    cs_outcome_rule(&model, &p, 900, &r);
    assert_true(fabs(r.dwell_s - 0.1 / 0.005) < 1e-6);
    assert_string_equal(r.slowest_what, "the tension loop's integral time K_T/K_I");
    model.winch.time_constant_s = 30;
    cs_outcome_rule(&model, &p, 900, &r);
    assert_true(fabs(r.dwell_s - 30) < 1e-9);
    assert_string_equal(r.slowest_what, "the winch's rate lag");
    p = (cm_params_t)CM_PARAMS_DEFAULT;
    model.winch.time_constant_s = 5;
    model.waves.hs_m = 1.9;
    model.waves.tp_s = 8.8;
    cs_outcome_rule(&model, &p, 600, &r);
    assert_true(r.sea && fabs(r.dwell_s - 30 * 8.8) < 1e-9 && fabs(r.judge_from_t_s - (600 - 264)) < 1e-9);
    assert_true(fabs(r.tension_std_max_frac - 0.25) < 1e-12 && fabs(r.slack_frac - 0.01) < 1e-12);
}

/* A calm run under the dwell rule: in the bands for the last 100 s is
 * settled; entering them 99.9 s before the end is too short (the stay may be
 * a crossing), and so is a run shorter than the dwell that never got there;
 * a long run out of the bands is not settled. */
static void test_dwell_rule_verdicts(void **state)
{
    (void)state;
    cs_system_model_t model;
    memset(&model, 0, sizeof model);
    model.winch.time_constant_s = 5;
    const cm_params_t p = CM_PARAMS_DEFAULT;
    cs_summary_rule_t rule;
    const cs_summary_meta_t m = {"x.ini", 300, 1.0, 0.5, 0.1, 0, NULL, 0};
    char text[8192], json[32768];
    cs_summary_t s;
    /* {tick the bands are entered at, expected verdict} over 300 s */
    const struct {
        int enter_k;
        cs_verdict_t v;
    } cases[] = {{2000, CS_VERDICT_SETTLED}, {2001, CS_VERDICT_TOO_SHORT}, {3001, CS_VERDICT_NOT_SETTLED}};
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        cs_summary_init(&s, 0);
        cs_outcome_rule(&model, &p, 300, &rule);
        cs_summary_set_rule(&s, &rule);
        for (int k = 0; k <= 3000; k++)
            add_auto(&s, 0.1 * k, k < cases[c].enter_k ? 400 : 487.68, 487.68, 311.38, 311.38, 0, 1, 0);
        cs_outcome_t o;
        cs_outcome_compute(&s, &m, &o);
        if (o.verdict != cases[c].v)
            fail_msg("enter at tick %d: %s, expected %s", cases[c].enter_k, cs_verdict_name(o.verdict),
                     cs_verdict_name(cases[c].v));
        cs_outcome_text(&o, text, sizeof text);
        assert_true(cs_outcome_json(&o, 0, json, sizeof json) < sizeof json);
        if (c == 0 && (!strstr(text, "Settled (") ||
                       !strstr(text, "at t = 200.0 s; held for the last 100.0 s "
                                     "(the rule: at least 100.0 s, the scope "
                                     "loop's 1/K_V)") ||
                       !strstr(json, "\"settle_time_s\": 200") || !strstr(json, "\"rule_dwell_s\": 100,")))
            fail_msg("%s\n%s", text, json);
        if (c == 1 &&
            (strstr(text, "Settled (") || !strstr(text, "Verdict: too_short") ||
             !strstr(text, "from t = 200.1 s, only 99.9 s before the end: settled needs them held for "
                           "100.0 s") ||
             !strstr(json, "\"settle_time_s\": null") || !strstr(json, "\"in_bands_from_t_s\": 200.")))
            fail_msg("%s\n%s", text, json);
        if (c == 2 && (!strstr(text, "Not settled (") || !strstr(json, "\"verdict\": \"not_settled\"")))
            fail_msg("%s\n%s", text, json);
        /* calm and on the track's line: no wave statistics, no cross-track line */
        if (strstr(text, "Tension from t") || strstr(text, "Cross-track") || strstr(text, "Slack at"))
            fail_msg("%s", text);
    }
    /* 50 s out of the bands: too short to tell (the controller in AUTO) */
    cs_summary_init(&s, 0);
    cs_outcome_rule(&model, &p, 50, &rule);
    cs_summary_set_rule(&s, &rule);
    for (int k = 0; k <= 500; k++)
        add_auto(&s, 0.1 * k, 400, 487.68, 311.38, 311.38, 0, 1, 0);
    const cs_summary_meta_t m50 = {"x.ini", 50, 1.0, 0.5, 0.1, 0, NULL, 0};
    assert_int_equal(cs_summary_verdict(&s, &m50), CS_VERDICT_TOO_SHORT);
    cs_summary_format(&s, &m50, text, sizeof text);
    if (!strstr(text, "The run is 50.0 s; settled needs the bands held for 100.0 s (the scope loop's 1/K_V)"))
        fail_msg("%s", text);
    assert_int_equal(cs_verdict_parse("too_short"), CS_VERDICT_TOO_SHORT);
}

/* A sea state is judged on the window's statistics, each criterion on its
 * own: a tension swinging +-40 % about the goal (std 28 % > 25 %) fails on
 * its standard deviation however the last tick sits; +-30 % (21 %) passes;
 * one tick of slack at the ship end, or a render, fails on its own. */
static void test_sea_state_verdict(void **state)
{
    (void)state;
    cs_system_model_t model;
    memset(&model, 0, sizeof model);
    model.winch.time_constant_s = 5;
    model.waves.hs_m = 1;
    model.waves.tp_s = 5; /* 150 s of wave groups */
    const cm_params_t p = CM_PARAMS_DEFAULT;
    const cs_summary_meta_t m = {"x.ini", 300, 1.0, 0.5, 0.1, 0, NULL, 0};
    const double goal_n = 311.38;
    /* {amplitude as a fraction of the goal, ship-end slack tick, render tick, verdict, failed criterion} */
    const struct {
        double amp;
        int slack_k, render_k;
        cs_verdict_t v;
        const char *failed;
    } cases[] = {
        {0.40, -1, -1, CS_VERDICT_NOT_SETTLED, "tension_std"},
        {0.30, -1, -1, CS_VERDICT_SETTLED, NULL},
        {0.30, 2500, -1, CS_VERDICT_NOT_SETTLED, "slack"},
        {0.30, -1, 2600, CS_VERDICT_NOT_SETTLED, "over_tension"},
    };
    char json[32768], text[8192], want[128];
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        cs_summary_t s;
        cs_summary_rule_t rule;
        cs_summary_init(&s, 30);
        cs_outcome_rule(&model, &p, 300, &rule);
        cs_summary_set_rule(&s, &rule);
        for (int k = 0; k <= 3000; k++) {
            /* a 5 s sine: its std is amp / sqrt(2) of the goal; the last tick on the goal */
            const double t = 0.1 * k,
                         tension = goal_n * (1 + cases[c].amp * sin(2 * 3.14159265358979323846 * t / 5.0));
            cs_summary_add(&s, t, 487.68, 487.68, tension, goal_n, 0, 1, 0);
            cs_summary_add_controller(&s, 1, k == cases[c].render_k ? CM_ST_RENDER : 0, 1, NULL);
            cs_summary_add_tow(&s, k == cases[c].slack_k ? 1.0 : tension);
        }
        cs_outcome_t o;
        cs_outcome_compute(&s, &m, &o);
        if (o.verdict != cases[c].v)
            fail_msg("case %zu: %s", c, cs_verdict_name(o.verdict));
        assert_true(fabs(o.win_tension_std_n - goal_n * cases[c].amp / sqrt(2)) < 0.01 * goal_n);
        assert_true(fabs(s.win.from_t_s - 150.0) < 1e-6);
        int failed = 0;
        for (int i = 0; i < o.n_checks; i++)
            if (!o.checks[i].pass) {
                failed++;
                assert_non_null(cases[c].failed);
                assert_string_equal(o.checks[i].name, cases[c].failed);
            }
        assert_int_equal(failed, cases[c].failed ? 1 : 0);
        assert_true(cs_outcome_json(&o, 0, json, sizeof json) < sizeof json);
        cs_outcome_text(&o, text, sizeof text);
        if (cases[c].failed) {
            snprintf(want, sizeof want, "{\"name\": \"%s\", \"pass\": false", cases[c].failed);
            if (!strstr(json, want) || !strstr(text, " FAILED") || !strstr(json, "\"settle_time_s\": null"))
                fail_msg("%s\n%s", text, json);
        } else if (strstr(text, "FAILED") || !strstr(text, "Tension from t = 30.0 s: mean") ||
                   !strstr(text, "At the ship end (the tow point) from t = 30.0 s: mean") ||
                   !strstr(text, "Judged statistically (a sea state) over t = "
                                 "150.0..300.0 s"))
            fail_msg("%s", text);
    }
}

/* The causes of a verdict other than settled: the plant's limits (thrust,
 * winch rate and acceleration) and the controller's bits, each with its
 * share of the ticks and its times, the ones set at the end first; none for
 * a settled run. */
static void test_causes(void **state)
{
    (void)state;
    cs_system_model_t model;
    memset(&model, 0, sizeof model);
    model.uuv.max_thrust_n = 489.1;
    model.uuv.max_reverse_thrust_n = 100;
    model.uuv.max_vertical_force_n = 500;
    model.uuv.max_sway_force_n = 400;
    model.winch.max_rate_mps = 0.762;
    model.winch.max_accel_mps2 = 0.15;
    const cs_summary_meta_t m = {"x.ini", 100, 1.0, 0.5, 0.1, 0, NULL, 0};
    cs_summary_t s;
    cs_summary_init(&s, 0);
    double rate = 0;
    for (int k = 0; k <= 1000; k++) {
        const double t = 0.1 * k;
        /* the scope leaves its band at t = 40 s for good; SCOPE_MIN from t = 60 s; the winch accelerates
         * at its limit (0.015 m/s a tick) from t = 10 s until it reaches its rate limit */
        cs_summary_add(&s, t, k < 400 ? 487.68 : 400, 487.68, 311.38, 311.38, 0, 1, 0);
        cs_summary_add_controller(&s, CM_MODE_AUTO, k >= 600 ? CM_ST_SCOPE_MIN : 0, 1, NULL);
        if (k > 100)
            rate = fmin(rate + 0.15 * 0.1, 0.762);
        cs_summary_add_plant(&s, k >= 250 ? 489.1 : 300, 0, 0, -rate, &model);
    }
    cs_outcome_t o;
    cs_outcome_compute(&s, &m, &o);
    assert_int_equal(o.verdict, CS_VERDICT_NOT_SETTLED);
    /* set at the end, longest-standing first: the winch rate (from t = 15.1 s: 0.762 / 0.015 = 50.8 ticks
     * after t = 10 s), thrust (25 s), scope band (40 s), SCOPE_MIN (60 s); then the acceleration (t = 10.1
     * to 15.0 s), which stopped */
    const cs_limit_t order[] = {CS_LIM_WINCH_RATE, CS_LIM_THRUST_MAX, CS_LIM_SCOPE_BAND, CS_LIM_SCOPE_MIN,
                                CS_LIM_WINCH_ACCEL};
    assert_int_equal(o.n_causes, 5);
    for (int i = 0; i < 5; i++)
        if (o.causes[i].lim != order[i])
            fail_msg("cause %d: %s", i, cs_limit_name(o.causes[i].lim));
    assert_true(fabs(o.causes[1].frac - 751.0 / 1001) < 1e-12);
    assert_true(fabs(o.causes[0].k->since_t_s - 15.1) < 1e-9);
    assert_true(fabs(o.causes[4].k->first_t_s - 10.1) < 1e-9 && !o.causes[4].k->on);
    char text[8192], json[32768];
    cs_outcome_text(&o, text, sizeof text);
    if (!strstr(text,
                "Causes: the winch at its rate limit for 84.9 % of the run, from t = 15.1 s to the end; "
                "the vehicle's thrust at its maximum for 75.0 % of the run, from t = 25.0 s to the "
                "end; the scope outside its band for 60.0 % of the run, from t = 40.0 s to the end;") ||
        !strstr(text,
                "the scope below its minimum, reel-in blocked (SCOPE_MIN) for 40.1 % of the run, from t = "
                "60.0 s to the end") ||
        !strstr(text,
                "the winch at its acceleration limit for 5.0 % of the run, from t = 10.1 s to t = 15.0 s"))
        fail_msg("%s", text);
    assert_true(cs_outcome_json(&o, 0, json, sizeof json) < sizeof json);
    if (!strstr(json, "{\"name\": \"scope_min\", \"fraction\": 0.40") ||
        !strstr(json, "\"kind\": \"cause\", \"name\": \"thrust_saturated\""))
        fail_msg("%s", json);
    /* settled: no causes */
    cs_summary_init(&s, 0);
    for (int k = 0; k < 10; k++) {
        add_auto(&s, 0.1 * k, 487.68, 487.68, 311.38, 311.38, 0, 1, 0);
        cs_summary_add_plant(&s, 489.1, 0, 0, 0, &model);
    }
    cs_outcome_compute(&s, &m, &o);
    assert_int_equal(o.verdict, CS_VERDICT_SETTLED);
    assert_int_equal(o.n_causes, 0);
}

/* Slack intervals at each end and the snap loads that end them: an interval
 * runs from the first tick below 1 % of the goal to the first tick back above
 * it, its snap load is the peak within the next 2 s (not a peak after them);
 * an interval open at the end has no snap. */
static void test_slack_and_snap(void **state)
{
    (void)state;
    cs_summary_t s;
    cs_summary_init(&s, 0);
    const double goal_n = 311.38; /* slack below 3.1138 N */
    for (int k = 0; k <= 400; k++) {
        const double t = 0.1 * k;
        double v = goal_n, ship = goal_n;
        if (k >= 100 && k < 103) /* 0.3 s slack at the vehicle, then 900 N at t = 11.5 s, 2000 N at 13.0 s */
            v = 1.0;
        else if (k == 105)
            v = 900;
        else if (k == 130)
            v = 2000;
        if (k >= 200 &&
            k < 205) /* ship end: 0.5 s, snap at t = 20.5 s; then slack from t = 39.8 s to the end */
            ship = 0;
        else if (k == 205)
            ship = 700;
        else if (k >= 398)
            ship = 2.0;
        cs_summary_add(&s, t, 487.68, 487.68, v, goal_n, 0, 1, 0);
        cs_summary_add_tow(&s, ship);
    }
    assert_int_equal(s.slack.n, 1);
    assert_true(fabs(s.slack.ev[0].t_s - 10.0) < 1e-9 && fabs(s.slack.ev[0].duration_s - 0.3) < 1e-9);
    assert_true(s.slack.ev[0].snap_n == 900 && fabs(s.slack.ev[0].snap_t_s - 10.5) < 1e-9);
    assert_true(s.slack.max_snap_n == 900 && !s.slack.in_slack);
    assert_int_equal(s.tow_slack.n, 1);
    assert_true(fabs(s.tow_slack.ev[0].duration_s - 0.5) < 1e-9 && s.tow_slack.ev[0].snap_n == 700);
    assert_true(s.tow_slack.in_slack && fabs(s.tow_slack.start_t_s - 39.8) < 1e-9);
    const cs_summary_meta_t m = {"x.ini", 40, 1.0, 0.5, 0.1, 0, NULL, 0};
    char text[8192], json[32768];
    cs_summary_format(&s, &m, text, sizeof text);
    if (!strstr(text,
                "Slack at the vehicle (tension below 1 % of the goal): 1 interval(s), 0.3 s in all, the "
                "longest 0.3 s from t = 10.0 s, the largest snap load 900.0 N at t = 10.5 s") ||
        !strstr(text, "Slack at the ship end (tension below 1 % of the goal): 1 interval(s), 0.5 s in all") ||
        !strstr(text, "slack at the end, from t = 39.8 s"))
        fail_msg("%s", text);
    assert_true(cs_summary_json(&s, &m, 0, json, sizeof json) < sizeof json);
    if (!strstr(json, "\"slack_vehicle_intervals\": 1,") ||
        !strstr(json, "\"slack_vehicle_events\": [{\"t_s\": 10, \"duration_s\": 0.3") ||
        !strstr(json, "\"slack_ship_max_snap_n\": 700,") ||
        !strstr(json, "\"slack_ship_at_end_since_t_s\": 39.8"))
        fail_msg("%s", json);
}

/* The largest summary a run can write fits the space reserved for it at the
 * start (a full disk still gets it) and the text buffer: every event kept
 * (48, the rest counted), every limit a cause, 64 slack intervals kept at
 * each end, a sea state's criteria. */
static void test_worst_case_summary_fits_its_reserve(void **state)
{
    (void)state;
    cs_system_model_t model;
    memset(&model, 0, sizeof model);
    model.uuv.max_thrust_n = model.uuv.max_reverse_thrust_n = 100;
    model.uuv.max_vertical_force_n = model.uuv.max_sway_force_n = 100;
    model.winch.max_rate_mps = 0.762;
    model.winch.max_accel_mps2 = 0.15;
    model.winch.time_constant_s = 5;
    model.waves.hs_m = 1;
    model.waves.tp_s = 5;
    const cm_params_t p = CM_PARAMS_DEFAULT;
    cs_summary_t *s = malloc(sizeof *s);
    assert_non_null(s);
    cs_summary_rule_t rule;
    cs_summary_init(s, 0);
    cs_outcome_rule(&model, &p, 300, &rule);
    cs_summary_set_rule(s, &rule);
    char cmd[320];
    memset(cmd, 'x', sizeof cmd - 1);
    cmd[sizeof cmd - 1] = '\0';
    for (int k = 0; k <= 3000; k++) {
        const double t = 0.1 * k, tension = k % 20 < 2 ? 0 : 311.38 * (2 + (k % 7));
        cs_summary_add(s, t, 300 + k % 3, 487.68, tension, 311.38, 0, 1, 0);
        cs_summary_add_controller(s, k % 40 < 20 ? CM_MODE_AUTO : CM_MODE_MANUAL, k % 2 ? 0xffffu : 0, k % 3,
                                  cmd);
        cs_summary_add_tow(s, tension);
        cs_summary_add_track(s, t, 1.0 * (k % 5));
        cs_summary_add_geometry(s, 480, 12);
        cs_summary_add_plant(s, k % 2 ? 100 : -100, 100, -100, k % 2 ? 0.762 : -0.762, &model);
    }
    const cs_summary_meta_t m = {"x.ini", 300, 1.0, 0.5, 0.1, 0, NULL, 3};
    cs_outcome_t o;
    cs_outcome_compute(s, &m, &o);
    assert_int_equal(s->n_events, CS_SUMMARY_MAX_EVENTS);
    assert_int_equal(s->slack.n, CS_SLACK_MAX_EVENTS);
    assert_int_equal(o.n_causes, CS_LIM_COUNT);
    static char text[4 * CS_SUMMARY_TXT_RESERVE], json[4 * CS_SUMMARY_JSON_RESERVE];
    cs_outcome_text(&o, text, sizeof text);
    const size_t json_len = cs_outcome_json(&o, 0, json, sizeof json);
    print_message("worst case: summary.txt %zu B (reserve %d), summary.json %zu B (reserve %d)\n",
                  strlen(text), CS_SUMMARY_TXT_RESERVE, json_len, CS_SUMMARY_JSON_RESERVE);
    assert_true(strlen(text) < CS_SUMMARY_TXT_RESERVE);
    assert_true(json_len < CS_SUMMARY_JSON_RESERVE);
    free(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_files),
        cmocka_unit_test(test_drive_columns),
        cmocka_unit_test(test_unwritable_dir),
        cmocka_unit_test(test_summary_settling),
        cmocka_unit_test(test_summary_not_settled),
        cmocka_unit_test(test_summary_goal_step),
        cmocka_unit_test(test_summary_stiffness_warning),
        cmocka_unit_test(test_summary_diverged),
        cmocka_unit_test(test_rows_whole_when_the_disk_fills),
        cmocka_unit_test(test_output_folder),
        cmocka_unit_test(test_verdicts),
        cmocka_unit_test(test_dwell_rule_from_the_gains),
        cmocka_unit_test(test_dwell_rule_verdicts),
        cmocka_unit_test(test_sea_state_verdict),
        cmocka_unit_test(test_causes),
        cmocka_unit_test(test_slack_and_snap),
        cmocka_unit_test(test_worst_case_summary_fits_its_reserve),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
