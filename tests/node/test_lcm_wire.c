/* The LCM wire mapping: cm_io structs survive a trip through the generated
 * LCM types and their encoding at every field's range ends, and values the
 * cm_io types cannot hold are rejected, not truncated. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <stdlib.h>
#include <string.h>

#include "cablemgr/cablemgr.h"
#include "cmhost/cm_lcm.h"

static void wire_sensor(const cablemgr_sensor_t *in, cablemgr_sensor_t *out)
{
    uint8_t buf[512];
    int n = cablemgr_sensor_t_encode(buf, 0, sizeof buf, in);
    assert_true(n > 0);
    assert_int_equal(cablemgr_sensor_t_decode(buf, 0, n, out), n);
}

static void test_sensor_round_trip_at_range_ends(void **state)
{
    (void)state;
    const int32_t lo[] = {0, 0, CM_SHIP_SPEED_MIN_MMPS, 0, CM_LATERAL_MIN_DM};
    const int32_t hi[] = {CM_TENSION_MAX_CN, CM_SCOPE_MAX_MM, CM_SHIP_SPEED_MAX_MMPS, CM_DEPTH_MAX_CM,
                          CM_LATERAL_MAX_DM};
    for (int end = 0; end < 2; end++) {
        const int32_t *v = end ? hi : lo;
        cm_sensor_t s = {.seq = end ? UINT32_MAX : 0,
                         .tension_cn = v[0],
                         .tension_valid = (uint8_t)end,
                         .tension_fresh = (uint8_t)!end,
                         .scope_mm = v[1],
                         .ship_speed_mmps = v[2],
                         .vehicle_depth_cm = v[3],
                         .lateral_offset_dm = v[4]};
        cm_operator_t op = {.op_seq = end ? UINT32_MAX : 0,
                            .mode_request = end ? CM_MODE_ESTOP : CM_MODE_OFF,
                            .override_scope = (uint8_t)end,
                            .override_tension = (uint8_t)!end,
                            .fault_reset = (uint8_t)end,
                            .scope_goal_mm = end ? CM_SCOPE_MAX_MM : 0,
                            .tension_goal_cn = end ? CM_TENSION_MAX_CN : 0,
                            .manual_payout_umps =
                                end ? CM_MANUAL_PAYOUT_MAX_UMPS : CM_MANUAL_PAYOUT_MIN_UMPS};
        cablemgr_sensor_t m, back;
        cm_lcm_sensor_to_msg(UINT64_MAX - (uint64_t)end, end ? UINT32_MAX : 0u, &s, &op, &m);
        wire_sensor(&m, &back);
        cm_sensor_t s2;
        cm_operator_t op2;
        uint64_t run;
        char err[160];
        uint32_t digest;
        assert_int_equal(cm_lcm_sensor_from_msg(&back, &run, &digest, &s2, &op2, err, sizeof err), 0);
        assert_int_equal(digest, end ? UINT32_MAX : 0u);
        assert_true(run == UINT64_MAX - (uint64_t)end);
        assert_int_equal(s2.seq, s.seq);
        assert_int_equal(s2.tension_cn, s.tension_cn);
        assert_int_equal(s2.tension_valid, s.tension_valid);
        assert_int_equal(s2.tension_fresh, s.tension_fresh);
        assert_int_equal(s2.scope_mm, s.scope_mm);
        assert_int_equal(s2.ship_speed_mmps, s.ship_speed_mmps);
        assert_int_equal(s2.vehicle_depth_cm, s.vehicle_depth_cm);
        assert_int_equal(s2.lateral_offset_dm, s.lateral_offset_dm);
        assert_int_equal(op2.op_seq, op.op_seq);
        assert_int_equal(op2.mode_request, op.mode_request);
        assert_int_equal(op2.override_scope, op.override_scope);
        assert_int_equal(op2.override_tension, op.override_tension);
        assert_int_equal(op2.fault_reset, op.fault_reset);
        assert_int_equal(op2.scope_goal_mm, op.scope_goal_mm);
        assert_int_equal(op2.tension_goal_cn, op.tension_goal_cn);
        assert_int_equal(op2.manual_payout_umps, op.manual_payout_umps);
        assert_true(back.sim_time_us == (int64_t)s.seq * CM_PERIOD_MS * 1000);
    }
}

static void test_sensor_rejects_what_cm_io_cannot_hold(void **state)
{
    (void)state;
    cm_sensor_t s = {.seq = 10};
    cm_operator_t op = {0};
    cablemgr_sensor_t m;
    uint64_t run;
    uint32_t digest;
    char err[160];
    const int64_t bad_seq[] = {-1, (int64_t)UINT32_MAX + 1};
    for (int i = 0; i < 2; i++) {
        cm_lcm_sensor_to_msg(1, 0u, &s, &op, &m);
        m.seq = bad_seq[i];
        m.sim_time_us = m.seq * CM_PERIOD_MS * 1000;
        assert_int_equal(cm_lcm_sensor_from_msg(&m, &run, &digest, &s, &op, err, sizeof err), -1);
        assert_non_null(strstr(err, "outside 0..4294967295"));
        cm_lcm_sensor_to_msg(1, 0u, &s, &op, &m);
        m.op.op_seq = bad_seq[i];
        assert_int_equal(cm_lcm_sensor_from_msg(&m, &run, &digest, &s, &op, err, sizeof err), -1);
    }
    cm_lcm_sensor_to_msg(1, 0u, &s, &op, &m);
    m.sim_time_us += 1;
    assert_int_equal(cm_lcm_sensor_from_msg(&m, &run, &digest, &s, &op, err, sizeof err), -1);
    assert_non_null(strstr(err, "sim_time_us"));
}

static void test_command_round_trip_and_rejects(void **state)
{
    (void)state;
    cm_command_t c = {.seq = UINT32_MAX,
                      .payout_rate_cmd_umps = CM_PAYOUT_RATE_MIN_UMPS,
                      .vehicle_speed_cmd_umps = CM_VEHICLE_SPEED_MAX_UMPS,
                      .mode = CM_MODE_MANUAL,
                      .status = UINT16_MAX,
                      .scope_goal_mm = CM_SCOPE_MAX_MM,
                      .tension_goal_cn = CM_TENSION_MAX_CN};
    cablemgr_command_t m, back;
    const cm_can_ident_t id = {UINT32_MAX, 0x12345678u};
    cm_can_ident_t id2;
    cm_lcm_command_to_msg(5, 1, &id, &c, &m);
    uint8_t buf[256];
    int n = cablemgr_command_t_encode(buf, 0, sizeof buf, &m);
    assert_int_equal(cablemgr_command_t_decode(buf, 0, n, &back), n);
    cm_command_t c2;
    uint64_t run;
    int wd;
    char err[160];
    assert_int_equal(cm_lcm_command_from_msg(&back, &run, &wd, &id2, &c2, err, sizeof err), 0);
    assert_int_equal(id2.instance_id, id.instance_id);
    assert_int_equal(id2.params_digest, id.params_digest);
    assert_true(run == 5);
    assert_int_equal(wd, 1);
    assert_memory_equal(&c2, &c, offsetof(cm_command_t, seq) + sizeof c.seq);
    assert_int_equal(c2.payout_rate_cmd_umps, c.payout_rate_cmd_umps);
    assert_int_equal(c2.vehicle_speed_cmd_umps, c.vehicle_speed_cmd_umps);
    assert_int_equal(c2.mode, c.mode);
    assert_int_equal(c2.status, c.status);
    assert_int_equal(c2.scope_goal_mm, c.scope_goal_mm);
    assert_int_equal(c2.tension_goal_cn, c.tension_goal_cn);

    cablemgr_command_t bad = m;
    bad.status = UINT16_MAX + 1;
    assert_int_equal(cm_lcm_command_from_msg(&bad, &run, &wd, &id2, &c2, err, sizeof err), -1);
    bad = m;
    bad.status = -1;
    assert_int_equal(cm_lcm_command_from_msg(&bad, &run, &wd, &id2, &c2, err, sizeof err), -1);
    bad = m;
    bad.seq = -1;
    assert_int_equal(cm_lcm_command_from_msg(&bad, &run, &wd, &id2, &c2, err, sizeof err), -1);
    bad = m;
    bad.watchdog = 2;
    assert_int_equal(cm_lcm_command_from_msg(&bad, &run, &wd, &id2, &c2, err, sizeof err), -1);
    bad = m;
    bad.instance_id = 0;
    assert_int_equal(cm_lcm_command_from_msg(&bad, &run, &wd, &id2, &c2, err, sizeof err), -1);
}

/* Issue reproducers: commands the CAN path refuses were taken over LCM
 * (payout and vehicle speed of +-2^31 um/s, mode 200, negative goals). Each
 * is refused, names its field, and leaves the output untouched. */
static void test_out_of_range_commands_refused_like_can(void **state)
{
    (void)state;
    const cm_command_t good = {
        .seq = 7, .mode = CM_MODE_AUTO, .scope_goal_mm = 487680, .tension_goal_cn = 31138};
    const cm_can_ident_t id = {0xABCDu, 0u};
    cablemgr_command_t m;
    cm_lcm_command_to_msg(5, 0, &id, &good, &m);
    struct {
        const char *field;
        cablemgr_command_t m;
    } bad[8];
    for (int i = 0; i < 8; i++)
        bad[i].m = m;
    bad[0].field = "payout_rate_cmd_umps";
    bad[0].m.payout_rate_cmd_umps = INT32_MIN; /* -2^31 */
    bad[1].field = "payout_rate_cmd_umps";
    bad[1].m.payout_rate_cmd_umps = INT32_MAX;
    bad[2].field = "vehicle_speed_cmd_umps";
    bad[2].m.vehicle_speed_cmd_umps = INT32_MIN;
    bad[3].field = "vehicle_speed_cmd_umps";
    bad[3].m.vehicle_speed_cmd_umps = CM_SIG_MAX(CM_SIG_VEHICLE_SPEED_CMD_UMPS) + 1;
    bad[4].field = "mode";
    bad[4].m.mode = 200;
    bad[5].field = "scope_goal_mm";
    bad[5].m.scope_goal_mm = -1;
    bad[6].field = "tension_goal_cn";
    bad[6].m.tension_goal_cn = -31138;
    bad[7].field = "scope_goal_mm";
    bad[7].m.scope_goal_mm = CM_SIG_MAX(CM_SIG_CMD_SCOPE_GOAL_MM) + 1;
    for (int i = 0; i < 8; i++) {
        cm_command_t out = {.seq = 99};
        cm_can_ident_t id2;
        uint64_t run;
        int wd;
        char err[256];
        assert_int_equal(cm_lcm_command_from_msg(&bad[i].m, &run, &wd, &id2, &out, err, sizeof err), -1);
        assert_non_null(strstr(err, bad[i].field));
        assert_int_equal(out.seq, 99);
    }
}

static void test_url_resolution(void **state)
{
    (void)state;
    unsetenv("LCM_DEFAULT_URL");
    assert_string_equal(cm_lcm_resolve_url(NULL), CM_LCM_FALLBACK_URL);
    assert_string_equal(cm_lcm_resolve_url(""), CM_LCM_FALLBACK_URL);
    setenv("LCM_DEFAULT_URL", "udpm://239.1.2.3:9999?ttl=0", 1);
    assert_string_equal(cm_lcm_resolve_url(NULL), "udpm://239.1.2.3:9999?ttl=0");
    assert_string_equal(cm_lcm_resolve_url("udpm://239.9.9.9:1?ttl=0"), "udpm://239.9.9.9:1?ttl=0");
    unsetenv("LCM_DEFAULT_URL");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sensor_round_trip_at_range_ends),
        cmocka_unit_test(test_sensor_rejects_what_cm_io_cannot_hold),
        cmocka_unit_test(test_command_round_trip_and_rejects),
        cmocka_unit_test(test_out_of_range_commands_refused_like_can),
        cmocka_unit_test(test_url_resolution),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
