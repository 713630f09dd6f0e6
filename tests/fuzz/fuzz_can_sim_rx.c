/* The simulator's CAN receive path (cm_can_sim_rx): any frame sequence.
 * Oracles: a wrong DLC, a bad CRC or a broken counter is rejected, with that
 * reason and one count; an answer is assembled only from a Status whose
 * WinchVehicleCmd, GoalsInForce, Identity and NodeParams carry its SeqLo, never from one flagged
 * Watchdog; its values are in range, and packed again they give the accepted
 * frames' bits. */
#include "fuzz_can.h"

/* the answer's data frames first (WinchVehicleCmd, GoalsInForce, Identity,
 * NodeParams, DriveCmd), then Status and Heartbeat, as the codec sends them */
enum { N_DATA = 5, STATUS = 5, HEARTBEAT = 6, N_IDS = 7 };
static const uint16_t ids[N_IDS] = {CM_CAN_ID_WINCH_VEHICLE_CMD, CM_CAN_ID_GOALS_IN_FORCE, CM_CAN_ID_IDENTITY,
                                    CM_CAN_ID_NODE_PARAMS,       CM_CAN_ID_DRIVE_CMD,      CM_CAN_ID_STATUS,
                                    CM_CAN_ID_HEARTBEAT};
/* the codec's frame lists and these must not drift apart again */
typedef char fuzz_ids_are_the_codecs[N_IDS == CM_CAN_CTRL_FRAMES ? 1 : -1];

static int index_of(uint16_t id)
{
    for (unsigned i = 0; i < N_IDS; i++)
        if (ids[i] == id)
            return (int)i;
    return -1;
}

static void check_answer(const cm_command_t *c, const cm_can_ident_t *ident, int watchdog,
                         const cm_can_frame_t *status, const cm_can_frame_t held[N_DATA])
{
    const cm_command_t *command_p = c;
    CM_COMMAND_SIGNALS(FUZZ_IN_SIGNAL_RANGE)
    cm_can_tx_t tx;
    cm_can_tx_init(&tx);
    uint32_t rejects[CM_CAN_REJ_KINDS] = {0};
    cm_can_frame_t again[CM_CAN_CTRL_FRAMES];
    FUZZ_CHECK(cm_can_encode_ctrl(&tx, c, watchdog, ident, rejects, again) == 0,
               "a decoded answer does not encode");
    for (unsigned i = 0; i < N_DATA; i++)
        FUZZ_CHECK(again[i].id == ids[i] && same_payload(again[i].data, held[i].data),
                   "frame 0x%03x repacked differs", ids[i]);
    FUZZ_CHECK(same_payload(again[STATUS].data, status->data), "Status repacked differs");
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_in_t in = {data, size};
    cm_can_sim_rx_t rx;
    cm_can_sim_rx_init(&rx);
    ref_e2e_t e2e[N_IDS];
    memset(e2e, 0, sizeof e2e);
    cm_can_frame_t held[N_DATA];
    int have[N_DATA] = {0};
    uint32_t heartbeats = 0, watchdogs = 0;
    cm_can_frame_t f;
    while (fuzz_can_frame(&in, &f)) {
        uint32_t before[CM_CAN_REJ_KINDS];
        memcpy(before, rx.rejects, sizeof before);
        cm_command_t c;
        memset(&c, 0xA5, sizeof c);
        enum cm_can_reject why = CM_CAN_REJ_KINDS;
        int r = cm_can_sim_rx(&rx, &f, &c, &why);
        int idx = index_of(f.id);
        int want = idx < 0 ? CM_CAN_REJ_UNKNOWN : ref_e2e(&e2e[idx], &f);
        check_reject(r, why, want, before, rx.rejects, &f);
        if (r != CM_CAN_RX_REJECTED) {
            FUZZ_CHECK(f.dlc == CM_CAN_DLC && ref_crc_ok(&f), "accepted a frame with DLC %u or a bad CRC",
                       f.dlc);
        }
        if (r != CM_CAN_RX_TICK) {
            FUZZ_CHECK(c.seq == 0xA5A5A5A5u, "the answer was written without a tick");
        }
        if (idx < 0)
            continue;
        if (idx < N_DATA) {
            FUZZ_CHECK(r != CM_CAN_RX_TICK, "a data frame closed an answer");
            if (r == CM_CAN_RX_ACCEPTED) {
                held[idx] = f;
                have[idx] = 1;
            }
            continue;
        }
        if (idx == HEARTBEAT) {
            FUZZ_CHECK(r != CM_CAN_RX_TICK, "a heartbeat closed an answer");
            heartbeats += r == CM_CAN_RX_ACCEPTED;
            FUZZ_CHECK(rx.heartbeats == heartbeats, "heartbeats %u, accepted %u", rx.heartbeats, heartbeats);
            continue;
        }
        /* Status: mode in bits 12..13, Watchdog bit 14 */
        int watchdog = (f.data[1] >> 6) & 1;
        if (r == CM_CAN_RX_TICK || r == CM_CAN_RX_ACCEPTED ||
            (r == CM_CAN_RX_REJECTED && why == CM_CAN_REJ_STALE)) {
            unsigned seqlo = f.data[2] & 0x0Fu;
            int complete = 1;
            for (unsigned i = 0; i < N_DATA; i++)
                complete &= have[i] && (held[i].data[1] >> 4) == seqlo;
            FUZZ_CHECK(complete == (r != CM_CAN_RX_REJECTED), "Status %s with the answer's frames %s",
                       r != CM_CAN_RX_REJECTED ? "accepted" : "refused",
                       complete ? "complete" : "incomplete");
            FUZZ_CHECK((r == CM_CAN_RX_TICK) == (complete && !watchdog),
                       "a watchdog Status answered, or an answer was lost");
            if (r == CM_CAN_RX_TICK)
                check_answer(&c, &rx.ident, 0, &f, held);
            if (r == CM_CAN_RX_ACCEPTED) {
                watchdogs++;
                check_answer(&rx.watchdog, &rx.ident, 1, &f, held);
            }
            FUZZ_CHECK(rx.watchdog_cmds == watchdogs, "watchdog commands %u, accepted %u", rx.watchdog_cmds,
                       watchdogs);
            memset(have, 0, sizeof have);
        }
    }
    return 0;
}
