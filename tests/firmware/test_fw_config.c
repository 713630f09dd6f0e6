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

#include "cm_config.h"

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
        "[scenario]\n"
        "name = deploy ; other sections are not ours\n"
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
        "[sim]\n"
        "anything = goes\n";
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
    expect_error("[goal_table]\ndepth_m = 10, 700\n", "depth_m", "outside [0, 655.35]");
    expect_error("[goal_table]\nlateral_m = 1, 2, 3, 4, 5\n", "lateral_m", "more than 4 values");
    /* cross-key rules checked after the whole file */
    expect_error("[controller]\nintegrator_limit_mps = 1\n", "[controller] integrator_limit_mps", "rate_max");
    expect_error("[controller]\nscope_max_m = 480\n", "[goal_table] scope_m", "scope_min..scope_max");
    expect_error("[goal_table]\ndepth_m = 10, 50, 100\n", "[goal_table]", "count");
    expect_error("[goal_table]\ndepth_m = 100, 75, 50, 25, 10\n", "[goal_table] depth_m",
                 "strictly increasing");
    expect_error("[controller]\nrender_n = 300\n", "[goal_table] tension_n", "render");
    /* a line inih cannot hold */
    char longline[400] = "[goal_table]\nscope_m = 400";
    for (int i = 0; i < 40; i++)
        strcat(longline, ", 400");
    strcat(longline, "\n");
    expect_error(longline, ":2: line longer than", "indented line");
    /* syntax */
    expect_error("[controller\nkt_mps_per_n = 0.01\n", ":1:", "syntax");
    /* missing file */
    cm_params_t p;
    char err[128];
    cm_params_default(&p);
    assert_int_equal(cm_config_load("/nonexistent/x.ini", &p, err, sizeof err), -1);
    assert_non_null(strstr(err, "/nonexistent/x.ini: cannot open"));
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

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(loads_every_key),
        cmocka_unit_test(rejects_bad_values),
        cmocka_unit_test(rejects_values_that_round_to_zero),
        cmocka_unit_test(set_api),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
