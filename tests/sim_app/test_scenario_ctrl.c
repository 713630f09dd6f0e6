/* Scenario files read whole (cs_scenario_load_all, as cablesim does): the
 * controller's sections go through the firmware's own config code, so unknown
 * controller keys and bad values are refused with file:line and key, and the
 * shipped scenarios load and pass cm_init. */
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

#include "cablesim/scenario_ctrl.h"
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
        cmocka_unit_test(test_section_lists_agree),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
