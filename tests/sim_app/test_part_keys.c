/* The scenario key table takes the parts' rows (sys_part.h) after its own:
 * [winch] model chooses a registered winch, a part's keys of every kind land
 * in its model, and their errors carry file:line, the key and the reason as
 * the table's own do. */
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

#include "cablesim/sys_part.h"
#include "scenario.h"

#define MINIMAL                                                                                              \
    "[run]\nn = 10\nduration_s = 10\ninitial = straight\ninitial_scope_m = 100\ninitial_dir = 1 0 -1\n"      \
    "[ship]\nspeed_cmd_mps = 1.5\n[uuv]\ndepth_cmd_m = 50\n"

static char path[64], err[512];
static cs_scenario_t sc;

/* MINIMAL then `extra`: the loader's result. */
static int load(const char *extra)
{
    strcpy(path, "/tmp/test_part_keys_XXXXXX");
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    FILE *f = fdopen(fd, "w");
    fprintf(f, "%s%s", MINIMAL, extra);
    fclose(f);
    err[0] = '\0';
    const int r = cs_scenario_load(path, &sc, NULL, NULL, err, sizeof err);
    unlink(path);
    return r;
}

static void expect_error(int line, const char *what)
{
    char where[96];
    snprintf(where, sizeof where, "%s:%d:", path, line);
    if (!strstr(err, where) || !strstr(err, what))
        fail_msg("error '%s' lacks '%s' or '%s'", err, where, what);
}

static void test_winch_model_chosen(void **st)
{
    (void)st;
    assert_int_equal(load(""), 0);
    assert_int_equal(sc.model.part_model[CS_PART_WINCH], 0);
    assert_ptr_equal(cs_part_of(&sc.model, CS_PART_WINCH), &cs_part_winch);
    assert_int_equal(load("[winch]\nmodel = fast\nfast_max_power_w = 5000\nfast_time_constant_s = 0.1\n"), 0);
    assert_ptr_equal(cs_part_of(&sc.model, CS_PART_WINCH), &cs_part_winch_fast);
    assert_true(sc.model.winch_fast.max_power_w == 5000.0);
    assert_true(sc.model.winch_fast.time_constant_s == 0.1);
    /* the rest of its parameters and the paper winch's keep their defaults */
    cs_system_model_t d;
    cs_system_model_default(&d, 10);
    assert_true(sc.model.winch_fast.max_rate_mps == d.winch_fast.max_rate_mps);
    assert_true(sc.model.winch.time_constant_s == d.winch.time_constant_s);
    assert_int_equal(load("[winch]\nmodel = paper\n"), 0);
    assert_int_equal(sc.model.part_model[CS_PART_WINCH], 0);
    assert_int_equal(load("[ship]\nmodel = paper\n[uuv]\nmodel = paper\n"), 0);
}

static void test_rows_of_every_kind(void **st)
{
    (void)st;
    assert_int_equal(load("[ship]\nheading_deg = 90\ntow_point_m = -10 2 -1\n[uuv]\nmass_kg = 250\n"), 0);
    assert_true(fabs(sc.model.ship.heading0_rad - 0.5 * 3.14159265358979323846) < 1e-15);
    assert_true(sc.model.ship.tow_point_m[0] == -10.0 && sc.model.ship.tow_point_m[1] == 2.0 &&
                sc.model.ship.tow_point_m[2] == -1.0);
    assert_true(sc.model.uuv.mass_kg == 250.0);
    assert_true(sc.ship_speed_cmd_mps == 1.5); /* the table's own row in the same section */
}

static void test_errors_name_line_key_reason(void **st)
{
    (void)st;
    /* MINIMAL is 10 lines: [winch] is line 11 */
    assert_int_equal(load("[winch]\nmodel = drum\n"), -1);
    expect_error(12, "[winch] model: 'drum' is not one of paper, fast, ideal");
    assert_int_equal(load("[winch]\nfast_max_rate_mps = 9\n"), -1);
    expect_error(12, "[winch] fast_max_rate_mps: 9 is out of range (0, 8.388607]");
    assert_int_equal(load("[winch]\nmax_rate_mps = 9\n"), -1);
    expect_error(12, "[winch] max_rate_mps: 9 is out of range (0, 8.388607]");
    assert_int_equal(load("[winch]\nfast_max_power_w = 100\nfast_max_power_w = 200\n"), -1);
    expect_error(13, "[winch] fast_max_power_w: given twice (first at line 12)");
    assert_int_equal(load("[winch]\nfast_max_power = 100\n"), -1);
    expect_error(12, "[winch] fast_max_power: unknown key");
    assert_int_equal(load("[ship]\nheading_deg = 900\n"), -1);
    expect_error(12, "[ship] heading_deg: 900 is out of range [-720, 720]");
}

/* The ideal winch by name with its keys (the copy's angle in degrees, kept
 * in radians); the regular wave and the sheave sensor's command; a bad
 * value named with its line. */
static void test_ideal_winch_and_sea_keys(void **st)
{
    (void)st;
    assert_int_equal(
        load("[winch]\nmodel = ideal\nideal_drum_mass_kg = 2\nideal_copy_motion = 1\n"
             "ideal_copy_angle_deg = 90\n[waves]\nhs_m = 2\ntp_s = 8\nregular = 1\n"
             "[commands]\nat = 0 mode=auto\nat = 5 sheave_sensor=fail\nat = 8 sheave_sensor=ok\n"),
        0);
    assert_ptr_equal(cs_part_of(&sc.model, CS_PART_WINCH), &cs_part_winch_ideal);
    assert_true(sc.model.winch_ideal.drum_mass_kg == 2.0);
    assert_int_equal(sc.model.winch_ideal.copy_motion, 1);
    assert_true(fabs(sc.model.winch_ideal.copy_angle_rad - 1.5707963267948966) < 1e-15);
    assert_int_equal(sc.model.waves.regular, 1);
    assert_int_equal(sc.n_events, 3);
    assert_true((sc.events[1].have & CS_OP_SHEAVE_SENSOR) && sc.events[1].sheave_sensor == 1);
    assert_true((sc.events[2].have & CS_OP_SHEAVE_SENSOR) && sc.events[2].sheave_sensor == 0);
    assert_int_equal(load("[winch]\nmodel = ideal\nideal_drum_mass_kg = 0\n"), -1);
    expect_error(13, "[winch] ideal_drum_mass_kg: 0 is out of range (0, 10000]");
    assert_int_equal(load("[commands]\nat = 0 sheave_sensor=broken\n"), -1);
    expect_error(12, "sheave_sensor='broken' is not one of ok, fail");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_ideal_winch_and_sea_keys),
        cmocka_unit_test(test_winch_model_chosen),
        cmocka_unit_test(test_rows_of_every_kind),
        cmocka_unit_test(test_errors_name_line_key_reason),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
