/* cablemgr-node over SocketCAN (--transport can --can-if IF): the frames of
 * firmware/can/cablemgr.dbc through the firmware codec into node_core, which
 * keeps the seq cache and the stale watchdog; watchdog commands go out flagged
 * (Status.Watchdog) so a lockstep peer never takes them for an answer.
 *
 * Lockstep (default): a complete tick is answered at once. Free-running
 * (--free-run, the winch MCU's way, for cablesim --realtime): the node steps
 * every CM_PERIOD_MS on its own clock, phased to the first sample, with the
 * latest valid tick received since its previous step; none new, no step (the
 * stale watchdog takes over when samples stop). */
#include <inttypes.h>
#include <stdio.h>

#include "can_node_io.h"
#include "cmhost/cm_clock.h"
#include "node_transport.h"

typedef struct {
    node_can_io_t io;
    uint64_t run_id;
    uint32_t last_seq;
    int have_seq;
    uint64_t free_steps, superseded;
} node_can_state_t;

static int answer(node_can_state_t *st, node_core_t *nc, const cm_sensor_t *s, const cm_operator_t *op)
{
    cm_command_t out;
    char err[256];
    /* CAN frames carry no run id: a bus delivers in order, so a tick going
     * back to 0 is a new run of the ship side. */
    if (st->have_seq && s->seq == 0 && st->last_seq != 0) {
        st->run_id++;
    }
    st->have_seq = 1;
    st->last_seq = s->seq;
    {
        enum node_verdict v =
            node_core_on_sensor(nc, st->run_id, s, op, st->io.rx.params_digest, cm_clock_ms(), &out);
        if ((v == NODE_REPLY_NEW || v == NODE_REPLY_CACHED) &&
            node_can_send(&st->io, &out, 0, err, sizeof err) != 0) {
            fprintf(stderr, "cablemgr-node: %s\n", err);
            return -1;
        }
    }
    return 0;
}

int node_can_run(node_core_t *nc, const node_opts_t *o, volatile sig_atomic_t *stop)
{
    static node_can_state_t st;
    char err[256];
    int rc = 0;
    int pending = 0;
    int64_t next_step_ms = 0;
    cm_sensor_t ps;
    cm_operator_t pop;
    if (!o->can_if) {
        fprintf(stderr, "cablemgr-node: --transport can needs --can-if IF (e.g. vcan0)\n");
        return -1;
    }
    if (node_can_open(&st.io, o->can_if, err, sizeof err) != 0) {
        fprintf(stderr, "cablemgr-node: %s\n", err);
        return -1;
    }
    st.run_id = 1;
    st.io.ident.instance_id = nc->instance_id;
    st.io.ident.params_digest = nc->params_digest;
    fprintf(stderr,
            "cablemgr-node: listening on CAN %s (%s), stale after %" PRId64 " ms; instance %08" PRIx32
            ", parameter digest %08" PRIx32 " (%s)\n",
            o->can_if, o->free_run ? "free-running" : "lockstep", nc->stale_ms, nc->instance_id,
            nc->params_digest, nc->params_source);
    fflush(stderr);
    while (!*stop) {
        cm_sensor_t s;
        cm_operator_t op;
        cm_command_t out;
        int64_t now = cm_clock_ms();
        int64_t deadline = node_core_next_deadline_ms(nc);
        int64_t wait_ms;
        int r;
        if (o->free_run && pending && next_step_ms < deadline) {
            deadline = next_step_ms;
        }
        wait_ms = deadline - now;
        if (wait_ms > 200) {
            wait_ms = 200; /* bounded so a stop request is seen promptly */
        }
        if (wait_ms < 0) {
            wait_ms = 0;
        }
        r = node_can_recv(&st.io, (int)wait_ms, &s, &op, err, sizeof err);
        if (r < 0) {
            if (*stop) {
                break;
            }
            fprintf(stderr, "cablemgr-node: %s\n", err);
            rc = -1;
            break;
        }
        if (r == 1 && !o->free_run && answer(&st, nc, &s, &op) != 0) {
            rc = -1;
            break;
        }
        if (r == 1 && o->free_run) {
            if (pending) {
                st.superseded++;
            }
            ps = s;
            pop = op;
            pending = 1;
            if (next_step_ms == 0) {
                next_step_ms = cm_clock_ms();
            }
        }
        if (o->free_run && pending && cm_clock_ms() >= next_step_ms) {
            pending = 0;
            st.free_steps++;
            next_step_ms += CM_PERIOD_MS;
            if (next_step_ms < cm_clock_ms()) {
                next_step_ms = cm_clock_ms() + CM_PERIOD_MS; /* fell behind: re-phase */
            }
            if (answer(&st, nc, &ps, &pop) != 0) {
                rc = -1;
                break;
            }
        }
        if (node_core_poll(nc, cm_clock_ms(), &out) && node_can_send(&st.io, &out, 1, err, sizeof err) != 0) {
            fprintf(stderr, "cablemgr-node: %s\n", err);
            rc = -1;
            break;
        }
    }
    fprintf(stderr,
            "cablemgr-node: CAN %s: %" PRIu32 " ticks received, rejected frames: dlc %" PRIu32
            ", crc %" PRIu32 ", counter %" PRIu32 ", range %" PRIu32 ", stale %" PRIu32 ", unknown %" PRIu32
            "; error frames %" PRIu32 "\n",
            o->can_if, st.io.ticks, st.io.rx.rejects[CM_CAN_REJ_DLC], st.io.rx.rejects[CM_CAN_REJ_CRC],
            st.io.rx.rejects[CM_CAN_REJ_COUNTER], st.io.rx.rejects[CM_CAN_REJ_RANGE],
            st.io.rx.rejects[CM_CAN_REJ_STALE], st.io.rx.rejects[CM_CAN_REJ_UNKNOWN], st.io.error_frames);
    if (o->free_run) {
        fprintf(stderr,
                "cablemgr-node: free-running: %" PRIu64 " timer steps, %" PRIu64 " ticks superseded\n",
                st.free_steps, st.superseded);
    }
    node_can_close(&st.io);
    return rc;
}
