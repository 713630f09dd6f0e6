/* Quantization into cm_io.h's integer fields: round to nearest in each
 * field's LSB, round trip within half an LSB, range ends accepted and one LSB
 * past them refused, NaN refused, out-of-range tension flagged invalid. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <string.h>

#include "cablesim/quantize.h"

static cs_system_obs_t nominal(void)
{
    cs_system_obs_t o;
    memset(&o, 0, sizeof o);
    o.tension_n = 311.3755;
    o.scope_m = 487.68;
    o.ship_speed_mps = 1.8288;
    o.uuv_pos_m[2] = -100.004;
    o.uuv_pos_m[1] = 2.26;
    o.ship_pos_m[1] = 0.1;
    o.lateral_offset_m = 2.16; /* the vehicle's offset from the formation's track (system.h) */
    return o;
}

static void test_round_to_nearest(void **state)
{
    (void)state;
    int32_t q;
    assert_int_equal(cs_quantize(1.0004, 1e-3, -10000, 10000, &q), 0);
    assert_int_equal(q, 1000);
    assert_int_equal(cs_quantize(1.0006, 1e-3, -10000, 10000, &q), 0);
    assert_int_equal(q, 1001);
    assert_int_equal(cs_quantize(-1.0006, 1e-3, -10000, 10000, &q), 0);
    assert_int_equal(q, -1001);
    assert_int_equal(cs_quantize(0.5, 1.0, -10, 10, &q), 0); /* halves away from zero */
    assert_int_equal(q, 1);
    assert_int_equal(cs_quantize(-2.5, 1.0, -10, 10, &q), 0);
    assert_int_equal(q, -3);
    assert_int_equal(cs_quantize(10.4, 1.0, -10, 10, &q), 0);
    assert_int_equal(q, 10);
    assert_int_equal(cs_quantize(10.5, 1.0, -10, 10, &q), -1);
    /* far outside int32 and non-finite: rejected before any conversion (the
     * sanitized build traps a float-to-int overflow) */
    q = 7;
    assert_int_equal(cs_quantize(1e300, 1e-3, -10000, 10000, &q), -1);
    assert_int_equal(cs_quantize(-1e300, 1e-3, -10000, 10000, &q), -1);
    assert_int_equal(cs_quantize(3e9, 1.0, -2147483647L - 1, 2147483647L, &q), -1);
    assert_int_equal(cs_quantize(INFINITY, 1.0, -10, 10, &q), -1);
    assert_int_equal(cs_quantize(NAN, 1.0, -10, 10, &q), -1);
    assert_int_equal(q, 7); /* untouched on error */
}

static void test_round_trip(void **state)
{
    (void)state;
    /* a sweep of values: quantize then scale back must be within half an LSB */
    const double lsb[] = {0.01, 0.001, 0.01, 0.1, 1e-6};
    for (int j = 0; j < 5; j++)
        for (int i = -1000; i <= 1000; i++) {
            double x = i * 0.00797 + 0.00021 * j;
            int32_t q;
            assert_int_equal(cs_quantize(x, lsb[j], -8388608, 8388607, &q), 0);
            assert_true(fabs(q * lsb[j] - x) <= 0.5 * lsb[j] * (1 + 1e-9));
        }
}

static void test_sensor_fields(void **state)
{
    (void)state;
    cs_system_obs_t o = nominal();
    cm_sensor_t s;
    char err[256];
    assert_int_equal(cs_quantize_sensor(&o, 42, &s, err, sizeof err), 0);
    assert_int_equal(s.seq, 42);
    assert_int_equal(s.tension_cn, 31138);
    assert_int_equal(s.tension_valid, 1);
    assert_int_equal(s.scope_mm, 487680);
    assert_int_equal(s.ship_speed_mmps, 1829);
    assert_int_equal(s.vehicle_depth_cm, 10000); /* depth = -z */
    assert_int_equal(s.lateral_offset_dm, 22);   /* relative to the ship's track */
}

/* The formation's bend: the vehicle's heading less the ship's, wrapped to
 * [-180, 180] deg whatever turns either heading has accumulated. */
static void test_vehicle_bend(void **state)
{
    (void)state;
    const double deg = 3.14159265358979323846 / 180.0;
    const struct {
        double uuv_deg, ship_deg;
        int32_t want_cdeg;
    } cases[] = {{0, 0, 0},       {90, 0, 9000},       {0, 90, -9000},    {350, 10, -2000},
                 {10, 350, 2000}, {720 + 45, 0, 4500}, {-170, 170, 2000}, {12.345, 0, 1235}};
    for (unsigned k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        cs_system_obs_t o = nominal();
        cm_sensor_t s;
        char err[256];
        o.uuv_heading_rad = cases[k].uuv_deg * deg;
        o.ship_heading_rad = cases[k].ship_deg * deg;
        assert_int_equal(cs_quantize_sensor(&o, 0, &s, err, sizeof err), 0);
        assert_int_equal(s.vehicle_bend_cdeg, cases[k].want_cdeg);
    }
}

static void test_range_edges(void **state)
{
    (void)state;
    cs_system_obs_t o = nominal();
    cm_sensor_t s;
    char err[256];
    o.scope_m = 8388.607; /* top of the payout counter */
    assert_int_equal(cs_quantize_sensor(&o, 0, &s, err, sizeof err), 0);
    assert_int_equal(s.scope_mm, 8388607);
    o.scope_m = 8388.608;
    assert_int_equal(cs_quantize_sensor(&o, 0, &s, err, sizeof err), -1);
    assert_non_null(strstr(err, "scope"));
    o = nominal();
    o.uuv_pos_m[2] = 0.004; /* rounds to depth 0: still in range */
    assert_int_equal(cs_quantize_sensor(&o, 0, &s, err, sizeof err), 0);
    assert_int_equal(s.vehicle_depth_cm, 0);
    o.uuv_pos_m[2] = 0.006; /* above the surface */
    assert_int_equal(cs_quantize_sensor(&o, 0, &s, err, sizeof err), -1);
    assert_non_null(strstr(err, "depth"));
    o = nominal();
    o.ship_speed_mps = -32.768;
    assert_int_equal(cs_quantize_sensor(&o, 0, &s, err, sizeof err), 0);
    assert_int_equal(s.ship_speed_mmps, -32768);
    o.ship_speed_mps = 32.768;
    assert_int_equal(cs_quantize_sensor(&o, 0, &s, err, sizeof err), -1);
    o = nominal();
    o.ship_speed_mps = NAN;
    assert_int_equal(cs_quantize_sensor(&o, 0, &s, err, sizeof err), -1);
}

static void test_tension_out_of_range_flagged(void **state)
{
    (void)state;
    cs_system_obs_t o = nominal();
    cm_sensor_t s;
    char err[256];
    o.tension_n = 167772.15;
    assert_int_equal(cs_quantize_sensor(&o, 0, &s, err, sizeof err), 0);
    assert_int_equal(s.tension_valid, 1);
    assert_int_equal(s.tension_cn, 16777215);
    o.tension_n = 167772.16;
    assert_int_equal(cs_quantize_sensor(&o, 0, &s, err, sizeof err), 0);
    assert_int_equal(s.tension_valid, 0);
    o.tension_n = NAN;
    assert_int_equal(cs_quantize_sensor(&o, 0, &s, err, sizeof err), -1);
}

/* The sheave's load cell as the vehicle's (out of range or not a number:
 * flagged invalid, at the range end); the drive's rate and power (> 0
 * hauling in against the sheave's tension) saturate at their range. */
static void test_sheave_and_drive(void **state)
{
    (void)state;
    cs_system_obs_t o = nominal();
    cm_sensor_t s;
    char err[256];
    o.tow_tension_n = 295.04;
    o.payout_rate_mps = -0.25; /* hauling in: the drive works against 295 N */
    assert_int_equal(cs_quantize_sensor(&o, 0, &s, err, sizeof err), 0);
    assert_int_equal(s.sheave_tension_dn, 2950);
    assert_int_equal(s.sheave_tension_valid, 1);
    assert_int_equal(s.sheave_tension_fresh, 1);
    assert_int_equal(s.drive_rate_umps, -250000);
    assert_int_equal(s.drive_power_w, 74); /* 295.04 N * 0.25 m/s = 73.76 W */
    o.payout_rate_mps = 0.5;               /* paying out under tension: the cable drives the winch */
    assert_int_equal(cs_quantize_sensor(&o, 0, &s, err, sizeof err), 0);
    assert_int_equal(s.drive_power_w, -148);
    o.tow_tension_n = 104857.56;
    assert_int_equal(cs_quantize_sensor(&o, 0, &s, err, sizeof err), 0);
    assert_int_equal(s.sheave_tension_valid, 0);
    assert_int_equal(s.sheave_tension_dn, 1048575);
    o.tow_tension_n = NAN;
    assert_int_equal(cs_quantize_sensor(&o, 0, &s, err, sizeof err), 0);
    assert_int_equal(s.sheave_tension_valid, 0);
    assert_int_equal(s.sheave_tension_dn, 0);
    assert_int_equal(s.drive_power_w, 0); /* not a number: no power known */
    o.tow_tension_n = 300.0;
    o.payout_rate_mps = 1e6;
    assert_int_equal(cs_quantize_sensor(&o, 0, &s, err, sizeof err), 0);
    assert_int_equal(s.drive_rate_umps, 8388607);
    assert_int_equal(s.drive_power_w, -8388608);
}

static void test_command_to_si(void **state)
{
    (void)state;
    cm_command_t c;
    memset(&c, 0, sizeof c);
    c.payout_rate_cmd_umps = -8388608;
    c.vehicle_speed_cmd_umps = 2286000;
    c.scope_goal_mm = 670560;
    c.tension_goal_cn = 31138;
    cs_command_si_t si;
    cs_command_to_si(&c, &si);
    assert_true(fabs(si.payout_rate_cmd_mps + 8.388608) < 1e-12);
    assert_true(fabs(si.vehicle_speed_cmd_mps - 2.286) < 1e-12);
    assert_true(fabs(si.scope_goal_m - 670.56) < 1e-12);
    assert_true(fabs(si.tension_goal_n - 311.38) < 1e-12);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_round_to_nearest), cmocka_unit_test(test_round_trip),
        cmocka_unit_test(test_sensor_fields),    cmocka_unit_test(test_vehicle_bend),
        cmocka_unit_test(test_range_edges),      cmocka_unit_test(test_tension_out_of_range_flagged),
        cmocka_unit_test(test_sheave_and_drive), cmocka_unit_test(test_command_to_si),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
