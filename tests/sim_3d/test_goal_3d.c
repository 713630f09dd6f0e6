/* The goal check at scenario load (cs_goals_check, the steady solver) on the
 * 3-D scenarios: the vehicle holds its track in the cross current, so the
 * goal of sim/scenarios/crosscurrent.ini is feasible; a copy of it whose
 * vehicle has too little sway force, or none, is told why not. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>

#include "goal_check.h"
#include "scenario_ctrl.h"

static int check(const char *path, char *out, size_t len)
{
    static cs_scenario_t sc;
    cm_params_t p;
    char err[512];
    if (cs_scenario_load_all(path, &sc, &p, err, sizeof err) != 0)
        fail_msg("%s: %s", path, err);
    FILE *f = fmemopen(out, len, "w");
    assert_non_null(f);
    int bad = cs_goals_check(path, &sc, &p, f, "");
    fclose(f);
    return bad;
}

/* crosscurrent.ini with `line` added to its [uuv] section. */
static const char *copy_with(const char *line)
{
    static char path[64];
    strcpy(path, "/tmp/test_goal_3d_XXXXXX");
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    FILE *out = fdopen(fd, "w"), *in = fopen("sim/scenarios/crosscurrent.ini", "r");
    assert_non_null(out);
    assert_non_null(in);
    char buf[512];
    int added = 0;
    while (fgets(buf, sizeof buf, in)) {
        fputs(buf, out);
        if (strncmp(buf, "[uuv]", 5) == 0) {
            fprintf(out, "%s\n", line);
            added = 1;
        }
    }
    fclose(in);
    fclose(out);
    assert_true(added);
    return path;
}

static void test_cross_current_goal(void **st)
{
    (void)st;
    char out[4096] = "";
    assert_int_equal(check("sim/scenarios/crosscurrent.ini", out, sizeof out), 0);
    assert_int_equal(check("sim/scenarios/offset100.ini", out, sizeof out), 0);
    /* 10 N of sway force cannot hold the track */
    const char *path = copy_with("max_sway_force_n = 10");
    assert_int_equal(check(path, out, sizeof out), 1);
    unlink(path);
    printf("  %s", out);
    assert_non_null(strstr(out, "holding the track against a 0.30 m/s cross current needs "));
    assert_non_null(strstr(out, "of sway force"));
    assert_non_null(strstr(out, "the vehicle has 10.0 N"));
    /* without a cross-track loop the vehicle drifts with the current (the
     * solver then has the cable not pull it sideways) and the cable leaves
     * the tow point too flat */
    path = copy_with("sway_kp = 0\nsway_kd = 0\nsway_ki = 0");
    assert_int_equal(check(path, out, sizeof out), 1);
    unlink(path);
    printf("  %s", out);
    assert_non_null(strstr(out, "below the horizontal"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_cross_current_goal),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
