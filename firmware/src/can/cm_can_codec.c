/* The lockstep loop's frames (firmware/can/cablemgr.dbc) with the E2E layer.
 * Pack and unpack are cantools' code generated from the DBC at build time
 * (cm_dbc.h, tools/gen/gen_can_codec.py); the cm_io.h fields go to and from its
 * signals by the signal table (cm_signals.h), which also gives the ranges.
 * Written here: the E2E layer (CRC, rolling counter, SeqLo, tick assembly)
 * and the signals that are not cm_io.h fields (digests, identity, watchdog,
 * reject counts). Every unpack is checked by packing the decoded values
 * again: a frame that does not come back bit for bit (a reserved bit set), or
 * whose values leave the table's ranges, is rejected. */
#include "cablemgr/cm_can.h"
#include "cablemgr/cm_signals.h"
#include "cm_dbc.h"

#define SEQLO(seq) ((uint8_t)((seq)&0x0Fu))
#define NO_SEQLO 0xFFu

/* cm_can.h's identifiers are the DBC's (a renamed message fails to compile). */
typedef char cm_can_ids_are_the_dbcs[(CM_CAN_ID_SYNC == CM_DBC_SYNC_FRAME_ID &&
                                      CM_CAN_ID_SENSOR_TENSION == CM_DBC_SENSOR_TENSION_FRAME_ID &&
                                      CM_CAN_ID_SENSOR_WINCH == CM_DBC_SENSOR_WINCH_FRAME_ID &&
                                      CM_CAN_ID_SENSOR_VEHICLE == CM_DBC_SENSOR_VEHICLE_FRAME_ID &&
                                      CM_CAN_ID_SENSOR_DRIVE == CM_DBC_SENSOR_DRIVE_FRAME_ID &&
                                      CM_CAN_ID_OPERATOR_MODE == CM_DBC_OPERATOR_MODE_FRAME_ID &&
                                      CM_CAN_ID_OPERATOR_GOALS == CM_DBC_OPERATOR_GOALS_FRAME_ID &&
                                      CM_CAN_ID_OPERATOR_MANUAL == CM_DBC_OPERATOR_MANUAL_FRAME_ID &&
                                      CM_CAN_ID_SIM_PARAMS == CM_DBC_SIM_PARAMS_FRAME_ID &&
                                      CM_CAN_ID_WINCH_VEHICLE_CMD == CM_DBC_WINCH_VEHICLE_CMD_FRAME_ID &&
                                      CM_CAN_ID_GOALS_IN_FORCE == CM_DBC_GOALS_IN_FORCE_FRAME_ID &&
                                      CM_CAN_ID_IDENTITY == CM_DBC_IDENTITY_FRAME_ID &&
                                      CM_CAN_ID_NODE_PARAMS == CM_DBC_NODE_PARAMS_FRAME_ID &&
                                      CM_CAN_ID_DRIVE_CMD == CM_DBC_DRIVE_CMD_FRAME_ID &&
                                      CM_CAN_ID_STATUS == CM_DBC_STATUS_FRAME_ID &&
                                      CM_CAN_ID_HEARTBEAT == CM_DBC_HEARTBEAT_FRAME_ID)
                                         ? 1
                                         : -1];

/* int64 parameters: one check serves every field width (and no comparison
 * of an unsigned field with 0 is written out). */
static int in_range(int64_t v, int64_t lo, int64_t hi)
{
    return v >= lo && v <= hi;
}

/* ---- the frames: the generated messages -------------------------------------- */
/* X(index, message as cantools' C code names it, its FRAME_ID prefix). The
 * ship's frames in sending order; the controller's with the answer's data
 * frames first (index = have_seqlo slot), then Status and Heartbeat. */
/* clang-format off */
#define SIM_MESSAGES(X)                                                                                      \
    X(SIM_TENSION, sensor_tension, SENSOR_TENSION)                                                           \
    X(SIM_WINCH, sensor_winch, SENSOR_WINCH)                                                                 \
    X(SIM_VEHICLE, sensor_vehicle, SENSOR_VEHICLE)                                                           \
    X(SIM_DRIVE, sensor_drive, SENSOR_DRIVE)                                                                 \
    X(SIM_OP_MODE, operator_mode, OPERATOR_MODE)                                                             \
    X(SIM_OP_GOALS, operator_goals, OPERATOR_GOALS)                                                          \
    X(SIM_OP_MANUAL, operator_manual, OPERATOR_MANUAL)                                                       \
    X(SIM_PARAMS, sim_params, SIM_PARAMS)                                                                    \
    X(SIM_SYNC, sync, SYNC)
#define CTRL_MESSAGES(X)                                                                                     \
    X(CTRL_CMD, winch_vehicle_cmd, WINCH_VEHICLE_CMD)                                                        \
    X(CTRL_GOALS, goals_in_force, GOALS_IN_FORCE)                                                            \
    X(CTRL_IDENT, identity, IDENTITY)                                                                        \
    X(CTRL_NODE_PARAMS, node_params, NODE_PARAMS)                                                            \
    X(CTRL_DRIVE, drive_cmd, DRIVE_CMD)                                                                      \
    X(CTRL_STATUS, status, STATUS)                                                                           \
    X(CTRL_HEARTBEAT, heartbeat, HEARTBEAT)
/* clang-format on */
#define MSG_INDEX(idx, name, NAME) idx,
#define MSG_ID(idx, name, NAME) CM_DBC_##NAME##_FRAME_ID,
#define MSG_MEMBER(idx, name, NAME) struct cm_dbc_##name##_t name;
#define MSG_PACK(idx, name, NAME)                                                                            \
    case CM_DBC_##NAME##_FRAME_ID:                                                                           \
        return packed(cm_dbc_##name##_pack(d, &m->name, CM_CAN_DLC));
#define MSG_UNPACK(idx, name, NAME)                                                                          \
    case CM_DBC_##NAME##_FRAME_ID:                                                                           \
        (void)cm_dbc_##name##_unpack(&m->name, d, CM_CAN_DLC);                                               \
        break;

enum { SIM_MESSAGES(MSG_INDEX) SIM_N };
enum { CTRL_MESSAGES(MSG_INDEX) CTRL_N };
typedef char cm_can_frame_counts[(SIM_N == CM_CAN_SIM_FRAMES && CTRL_N == CM_CAN_CTRL_FRAMES) ? 1 : -1];
static const uint16_t sim_ids[CM_CAN_SIM_FRAMES] = {SIM_MESSAGES(MSG_ID)};
static const uint16_t ctrl_ids[CM_CAN_CTRL_FRAMES] = {CTRL_MESSAGES(MSG_ID)};

/* The messages of both sides (each side fills its own). */
typedef struct {
    SIM_MESSAGES(MSG_MEMBER)
    CTRL_MESSAGES(MSG_MEMBER)
} msgs_t;

/* ---- the table's fields <-> the messages ---------------------------------------- */
/* X-macros over the table rows (cm_signals.h): struct k's field f <-> message
 * m's signal s. The struct pointers are named after the struct column. */
#define TO_MSG(k, f, m, s, n, d, u, lo, hi, t, doc) msgs->m.s = k##_p->f;
#define FROM_MSG(k, f, m, s, n, d, u, lo, hi, t, doc) k##_p->f = msgs->m.s;
#define IN_RANGE(k, f, m, s, n, d, u, lo, hi, t, doc) &&in_range(k##_p->f, lo, hi)
#define FIRST_BAD(k, f, m, s, n, d, u, lo, hi, t, doc)                                                       \
    if (!bad && !in_range(k##_p->f, lo, hi))                                                                 \
        bad = #f;

static int sim_in_range(const cm_sensor_t *sensor_p, const cm_operator_t *operator_p)
{
    return 1 CM_SENSOR_SIGNALS(IN_RANGE) CM_OPERATOR_SIGNALS(IN_RANGE);
}

static void sim_to_msgs(const cm_sensor_t *sensor_p, const cm_operator_t *operator_p, uint32_t digest,
                        msgs_t *msgs)
{
    static const msgs_t zero;
    *msgs = zero;
    CM_SENSOR_SIGNALS(TO_MSG)
    CM_OPERATOR_SIGNALS(TO_MSG)
    msgs->sim_params.sim_params_digest = digest;
}

static void sim_from_msgs(const msgs_t *msgs, cm_sensor_t *sensor_p, cm_operator_t *operator_p,
                          uint32_t *digest)
{
    CM_SENSOR_SIGNALS(FROM_MSG)
    CM_OPERATOR_SIGNALS(FROM_MSG)
    *digest = msgs->sim_params.sim_params_digest;
}

int cm_can_command_check(const cm_command_t *command_p, const char **field)
{
    const char *bad = 0;
    CM_COMMAND_SIGNALS(FIRST_BAD)
    if (field) {
        *field = bad;
    }
    return bad ? -1 : 0;
}

/* The heartbeat's count of each reject kind. */
#define HEARTBEAT_SIGNALS(X)                                                                                 \
    X(CM_CAN_REJ_DLC, rej_dlc)                                                                               \
    X(CM_CAN_REJ_CRC, rej_crc)                                                                               \
    X(CM_CAN_REJ_COUNTER, rej_counter)                                                                       \
    X(CM_CAN_REJ_RANGE, rej_range)                                                                           \
    X(CM_CAN_REJ_STALE, rej_stale)                                                                           \
    X(CM_CAN_REJ_UNKNOWN, rej_unknown)
#define REJ_TO_MSG(kind, sig) msgs->heartbeat.sig = rej[kind];
#define REJ_FROM_MSG(kind, sig) rej[kind] = msgs->heartbeat.sig;

static void ctrl_to_msgs(const cm_command_t *command_p, uint8_t watchdog, const cm_can_ident_t *id,
                         const uint8_t rej[CM_CAN_REJ_KINDS], msgs_t *msgs)
{
    static const msgs_t zero;
    *msgs = zero;
    CM_COMMAND_SIGNALS(TO_MSG)
    msgs->status.watchdog = watchdog;
    msgs->identity.instance_id = id->instance_id;
    msgs->node_params.node_params_digest = id->params_digest;
    HEARTBEAT_SIGNALS(REJ_TO_MSG)
}

static void ctrl_from_msgs(const msgs_t *msgs, cm_command_t *command_p, uint8_t *watchdog, cm_can_ident_t *id,
                           uint8_t rej[CM_CAN_REJ_KINDS])
{
    CM_COMMAND_SIGNALS(FROM_MSG)
    *watchdog = msgs->status.watchdog;
    id->instance_id = msgs->identity.instance_id;
    id->params_digest = msgs->node_params.node_params_digest;
    HEARTBEAT_SIGNALS(REJ_FROM_MSG)
}

/* ---- one frame: the generated pack/unpack ---------------------------------- */
/* Bits 12..15 of the data frames: SeqLo, the E2E layer's. */
static void put_seqlo(uint8_t d[8], uint32_t seq)
{
    cm_can_put_bits(d, 12, 4, SEQLO(seq));
}

/* A generated pack's result: it returns the frame length. */
static int packed(int n)
{
    return n == (int)CM_CAN_DLC ? 0 : -1;
}

/* Frame id from the messages m; -1 also for a value the DBC's range refuses
 * that is not a table field (an instance id of 0). */
static int pack(uint16_t id, const msgs_t *m, uint8_t d[8])
{
    if (id == CM_DBC_IDENTITY_FRAME_ID && !cm_dbc_identity_instance_id_is_in_range(m->identity.instance_id)) {
        return -1;
    }
    switch (id) {
        SIM_MESSAGES(MSG_PACK)
        CTRL_MESSAGES(MSG_PACK)
    default:
        return -1;
    }
}

/* Frame id into its message of m; the other messages are untouched. */
static void unpack(uint16_t id, const uint8_t d[8], msgs_t *m)
{
    switch (id) {
        SIM_MESSAGES(MSG_UNPACK)
        CTRL_MESSAGES(MSG_UNPACK)
    default:
        break;
    }
}

static uint8_t sat8(uint32_t v)
{
    return v > 255u ? 255u : (uint8_t)v;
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
    msgs_t m;
    unsigned i;
    if (!sim_in_range(s, op)) {
        return -1;
    }
    sim_to_msgs(s, op, params_digest, &m);
    for (i = 0; i < CM_CAN_SIM_FRAMES; i++) {
        if (pack(sim_ids[i], &m, out[i].data) != 0) {
            return -1;
        }
        if (i != SIM_SYNC) {
            put_seqlo(out[i].data, s->seq);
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
    msgs_t m;
    unsigned i;
    if (watchdog < 0 || watchdog > 1 || cm_can_command_check(cmd, 0) != 0) {
        return -1;
    }
    for (i = 0; i < CM_CAN_REJ_KINDS; i++) {
        rej[i] = sat8(rejects[i]);
    }
    ctrl_to_msgs(cmd, (uint8_t)watchdog, ident, rej, &m);
    for (i = 0; i < CM_CAN_CTRL_FRAMES; i++) {
        if (pack(ctrl_ids[i], &m, out[i].data) != 0) {
            return -1;
        }
        if (i < CTRL_STATUS) {
            put_seqlo(out[i].data, cmd->seq);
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
    cm_sensor_t ts;
    cm_operator_t to;
    uint32_t digest;
    msgs_t m;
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
    /* The held fields (all in range) stand for the other frames' signals,
     * so the tick's seq stays the held one until Sync brings its own. */
    sim_to_msgs(&rx->sensor, &rx->op, rx->held_params_digest, &m);
    unpack(f->id, f->data, &m);
    ts = rx->sensor;
    to = rx->op;
    sim_from_msgs(&m, &ts, &to, &digest);
    if (!sim_in_range(&ts, &to) || pack(f->id, &m, again) != 0 || !same_payload(f->data, again)) {
        return reject(rx->rejects, CM_CAN_REJ_RANGE, reason);
    }
    if (idx != SIM_SYNC) {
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
    static const uint8_t no_rej[CM_CAN_REJ_KINDS];
    cm_command_t tc = rx->cmd;
    cm_can_ident_t tid = rx->held_ident;
    uint8_t rej[CM_CAN_REJ_KINDS];
    msgs_t m;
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
    /* as cm_can_ctrl_rx: the held answer stands for the other frames */
    ctrl_to_msgs(&rx->cmd, 0, &rx->held_ident, no_rej, &m);
    unpack(f->id, f->data, &m);
    ctrl_from_msgs(&m, &tc, &watchdog, &tid, rej);
    if (cm_can_command_check(&tc, 0) != 0 || pack(f->id, &m, again) != 0 || !same_payload(f->data, again)) {
        return reject(rx->rejects, CM_CAN_REJ_RANGE, reason);
    }
    switch (idx) {
    case CTRL_CMD:
    case CTRL_GOALS:
    case CTRL_IDENT:
    case CTRL_NODE_PARAMS:
    case CTRL_DRIVE:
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
