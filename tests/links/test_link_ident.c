/* One safe command for the core and every link, and the simulator's rules of
 * one controller and one parameter set per run (cablesim/link_ident.h). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "cablemgr/cablemgr.h"
#include "cablemgr/cm_digest.h"
#include "cablesim/link_ident.h"

#include "../common/test_io.h"

/* Issue reproducer: cm_ctrl.c's step_safe clamped and set SAFE_HOLD, the CAN
 * link's safe command did neither and used the scope as its goal. Now both
 * are cm_safe_command: the core's output without parameters equals it, for
 * ship speeds inside, at and beyond the output range. */
static void test_core_and_links_share_one_safe_command(void **state)
{
    static const int32_t ships[] = {0, 1829, -1829, 8388, 8389, 32767, -32768, 40000};
    (void)state;
    for (unsigned i = 0; i < sizeof ships / sizeof ships[0]; i++) {
        cm_ctrl_t c;
        cm_command_t core, safe;
        cm_sensor_t s = {.seq = 77,
                         .tension_cn = 31138,
                         .tension_valid = 1,
                         .tension_fresh = 1,
                         .scope_mm = 487680,
                         .ship_speed_mmps = ships[i],
                         .vehicle_depth_cm = 5000,
                         .lateral_offset_dm = 0};
        memset(&c, 0, sizeof c); /* no parameters: the core can only be safe */
        cm_step(&c, &s, NULL, &core);
        cm_safe_command(&s, &safe);
        test_assert_cmd_equal(&core, &safe);
        assert_int_equal(safe.seq, 77);
        assert_int_equal(safe.payout_rate_cmd_umps, 0);
        assert_int_equal(safe.mode, CM_MODE_OFF);
        assert_true(safe.status & CM_ST_SAFE_HOLD);
        assert_int_equal(safe.scope_goal_mm, 0);
        assert_int_equal(safe.tension_goal_cn, 0);
        if (ships[i] >= CM_SHIP_SPEED_MIN_MMPS && ships[i] <= CM_SHIP_SPEED_MAX_MMPS) {
            int64_t want = (int64_t)ships[i] * 1000;
            int sat = want > CM_VEHICLE_SPEED_MAX_UMPS || want < CM_VEHICLE_SPEED_MIN_UMPS;
            if (want > CM_VEHICLE_SPEED_MAX_UMPS)
                want = CM_VEHICLE_SPEED_MAX_UMPS;
            if (want < CM_VEHICLE_SPEED_MIN_UMPS)
                want = CM_VEHICLE_SPEED_MIN_UMPS;
            assert_int_equal(safe.vehicle_speed_cmd_umps, want);
            assert_int_equal(!!(safe.status & CM_ST_OUTPUT_SAT), sat);
        } else {
            assert_int_equal(safe.vehicle_speed_cmd_umps, 0); /* no trusted ship speed */
        }
    }
}

static cm_sensor_t tick(uint32_t k)
{
    cm_sensor_t s = {.seq = k,
                     .tension_cn = 31138,
                     .tension_valid = 1,
                     .tension_fresh = 1,
                     .scope_mm = 487680,
                     .ship_speed_mmps = 1829,
                     .vehicle_depth_cm = 5000,
                     .lateral_offset_dm = 0};
    return s;
}

static cm_command_t auto_cmd(uint32_t k)
{
    cm_command_t c = {k, 12345, 1900000, CM_MODE_AUTO, 0, 487680, 31138, 0, 0, 0};
    return c;
}

static void test_digest_mismatch_names_both_and_the_keys(void **state)
{
    cm_params_t sim, node;
    cs_ident_t id;
    char err[1024];
    cm_sensor_t s = tick(0);
    (void)state;
    cm_params_default(&sim);
    cm_params_default(&node);
    sim.kt_nmps_per_n = 10000000;
    cs_ident_init(&id, &sim, "gains.ini");
    cm_can_ident_t reply = {0x1234u, cm_params_digest(&node)};
    assert_int_equal(cs_ident_on_reply(&id, &reply, &s, 0, 250, err, sizeof err), -1);
    assert_non_null(strstr(err, "gains.ini"));
    assert_non_null(strstr(err, "built-in defaults"));
    assert_non_null(strstr(err, "kt_nmps_per_n 10000000/6852176"));
    /* the same parameters: accepted and bound */
    reply.params_digest = cm_params_digest(&sim);
    assert_int_equal(cs_ident_on_reply(&id, &reply, &s, 0, 250, err, sizeof err), 0);
    assert_int_equal(id.bound, 0x1234u);
}

static void test_second_controller_and_restart(void **state)
{
    cm_params_t p;
    cs_ident_t id;
    char err[512];
    (void)state;
    cm_params_default(&p);
    cs_ident_init(&id, &p, "s.ini");
    cm_can_ident_t a = {0xAu, cm_params_digest(&p)}, b = {0xBu, a.params_digest}, c = {0xCu, a.params_digest};
    cm_sensor_t s = tick(10);
    assert_int_equal(cs_ident_on_reply(&id, &a, &s, 1000, 250, err, sizeof err), 0);
    /* b while a answered 100 ms ago: a second controller */
    assert_int_equal(cs_ident_on_reply(&id, &b, &s, 1100, 250, err, sizeof err), -1);
    assert_non_null(strstr(err, "two controllers at seq 10"));
    /* b after a has been silent for the resend interval: a restart */
    cs_ident_init(&id, &p, "s.ini");
    assert_int_equal(cs_ident_on_reply(&id, &a, &s, 1000, 250, err, sizeof err), 0);
    s = tick(11);
    assert_int_equal(cs_ident_on_reply(&id, &b, &s, 1300, 250, err, sizeof err), 0);
    assert_int_equal(id.bound, 0xBu);
    assert_int_equal(id.restarts, 1);
    /* held on the safe command while the operator's command is the old one */
    cm_operator_t op = {3, CM_MODE_AUTO, 0, 0, 0, 0, 0, 0};
    for (uint32_t k = 11; k < 20; k++) {
        cm_sensor_t sk = tick(k);
        cm_command_t cmd = auto_cmd(k), safe;
        cs_ident_apply(&id, &sk, &op, &cmd);
        cm_safe_command(&sk, &safe);
        test_assert_cmd_equal(&cmd, &safe);
    }
    /* a new operator command that is not AUTO does not re-arm */
    op.op_seq = 4;
    op.mode_request = CM_MODE_OFF;
    {
        cm_sensor_t sk = tick(20);
        cm_command_t cmd = auto_cmd(20);
        cs_ident_apply(&id, &sk, &op, &cmd);
        assert_int_equal(cmd.mode, CM_MODE_OFF);
        assert_int_equal(cmd.payout_rate_cmd_umps, 0);
    }
    /* a fresh AUTO does */
    op.op_seq = 5;
    op.mode_request = CM_MODE_AUTO;
    {
        cm_sensor_t sk = tick(21);
        cm_command_t cmd = auto_cmd(21), want = auto_cmd(21);
        cs_ident_apply(&id, &sk, &op, &cmd);
        test_assert_cmd_equal(&cmd, &want);
    }
    assert_int_equal(id.held_ticks, 10);
    /* the old instance answering again: two controllers */
    s = tick(22);
    assert_int_equal(cs_ident_on_reply(&id, &a, &s, 99999, 250, err, sizeof err), -1);
    assert_non_null(strstr(err, "answers again"));
    /* a third one after b fell silent: another restart */
    assert_int_equal(cs_ident_on_reply(&id, &c, &s, 99999, 250, err, sizeof err), 0);
    assert_int_equal(id.restarts, 2);
}

/* In lockstep the bound controller is live until the simulator has had to
 * send a tick again since its last reply: the simulator's own judgement of a
 * silence, not the time between its handling of two replies, which a stall of
 * a busy simulator stretches. Before, a 5 s stall between the two
 * controllers' replies to one tick made the second a restart. */
static void test_lockstep_liveness_is_the_simulators_resends(void **state)
{
    cm_params_t p;
    cs_ident_t id;
    char err[512];
    (void)state;
    cm_params_default(&p);
    cm_can_ident_t a = {0xAu, cm_params_digest(&p)}, b = {0xBu, a.params_digest};
    cm_sensor_t s = tick(10);
    /* the clock's rule (real time), for contrast: the stall reads as a silence */
    cs_ident_init(&id, &p, "s.ini");
    assert_int_equal(cs_ident_on_reply(&id, &a, &s, 1000, 250, err, sizeof err), 0);
    assert_int_equal(cs_ident_on_reply(&id, &b, &s, 6000, 250, err, sizeof err), 0);
    assert_int_equal(id.restarts, 1);
    /* lockstep: the same replies, no resend between them: two controllers */
    cs_ident_init(&id, &p, "s.ini");
    id.by_resends = 1;
    assert_int_equal(cs_ident_on_reply(&id, &a, &s, 1000, 250, err, sizeof err), 0);
    assert_int_equal(cs_ident_on_reply(&id, &b, &s, 6000, 250, err, sizeof err), -1);
    assert_non_null(strstr(err, "answers while instance 0000000a is live"));
    assert_int_equal(id.restarts, 0);
    /* a's answer to the resend (its cached reply) keeps it live */
    cs_ident_init(&id, &p, "s.ini");
    id.by_resends = 1;
    assert_int_equal(cs_ident_on_reply(&id, &a, &s, 1000, 250, err, sizeof err), 0);
    cs_ident_on_resend(&id);
    assert_int_equal(cs_ident_on_reply(&id, &a, &s, 1300, 250, err, sizeof err), 0);
    assert_int_equal(cs_ident_on_reply(&id, &b, &s, 9000, 250, err, sizeof err), -1);
    /* a resend since a's last reply: a silence, so b is a restart, however
     * soon by the clock the simulator handles b's reply */
    cs_ident_init(&id, &p, "s.ini");
    id.by_resends = 1;
    assert_int_equal(cs_ident_on_reply(&id, &a, &s, 1000, 250, err, sizeof err), 0);
    s = tick(11);
    cs_ident_on_resend(&id);
    assert_int_equal(cs_ident_on_reply(&id, &b, &s, 1001, 250, err, sizeof err), 0);
    assert_int_equal(id.bound, 0xBu);
    assert_int_equal(id.restarts, 1);
    /* and a answering again after that is still two controllers */
    assert_int_equal(cs_ident_on_reply(&id, &a, &s, 1002, 250, err, sizeof err), -1);
    assert_non_null(strstr(err, "answers again"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_core_and_links_share_one_safe_command),
        cmocka_unit_test(test_digest_mismatch_names_both_and_the_keys),
        cmocka_unit_test(test_second_controller_and_restart),
        cmocka_unit_test(test_lockstep_liveness_is_the_simulators_resends),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
