/* Pack and unpack the lockstep loop's frames (firmware/can/cablemgr.dbc) with
 * the E2E layer. Every unpack is checked by packing the decoded values again:
 * a frame that does not come back bit for bit (a raw value out of range, a
 * reserved bit set) is rejected. */
#include "cablemgr/cm_can.h"

#define SEQLO(seq) ((uint8_t)((seq)&0x0Fu))
#define NO_SEQLO 0xFFu

static int in_range(int32_t v, int32_t lo, int32_t hi)
{
    return v >= lo && v <= hi;
}

static void clear8(uint8_t d[8])
{
    unsigned i;
    for (i = 0; i < 8u; i++) {
        d[i] = 0;
    }
}

/* ---- the ship's frames, bits 12..63 (index order = sending order) ---------- */
enum { SIM_TENSION, SIM_WINCH, SIM_VEHICLE, SIM_OP_MODE, SIM_OP_GOALS, SIM_OP_MANUAL, SIM_PARAMS, SIM_SYNC };
static const uint16_t sim_ids[CM_CAN_SIM_FRAMES] = {
    CM_CAN_ID_SENSOR_TENSION, CM_CAN_ID_SENSOR_WINCH,    CM_CAN_ID_SENSOR_VEHICLE, CM_CAN_ID_OPERATOR_MODE,
    CM_CAN_ID_OPERATOR_GOALS, CM_CAN_ID_OPERATOR_MANUAL, CM_CAN_ID_SIM_PARAMS,     CM_CAN_ID_SYNC,
};
/* the answer's data frames first (index = have_seqlo slot), then Status */
enum { CTRL_CMD, CTRL_GOALS, CTRL_IDENT, CTRL_NODE_PARAMS, CTRL_STATUS, CTRL_HEARTBEAT };
static const uint16_t ctrl_ids[CM_CAN_CTRL_FRAMES] = {
    CM_CAN_ID_WINCH_VEHICLE_CMD, CM_CAN_ID_GOALS_IN_FORCE, CM_CAN_ID_IDENTITY,
    CM_CAN_ID_NODE_PARAMS,       CM_CAN_ID_STATUS,         CM_CAN_ID_HEARTBEAT,
};

static int flag_ok(uint8_t v)
{
    return v <= 1u;
}

/* Packs the part of (s, op, digest) carried by sim frame idx; seq gives SeqLo/Seq. */
static int pack_sim(unsigned idx, const cm_sensor_t *s, const cm_operator_t *op, uint32_t digest,
                    uint8_t d[8])
{
    uint8_t seqlo = SEQLO(s->seq);
    clear8(d);
    if (idx != SIM_SYNC) {
        cm_can_put_bits(d, 12, 4, seqlo);
    }
    switch (idx) {
    case SIM_TENSION:
        if (!in_range(s->tension_cn, 0, CM_CAN_U24_MAX) || !flag_ok(s->tension_valid) ||
            !flag_ok(s->tension_fresh)) {
            return -1;
        }
        cm_can_put_bits(d, 16, 24, (uint32_t)s->tension_cn);
        cm_can_put_bits(d, 40, 1, s->tension_valid);
        cm_can_put_bits(d, 41, 1, s->tension_fresh);
        return 0;
    case SIM_WINCH:
        if (!in_range(s->scope_mm, 0, CM_CAN_U23_MAX) ||
            !in_range(s->ship_speed_mmps, CM_CAN_S16_MIN, CM_CAN_S16_MAX)) {
            return -1;
        }
        cm_can_put_bits(d, 16, 24, (uint32_t)s->scope_mm);
        cm_can_put_bits(d, 40, 16, (uint32_t)s->ship_speed_mmps);
        return 0;
    case SIM_VEHICLE:
        if (!in_range(s->vehicle_depth_cm, 0, CM_CAN_U16_MAX) ||
            !in_range(s->lateral_offset_dm, CM_CAN_S16_MIN, CM_CAN_S16_MAX)) {
            return -1;
        }
        cm_can_put_bits(d, 16, 16, (uint32_t)s->vehicle_depth_cm);
        cm_can_put_bits(d, 32, 16, (uint32_t)s->lateral_offset_dm);
        return 0;
    case SIM_OP_MODE:
        if (op->mode_request > CM_CAN_MODE_MAX || !flag_ok(op->override_scope) ||
            !flag_ok(op->override_tension) || !flag_ok(op->fault_reset)) {
            return -1;
        }
        cm_can_put_bits(d, 16, 32, op->op_seq);
        cm_can_put_bits(d, 48, 4, op->mode_request);
        cm_can_put_bits(d, 52, 1, op->override_scope);
        cm_can_put_bits(d, 53, 1, op->override_tension);
        cm_can_put_bits(d, 54, 1, op->fault_reset);
        return 0;
    case SIM_OP_GOALS:
        if (!in_range(op->scope_goal_mm, 0, CM_CAN_U23_MAX) ||
            !in_range(op->tension_goal_cn, 0, CM_CAN_U24_MAX)) {
            return -1;
        }
        cm_can_put_bits(d, 16, 24, (uint32_t)op->scope_goal_mm);
        cm_can_put_bits(d, 40, 24, (uint32_t)op->tension_goal_cn);
        return 0;
    case SIM_OP_MANUAL:
        if (!in_range(op->manual_payout_umps, CM_CAN_S24_MIN, CM_CAN_S24_MAX)) {
            return -1;
        }
        cm_can_put_bits(d, 16, 24, (uint32_t)op->manual_payout_umps);
        return 0;
    case SIM_PARAMS:
        cm_can_put_bits(d, 16, 32, digest);
        return 0;
    default: /* SIM_SYNC */
        cm_can_put_bits(d, 16, 32, s->seq);
        return 0;
    }
}

/* Decodes sim frame idx into (s, op, digest); fields of other frames are untouched. */
static void unpack_sim(unsigned idx, const uint8_t d[8], cm_sensor_t *s, cm_operator_t *op, uint32_t *digest)
{
    switch (idx) {
    case SIM_TENSION:
        s->tension_cn = (int32_t)cm_can_get_bits(d, 16, 24);
        s->tension_valid = (uint8_t)cm_can_get_bits(d, 40, 1);
        s->tension_fresh = (uint8_t)cm_can_get_bits(d, 41, 1);
        break;
    case SIM_WINCH:
        s->scope_mm = (int32_t)cm_can_get_bits(d, 16, 24);
        s->ship_speed_mmps = cm_can_get_sbits(d, 40, 16);
        break;
    case SIM_VEHICLE:
        s->vehicle_depth_cm = (int32_t)cm_can_get_bits(d, 16, 16);
        s->lateral_offset_dm = cm_can_get_sbits(d, 32, 16);
        break;
    case SIM_OP_MODE:
        op->op_seq = cm_can_get_bits(d, 16, 32);
        op->mode_request = (uint8_t)cm_can_get_bits(d, 48, 4);
        op->override_scope = (uint8_t)cm_can_get_bits(d, 52, 1);
        op->override_tension = (uint8_t)cm_can_get_bits(d, 53, 1);
        op->fault_reset = (uint8_t)cm_can_get_bits(d, 54, 1);
        break;
    case SIM_OP_GOALS:
        op->scope_goal_mm = (int32_t)cm_can_get_bits(d, 16, 24);
        op->tension_goal_cn = (int32_t)cm_can_get_bits(d, 40, 24);
        break;
    case SIM_OP_MANUAL:
        op->manual_payout_umps = cm_can_get_sbits(d, 16, 24);
        break;
    case SIM_PARAMS:
        *digest = cm_can_get_bits(d, 16, 32);
        break;
    default:
        s->seq = cm_can_get_bits(d, 16, 32);
        break;
    }
}

/* ---- the controller's frames ----------------------------------------------- */
static uint8_t sat8(uint32_t v)
{
    return v > 255u ? 255u : (uint8_t)v;
}

int cm_can_command_check(const cm_command_t *c, const char **field)
{
    const char *bad = 0;
    if (!in_range(c->payout_rate_cmd_umps, CM_CAN_S24_MIN, CM_CAN_S24_MAX)) {
        bad = "payout_rate_cmd_umps";
    } else if (!in_range(c->vehicle_speed_cmd_umps, CM_CAN_S24_MIN, CM_CAN_S24_MAX)) {
        bad = "vehicle_speed_cmd_umps";
    } else if (!in_range(c->scope_goal_mm, 0, CM_CAN_U23_MAX)) {
        bad = "scope_goal_mm";
    } else if (!in_range(c->tension_goal_cn, 0, CM_CAN_U24_MAX)) {
        bad = "tension_goal_cn";
    } else if (c->mode > CM_CAN_MODE_MAX) {
        bad = "mode";
    }
    if (field) {
        *field = bad;
    }
    return bad ? -1 : 0;
}

static int pack_ctrl(unsigned idx, const cm_command_t *c, uint8_t watchdog, const cm_can_ident_t *id,
                     const uint8_t rej[CM_CAN_REJ_KINDS], uint8_t d[8])
{
    unsigned k;
    clear8(d);
    switch (idx) {
    case CTRL_CMD:
        if (!in_range(c->payout_rate_cmd_umps, CM_CAN_S24_MIN, CM_CAN_S24_MAX) ||
            !in_range(c->vehicle_speed_cmd_umps, CM_CAN_S24_MIN, CM_CAN_S24_MAX)) {
            return -1;
        }
        cm_can_put_bits(d, 12, 4, SEQLO(c->seq));
        cm_can_put_bits(d, 16, 24, (uint32_t)c->payout_rate_cmd_umps);
        cm_can_put_bits(d, 40, 24, (uint32_t)c->vehicle_speed_cmd_umps);
        return 0;
    case CTRL_GOALS:
        if (!in_range(c->scope_goal_mm, 0, CM_CAN_U23_MAX) ||
            !in_range(c->tension_goal_cn, 0, CM_CAN_U24_MAX)) {
            return -1;
        }
        cm_can_put_bits(d, 12, 4, SEQLO(c->seq));
        cm_can_put_bits(d, 16, 24, (uint32_t)c->scope_goal_mm);
        cm_can_put_bits(d, 40, 24, (uint32_t)c->tension_goal_cn);
        return 0;
    case CTRL_IDENT:
        if (id->instance_id == 0u) {
            return -1;
        }
        cm_can_put_bits(d, 12, 4, SEQLO(c->seq));
        cm_can_put_bits(d, 16, 32, id->instance_id);
        return 0;
    case CTRL_NODE_PARAMS:
        cm_can_put_bits(d, 12, 4, SEQLO(c->seq));
        cm_can_put_bits(d, 16, 32, id->params_digest);
        return 0;
    case CTRL_STATUS:
        if (c->mode > CM_CAN_MODE_MAX || watchdog > 1u) {
            return -1;
        }
        cm_can_put_bits(d, 12, 2, c->mode);
        cm_can_put_bits(d, 14, 1, watchdog);
        cm_can_put_bits(d, 16, 32, c->seq);
        cm_can_put_bits(d, 48, 16, c->status);
        return 0;
    default: /* CTRL_HEARTBEAT */
        for (k = 0; k < CM_CAN_REJ_KINDS; k++) {
            cm_can_put_bits(d, 16u + 8u * k, 8, rej[k]);
        }
        return 0;
    }
}

static void unpack_ctrl(unsigned idx, const uint8_t d[8], cm_command_t *c, uint8_t *watchdog,
                        cm_can_ident_t *id, uint8_t rej[CM_CAN_REJ_KINDS])
{
    unsigned k;
    switch (idx) {
    case CTRL_IDENT:
        id->instance_id = cm_can_get_bits(d, 16, 32);
        break;
    case CTRL_NODE_PARAMS:
        id->params_digest = cm_can_get_bits(d, 16, 32);
        break;
    case CTRL_CMD:
        c->payout_rate_cmd_umps = cm_can_get_sbits(d, 16, 24);
        c->vehicle_speed_cmd_umps = cm_can_get_sbits(d, 40, 24);
        break;
    case CTRL_GOALS:
        c->scope_goal_mm = (int32_t)cm_can_get_bits(d, 16, 24);
        c->tension_goal_cn = (int32_t)cm_can_get_bits(d, 40, 24);
        break;
    case CTRL_STATUS:
        c->mode = (uint8_t)cm_can_get_bits(d, 12, 2);
        *watchdog = (uint8_t)cm_can_get_bits(d, 14, 1);
        c->seq = cm_can_get_bits(d, 16, 32);
        c->status = (uint16_t)cm_can_get_bits(d, 48, 16);
        break;
    default:
        for (k = 0; k < CM_CAN_REJ_KINDS; k++) {
            rej[k] = (uint8_t)cm_can_get_bits(d, 16u + 8u * k, 8);
        }
        break;
    }
}

/* ---- E2E --------------------------------------------------------------------- */
static void seal(cm_can_frame_t *f, uint16_t id, uint8_t *counter)
{
    f->id = id;
    f->dlc = CM_CAN_DLC;
    f->data[1] = (uint8_t)((f->data[1] & 0xF0u) | (*counter & 0x0Fu));
    *counter = (uint8_t)((*counter + 1u) & 0x0Fu);
    f->data[0] = cm_can_frame_crc(f);
}

/* DLC, CRC and counter of a received frame; 0 or the reject kind + 1. */
static int e2e_check(cm_can_e2e_rx_t *st, const cm_can_frame_t *f)
{
    uint8_t counter;
    uint8_t delta;
    int was_seen;
    if (f->dlc != CM_CAN_DLC) {
        return CM_CAN_REJ_DLC + 1;
    }
    if (cm_can_frame_crc(f) != f->data[0]) {
        return CM_CAN_REJ_CRC + 1;
    }
    counter = (uint8_t)(f->data[1] & 0x0Fu);
    delta = (uint8_t)((counter - st->last_counter) & 0x0Fu);
    was_seen = st->seen;
    /* Resynchronise on every frame with a good CRC, so one lost frame costs
     * one rejected frame, not the rest of the stream. */
    st->seen = 1;
    st->last_counter = counter;
    if (was_seen && delta != 1u) {
        return CM_CAN_REJ_COUNTER + 1;
    }
    return 0;
}

/* Bytes 1..7 without the counter nibble: what pack_* regenerates. */
static int same_payload(const uint8_t a[8], const uint8_t b[8])
{
    unsigned i;
    if ((a[1] & 0xF0u) != (b[1] & 0xF0u)) {
        return 0;
    }
    for (i = 2; i < 8u; i++) {
        if (a[i] != b[i]) {
            return 0;
        }
    }
    return 1;
}

static int reject(uint32_t *rejects, enum cm_can_reject why, enum cm_can_reject *reason)
{
    if (rejects[why] != 0xFFFFFFFFu) {
        rejects[why]++;
    }
    if (reason) {
        *reason = why;
    }
    return CM_CAN_RX_REJECTED;
}

/* ---- public API ------------------------------------------------------------- */
void cm_can_tx_init(cm_can_tx_t *tx)
{
    unsigned i;
    for (i = 0; i < sizeof tx->counter; i++) {
        tx->counter[i] = 0;
    }
}

void cm_can_ctrl_rx_init(cm_can_ctrl_rx_t *rx)
{
    static const cm_can_ctrl_rx_t zero;
    unsigned i;
    *rx = zero;
    for (i = 0; i < CM_CAN_SIM_FRAMES - 1u; i++) {
        rx->have_seqlo[i] = NO_SEQLO;
    }
}

void cm_can_sim_rx_init(cm_can_sim_rx_t *rx)
{
    static const cm_can_sim_rx_t zero;
    unsigned i;
    *rx = zero;
    for (i = 0; i < sizeof rx->have_seqlo; i++) {
        rx->have_seqlo[i] = NO_SEQLO;
    }
}

int cm_can_encode_sim(cm_can_tx_t *tx, const cm_sensor_t *s, const cm_operator_t *op, uint32_t params_digest,
                      cm_can_frame_t out[CM_CAN_SIM_FRAMES])
{
    unsigned i;
    for (i = 0; i < CM_CAN_SIM_FRAMES; i++) {
        if (pack_sim(i, s, op, params_digest, out[i].data) != 0) {
            return -1;
        }
    }
    for (i = 0; i < CM_CAN_SIM_FRAMES; i++) {
        seal(&out[i], sim_ids[i], &tx->counter[i]);
    }
    return 0;
}

int cm_can_encode_ctrl(cm_can_tx_t *tx, const cm_command_t *cmd, int watchdog, const cm_can_ident_t *ident,
                       const uint32_t rejects[CM_CAN_REJ_KINDS], cm_can_frame_t out[CM_CAN_CTRL_FRAMES])
{
    uint8_t rej[CM_CAN_REJ_KINDS];
    unsigned i;
    for (i = 0; i < CM_CAN_REJ_KINDS; i++) {
        rej[i] = sat8(rejects[i]);
    }
    for (i = 0; i < CM_CAN_CTRL_FRAMES; i++) {
        if (watchdog < 0 || watchdog > 1 ||
            pack_ctrl(i, cmd, (uint8_t)watchdog, ident, rej, out[i].data) != 0) {
            return -1;
        }
    }
    for (i = 0; i < CM_CAN_CTRL_FRAMES; i++) {
        seal(&out[i], ctrl_ids[i], &tx->counter[i]);
    }
    return 0;
}

static int index_of(const uint16_t *ids, unsigned n, uint16_t id)
{
    unsigned i;
    for (i = 0; i < n; i++) {
        if (ids[i] == id) {
            return (int)i;
        }
    }
    return -1;
}

int cm_can_ctrl_rx(cm_can_ctrl_rx_t *rx, const cm_can_frame_t *f, cm_sensor_t *s, cm_operator_t *op,
                   enum cm_can_reject *reason)
{
    cm_sensor_t ts = rx->sensor;
    cm_operator_t to = rx->op;
    uint32_t digest = rx->held_params_digest;
    uint8_t again[8];
    unsigned i;
    int e;
    int idx = index_of(sim_ids, CM_CAN_SIM_FRAMES, f->id);
    if (idx < 0) {
        return reject(rx->rejects, CM_CAN_REJ_UNKNOWN, reason);
    }
    e = e2e_check(&rx->e2e[idx], f);
    if (e) {
        return reject(rx->rejects, (enum cm_can_reject)(e - 1), reason);
    }
    unpack_sim((unsigned)idx, f->data, &ts, &to, &digest);
    if (idx != SIM_SYNC) {
        ts.seq = cm_can_get_bits(f->data, 12, 4); /* only SeqLo matters for the repack */
    }
    if (pack_sim((unsigned)idx, &ts, &to, digest, again) != 0 || !same_payload(f->data, again)) {
        return reject(rx->rejects, CM_CAN_REJ_RANGE, reason);
    }
    if (idx != SIM_SYNC) {
        ts.seq = rx->sensor.seq;
        rx->sensor = ts;
        rx->op = to;
        rx->held_params_digest = digest;
        rx->have_seqlo[idx] = (uint8_t)cm_can_get_bits(f->data, 12, 4);
        return CM_CAN_RX_ACCEPTED;
    }
    /* Sync: the tick is complete only if every data frame belongs to it. Held
     * frames are dropped either way: each tick brings its own. */
    e = 0;
    for (i = 0; i < CM_CAN_SIM_FRAMES - 1u; i++) {
        if (rx->have_seqlo[i] != SEQLO(ts.seq)) {
            e = 1;
        }
        rx->have_seqlo[i] = NO_SEQLO;
    }
    if (e) {
        return reject(rx->rejects, CM_CAN_REJ_STALE, reason);
    }
    rx->sensor.seq = ts.seq;
    rx->params_digest = rx->held_params_digest;
    *s = rx->sensor;
    *op = rx->op;
    return CM_CAN_RX_TICK;
}

int cm_can_sim_rx(cm_can_sim_rx_t *rx, const cm_can_frame_t *f, cm_command_t *cmd, enum cm_can_reject *reason)
{
    cm_command_t tc = rx->cmd;
    cm_can_ident_t tid = rx->held_ident;
    uint8_t rej[CM_CAN_REJ_KINDS];
    uint8_t again[8];
    uint8_t watchdog = 0;
    unsigned i;
    int e;
    int idx = index_of(ctrl_ids, CM_CAN_CTRL_FRAMES, f->id);
    if (idx < 0) {
        return reject(rx->rejects, CM_CAN_REJ_UNKNOWN, reason);
    }
    e = e2e_check(&rx->e2e[idx], f);
    if (e) {
        return reject(rx->rejects, (enum cm_can_reject)(e - 1), reason);
    }
    unpack_ctrl((unsigned)idx, f->data, &tc, &watchdog, &tid, rej);
    if (idx < CTRL_STATUS) {
        tc.seq = cm_can_get_bits(f->data, 12, 4);
    }
    if (pack_ctrl((unsigned)idx, &tc, watchdog, &tid, rej, again) != 0 || !same_payload(f->data, again)) {
        return reject(rx->rejects, CM_CAN_REJ_RANGE, reason);
    }
    switch (idx) {
    case CTRL_CMD:
    case CTRL_GOALS:
    case CTRL_IDENT:
    case CTRL_NODE_PARAMS:
        tc.seq = rx->cmd.seq;
        rx->cmd = tc;
        rx->held_ident = tid;
        rx->have_seqlo[idx] = (uint8_t)cm_can_get_bits(f->data, 12, 4);
        return CM_CAN_RX_ACCEPTED;
    case CTRL_HEARTBEAT:
        for (i = 0; i < CM_CAN_REJ_KINDS; i++) {
            rx->peer_rejects[i] = rej[i];
        }
        rx->heartbeats++;
        return CM_CAN_RX_ACCEPTED;
    default:
        break;
    }
    e = 0;
    for (i = 0; i < sizeof rx->have_seqlo; i++) {
        if (rx->have_seqlo[i] != SEQLO(tc.seq)) {
            e = 1;
        }
        rx->have_seqlo[i] = NO_SEQLO;
    }
    if (e) {
        return reject(rx->rejects, CM_CAN_REJ_STALE, reason);
    }
    rx->ident = rx->held_ident;
    rx->cmd.seq = tc.seq;
    rx->cmd.mode = tc.mode;
    rx->cmd.status = tc.status;
    if (watchdog) {
        rx->watchdog = rx->cmd;
        rx->watchdog_cmds++;
        return CM_CAN_RX_ACCEPTED;
    }
    *cmd = rx->cmd;
    return CM_CAN_RX_TICK;
}
