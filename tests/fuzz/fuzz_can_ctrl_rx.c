/* The controller's CAN receive path (cm_can_ctrl_rx): any frame sequence.
 * Oracles: a wrong DLC, a bad CRC or a broken counter is rejected, with that
 * reason and one count; a tick is assembled only from the eight data frames of
 * that tick (their SeqLo equal to the Sync's); the tick's values are in their
 * signals' ranges, and packed again they give the accepted frames' bits. */
#include "fuzz_can.h"

static const uint16_t ids[] = {
    CM_CAN_ID_SENSOR_TENSION,  CM_CAN_ID_SENSOR_WINCH,  CM_CAN_ID_SENSOR_VEHICLE,
    CM_CAN_ID_SENSOR_DRIVE,    CM_CAN_ID_OPERATOR_MODE, CM_CAN_ID_OPERATOR_GOALS,
    CM_CAN_ID_OPERATOR_MANUAL, CM_CAN_ID_SIM_PARAMS,    CM_CAN_ID_SYNC,
};
#define SYNC (CM_CAN_SIM_FRAMES - 1u)
/* one identifier per frame the codec sends: a zero left over means a frame
 * of the codec this list lacks */
typedef char fuzz_ids_are_the_codecs[sizeof ids / sizeof ids[0] == CM_CAN_SIM_FRAMES ? 1 : -1];

static int index_of(uint16_t id)
{
    for (unsigned i = 0; i < CM_CAN_SIM_FRAMES; i++)
        if (ids[i] == id)
            return (int)i;
    return -1;
}

static void check_tick(const cm_sensor_t *s, const cm_operator_t *op, uint32_t digest,
                       const cm_can_frame_t *sync, const cm_can_frame_t held[SYNC])
{
    uint32_t seq = (uint32_t)sync->data[2] | (uint32_t)sync->data[3] << 8 | (uint32_t)sync->data[4] << 16 |
                   (uint32_t)sync->data[5] << 24;
    FUZZ_CHECK(s->seq == seq, "tick seq %u, Sync carries %u", s->seq, seq);
    const cm_sensor_t *sensor_p = s;
    const cm_operator_t *operator_p = op;
    CM_SENSOR_SIGNALS(FUZZ_IN_SIGNAL_RANGE)
    CM_OPERATOR_SIGNALS(FUZZ_IN_SIGNAL_RANGE)
    /* the values, packed again, are the accepted frames bit for bit */
    cm_can_tx_t tx;
    cm_can_tx_init(&tx);
    cm_can_frame_t again[CM_CAN_SIM_FRAMES];
    FUZZ_CHECK(cm_can_encode_sim(&tx, s, op, digest, again) == 0, "a decoded tick does not encode");
    for (unsigned i = 0; i < CM_CAN_SIM_FRAMES; i++) {
        const cm_can_frame_t *f = i == SYNC ? sync : &held[i];
        FUZZ_CHECK(again[i].id == f->id && same_payload(again[i].data, f->data),
                   "frame 0x%03x repacked differs", f->id);
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_in_t in = {data, size};
    cm_can_ctrl_rx_t rx;
    cm_can_ctrl_rx_init(&rx);
    ref_e2e_t e2e[CM_CAN_SIM_FRAMES];
    memset(e2e, 0, sizeof e2e);
    cm_can_frame_t held[SYNC];
    int have[SYNC] = {0};
    cm_can_frame_t f;
    while (fuzz_can_frame(&in, &f)) {
        uint32_t before[CM_CAN_REJ_KINDS];
        memcpy(before, rx.rejects, sizeof before);
        cm_sensor_t s;
        cm_operator_t op;
        memset(&s, 0xA5, sizeof s);
        memset(&op, 0xA5, sizeof op);
        enum cm_can_reject why = CM_CAN_REJ_KINDS;
        int r = cm_can_ctrl_rx(&rx, &f, &s, &op, &why);
        int idx = index_of(f.id);
        int want = idx < 0 ? CM_CAN_REJ_UNKNOWN : ref_e2e(&e2e[idx], &f);
        check_reject(r, why, want, before, rx.rejects, &f);
        FUZZ_CHECK(r == CM_CAN_RX_REJECTED || r == CM_CAN_RX_ACCEPTED || r == CM_CAN_RX_TICK, "result %d", r);
        if (r != CM_CAN_RX_REJECTED) {
            FUZZ_CHECK(f.dlc == CM_CAN_DLC && ref_crc_ok(&f), "accepted a frame with DLC %u or a bad CRC",
                       f.dlc);
        }
        if (idx < 0)
            continue;
        if ((unsigned)idx != SYNC) {
            FUZZ_CHECK(r != CM_CAN_RX_TICK, "a data frame closed a tick");
            if (r == CM_CAN_RX_ACCEPTED) {
                held[idx] = f;
                have[idx] = 1;
            }
            continue;
        }
        FUZZ_CHECK(r != CM_CAN_RX_ACCEPTED, "Sync accepted without a tick");
        if (r == CM_CAN_RX_TICK || (r == CM_CAN_RX_REJECTED && why == CM_CAN_REJ_STALE)) {
            unsigned seqlo = (f.data[2] & 0x0Fu);
            int complete = 1;
            for (unsigned i = 0; i < SYNC; i++)
                complete &= have[i] && (held[i].data[1] >> 4) == seqlo;
            FUZZ_CHECK(complete == (r == CM_CAN_RX_TICK), "tick %s with the data frames %s",
                       r == CM_CAN_RX_TICK ? "closed" : "refused", complete ? "complete" : "incomplete");
            if (r == CM_CAN_RX_TICK)
                check_tick(&s, &op, rx.params_digest, &f, held);
            memset(have, 0, sizeof have);
        } else {
            FUZZ_CHECK(s.seq == 0xA5A5A5A5u && op.op_seq == 0xA5A5A5A5u, "a rejected Sync wrote the tick");
        }
    }
    return 0;
}
