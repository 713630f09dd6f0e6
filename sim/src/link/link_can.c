/* cs_link_t over SocketCAN: at tick k send the six data frames and Sync(k),
 * then wait for WinchVehicleCmd, GoalsInForce and Status(k). A missing answer
 * is sent again (fresh counters, same values), so retransmission never
 * changes a run; after the retries the run stops with the seq and the peer. */
#include "cablesim/link_can.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "can_socket.h"
#include "cablemgr/cm_can.h"

typedef struct {
    int fd;
    char ifname[32];
    cs_link_can_opts_t opts;
    cm_can_tx_t tx;
    cm_can_sim_rx_t rx;
    cs_link_can_stats_t st;
} link_can_t;

static int64_t now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (int64_t)ts.tv_sec * 1000 + ts.tv_nsec / 1000000;
}

static int send_tick(link_can_t *l, const cm_sensor_t *s, const cm_operator_t *op, char *err, size_t err_len)
{
    cm_can_frame_t f[CM_CAN_SIM_FRAMES];
    if (cm_can_encode_sim(&l->tx, s, op, f) != 0) {
        snprintf(err, err_len,
                 "seq %u: a sensor or operator value is outside its CAN signal's range "
                 "(tension %d cN, scope %d mm, ship %d mm/s, depth %d cm, lateral %d dm)",
                 (unsigned)s->seq, (int)s->tension_cn, (int)s->scope_mm, (int)s->ship_speed_mmps,
                 (int)s->vehicle_depth_cm, (int)s->lateral_offset_dm);
        return -1;
    }
    for (unsigned i = 0; i < CM_CAN_SIM_FRAMES; i++) {
        if (can_socket_send(l->fd, &f[i], err, err_len) != 0) {
            return -1;
        }
        l->st.frames_sent++;
    }
    return 0;
}

/* One received frame into the assembler: 1 with a complete command, 2 a
 * frame taken without one, 0 nothing within timeout_ms, -1 on a fatal error
 * (socket, bus-off). */
static int take(link_can_t *l, int timeout_ms, cm_command_t *cmd, char *err, size_t err_len)
{
    cm_can_frame_t f;
    int bus_off;
    int r = can_socket_recv(l->fd, timeout_ms, &f, &bus_off, err, err_len);
    if (r <= 0) {
        return r;
    }
    if (r == 2) {
        l->st.error_frames++;
        fprintf(stderr, "cablesim: %s on %s\n", err, l->ifname);
        if (bus_off) {
            char what[160];
            snprintf(what, sizeof what, "%s", err);
            snprintf(err, err_len, "%s: %s, stopping", l->ifname, what);
            return -1;
        }
        return 2;
    }
    l->st.frames_received++;
    r = cm_can_sim_rx(&l->rx, &f, cmd, NULL);
    for (unsigned k = 0; k < CM_CAN_REJ_KINDS; k++) {
        l->st.rejects[k] = l->rx.rejects[k];
        l->st.peer_rejects[k] = l->rx.peer_rejects[k];
    }
    return r == CM_CAN_RX_TICK ? 1 : 2;
}

static int exchange(void *ctx, const cm_sensor_t *s, const cm_operator_t *op, cm_command_t *cmd, char *err,
                    size_t err_len)
{
    link_can_t *l = ctx;
    for (int attempt = 0; attempt <= l->opts.retries; attempt++) {
        int64_t deadline;
        if (attempt > 0) {
            l->st.retransmissions++;
        }
        if (send_tick(l, s, op, err, err_len) != 0) {
            return -1;
        }
        deadline = now_ms() + l->opts.timeout_ms;
        for (;;) {
            cm_command_t c;
            int64_t left = deadline - now_ms();
            int r;
            if (left < 0) {
                break;
            }
            r = take(l, (int)left, &c, err, err_len);
            if (r < 0) {
                return -1;
            }
            if (r == 1 && c.seq == s->seq) {
                *cmd = c;
                return 0;
            }
            /* r == 1 with another seq: a late answer to an earlier send; ignore. */
        }
    }
    snprintf(err, err_len, "no command for seq %u from the controller on CAN %s after %d sends %d ms apart",
             (unsigned)s->seq, l->ifname, l->opts.retries + 1, l->opts.timeout_ms);
    return -1;
}

static void close_link(void *ctx)
{
    link_can_t *l = ctx;
    if (l->fd >= 0) {
        close(l->fd);
    }
    free(l);
}

int cs_link_can_open(cs_link_t *link, const char *ifname, const cs_link_can_opts_t *opts, char *err,
                     size_t err_len)
{
    static const uint16_t ids[] = {CM_CAN_ID_WINCH_VEHICLE_CMD, CM_CAN_ID_GOALS_IN_FORCE, CM_CAN_ID_STATUS,
                                   CM_CAN_ID_HEARTBEAT};
    link_can_t *l;
    if (strlen(ifname) >= sizeof l->ifname) {
        snprintf(err, err_len, "CAN interface name too long: %s", ifname);
        return -1;
    }
    l = calloc(1, sizeof *l);
    if (!l) {
        snprintf(err, err_len, "out of memory");
        return -1;
    }
    l->fd = can_socket_open(ifname, ids, sizeof ids / sizeof ids[0], err, err_len);
    if (l->fd < 0) {
        free(l);
        return -1;
    }
    snprintf(l->ifname, sizeof l->ifname, "%s", ifname);
    l->opts.timeout_ms = opts && opts->timeout_ms > 0 ? opts->timeout_ms : CS_LINK_CAN_TIMEOUT_MS_DEFAULT;
    l->opts.retries = opts && opts->retries >= 0 ? opts->retries : CS_LINK_CAN_RETRIES_DEFAULT;
    cm_can_tx_init(&l->tx);
    cm_can_sim_rx_init(&l->rx);
    link->ctx = l;
    link->exchange = exchange;
    link->publish_state = NULL;
    link->close = close_link;
    return 0;
}

void cs_link_can_stats(const cs_link_t *link, cs_link_can_stats_t *out)
{
    *out = ((const link_can_t *)link->ctx)->st;
}

int cs_link_can_send_tick(const cs_link_t *link, const cm_sensor_t *s, const cm_operator_t *op, char *err,
                          size_t err_len)
{
    return send_tick(link->ctx, s, op, err, err_len);
}

int cs_link_can_poll_command(const cs_link_t *link, cm_command_t *cmd, char *err, size_t err_len)
{
    int got = 0;
    for (;;) {
        cm_command_t c;
        int r = take(link->ctx, 0, &c, err, err_len);
        if (r < 0) {
            return -1;
        }
        if (r == 0) {
            return got;
        }
        if (r == 1) {
            *cmd = c;
            got = 1;
        }
    }
}
