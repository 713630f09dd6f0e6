/* cablemgr-node over SocketCAN (--transport can --can-if IF): the frames of
 * firmware/can/cablemgr.dbc through the firmware codec into node_core, which
 * keeps the seq cache and the stale watchdog; watchdog commands go out flagged
 * (Status.Watchdog) so a lockstep peer never takes them for an answer. */
#include <inttypes.h>
#include <stdio.h>

#include "can_node_io.h"
#include "node_transport.h"

int node_can_run(node_core_t *nc, const node_opts_t *o, volatile sig_atomic_t *stop)
{
    static node_can_t n;
    char err[256];
    uint64_t run_id = 1;
    uint32_t last_seq = 0;
    int have_seq = 0;
    int rc = 0;
    if (!o->can_if) {
        fprintf(stderr, "cablemgr-node: --transport can needs --can-if IF (e.g. vcan0)\n");
        return -1;
    }
    if (node_can_open(&n, o->can_if, err, sizeof err) != 0) {
        fprintf(stderr, "cablemgr-node: %s\n", err);
        return -1;
    }
    fprintf(stderr, "cablemgr-node: listening on CAN %s, stale after %" PRId64 " ms\n", o->can_if,
            nc->stale_ms);
    fflush(stderr);
    while (!*stop) {
        cm_sensor_t s;
        cm_operator_t op;
        cm_command_t out;
        int64_t wait_ms = node_core_next_deadline_ms(nc) - node_now_ms();
        int r;
        if (wait_ms > 200) {
            wait_ms = 200; /* bounded so a stop request is seen promptly */
        }
        if (wait_ms < 0) {
            wait_ms = 0;
        }
        r = node_can_recv(&n, (int)wait_ms, &s, &op, err, sizeof err);
        if (r < 0) {
            if (*stop) {
                break;
            }
            fprintf(stderr, "cablemgr-node: %s\n", err);
            rc = -1;
            break;
        }
        if (r == 1) {
            /* CAN frames carry no run id: a bus delivers in order, so a tick
             * going back to 0 is a new run of the ship side. */
            if (have_seq && s.seq == 0 && last_seq != 0) {
                run_id++;
            }
            have_seq = 1;
            last_seq = s.seq;
            if (node_core_on_sensor(nc, run_id, &s, &op, node_now_ms(), &out) != NODE_DROP_OLD &&
                node_can_send(&n, &out, 0, err, sizeof err) != 0) {
                fprintf(stderr, "cablemgr-node: %s\n", err);
                rc = -1;
                break;
            }
        }
        if (node_core_poll(nc, node_now_ms(), &out) && node_can_send(&n, &out, 1, err, sizeof err) != 0) {
            fprintf(stderr, "cablemgr-node: %s\n", err);
            rc = -1;
            break;
        }
    }
    fprintf(stderr,
            "cablemgr-node: CAN %s: %" PRIu32 " ticks, rejected frames: dlc %" PRIu32 ", crc %" PRIu32
            ", counter %" PRIu32 ", range %" PRIu32 ", stale %" PRIu32 ", unknown %" PRIu32
            "; error frames %" PRIu32 "\n",
            o->can_if, n.ticks, n.rx.rejects[CM_CAN_REJ_DLC], n.rx.rejects[CM_CAN_REJ_CRC],
            n.rx.rejects[CM_CAN_REJ_COUNTER], n.rx.rejects[CM_CAN_REJ_RANGE], n.rx.rejects[CM_CAN_REJ_STALE],
            n.rx.rejects[CM_CAN_REJ_UNKNOWN], n.error_frames);
    node_can_close(&n);
    return rc;
}
