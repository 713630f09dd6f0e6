/* The SocketCAN transport of the lockstep loop (frames of
 * firmware/can/cablemgr.dbc on a raw CAN socket). */
#ifndef CABLESIM_LINK_CAN_H
#define CABLESIM_LINK_CAN_H

#include <stddef.h>
#include <stdint.h>

#include "cablesim/link.h"

typedef struct {
    int timeout_ms; /* wait for the command of a tick before sending it again */
    int retries;    /* sends after the first before giving up */
} cs_link_can_opts_t;

#define CS_LINK_CAN_TIMEOUT_MS_DEFAULT 500
#define CS_LINK_CAN_RETRIES_DEFAULT 3

/* Counters for reports (cs_link_can_stats on an open CAN link). */
typedef struct {
    uint64_t frames_sent, frames_received, retransmissions;
    uint64_t rejects[6];     /* by enum cm_can_reject */
    uint64_t error_frames;   /* CAN error frames seen */
    uint8_t peer_rejects[6]; /* the controller's own counts, from its heartbeat */
} cs_link_can_stats_t;

/* Opens a raw CAN socket on ifname (e.g. "vcan0") and fills *link. 0 ok;
 * < 0 with a message in err (no such interface, no CAN in the kernel, ...). */
int cs_link_can_open(cs_link_t *link, const char *ifname, const cs_link_can_opts_t *opts, char *err,
                     size_t err_len);
void cs_link_can_stats(const cs_link_t *link, cs_link_can_stats_t *out);

/* Non-blocking halves for a wall-clock-paced loop (cablesim --realtime):
 * send the frames of a tick; take the newest complete valid command so far
 * (1 if one arrived, 0 if none, < 0 on a socket error or bus-off). */
int cs_link_can_send_tick(const cs_link_t *link, const cm_sensor_t *s, const cm_operator_t *op, char *err,
                          size_t err_len);
int cs_link_can_poll_command(const cs_link_t *link, cm_command_t *cmd, char *err, size_t err_len);

#endif
