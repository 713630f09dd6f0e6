/* cs_link_t over SocketCAN (see cablesim/link_can.h). Retransmission sends the
 * same values with fresh counters, so it never changes a run. */
#include "cablesim/link_can.h"

#include <errno.h>
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "cmhost/can_socket.h"
#include "cmhost/cm_clock.h"
#include "cmhost/cm_rtt.h"
#include "cablemgr/cablemgr.h"
#include "cablemgr/cm_can.h"
#include "cablesim/link_ident.h"
#include "cablesim/link_realtime.h"

/* The controller's answer frames since its last Status, so that a broken
 * handshake is named (firmware/can/README.md, "Tick order"): a Status is an
 * answer only after WinchVehicleCmd, GoalsInForce, Identity, NodeParams and
 * DriveCmd of its tick (the codec's answer frames before Status, in their
 * identifiers' order). */
enum { ANSWER_DATA_FRAMES = 5 };
static const char *const ANSWER_DATA_NAMES[ANSWER_DATA_FRAMES] = {"WinchVehicleCmd", "GoalsInForce",
                                                                  "Identity", "NodeParams", "DriveCmd"};
typedef char answer_frames_are_the_codecs[CM_CAN_ID_DRIVE_CMD - CM_CAN_ID_WINCH_VEHICLE_CMD + 1 ==
                                                      ANSWER_DATA_FRAMES &&
                                                  ANSWER_DATA_FRAMES == CM_CAN_CTRL_FRAMES - 2
                                              ? 1
                                              : -1];
typedef struct {
    int seqlo[ANSWER_DATA_FRAMES]; /* of each accepted since the last Status; -1: none */
    int stale_seqlo;               /* SeqLo of the last Status refused as stale; -1: none */
    int late_seqlo; /* that SeqLo until the next Status: a data frame of it came after its Status */
    uint32_t stale_seq;
    char lacks[240];   /* what that Status lacked */
    int late_reported; /* a data frame after its Status was reported */
} answer_watch_t;

typedef struct {
    cs_link_t link;
    int fd;
    char ifname[32];
    cs_link_can_opts_t opts;
    cm_can_tx_t tx;
    cm_can_sim_rx_t rx;
    cs_link_can_stats_t st;
    cs_ident_t ident;
    cs_realtime_t rt;
    answer_watch_t aw;
    /* round trip of each lockstep exchange, us (only with rtt_out) */
    char *rtt_out;
    cm_rtt_log_t rtt;
} link_can_t;

static int stop_requested(const link_can_t *l, uint32_t seq, char *err, size_t err_len)
{
    if (!l->opts.stop || !*l->opts.stop) {
        return 0;
    }
    snprintf(err, err_len, "seq %u: stopped by signal %d while waiting for the controller", (unsigned)seq,
             (int)*l->opts.stop);
    return 1;
}

/* 0 at t_us, -1 (message in err) when a stop was requested first. */
static int sleep_until_us(link_can_t *l, uint32_t seq, int64_t t_us, char *err, size_t err_len)
{
    struct timespec ts = {(time_t)(t_us / 1000000), (long)(t_us % 1000000) * 1000};
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL) == EINTR) {
        if (stop_requested(l, seq, err, err_len)) {
            return -1;
        }
    }
    return 0;
}

static int send_tick(link_can_t *l, const cm_sensor_t *s, const cm_operator_t *op, char *err, size_t err_len)
{
    cm_can_frame_t f[CM_CAN_SIM_FRAMES];
    if (cs_ident_encode_tick(&l->ident, &l->tx, s, op, f, err, err_len) != 0) {
        return -1;
    }
    for (unsigned i = 0; i < CM_CAN_SIM_FRAMES; i++) {
        if (can_socket_send(l->fd, &f[i], l->opts.timeout_ms, err, err_len) != 0) {
            return -1;
        }
        l->st.frames_sent++;
    }
    return 0;
}

static void watch_reset(answer_watch_t *w)
{
    for (unsigned i = 0; i < ANSWER_DATA_FRAMES; i++)
        w->seqlo[i] = -1;
}

/* After the codec took or refused frame f (r, reason): what the handshake lacks. */
static void watch_frame(link_can_t *l, const cm_can_frame_t *f, int r, enum cm_can_reject reason)
{
    answer_watch_t *w = &l->aw;
    const int seqlo = (int)cm_can_get_bits(f->data, 12, 4);
    if (f->id >= CM_CAN_ID_WINCH_VEHICLE_CMD && f->id <= CM_CAN_ID_DRIVE_CMD) {
        if (r != CM_CAN_RX_ACCEPTED)
            return;
        const unsigned i = f->id - CM_CAN_ID_WINCH_VEHICLE_CMD;
        w->seqlo[i] = seqlo;
        if (seqlo == w->late_seqlo && !w->late_reported) {
            w->late_reported = 1;
            fprintf(stderr,
                    "cablesim: CAN %s: %s of seq %u came after its Status, which was refused as stale: the "
                    "controller must send WinchVehicleCmd, GoalsInForce, Identity, NodeParams and DriveCmd "
                    "before Status (firmware/can/README.md, \"Tick order\"); each such tick costs a resend\n",
                    l->ifname, ANSWER_DATA_NAMES[i], (unsigned)w->stale_seq);
        }
        return;
    }
    if (f->id != CM_CAN_ID_STATUS)
        return;
    if (r == CM_CAN_RX_REJECTED && reason == CM_CAN_REJ_STALE) {
        const uint32_t seq = cm_can_get_bits(f->data, 16, 32);
        size_t n = 0;
        w->lacks[0] = 0;
        for (unsigned i = 0; i < ANSWER_DATA_FRAMES; i++) {
            int k = 0;
            if (w->seqlo[i] < 0)
                k = snprintf(w->lacks + n, sizeof w->lacks - n, "%sno %s", n ? ", " : "",
                             ANSWER_DATA_NAMES[i]);
            else if (w->seqlo[i] != (int)(seq & 0x0Fu))
                k = snprintf(w->lacks + n, sizeof w->lacks - n, "%s%s of SeqLo %d", n ? ", " : "",
                             ANSWER_DATA_NAMES[i], w->seqlo[i]);
            if (k > 0 && (size_t)k < sizeof w->lacks - n)
                n += (size_t)k;
        }
        w->stale_seq = seq;
        w->stale_seqlo = (int)(seq & 0x0Fu);
        w->late_seqlo = w->stale_seqlo;
    } else {
        w->late_seqlo = -1; /* a later tick with the same SeqLo is not late */
    }
    watch_reset(w);
}

/* One received frame into the assembler: 1 with a complete answer in *cmd, 2 a
 * frame taken without one, 0 nothing within timeout_ms, -1 on a fatal error
 * (socket, bus-off, a second controller, other parameters). s is the tick in
 * progress (for the time of a restart). */
static int take(link_can_t *l, const cm_sensor_t *s, int timeout_ms, cm_command_t *cmd, char *err,
                size_t err_len)
{
    uint64_t wd_before = l->rx.watchdog_cmds;
    cm_can_frame_t f;
    int bus_off;
    int r = can_socket_recv(l->fd, timeout_ms, &f, &bus_off, err, err_len);
    if (r <= 0) {
        return r;
    }
    if (r == 2) {
        l->st.error_frames++;
        return can_socket_error_frame("cablesim", l->ifname, bus_off, err, err_len) != 0 ? -1 : 2;
    }
    l->st.frames_received++;
    /* Who sent it, even when the codec rejects it for its counter: two
     * controllers' interleaved streams break each other's counters, so
     * their Identity frames would otherwise never be seen. A good CRC and
     * DLC make it a well-formed frame of some controller. */
    if (f.id == CM_CAN_ID_IDENTITY && f.dlc == CM_CAN_DLC && cm_can_frame_crc(&f) == f.data[0] &&
        cm_can_get_bits(f.data, 16, 32) != 0u &&
        cs_ident_on_instance(&l->ident, cm_can_get_bits(f.data, 16, 32), s, cm_clock_ms(), l->opts.timeout_ms,
                             err, err_len) != 0) {
        return -1;
    }
    enum cm_can_reject reason = CM_CAN_REJ_DLC;
    r = cm_can_sim_rx(&l->rx, &f, cmd, &reason);
    watch_frame(l, &f, r, reason);
    for (unsigned k = 0; k < CM_CAN_REJ_KINDS; k++) {
        l->st.rejects[k] = l->rx.rejects[k];
        l->st.peer_rejects[k] = l->rx.peer_rejects[k];
    }
    l->st.watchdog_cmds = l->rx.watchdog_cmds;
    if ((r == CM_CAN_RX_TICK || l->rx.watchdog_cmds != wd_before) &&
        cs_ident_on_reply(&l->ident, &l->rx.ident, s, cm_clock_ms(), l->opts.timeout_ms, err, err_len) != 0) {
        return -1;
    }
    return r == CM_CAN_RX_TICK ? 1 : 2;
}

static int exchange_lockstep(void *ctx, const cm_sensor_t *s, const cm_operator_t *op, cm_command_t *cmd,
                             char *err, size_t err_len)
{
    link_can_t *l = ctx;
    const int64_t t0 = cm_clock_us();
    for (int attempt = 0; attempt <= l->opts.retries; attempt++) {
        int64_t deadline;
        if (attempt > 0) {
            l->st.retransmissions++;
            cs_ident_on_resend(&l->ident);
        }
        if (send_tick(l, s, op, err, err_len) != 0) {
            return -1;
        }
        deadline = cm_clock_us() + (int64_t)l->opts.timeout_ms * 1000;
        for (;;) {
            cm_command_t c;
            int64_t left_us = deadline - cm_clock_us();
            int r;
            if (stop_requested(l, s->seq, err, err_len)) {
                return -1;
            }
            if (left_us < 0) {
                break;
            }
            r = take(l, s, (int)((left_us + 999) / 1000), &c, err, err_len);
            if (r < 0) {
                return -1;
            }
            if (r == 1 && c.seq == s->seq) {
                *cmd = c;
                cs_ident_apply(&l->ident, s, op, cmd);
                l->st.ticks++;
                if (l->rtt_out) {
                    cm_rtt_record(&l->rtt, cm_clock_us() - t0);
                }
                return 0;
            }
            /* An answer with another seq: late, to an earlier send; ignored. */
        }
    }
    if (l->aw.stale_seqlo >= 0 && l->aw.stale_seq == s->seq && l->aw.lacks[0])
        snprintf(err, err_len,
                 "no command for seq %u from the controller on CAN %s after %d sends %d ms apart: its Status "
                 "came without the frames an answer needs before it (%s); a controller must send "
                 "WinchVehicleCmd, GoalsInForce, Identity and NodeParams of the tick, then Status "
                 "(firmware/can/README.md, \"Tick order\")",
                 (unsigned)s->seq, l->ifname, l->opts.retries + 1, l->opts.timeout_ms, l->aw.lacks);
    else
        snprintf(err, err_len,
                 "no command for seq %u from the controller on CAN %s after %d sends %d ms apart",
                 (unsigned)s->seq, l->ifname, l->opts.retries + 1, l->opts.timeout_ms);
    return -1;
}

/* Takes what is queued before the tick goes out: answers to earlier ticks. */
static int drain(link_can_t *l, const cm_sensor_t *s, char *err, size_t err_len)
{
    for (;;) {
        cm_command_t c;
        int r = take(l, s, 0, &c, err, err_len);
        if (r <= 0) {
            return r;
        }
        if (r == 1) {
            cs_realtime_note(&l->rt, &c, &l->st.rt);
        }
    }
}

static int exchange_realtime(void *ctx, const cm_sensor_t *s, const cm_operator_t *op, cm_command_t *cmd,
                             char *err, size_t err_len)
{
    link_can_t *l = ctx;
    const int64_t now_us = cm_clock_us();
    const int64_t due = cs_realtime_begin(&l->rt, s->seq, now_us, &l->st.rt);
    if (now_us <= due + 1000 && sleep_until_us(l, s->seq, due, err, err_len) != 0) {
        return -1;
    }
    if (drain(l, s, err, err_len) < 0 || send_tick(l, s, op, err, err_len) != 0) {
        return -1;
    }
    cs_realtime_sent(&l->rt);
    const int64_t answer_by = due + (int64_t)l->opts.answer_ms * 1000;
    while (!cs_realtime_answered(&l->rt)) {
        cm_command_t c;
        int64_t left_us = answer_by - cm_clock_us();
        int r;
        if (stop_requested(l, s->seq, err, err_len)) {
            return -1;
        }
        if (left_us <= 0) {
            break;
        }
        r = take(l, s, (int)((left_us + 999) / 1000), &c, err, err_len);
        if (r < 0) {
            return -1;
        }
        if (r == 1) {
            cs_realtime_note(&l->rt, &c, &l->st.rt);
        }
    }
    l->st.ticks++;
    cs_realtime_end(&l->rt, s, cmd, &l->st.rt);
    cs_ident_apply(&l->ident, s, op, cmd);
    return 0;
}

static void close_link(void *ctx)
{
    link_can_t *l = ctx;
    const cs_link_can_stats_t *st = &l->st;
    uint64_t rejected = 0;
    for (unsigned k = 0; k < CM_CAN_REJ_KINDS; k++) {
        rejected += st->rejects[k];
    }
    fprintf(
        stderr,
        "cablesim: CAN %s: %" PRIu64 " ticks, %" PRIu64 " frames sent, %" PRIu64 " received, %" PRIu64
        " retransmissions, %" PRIu64 " rejected (dlc %" PRIu64 " crc %" PRIu64 " counter %" PRIu64
        " range %" PRIu64 " stale %" PRIu64 " unknown %" PRIu64 "), %" PRIu64 " error frames, %" PRIu64
        " watchdog commands; controller rejected: dlc %u crc %u counter %u range %u stale %u unknown %u\n",
        l->ifname, st->ticks, st->frames_sent, st->frames_received, st->retransmissions, rejected,
        st->rejects[0], st->rejects[1], st->rejects[2], st->rejects[3], st->rejects[4], st->rejects[5],
        st->error_frames, st->watchdog_cmds, st->peer_rejects[0], st->peer_rejects[1], st->peer_rejects[2],
        st->peer_rejects[3], st->peer_rejects[4], st->peer_rejects[5]);
    if (l->ident.restarts) {
        fprintf(stderr,
                "cablesim: CAN %s: %" PRIu64 " controller restart(s), %" PRIu64 " ticks on the safe command "
                "after them\n",
                l->ifname, l->ident.restarts, l->ident.held_ticks);
    }
    if (l->opts.realtime) {
        fprintf(stderr,
                "cablesim: realtime: %" PRIu64 " ticks of %d ms: commands on time %" PRIu64 ", late %" PRIu64
                ", missing %" PRIu64 ", rejected frames %" PRIu64 "; overruns %" PRIu64
                " (worst %.1f ms); future-seq commands %" PRIu64 ", ticks on the safe command after %d "
                "periods without a newer one %" PRIu64 "\n",
                st->ticks, CM_PERIOD_MS, st->rt.on_time, st->rt.late, st->rt.missing, rejected,
                st->rt.overruns, st->rt.max_overrun_ms, st->rt.future, CS_LINK_CAN_MAX_AGE_TICKS,
                st->rt.expired);
    }
    if (l->rtt_out) {
        if (cm_rtt_write(&l->rtt, l->rtt_out) != 0) {
            fprintf(stderr, "cablesim: %s: cannot write the round-trip times\n", l->rtt_out);
        }
    }
    cm_rtt_free(&l->rtt);
    free(l->rtt_out);
    if (l->fd >= 0) {
        close(l->fd);
    }
    free(l);
}

cs_link_t *cs_link_can_open(const char *ifname, const cs_link_can_opts_t *opts, char *err, size_t err_len)
{
    link_can_t *l;
    if (!ifname || !*ifname) {
        snprintf(err, err_len, "no CAN interface given (--can-if IF, e.g. vcan0)");
        return NULL;
    }
    if (strlen(ifname) >= sizeof l->ifname) {
        snprintf(err, err_len, "CAN interface name too long: %s", ifname);
        return NULL;
    }
    l = calloc(1, sizeof *l);
    if (!l) {
        snprintf(err, err_len, "out of memory");
        return NULL;
    }
    l->fd = can_socket_open(ifname, err, err_len);
    if (l->fd < 0) {
        free(l);
        return NULL;
    }
    snprintf(l->ifname, sizeof l->ifname, "%s", ifname);
    if (opts && opts->rtt_out && (l->rtt_out = strdup(opts->rtt_out)) == NULL) {
        close(l->fd);
        free(l);
        snprintf(err, err_len, "out of memory");
        return NULL;
    }
    l->opts.timeout_ms = opts && opts->timeout_ms > 0 ? opts->timeout_ms : CS_LINK_CAN_TIMEOUT_MS_DEFAULT;
    l->opts.retries = opts && opts->retries >= 0 ? opts->retries : CS_LINK_CAN_RETRIES_DEFAULT;
    l->opts.realtime = opts ? opts->realtime : 0;
    l->opts.stop = opts ? opts->stop : NULL;
    l->opts.answer_ms = opts && opts->answer_ms > 0 && opts->answer_ms < CM_PERIOD_MS
                            ? opts->answer_ms
                            : CS_LINK_CAN_ANSWER_MS_DEFAULT;
    cm_can_tx_init(&l->tx);
    cm_can_sim_rx_init(&l->rx);
    watch_reset(&l->aw);
    l->aw.stale_seqlo = -1;
    l->aw.late_seqlo = -1;
    cs_ident_init(&l->ident, opts ? opts->params : NULL, opts ? opts->params_source : NULL);
    l->ident.by_resends = !l->opts.realtime; /* real time sends each tick once */
    cs_realtime_init(&l->rt, CS_LINK_CAN_MAX_AGE_TICKS);
    l->link.ctx = l;
    l->link.exchange = l->opts.realtime ? exchange_realtime : exchange_lockstep;
    l->link.publish_state = NULL;
    l->link.close = close_link;
    return &l->link;
}

void cs_link_can_stats(const cs_link_t *link, cs_link_can_stats_t *out)
{
    const link_can_t *l = link->ctx;
    *out = l->st;
    out->restarts = l->ident.restarts;
    out->held_ticks = l->ident.held_ticks;
}
