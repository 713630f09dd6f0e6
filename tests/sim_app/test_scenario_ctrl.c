/* Scenario files read whole (cs_scenario_load_all, as cablesim does), once:
 * the controller's sections go through the node's own config reader by the
 * scenario parser's hook, so unknown controller keys and bad values are
 * refused with file:line and key, the first error in the file is the one
 * reported, and the shipped scenarios load and pass cm_init. */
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

#include "scenario_ctrl.h"
#include "cmhost/cm_config.h"

static cs_scenario_t sc;

static void test_shipped_scenarios_load(void **state)
{
    (void)state;
    const char *const files[] = {"sim/scenarios/deploy.ini", "sim/scenarios/stationkeep.ini",
                                 "sim/scenarios/retrieve.ini"};
    const double goal_m[] = {670.56, 487.68, 304.8}; /* 2200, 1600, 1000 ft */
    for (int i = 0; i < 3; i++) {
        cm_params_t p;
        char err[512];
        if (cs_scenario_load_all(files[i], &sc, &p, err, sizeof err) != 0)
            fail_msg("%s", err);
        /* the paper's operating point: 1600 ft, 6 ft/s, 2.5 ft/s winch, 70 lb */
        assert_true(sc.initial_scope_m == 487.68);
        assert_true(sc.ship_speed_cmd_mps == 1.8288);
        assert_true(fabs(sc.model.winch.max_rate_mps - 0.762) < 1e-12);
        assert_true(sc.n_events >= 1 && sc.events[sc.n_events - 1].scope_goal_m == goal_m[i]);
        assert_true(sc.events[0].tension_goal_n == 311.38);
        cm_ctrl_t c;
        assert_int_equal(cm_init(&c, &p), 0);
    }
}

static void check_controller_line(const char *line_text, const char *key, const char *reason)
{
    char path[] = "/tmp/test_scenario_ctrl_XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    FILE *out = fdopen(fd, "w");
    FILE *in = fopen("sim/scenarios/deploy.ini", "r");
    assert_non_null(in);
    char line[256];
    int n = 0, at = 0;
    while (fgets(line, sizeof line, in)) {
        fputs(line, out);
        n++;
        if (!strncmp(line, "[controller]", 12)) {
            fprintf(out, "%s\n", line_text);
            at = ++n;
        }
    }
    fclose(in);
    fclose(out);
    assert_true(at > 0);
    cm_params_t p;
    char err[512];
    assert_int_equal(cs_scenario_load_all(path, &sc, &p, err, sizeof err), -1);
    unlink(path);
    char where[64];
    snprintf(where, sizeof where, "%s:%d:", path, at);
    if (!strstr(err, where) || !strstr(err, key) || !strstr(err, reason))
        fail_msg("error '%s' lacks '%s', '%s' or '%s'", err, where, key, reason);
}

static void test_bad_controller_keys(void **state)
{
    (void)state;
    check_controller_line("no_such_gain = 1", "no_such_gain", "unknown key");
    check_controller_line("kt_mps_per_n = fast", "kt_mps_per_n", "not a finite number");
    check_controller_line("kv_per_s = 5", "kv_per_s", "outside");
}

static char tmp_path[64];

static int load_text(const char *text, cm_params_t *p, char *err, size_t err_len)
{
    strcpy(tmp_path, "/tmp/test_scenario_ctrl_XXXXXX");
    int fd = mkstemp(tmp_path);
    assert_true(fd >= 0);
    FILE *f = fdopen(fd, "w");
    fputs(text, f);
    fclose(f);
    int r = cs_scenario_load_all(tmp_path, &sc, p, err, err_len);
    unlink(tmp_path);
    return r;
}

static void expect_load_error(const char *text, int line, const char *reason)
{
    cm_params_t p;
    char err[512], where[96];
    assert_int_equal(load_text(text, &p, err, sizeof err), -1);
    snprintf(where, sizeof where, "%s:%d: ", tmp_path, line);
    if (strncmp(err, where, strlen(where)) || !strstr(err, reason))
        fail_msg("error '%s' is not '%s...%s'", err, where, reason);
    /* one error, once: no second FILE:LINE: in the message */
    if (strstr(err + strlen(where), tmp_path))
        fail_msg("error '%s' names the file twice", err);
}

#define MINIMAL                                                                                              \
    "[run]\nn = 5\nduration_s = 10\ninitial = straight\ninitial_scope_m = 400\ninitial_dir = 1 0 1\n"        \
    "[ship]\nspeed_cmd_mps = 1\n[uuv]\ndepth_cmd_m = 50\n"

/* One read: the controller's keys are judged where they stand, in file
 * order with the simulator's, with the node reader's own messages. */
static void test_one_read(void **state)
{
    (void)state;
    cm_params_t p;
    char err[512];
    /* the controller's values arrive; a list continues on indented lines */
    assert_int_equal(load_text(MINIMAL "[controller]\nkv_per_s = 0.03\n[goal_table]\n"
                                       "speed_mps = 1\ndepth_m = 50\nscope_m = 450\ntension_n = 300\n",
                               &p, err, sizeof err),
                     0);
    assert_int_equal(p.kv_uhz, 30000);
    assert_int_equal(p.goal.scope_mm[0], 450000);
    assert_int_equal(load_text(MINIMAL "[goal_table]\nspeed_mps = 1,\n  2\ndepth_m = 50\n"
                                       "scope_m = 450,\n  460\ntension_n = 300, 310\n",
                               &p, err, sizeof err),
                     0);
    assert_int_equal(p.goal.n_speed, 2);
    assert_int_equal(p.goal.scope_mm[1], 460000);
    /* the first error in the file wins, whoever reads its section: a bad
     * controller value before a bad simulator value */
    expect_load_error("[controller]\nkv_per_s = 5\n" MINIMAL "[cable]\ndiameter_m = -1\n", 2,
                      "[controller] kv_per_s: 5 outside (0, 1]");
    expect_load_error(MINIMAL "[cable]\ndiameter_m = -1\n[controller]\nkv_per_s = 5\n", 12,
                      "[cable] diameter_m: -1 is out of range");
    /* the node reader's rules through the hook: twice, a list item, a
     * continuation of a single value */
    expect_load_error(MINIMAL "[controller]\nkv_per_s = 0.02\nkv_per_s = 0.03\n", 13,
                      "[controller] kv_per_s: given twice (first at line 12)");
    expect_load_error(MINIMAL "[goal_table]\nscope_m = 450,\n  x\n", 13, "[goal_table] scope_m: item 2 'x'");
    expect_load_error(MINIMAL "[controller]\nkv_per_s = 0.02\n  0.03\n", 13,
                      "[controller] kv_per_s: continuation line on a single value");
    /* a cross-key rule, checked once the file is read, at the key's line */
    expect_load_error(MINIMAL "[controller]\nrender_n = 1000\nrender_hysteresis_n = 1000\n", 13,
                      "[controller] render_hysteresis_n");
    /* an indented first key of a section is a key (inih continues only a key) */
    assert_int_equal(load_text(MINIMAL "[cable]\n  diameter_m = 0.01\n[controller]\n  kv_per_s = 0.04\n", &p,
                               err, sizeof err),
                     0);
    assert_true(sc.model.cable.diameter_m == 0.01);
    assert_int_equal(p.kv_uhz, 40000);
    /* an indented line in the simulator's sections is not a second key */
    expect_load_error(MINIMAL "[cable]\ndiameter_m = 0.01\n  0.02\n", 13,
                      "[cable] diameter_m: an indented line continues this key's value");
}

/* The controller's loader skips exactly the simulator's sections: a section
 * one program reads is never an unknown section to the other. */
static void test_section_lists_agree(void **state)
{
    (void)state;
    const char *const *sim = cs_scenario_sections(), *const *ctrl = cm_config_scenario_sections();
    size_t i = 0;
    for (; sim[i] && ctrl[i]; i++)
        assert_string_equal(sim[i], ctrl[i]);
    assert_null(sim[i]);
    assert_null(ctrl[i]);
    assert_true(i >= 8);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_shipped_scenarios_load),
        cmocka_unit_test(test_bad_controller_keys),
        cmocka_unit_test(test_one_read),
        cmocka_unit_test(test_section_lists_agree),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
