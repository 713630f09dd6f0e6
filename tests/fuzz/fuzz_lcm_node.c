/* The node's LCM receive path, as node_lcm.c's handler runs it on the bytes
 * of each CABLEMGR_SENSOR message: the generated decoder, the wire mapping's
 * validation (cm_lcm_sensor_from_msg), then node_core_on_sensor (seq cache,
 * runs, watchdog) and the firmware core. Input: records of [advance of the
 * wall clock in 10 ms][u16 length][message bytes].
 * Oracles: an accepted message maps back to the very message (no value is
 * changed on the way in); a reply echoes its seq and stays inside the
 * configured limits; a retransmission gets the same reply as the first time. */
#include <string.h>

#include "cmhost/cm_lcm.h"
#include "fuzz_util.h"
#include "node_core.h"

static void same_sensor(const cm_sensor_t *a, const cm_sensor_t *b)
{
    FUZZ_CHECK(a->seq == b->seq && a->tension_cn == b->tension_cn && a->tension_valid == b->tension_valid &&
                   a->tension_fresh == b->tension_fresh && a->scope_mm == b->scope_mm &&
                   a->ship_speed_mmps == b->ship_speed_mmps && a->vehicle_depth_cm == b->vehicle_depth_cm &&
                   a->lateral_offset_dm == b->lateral_offset_dm,
               "sensor fields changed on a round trip");
}

static void same_op(const cm_operator_t *a, const cm_operator_t *b)
{
    FUZZ_CHECK(a->op_seq == b->op_seq && a->mode_request == b->mode_request &&
                   a->override_scope == b->override_scope && a->override_tension == b->override_tension &&
                   a->fault_reset == b->fault_reset && a->scope_goal_mm == b->scope_goal_mm &&
                   a->tension_goal_cn == b->tension_goal_cn && a->manual_payout_umps == b->manual_payout_umps,
               "operator fields changed on a round trip");
}

static void check_reply(const cm_params_t *p, const cm_command_t *c)
{
    FUZZ_CHECK(c->payout_rate_cmd_umps >= -p->rate_max_umps && c->payout_rate_cmd_umps <= p->rate_max_umps,
               "payout %d beyond rate_max %d", c->payout_rate_cmd_umps, p->rate_max_umps);
    FUZZ_CHECK(c->vehicle_speed_cmd_umps >= CM_VEHICLE_SPEED_MIN_UMPS &&
                   c->vehicle_speed_cmd_umps <= CM_VEHICLE_SPEED_MAX_UMPS,
               "vehicle %d", c->vehicle_speed_cmd_umps);
    FUZZ_CHECK(c->mode <= CM_MODE_ESTOP, "mode %u", c->mode);
}

/* Accepted: the message as the validation saw it is the one it maps back to. */
static void round_trip(const cablemgr_sensor_t *m, uint64_t run_id, uint32_t digest, const cm_sensor_t *s,
                       const cm_operator_t *op)
{
    cablemgr_sensor_t m2;
    cm_lcm_sensor_to_msg(run_id, digest, s, op, &m2);
    FUZZ_CHECK(m2.run_id == m->run_id && m2.params_digest == m->params_digest && m2.seq == m->seq &&
                   m2.sim_time_us == m->sim_time_us && m2.op.op_seq == m->op.op_seq &&
                   m2.tension_cn == m->tension_cn && m2.tension_valid == m->tension_valid &&
                   m2.tension_fresh == m->tension_fresh && m2.scope_mm == m->scope_mm &&
                   m2.ship_speed_mmps == m->ship_speed_mmps && m2.vehicle_depth_cm == m->vehicle_depth_cm &&
                   m2.lateral_offset_dm == m->lateral_offset_dm && m2.op.mode_request == m->op.mode_request &&
                   m2.op.override_scope == m->op.override_scope &&
                   m2.op.override_tension == m->op.override_tension &&
                   m2.op.fault_reset == m->op.fault_reset && m2.op.scope_goal_mm == m->op.scope_goal_mm &&
                   m2.op.tension_goal_cn == m->op.tension_goal_cn &&
                   m2.op.manual_payout_umps == m->op.manual_payout_umps,
               "an accepted sensor_t does not map back to itself");
    uint8_t buf[256];
    int n = cablemgr_sensor_t_encode(buf, 0, (int)sizeof buf, &m2);
    FUZZ_CHECK(n > 0, "encode %d", n);
    cablemgr_sensor_t m3;
    FUZZ_CHECK(cablemgr_sensor_t_decode(buf, 0, n, &m3) == n, "decode of an encoded message");
    uint64_t id3;
    uint32_t digest3;
    cm_sensor_t s3;
    cm_operator_t op3;
    char err[160];
    FUZZ_CHECK(cm_lcm_sensor_from_msg(&m3, &id3, &digest3, &s3, &op3, err, sizeof err) == 0,
               "re-encoded message refused: %s", err);
    FUZZ_CHECK(id3 == run_id && digest3 == digest, "run id or digest");
    same_sensor(&s3, s);
    same_op(&op3, op);
    cablemgr_sensor_t_decode_cleanup(&m3);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_in_t in = {data, size};
    static node_core_t nc; /* large: not on the stack */
    cm_params_t p;
    cm_params_default(&p);
    char err[256];
    FUZZ_CHECK(node_core_init(&nc, &p, 500, NULL, err, sizeof err) == 0, "node_core_init: %s", err);
    nc.exclusive_runs = 1; /* as node_lcm.c runs it */
    int64_t now_ms = 1000;
    cm_command_t last_new = {0};
    uint64_t last_run = 0;
    int have_last = 0;
    while (fuzz_left(&in) >= 3) {
        now_ms += 10 * (int64_t)fuzz_u8(&in);
        size_t len = fuzz_u16(&in);
        if (len > fuzz_left(&in))
            len = fuzz_left(&in);
        const uint8_t *msg_bytes = in.p;
        in.p += len;
        in.n -= len;
        cm_command_t out;
        if (now_ms >= node_core_next_deadline_ms(&nc) && node_core_poll(&nc, now_ms, &out))
            check_reply(&nc.params, &out);
        cablemgr_sensor_t m;
        if (cablemgr_sensor_t_decode(msg_bytes, 0, (int)len, &m) < 0)
            continue; /* LCM drops it before the handler */
        uint64_t run_id;
        cm_sensor_t s;
        cm_operator_t op;
        uint32_t digest = 0;
        int r = cm_lcm_sensor_from_msg(&m, &run_id, &digest, &s, &op, err, sizeof err);
        if (r == 0)
            round_trip(&m, run_id, digest, &s, &op);
        else
            FUZZ_CHECK(err[0] != 0, "a refusal without a message");
        cablemgr_sensor_t_decode_cleanup(&m);
        if (r != 0)
            continue;
        enum node_verdict v = node_core_on_sensor(&nc, run_id, &s, &op, digest, now_ms, &out);
        FUZZ_CHECK(v >= NODE_REPLY_NEW && v <= NODE_DROP_FOREIGN, "verdict %d", (int)v);
        if (v == NODE_REPLY_NEW || v == NODE_REPLY_CACHED) {
            FUZZ_CHECK(out.seq == s.seq, "reply seq %u to sample %u", out.seq, s.seq);
            check_reply(&nc.params, &out);
        }
        if (v == NODE_REPLY_CACHED && have_last && last_run == run_id && last_new.seq == s.seq) {
            FUZZ_CHECK(out.payout_rate_cmd_umps == last_new.payout_rate_cmd_umps &&
                           out.vehicle_speed_cmd_umps == last_new.vehicle_speed_cmd_umps &&
                           out.mode == last_new.mode && out.status == last_new.status &&
                           out.scope_goal_mm == last_new.scope_goal_mm &&
                           out.tension_goal_cn == last_new.tension_goal_cn,
                       "a retransmission got another reply");
        }
        if (v == NODE_REPLY_NEW) {
            last_new = out;
            last_run = run_id;
            have_last = 1;
        }
    }
    return 0;
}
