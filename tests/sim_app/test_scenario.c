/* Scenario parser: a valid file loads into the model, and each kind of bad
 * input is refused with file:line, the key and the reason. */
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

#include "cablemgr/cm_signals.h"
#include "scenario.h"

static const char *const BASE[] = {
    "; a complete scenario",
    "[run]",
    "n = 20",
    "dt_s = 0.01",
    "duration_s = 60",
    "snapshot_interval_s = 5",
    "initial = steady",
    "initial_scope_m = 487.68 ; 1600 ft",
    "initial_tension_n = 311.38",
    "[cable]",
    "diameter_m = 0.01",
    "density_kgpm3 = 1800",
    "water_density_kgpm3 = 1025",
    "gravity_mps2 = 9.81",
    "axial_friction_coeff = 0.01",
    "normal_drag_coeff = 1.2",
    "added_mass_coeff = 1",
    "hinge_stiffness_nm_per_rad = 0.1",
    "hinge_damping_nms_per_rad = 0.1",
    "[ship]",
    "speed_time_constant_s = 20",
    "tow_point_m = 0 0 0",
    "speed_cmd_mps = 1.8288",
    "[uuv]",
    "mass_kg = 500",
    "added_mass_kg = 100",
    "max_thrust_n = 800",
    "drag_coeff_n_per_mps2 = 10",
    "speed_kp = 500",
    "speed_ki = 50",
    "max_vertical_force_n = 500",
    "depth_kp = 200",
    "depth_kd = 400",
    "depth_ki = 5",
    "vertical_drag_coeff_n_per_mps2 = 50",
    "depth_cmd_m = 100",
    "[winch]",
    "max_rate_mps = 0.762",
    "max_accel_mps2 = 0.5",
    "time_constant_s = 0.5",
    "[current]",
    "point = 0 0.1 0 0",
    "point = 200 0 0 0",
    "[constraint]",
    "k1 = 2",
    "k2 = 1",
    "k3 = 0.1",
    "solver = newton",
    "tol_n = 1e-6",
    "max_iter = 50",
    "[commands]",
    "at = 0 mode=auto scope_goal_m=670.56 tension_goal_n=311.38",
    "at = 30 ship_speed_mps=2 vehicle_depth_m=120",
    "at = 40 tension_goal_n=table",
};
#define N_BASE ((int)(sizeof BASE / sizeof BASE[0]))

static char path[64];
static char err[512];
static cs_scenario_t sc;

/* Writes BASE with line `skip` (1-based) replaced by `repl` (NULL: dropped),
 * then `extra` appended; returns the loader's result. */
static int load_variant(int skip, const char *repl, const char *extra)
{
    strcpy(path, "/tmp/test_scenario_XXXXXX");
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    FILE *f = fdopen(fd, "w");
    for (int i = 0; i < N_BASE; i++) {
        if (i + 1 == skip) {
            if (repl)
                fprintf(f, "%s\n", repl);
        } else {
            fprintf(f, "%s\n", BASE[i]);
        }
    }
    if (extra)
        fprintf(f, "%s\n", extra);
    fclose(f);
    err[0] = '\0';
    int r = cs_scenario_load(path, &sc, NULL, NULL, err, sizeof err);
    unlink(path);
    return r;
}

static int line_of(const char *text)
{
    for (int i = 0; i < N_BASE; i++)
        if (!strcmp(BASE[i], text))
            return i + 1;
    fail_msg("no such base line: %s", text);
    return 0;
}

/* err must name the file and line, and contain each of the given words. */
static void expect_error(int line, const char *key, const char *reason)
{
    char where[96];
    snprintf(where, sizeof where, "%s:%d:", path, line);
    if (!strstr(err, where) || !strstr(err, key) || !strstr(err, reason))
        fail_msg("error '%s' lacks '%s', '%s' or '%s'", err, where, key, reason);
}

static void test_valid(void **state)
{
    (void)state;
    assert_int_equal(load_variant(0, NULL, NULL), 0);
    /* keys not given keep the documented defaults */
    cs_system_model_t def;
    cs_system_model_default(&def, 20);
    assert_true(sc.model.uuv.tension_feedforward == def.uuv.tension_feedforward);
    assert_true(sc.model.min_scope_m == def.min_scope_m);
    assert_int_equal(sc.model.cable.n, 20);
    assert_true(sc.model.dt_s == 0.01);
    assert_int_equal(sc.initial, CS_INITIAL_STEADY);
    assert_true(sc.initial_scope_m == 487.68);
    assert_true(sc.model.cable.diameter_m == 0.01);
    assert_true(sc.model.uuv.depth_kd == 400);
    assert_true(sc.vehicle_depth_cmd_m == 100);
    assert_int_equal(sc.model.current.n_points, 2);
    assert_true(sc.model.current.depth_m[1] == 200);
    assert_true(sc.model.current.vel_mps[0][0] == 0.1);
    assert_int_equal(sc.model.constraint.solver, CS_LAMBDA_NEWTON);
    assert_int_equal(sc.n_events, 3);
    assert_true(sc.events[0].have == (CS_OP_MODE | CS_OP_SCOPE_GOAL | CS_OP_TENSION_GOAL));
    assert_int_equal(sc.events[0].mode, 1);
    assert_true(sc.events[0].scope_goal_m == 670.56);
    assert_true(sc.events[1].have == (CS_OP_SHIP_SPEED | CS_OP_VEHICLE_DEPTH));
    assert_true(sc.events[1].t_s == 30);
    assert_true(sc.events[2].have == CS_OP_TENSION_GOAL);
    assert_int_equal(sc.events[2].tension_override, 0);
}

static void test_bad_number(void **state)
{
    (void)state;
    int line = line_of("diameter_m = 0.01");
    assert_int_equal(load_variant(line, "diameter_m = 0.01x", NULL), -1);
    expect_error(line, "diameter_m", "not a number");
    assert_int_equal(load_variant(line, "diameter_m = nan", NULL), -1);
    expect_error(line, "diameter_m", "not a number");
    line = line_of("n = 20");
    assert_int_equal(load_variant(line, "n = 2.5", NULL), -1);
    expect_error(line, "n", "not an integer");
    line = line_of("tow_point_m = 0 0 0");
    assert_int_equal(load_variant(line, "tow_point_m = 0 0", NULL), -1);
    expect_error(line, "tow_point_m", "three numbers");
    /* the words of a named key: each taken, anything else refused with the list */
    line = line_of("initial = steady");
    assert_int_equal(load_variant(line, "initial = curly", NULL), -1);
    expect_error(line, "initial", "'curly' is not one of straight, steady");
    line = line_of("solver = newton");
    assert_int_equal(load_variant(line, "solver = eq33", NULL), 0);
    assert_int_equal(sc.model.constraint.solver, CS_LAMBDA_EQ33);
    assert_int_equal(load_variant(line, "solver = Newton", NULL), -1);
    expect_error(line, "solver", "'Newton' is not one of newton, eq33");
}

static void test_out_of_range(void **state)
{
    (void)state;
    int line = line_of("n = 20");
    assert_int_equal(load_variant(line, "n = 0", NULL), -1);
    expect_error(line, "n", "out of range");
    assert_int_equal(load_variant(line, "n = 1001", NULL), -1);
    expect_error(line, "n", "out of range");
    line = line_of("diameter_m = 0.01");
    assert_int_equal(load_variant(line, "diameter_m = 0", NULL), -1); /* open at 0 */
    expect_error(line, "diameter_m", "out of range (0");
    line = line_of("dt_s = 0.01");
    assert_int_equal(load_variant(line, "dt_s = 0.03", NULL), -1);
    expect_error(line, "dt_s", "does not divide");
    line = line_of("point = 200 0 0 0");
    assert_int_equal(load_variant(line, "point = 0 0 0 0", NULL), -1);
    expect_error(line, "point", "not greater");
}

static void test_unknown_key_and_section(void **state)
{
    (void)state;
    int line = line_of("density_kgpm3 = 1800");
    assert_int_equal(load_variant(line, "colour = red", NULL), -1);
    expect_error(line, "colour", "unknown key");
    /* a near miss is named with the key meant (the names of its section); a
     * key of another section with the section it belongs in */
    assert_int_equal(load_variant(line, "normal_drag_coef = 1.5", NULL), -1);
    expect_error(line, "normal_drag_coef", "unknown key (did you mean normal_drag_coeff?)");
    assert_int_equal(load_variant(line, "max_thrust_n = 500", NULL), -1);
    expect_error(line, "max_thrust_n", "unknown key (did you mean [uuv] max_thrust_n? it belongs in [uuv])");
    assert_int_equal(load_variant(line, "colr = red", NULL), -1);
    expect_error(line, "colr", "unknown key");
    assert_null(strstr(err, "did you mean"));
    line = line_of("depth_cmd_m = 100");
    assert_int_equal(load_variant(line, "depth_cmd_ft = 164", NULL), -1);
    expect_error(line, "depth_cmd_ft", "unknown key (did you mean depth_cmd_m?)");
    /* named at the header, with the section meant (issue 10: a misspelled [Controller]) */
    assert_int_equal(load_variant(0, NULL, "[boat]\nlength_m = 3"), -1);
    expect_error(N_BASE + 1, "", "unknown section [boat]");
    assert_int_equal(load_variant(0, NULL, "[Controller]\nkt_mps_per_n = 0.01"), -1);
    expect_error(N_BASE + 1, "",
                 "unknown section [Controller] (did you mean [controller]? section names are "
                 "case-sensitive)");
    /* an empty misspelled section too: nothing in it, but the file says something it does not mean */
    assert_int_equal(load_variant(0, NULL, "[comands]"), -1);
    expect_error(N_BASE + 1, "", "unknown section [comands] (did you mean [commands]?)");
    /* without the controller's config hook, its sections are refused too */
    assert_int_equal(load_variant(0, NULL, "[controller]\nk_t = 0.1"), -1);
    expect_error(N_BASE + 2, "k_t", "controller");
    line = line_of("k1 = 2");
    assert_int_equal(load_variant(line, "k1 = 2\nk1 = 3", NULL), -1);
    expect_error(line + 1, "k1", "given twice");
}

static void test_missing_required(void **state)
{
    (void)state;
    int line = line_of("depth_cmd_m = 100");
    assert_int_equal(load_variant(line, NULL, NULL), -1);
    /* reported at the last line read of its section */
    expect_error(line - 1, "depth_cmd_m", "missing required key");
    line = line_of("duration_s = 60");
    assert_int_equal(load_variant(line, NULL, NULL), -1);
    expect_error(line_of("initial_tension_n = 311.38") - 1, "duration_s", "missing required key");
    line = line_of("initial_tension_n = 311.38");
    assert_int_equal(load_variant(line, NULL, NULL), -1);
    expect_error(line - 1, "initial_tension_n", "steady start");
}

static void write_bytes(const char *bytes, size_t n)
{
    strcpy(path, "/tmp/test_scenario_XXXXXX");
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    assert_int_equal(write(fd, bytes, n), (ssize_t)n);
    close(fd);
}

/* The whole base file with `insert` (n bytes) put before line `before`. */
static int load_with_bytes(int before, const char *insert, size_t n)
{
    char buf[8192];
    size_t len = 0;
    for (int i = 0; i < N_BASE; i++) {
        if (i + 1 == before) {
            memcpy(buf + len, insert, n);
            len += n;
        }
        len += (size_t)snprintf(buf + len, sizeof buf - len, "%s\n", BASE[i]);
    }
    write_bytes(buf, len);
    err[0] = '\0';
    int r = cs_scenario_load(path, &sc, NULL, NULL, err, sizeof err);
    unlink(path);
    return r;
}

/* issue 11, INI reader edge cases: the limit is what the message says, NUL
 * bytes are refused at their own line, cross-key errors name a line, a
 * command after the end is an error, a directory is not a scenario. */
static void test_reader_edges(void **state)
{
    (void)state;
    /* a 199-character line is taken; 200 characters are refused as longer than 199 */
    char line199[256], line200[256];
    memset(line199, ' ', sizeof line199);
    memcpy(line199, "k3 = 0.1", 8);
    line199[199] = '\0';
    assert_int_equal(strlen(line199), 199);
    int line = line_of("k3 = 0.1");
    assert_int_equal(load_variant(line, line199, NULL), 0);
    memcpy(line200, line199, 199);
    line200[199] = ';';
    line200[200] = '\0';
    assert_int_equal(load_variant(line, line200, NULL), -1);
    expect_error(line, "", "line of 200 characters is longer than 199 characters");

    /* a NUL byte: refused at the line that holds it, the next line's number unchanged */
    line = line_of("k2 = 1");
    assert_int_equal(load_with_bytes(line, "k9 = 1\0\n", 8), -1);
    expect_error(line, "", "NUL byte");
    assert_int_equal(load_with_bytes(line, "\0\n", 2), -1);
    expect_error(line, "", "NUL byte");

    /* a command after duration_s (60 s) would never act: an error at its line */
    line = line_of("at = 40 tension_goal_n=table");
    assert_int_equal(load_variant(line, "at = 60 tension_goal_n=table", NULL), 0);
    assert_int_equal(load_variant(line, "at = 60.5 tension_goal_n=table", NULL), -1);
    expect_error(line, "at", "after the end of the run ([run] duration_s = 60 s, line 5)");

    /* a straight start without a direction names the line of initial */
    line = line_of("initial = steady");
    assert_int_equal(load_variant(line, "initial = straight", NULL), -1);
    expect_error(line, "initial_dir", "initial = straight, line 7");

    /* a required section missing altogether: named at the end of the file */
    write_bytes("[run]\nn = 5\n", 12);
    assert_int_equal(cs_scenario_load(path, &sc, NULL, NULL, err, sizeof err), -1);
    unlink(path);
    expect_error(2, "duration_s", "missing required key");

    /* empty file, directory: no line to name, and said so */
    write_bytes("", 0);
    assert_int_equal(cs_scenario_load(path, &sc, NULL, NULL, err, sizeof err), -1);
    unlink(path);
    if (!strstr(err, "the file is empty"))
        fail_msg("%s", err);
    assert_int_equal(cs_scenario_load("sim/scenarios", &sc, NULL, NULL, err, sizeof err), -1);
    assert_string_equal(err, "sim/scenarios: is a directory, not a scenario file");
}

static void test_commands(void **state)
{
    (void)state;
    int line = line_of("at = 40 tension_goal_n=table");
    assert_int_equal(load_variant(line, "at = 20 tension_goal_n=table", NULL), -1);
    expect_error(line, "at", "before the previous");
    assert_int_equal(load_variant(line, "at = 40 speed=3", NULL), -1);
    /* the valid names listed, from the command table */
    expect_error(
        line, "at",
        "unknown command 'speed' (mode, scope_goal_m, tension_goal_n, manual_payout_mps, fault_reset, "
        "ship_speed_mps, vehicle_depth_m, ship_heading_deg, ship_turn_rate_dps, vehicle_offset_m, "
        "sheave_sensor)");
    assert_int_equal(load_variant(line, "at = 40 mode=fast", NULL), -1);
    expect_error(line, "at", "mode='fast' is not one of off, auto, manual, estop");
    assert_int_equal(load_variant(line, "at = 40 fault_reset=2", NULL), -1);
    expect_error(line, "at", "fault_reset='2': only 1 is meaningful");
    assert_int_equal(load_variant(line, "at = 40 manual_payout_mps=fast", NULL), -1);
    expect_error(line, "at", "manual_payout_mps='fast' is not a number");
    {
        /* just above the depth sensor's range (cm_signals.h) */
        const double top = CM_SIG_MAX_SI(CM_SIG_VEHICLE_DEPTH_CM);
        char cmd[64], want[96];
        snprintf(cmd, sizeof cmd, "at = 40 vehicle_depth_m=%.9g", top + 1);
        snprintf(want, sizeof want, "vehicle_depth_m=%.9g is out of range [%.9g, %.9g]", top + 1,
                 CM_SIG_MIN_SI(CM_SIG_VEHICLE_DEPTH_CM), top);
        assert_int_equal(load_variant(line, cmd, NULL), -1);
        expect_error(line, "at", want);
    }
    assert_int_equal(load_variant(line, "at = 40 scope_goal_m=-1", NULL), -1);
    expect_error(line, "at", "out of range");
    assert_int_equal(load_variant(line, "at = 40", NULL), -1);
    expect_error(line, "at", "changes nothing");
    assert_int_equal(load_variant(line, "when = 40 mode=off", NULL), -1);
    expect_error(line, "when", "unknown key");
}

/* The 3-D operations' keys (degrees in the file, radians in the model) and
 * commands, each bound named in its error. */
static void test_3d_keys_and_commands(void **state)
{
    (void)state;
    const double deg = 3.14159265358979323846 / 180.0;
    int ship = line_of("speed_cmd_mps = 1.8288"), line = line_of("at = 40 tension_goal_n=table");
    assert_int_equal(load_variant(ship,
                                  "speed_cmd_mps = 1.8288\nheading_deg = -30\nmax_turn_rate_dps = 2\n"
                                  "yaw_time_constant_s = 8\nheading_gain_per_s = 0.05",
                                  "at = 50 ship_heading_deg=60 ship_turn_rate_dps=1.5 vehicle_offset_m=-100"),
                     0);
    assert_true(fabs(sc.model.ship.heading0_rad + 30 * deg) < 1e-15);
    assert_true(fabs(sc.model.ship.max_turn_rate_rps - 2 * deg) < 1e-15);
    assert_true(sc.model.ship.yaw_time_constant_s == 8 && sc.model.ship.heading_gain_per_s == 0.05);
    const cs_op_event_t *ev = &sc.events[3];
    assert_int_equal(ev->have, CS_OP_SHIP_HEADING | CS_OP_SHIP_TURN_RATE | CS_OP_VEHICLE_OFFSET);
    assert_true(ev->ship_heading_deg == 60 && ev->ship_turn_rate_dps == 1.5 && ev->vehicle_offset_m == -100);
    int uuv = line_of("depth_cmd_m = 100");
    assert_int_equal(load_variant(uuv,
                                  "depth_cmd_m = 100\nmax_sway_force_n = 300\nsway_kp = 30\nsway_kd = 200\n"
                                  "sway_ki = 0.5\nheading_gain_per_s = 0.4\nmax_turn_rate_dps = 4\n"
                                  "max_crab_deg = 25\nlos_lookahead_m = 80",
                                  NULL),
                     0);
    const cs_uuv_model_t *u = &sc.model.uuv;
    assert_true(u->max_sway_force_n == 300 && u->sway_kp == 30 && u->sway_kd == 200 && u->sway_ki == 0.5);
    assert_true(u->heading_gain_per_s == 0.4 && u->los_lookahead_m == 80);
    assert_true(fabs(u->max_turn_rate_rps - 4 * deg) < 1e-15 && fabs(u->max_crab_rad - 25 * deg) < 1e-15);
    /* bounds */
    assert_int_equal(load_variant(ship, "speed_cmd_mps = 1.8288\nmax_turn_rate_dps = 0", NULL), -1);
    expect_error(ship + 1, "max_turn_rate_dps", "out of range");
    assert_int_equal(load_variant(uuv, "depth_cmd_m = 100\nmax_crab_deg = 90", NULL), -1);
    expect_error(uuv + 1, "max_crab_deg", "out of range");
    assert_int_equal(load_variant(line, "at = 40 ship_heading_deg=800", NULL), -1);
    expect_error(line, "at", "ship_heading_deg=800 is out of range [-720, 720]");
    assert_int_equal(load_variant(line, "at = 40 vehicle_offset_m=5000", NULL), -1);
    expect_error(line, "at", "vehicle_offset_m=5000 is out of range");
    assert_int_equal(load_variant(line, "at = 40 ship_turn_rate_dps=0", NULL), -1);
    expect_error(line, "at", "ship_turn_rate_dps=0 must be > 0 and at most the ship's limit");
    /* the default limit is 0.2 deg/s (sim/PARAMETERS.md) */
    assert_int_equal(load_variant(line, "at = 40 ship_turn_rate_dps=0.5", NULL), -1);
    expect_error(line, "at", "max_turn_rate_dps = 0.2)");
}

/* Every command of a line lands in its field, and is written back in the
 * file's spelling (the text of a rejected command in the summary). */
static void test_command_fields(void **state)
{
    (void)state;
    int line = line_of("at = 40 tension_goal_n=table");
    assert_int_equal(
        load_variant(line,
                     "at = 40 mode=manual scope_goal_m=table tension_goal_n=250.5 "
                     "manual_payout_mps=-0.25 fault_reset=1 ship_speed_mps=-1.5 vehicle_depth_m=42",
                     NULL),
        0);
    const cs_op_event_t *ev = &sc.events[2];
    assert_int_equal(ev->have, CS_OP_MODE | CS_OP_SCOPE_GOAL | CS_OP_TENSION_GOAL | CS_OP_MANUAL_RATE |
                                   CS_OP_FAULT_RESET | CS_OP_SHIP_SPEED | CS_OP_VEHICLE_DEPTH);
    assert_int_equal(ev->mode, 2);
    assert_int_equal(ev->scope_override, 0);
    assert_int_equal(ev->tension_override, 1);
    assert_true(ev->tension_goal_n == 250.5);
    assert_true(ev->manual_payout_mps == -0.25);
    assert_int_equal(ev->fault_reset, 1);
    assert_true(ev->ship_speed_mps == -1.5);
    assert_true(ev->vehicle_depth_m == 42);
    char text[256];
    size_t n = cs_op_event_format(ev, CS_OP_TO_CONTROLLER, text, sizeof text);
    assert_string_equal(text, " mode=manual scope_goal_m=table tension_goal_n=250.5 manual_payout_mps=-0.25 "
                              "fault_reset=1");
    assert_int_equal(n, strlen(text));
    cs_op_event_format(ev, CS_OP_SHIP_SPEED | CS_OP_VEHICLE_DEPTH, text, sizeof text);
    assert_string_equal(text, " ship_speed_mps=-1.5 vehicle_depth_m=42");
    /* a short buffer keeps whole assignments only */
    n = cs_op_event_format(ev, CS_OP_TO_CONTROLLER, text, 20);
    assert_string_equal(text, " mode=manual");
    assert_int_equal(n, strlen(" mode=manual"));
}

static void test_syntax_and_missing_file(void **state)
{
    (void)state;
    int line = line_of("k2 = 1");
    assert_int_equal(load_variant(line, "this line has no equals sign", NULL), -1);
    expect_error(line, "", "syntax error");
    assert_int_equal(cs_scenario_load("/nonexistent/x.ini", &sc, NULL, NULL, err, sizeof err), -1);
    assert_non_null(strstr(err, "/nonexistent/x.ini: cannot open"));
    char longline[400];
    memset(longline, 'x', sizeof longline - 1);
    longline[sizeof longline - 1] = '\0';
    memcpy(longline, "at = 1 mode=auto ", 17);
    line = line_of("at = 40 tension_goal_n=table");
    assert_int_equal(load_variant(line, longline, NULL), -1);
    expect_error(line, "", "longer than");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_valid),
        cmocka_unit_test(test_bad_number),
        cmocka_unit_test(test_out_of_range),
        cmocka_unit_test(test_unknown_key_and_section),
        cmocka_unit_test(test_missing_required),
        cmocka_unit_test(test_commands),
        cmocka_unit_test(test_command_fields),
        cmocka_unit_test(test_3d_keys_and_commands),
        cmocka_unit_test(test_reader_edges),
        cmocka_unit_test(test_syntax_and_missing_file),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
