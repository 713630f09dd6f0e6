/* The host configuration (cm_config_set / cm_config_load, libinih): values
 * converted from SI to the firmware's LSBs, every bad input rejected with
 * file, line, key and reason, and nothing changed on an error. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <cmocka.h>

#include "cmhost/cm_config.h"

static char path[64];

static const char *write_ini(const char *text)
{
    strcpy(path, "/tmp/fw_config_XXXXXX");
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    FILE *f = fdopen(fd, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
    return path;
}

/* Loads text over the defaults; returns the result, err holds the message. */
static int load(const char *text, cm_params_t *p, char *err, size_t n)
{
    cm_params_default(p);
    int r = cm_config_load(write_ini(text), p, err, n);
    unlink(path);
    return r;
}

static void loads_every_key(void **state)
{
    (void)state;
    cm_params_t p;
    char err[256] = "";
    const char *ini =
        "[run]\n"
        "n = 50 ; the simulator's sections are not ours\n"
        "[controller]\n"
        "kt_mps_per_n = 0.0068521759930147376\n"
        "ki_mps_per_ns = 3.4260879965073685e-4\n"
        "integrator_limit_mps = 0.3048\n"
        "rate_max_mps = 0.762\n"
        "kv_per_s = 0.02\n"
        "speed_limit_mps = 0.4572\n"
        "render_n = 1500\n"
        "render_hysteresis_n = 150.5\n"
        "scope_min_m = 300\n"
        "scope_max_m = 700.25\n"
        "scope_jump_max_m = 0.2\n"
        "stale_periods = 7\n"
        "clear_periods = 3\n"
        "[goal_table]\n"
        "speed_mps = 1.2192, 1.8288, 2.4384\n"
        "depth_m = 10, 100\n"
        "lateral_m = -20, 20\n"
        "scope_m = 426.72, 426.72, 430, 430,\n"
        "          487.68, 487.68, 490, 490,\n"
        "          548.64, 548.64, 550, 550\n"
        "tension_n = 222.41, 222.41, 230, 230, 311.38, 311.38, 320, 320, 400.34, 400.34, 410, 410\n"
        "[commands]\n"
        "at = 0 mode=auto\n";
    assert_int_equal(load(ini, &p, err, sizeof err), 0);
    assert_int_equal(p.kt_nmps_per_n, 6852176);
    assert_int_equal(p.ki_pmps_per_ns, 342608800);
    assert_int_equal(p.int_limit_umps, 304800);
    assert_int_equal(p.rate_max_umps, 762000);
    assert_int_equal(p.kv_uhz, 20000);
    assert_int_equal(p.speed_limit_umps, 457200);
    assert_int_equal(p.render_cn, 150000);
    assert_int_equal(p.render_hyst_cn, 15050);
    assert_int_equal(p.scope_min_mm, 300000);
    assert_int_equal(p.scope_max_mm, 700250);
    assert_int_equal(p.scope_jump_max_mm, 200);
    assert_int_equal(p.stale_periods, 7);
    assert_int_equal(p.clear_periods, 3);
    assert_int_equal(p.goal.n_speed, 3);
    assert_int_equal(p.goal.speed_mmps[1], 1829); /* 1828.8 rounded to the LSB */
    assert_int_equal(p.goal.n_depth, 2);
    assert_int_equal(p.goal.depth_cm[1], 10000);
    assert_int_equal(p.goal.n_lateral, 2);
    assert_int_equal(p.goal.lateral_dm[0], -200);
    assert_int_equal(p.goal.n_scope, 12); /* continuation lines joined */
    assert_int_equal(p.goal.scope_mm[4], 487680);
    assert_int_equal(p.goal.scope_mm[11], 550000);
    assert_int_equal(p.goal.tension_cn[4], 31138);
    assert_int_equal(cm_params_check(&p), CM_OK);
    /* and the controller runs on it */
    cm_ctrl_t c;
    assert_int_equal(cm_init(&c, &p), CM_OK);
}

static void expect_error(const char *ini, const char *needle1, const char *needle2)
{
    cm_params_t p, d;
    char err[256] = "";
    cm_params_default(&d);
    assert_int_equal(load(ini, &p, err, sizeof err), -1);
    if (!strstr(err, needle1) || (needle2 && !strstr(err, needle2)))
        print_error("message '%s' lacks '%s' / '%s'\n", err, needle1, needle2 ? needle2 : "");
    assert_non_null(strstr(err, needle1));
    if (needle2)
        assert_non_null(strstr(err, needle2));
    assert_non_null(strstr(err, "/tmp/fw_config_")); /* names the file */
    assert_memory_equal(&p, &d, sizeof p);           /* nothing changed */
}

static void rejects_bad_values(void **state)
{
    (void)state;
    expect_error("[controller]\nkt_mps_per_n = 0.01\nbogus_key = 1\n", ":3: [controller] bogus_key",
                 "unknown key");
    expect_error("[goal_table]\nspeed = 1, 2\n", ":2: [goal_table] speed", "unknown key");
    expect_error("[controller]\nkt_mps_per_n = fast\n", ":2: [controller] kt_mps_per_n",
                 "not a finite number");
    expect_error("[controller]\nkt_mps_per_n = nan\n", "kt_mps_per_n", "not a finite number");
    expect_error("[controller]\nkt_mps_per_n = inf\n", "kt_mps_per_n", "not a finite number");
    expect_error("[controller]\nkt_mps_per_n = 0.01 m/s\n", "kt_mps_per_n", "not a finite number");
    expect_error("[controller]\nkt_mps_per_n = 0\n", "kt_mps_per_n", "outside (0, 1]");
    expect_error("[controller]\nkt_mps_per_n = -0.1\n", "kt_mps_per_n", "outside");
    expect_error("[controller]\nkt_mps_per_n = 1e-12\n", "kt_mps_per_n", "rounds to 0");
    expect_error("[controller]\nrate_max_mps = 9\n", "rate_max_mps", "outside");
    expect_error("[controller]\nstale_periods = 2.5\n", "stale_periods", "whole number");
    expect_error("[controller]\nstale_periods = 0\n", "stale_periods", "outside");
    expect_error("[controller]\nscope_min_m =\n", "scope_min_m", "not a finite number");
    expect_error("[goal_table]\ndepth_m = 10,,100\n", ":2: [goal_table] depth_m", "empty item");
    expect_error("[goal_table]\ndepth_m = 10, x\n", "depth_m", "item 2 'x'");
    {
        /* just above the depth sensor's range (cm_signals.h) */
        const double top = CM_SIG_MAX_SI(CM_SIG_VEHICLE_DEPTH_CM);
        char ini[96], want[64];
        snprintf(ini, sizeof ini, "[goal_table]\ndepth_m = 10, %.9g\n", top + 1);
        snprintf(want, sizeof want, "outside [%g, %g]", CM_SIG_MIN_SI(CM_SIG_VEHICLE_DEPTH_CM), top);
        expect_error(ini, "depth_m", want);
    }
    expect_error("[goal_table]\nlateral_m = 1, 2, 3, 4, 5\n", "lateral_m", "more than 4 values");
    /* cross-key rules checked after the whole file */
    expect_error("[controller]\nintegrator_limit_mps = 1\n", ":2: [controller] integrator_limit_mps",
                 "rate_max");
    expect_error("[controller]\nscope_max_m = 480\n", ":2: [goal_table] scope_m", "scope_min..scope_max");
    expect_error("[goal_table]\ndepth_m = 10, 50, 100\n", "[goal_table]", "count");
    expect_error("[goal_table]\ndepth_m = 100, 75, 50, 25, 10\n", "[goal_table] depth_m",
                 "strictly increasing");
    expect_error("[controller]\nrender_n = 300\n", "[goal_table] tension_n", "render");
    /* a line inih cannot hold */
    char longline[400] = "[goal_table]\nscope_m = 400";
    for (int i = 0; i < 40; i++)
        strcat(longline, ", 400");
    strcat(longline, "\n");
    expect_error(longline, ":2: line of 213 characters is longer than 199 characters", "indented line");
    /* syntax */
    expect_error("[controller\nkt_mps_per_n = 0.01\n", ":1:", "syntax");
    /* missing file */
    cm_params_t p;
    char err[128];
    cm_params_default(&p);
    assert_int_equal(cm_config_load("/nonexistent/x.ini", &p, err, sizeof err), -1);
    assert_non_null(strstr(err, "/nonexistent/x.ini: cannot open"));
}

/* Issue 10 part 5 and issue 11: a section nobody reads, a key given twice,
 * NUL bytes, a directory are errors with file:line; lines up to the stated
 * limit are taken; cross-key errors name the line of a key involved. */
static void strict_loader(void **state)
{
    (void)state;
    /* the reproducers: a misspelled [Controller] and duplicate keys used to load the defaults */
    expect_error(
        "[run]\nn = 50\n[Controller]\nkt_mps_per_n = 0.01\n",
        ":3: unknown section [Controller] (did you mean [controller]? section names are case-sensitive)",
        NULL);
    expect_error("[controler]\n", ":1: unknown section [controler] (did you mean [controller]?)", NULL);
    expect_error("[boat]\nlength_m = 3\n", ":1: unknown section [boat]", NULL);
    expect_error("[controller]\nkt_mps_per_n = 0.01\nkv_per_s = 0.02\nkt_mps_per_n = 0.02\n",
                 ":4: [controller] kt_mps_per_n: given twice (first at line 2)", NULL);
    expect_error(
        "[goal_table]\ndepth_m = 10, 100\n[controller]\nkv_per_s = 0.02\n[goal_table]\ndepth_m = 10, 90\n",
        ":6: [goal_table] depth_m: given twice (first at line 2)", NULL);
    expect_error("kt_mps_per_n = 0.01\n[controller]\n", ":1: kt_mps_per_n: key outside any section", NULL);
    /* cross-key rules at the line of the key that broke them */
    expect_error("[controller]\nrender_n = 1000\n\nrender_hysteresis_n = 1000\n",
                 ":4: [controller] render_hysteresis_n", NULL);
    expect_error("[controller]\nscope_min_m = 300\nscope_max_m = 280\n", ":3: [controller] scope_min_m",
                 NULL);

    /* NUL bytes: refused at their own line */
    cm_params_t p, d;
    char err[256];
    cm_params_default(&d);
    static const char nul_ini[] = "[controller]\nkv_per_s = 0.02\0garbage\nkt_mps_per_n = 0.01\n";
    strcpy(path, "/tmp/fw_config_XXXXXX");
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    assert_int_equal(write(fd, nul_ini, sizeof nul_ini - 1), (ssize_t)(sizeof nul_ini - 1));
    close(fd);
    p = d;
    assert_int_equal(cm_config_load(path, &p, err, sizeof err), -1);
    unlink(path);
    if (!strstr(err, ":2: the line holds a NUL byte"))
        fail_msg("%s", err);
    assert_memory_equal(&p, &d, sizeof p);

    /* a 199-character line is within the limit the message states */
    char ini[512] = "[controller]\nkv_per_s = 0.02";
    size_t n = strlen(ini);
    memset(ini + n, ' ', 13 + 199 - n);
    ini[13 + 199] = '\0';
    strcat(ini, "\n");
    assert_int_equal(load(ini, &p, err, sizeof err), 0);
    assert_int_equal(p.kv_uhz, 20000);

    /* an indented first key of a section is a key, not a continuation (inih's rule) */
    assert_int_equal(load("[controller]\n  kv_per_s = 0.03\n", &p, err, sizeof err), 0);
    assert_int_equal(p.kv_uhz, 30000);
    /* a long line is told to continue on an indented line only where lists continue */
    char longkey[300] = "[controller]\nkv_per_s = 0.02";
    memset(longkey + strlen(longkey), ' ', 210);
    strcpy(longkey + 13 + 13 + 210, "\n");
    assert_int_equal(load(longkey, &p, err, sizeof err), -1);
    if (!strstr(err, ":2: line of 223 characters is longer than 199 characters") || strstr(err, "indented"))
        fail_msg("%s", err);

    /* a directory: an error, never the defaults */
    assert_int_equal(cm_config_load("/tmp", &p, err, sizeof err), -1);
    assert_string_equal(err, "/tmp: is a directory, not a scenario file");

    /* the shipped scenarios load (only known sections) */
    const char *shipped[] = {"sim/scenarios/deploy.ini", "sim/scenarios/retrieve.ini",
                             "sim/scenarios/stationkeep.ini"};
    for (size_t i = 0; i < 3; i++) {
        cm_params_default(&p);
        if (cm_config_load(shipped[i], &p, err, sizeof err) != 0)
            fail_msg("%s", err);
    }
}

/* A value written as non-zero never becomes 0 in the firmware: every key,
 * both signs where the range allows, with a message naming the resolution. */
static void rejects_values_that_round_to_zero(void **state)
{
    (void)state;
    const char *keys[] = {
        "kt_mps_per_n",    "ki_mps_per_ns", "integrator_limit_mps", "rate_max_mps", "kv_per_s",
        "speed_limit_mps", "render_n",      "render_hysteresis_n",  "scope_min_m",  "scope_max_m",
        "scope_jump_max_m"};
    char ini[128], key[64];
    for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++) {
        snprintf(ini, sizeof ini, "[controller]\n%s = 1e-15\n", keys[i]);
        snprintf(key, sizeof key, "[controller] %s", keys[i]);
        expect_error(ini, key, "rounds to 0 at the firmware's resolution");
    }
    /* 0.0004 m/s is 0.4 of the 1 mm/s LSB; -0.004 m is 0.4 of 1 cm */
    expect_error("[goal_table]\nspeed_mps = 0.0004, 2\n", "[goal_table] speed_mps",
                 "item 1 = 0.0004 rounds to 0");
    expect_error("[goal_table]\nspeed_mps = -0.0004, 2\n", "[goal_table] speed_mps", "rounds to 0");
    expect_error("[goal_table]\ndepth_m = 10, 0.004\n", "[goal_table] depth_m", "item 2 = 0.004 rounds to 0");
    expect_error("[goal_table]\nlateral_m = -0.04, 0, 1\n", "[goal_table] lateral_m", "rounds to 0");
    expect_error("[goal_table]\nscope_m = 1e-4\n", "[goal_table] scope_m", "rounds to 0");
    expect_error("[goal_table]\ntension_n = 0.004\n", "[goal_table] tension_n", "rounds to 0");
    /* an exact 0 where the range allows it is still fine */
    cm_params_t p;
    cm_params_default(&p);
    char err[256] = "";
    assert_int_equal(cm_config_set(&p, "controller", "render_hysteresis_n", "0", err, sizeof err), 0);
    assert_int_equal(p.render_hyst_cn, 0);
    assert_int_equal(cm_config_set(&p, "controller", "render_hysteresis_n", "0.004", err, sizeof err), -1);
    assert_non_null(strstr(err, "rounds to 0"));
    assert_int_equal(p.render_hyst_cn, 0);
}

/* The parameter table (CM_PARAMS) row by row, through the real config code
 * and checks: each row's key sets its field (the default, written in SI,
 * gives the default back), one LSB past its minimum and its maximum is
 * refused by the key, and by cm_params_check with the row's own error; the
 * row's message names its field. A row whose key or bounds do not reach its
 * field fails here. */
static void every_row_round_trips(void **state)
{
    (void)state;
    unsigned rows = 0;
#define ROW(f, t, d, key, n, den, u, lo, hi, rule, on, e, doc)                                               \
    do {                                                                                                     \
        cm_params_t p, q;                                                                                    \
        char v[64], err[256] = "";                                                                           \
        cm_params_default(&p);                                                                               \
        assert_int_equal(p.f, d);                                                                            \
        p.f = (t)(lo); /* another value, then back to the default */                                         \
        snprintf(v, sizeof v, "%.17g", (double)(d) * (n) / (den));                                           \
        if (cm_config_set(&p, "controller", key, v, err, sizeof err) != 0)                                   \
            fail_msg("%s = %s: %s", key, v, err);                                                            \
        assert_int_equal(p.f, d);                                                                            \
        snprintf(v, sizeof v, "%.17g", ((double)(hi) + 1) * (n) / (den));                                    \
        assert_int_equal(cm_config_set(&p, "controller", key, v, err, sizeof err), -1);                      \
        assert_non_null(strstr(err, key));                                                                   \
        snprintf(v, sizeof v, "%.17g", ((double)(lo)-1) * (n) / (den));                                      \
        assert_int_equal(cm_config_set(&p, "controller", key, v, err, sizeof err), -1);                      \
        cm_params_default(&q);                                                                               \
        q.f = (t)((int64_t)(hi) + 1);                                                                        \
        assert_int_equal(cm_params_check(&q), e);                                                            \
        q.f = (t)((int64_t)(lo)-1);                                                                          \
        assert_int_equal(cm_params_check(&q), e);                                                            \
        assert_non_null(strstr(cm_strerror(e), #f));                                                         \
        rows++;                                                                                              \
    } while (0);
    CM_PARAMS(ROW)
#undef ROW
    assert_int_equal(rows, CM_PARAMS_COUNT);
}

static void set_api(void **state)
{
    (void)state;
    cm_params_t p, d;
    char err[128];
    cm_params_default(&p);
    d = p;
    assert_int_equal(cm_config_set(&p, "sim", "dt_s", "0.01", err, sizeof err), 1);
    assert_int_equal(cm_config_set(&p, "controller", "nope", "1", err, sizeof err), -1);
    assert_non_null(strstr(err, "[controller] nope: unknown key"));
    assert_int_equal(cm_config_set(&p, "controller", "kv_per_s", "2", err, sizeof err), -1);
    assert_int_equal(cm_config_set(&p, "goal_table", "scope_m", "400, 500, x", err, sizeof err), -1);
    assert_memory_equal(&p, &d, sizeof p); /* a bad value changes nothing */
    assert_int_equal(cm_config_set(&p, "controller", "kv_per_s", "0.02", err, sizeof err), 0);
    assert_int_equal(p.kv_uhz, 20000);
    assert_int_equal(cm_config_set(&p, "goal_table", "speed_mps", "1.8288", err, sizeof err), 0);
    assert_int_equal(cm_config_set(&p, "goal_table", "depth_m", "50", err, sizeof err), 0);
    assert_int_equal(cm_config_set(&p, "goal_table", "scope_m", "487.68", err, sizeof err), 0);
    assert_int_equal(cm_config_set(&p, "goal_table", "tension_n", "311.376", err, sizeof err), 0);
    assert_int_equal(cm_params_check(&p), CM_OK);
    assert_int_equal(p.goal.tension_cn[0], 31138);
    assert_int_equal(cm_config_set(NULL, "controller", "kv_per_s", "0.02", err, sizeof err), -1);
}

/* [controller] goal_table = FILE: the table from a file beside the config,
 * the same as the section pasted in; its own errors name its lines. */
static void goal_table_from_a_file(void **state)
{
    (void)state;
    char dir[] = "/tmp/fw_config_dir_XXXXXX";
    assert_non_null(mkdtemp(dir));
    char table[96], cfg[96];
    snprintf(table, sizeof table, "%s/table.ini", dir);
    snprintf(cfg, sizeof cfg, "%s/run.ini", dir);
    const char *body = "[goal_table]\nspeed_mps = 1.0, 2.0\ndepth_m = 50\nscope_m = 500, 600\n"
                       "tension_n = 300, 250\n";
    FILE *f = fopen(table, "w");
    fprintf(f, "; written by an envelope\n%s", body);
    fclose(f);
    f = fopen(cfg, "w");
    fprintf(f, "[controller]\nkv_per_s = 0.02\ngoal_table = table.ini\n");
    fclose(f);
    cm_params_t p, pasted;
    char err[512] = "";
    cm_params_default(&p);
    assert_int_equal(cm_config_load(cfg, &p, err, sizeof err), 0);
    assert_int_equal(load(body, &pasted, err, sizeof err), 0);
    assert_memory_equal(&p.goal, &pasted.goal, sizeof p.goal);
    assert_int_equal(p.goal.n_speed, 2);
    assert_int_equal(p.goal.tension_cn[1], 25000);
    /* the table's own error, at its line, behind the config's key */
    f = fopen(table, "w");
    fprintf(f, "[goal_table]\nspeed_mps = 1.0, 2.0\ndepth_m = 50\nscope_m = 500\ntension_n = 300, 250\n");
    fclose(f);
    cm_params_default(&p);
    assert_int_equal(cm_config_load(cfg, &p, err, sizeof err), -1);
    assert_non_null(strstr(err, "run.ini:3: [controller] goal_table: "));
    assert_non_null(strstr(err, "table.ini:"));
    /* a missing file, and the table given twice */
    unlink(table);
    assert_int_equal(cm_config_load(cfg, &p, err, sizeof err), -1);
    assert_non_null(strstr(err, "run.ini:3: [controller] goal_table: "));
    assert_non_null(strstr(err, "No such file"));
    f = fopen(cfg, "w");
    fprintf(f, "[controller]\ngoal_table = table.ini\n%s", body);
    fclose(f);
    assert_int_equal(cm_config_load(cfg, &p, err, sizeof err), -1);
    assert_non_null(strstr(err, "give the table once"));
    unlink(cfg);
    rmdir(dir);
    /* a misspelt key names the one meant */
    assert_int_equal(load("[controller]\nkt_mps_per_nn = 0.1\n", &p, err, sizeof err), -1);
    assert_non_null(strstr(err, "[controller] kt_mps_per_nn: unknown key (did you mean kt_mps_per_n?)"));
    assert_int_equal(load("[controller]\ngoal_tabel = t.ini\n", &p, err, sizeof err), -1);
    assert_non_null(strstr(err, "(did you mean goal_table?)"));
    assert_int_equal(load("[goal_table]\nspeeds_mps = 1\n", &p, err, sizeof err), -1);
    assert_non_null(strstr(err, "(did you mean speed_mps?)"));
    assert_int_equal(load("[controller]\nxyz = 1\n", &p, err, sizeof err), -1);
    assert_null(strstr(err, "did you mean"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(loads_every_key),
        cmocka_unit_test(rejects_bad_values),
        cmocka_unit_test(rejects_values_that_round_to_zero),
        cmocka_unit_test(set_api),
        cmocka_unit_test(every_row_round_trips),
        cmocka_unit_test(strict_loader),
        cmocka_unit_test(goal_table_from_a_file),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
