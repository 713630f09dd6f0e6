/* Scenario files with the controller's sections handed to the firmware's own
 * config code (cm_config_set): unknown controller keys are refused with
 * file:line and key, and the shipped scenarios load with it. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cm_config.h"

#include "cablemgr/cablemgr.h"
#include "cablesim/scenario.h"

static int controller_key(void *ctx, const char *section, const char *key, const char *value, char *err,
                          size_t err_len)
{
    return cm_config_set(ctx, section, key, value, err, err_len);
}

static cs_scenario_t sc;

static void test_shipped_scenarios_load(void **state)
{
    (void)state;
    const char *const files[] = {"sim/scenarios/deploy.ini", "sim/scenarios/stationkeep.ini",
                                 "sim/scenarios/retrieve.ini"};
    for (int i = 0; i < 3; i++) {
        cm_params_t p;
        cm_params_default(&p);
        char err[512];
        if (cs_scenario_load(files[i], &sc, controller_key, &p, err, sizeof err) != 0)
            fail_msg("%s", err);
        cm_ctrl_t c;
        assert_int_equal(cm_init(&c, &p), 0);
    }
}

static void test_unknown_controller_key(void **state)
{
    (void)state;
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
            fputs("no_such_gain = 1\n", out);
            at = ++n;
        }
    }
    fclose(in);
    fclose(out);
    assert_true(at > 0);
    cm_params_t p;
    cm_params_default(&p);
    char err[512];
    assert_int_equal(cs_scenario_load(path, &sc, controller_key, &p, err, sizeof err), -1);
    unlink(path);
    char where[64];
    snprintf(where, sizeof where, "%s:%d:", path, at);
    if (!strstr(err, where) || !strstr(err, "no_such_gain") || !strstr(err, "unknown key"))
        fail_msg("error '%s' lacks '%s', the key or the reason", err, where);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_shipped_scenarios_load),
        cmocka_unit_test(test_unknown_controller_key),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
