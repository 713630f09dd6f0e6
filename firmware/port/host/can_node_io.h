/* The controller end of the CAN loop on a raw socket: assembles ticks from the
 * ship's frames with the firmware codec and sends the answers. Wire only:
 * repeated-seq caching and the stale watchdog are node_core's (node_can.c). */
#ifndef CABLEMGR_CAN_NODE_IO_H
#define CABLEMGR_CAN_NODE_IO_H

#include <stddef.h>
#include <stdint.h>

#include "cablemgr/cm_can.h"

/* How long a send waits for room in a full transmit queue: an answer later
 * than one control period is of no use, the ship has moved on. */
#define CM_CAN_NODE_SEND_TIMEOUT_MS 100

typedef struct {
    int fd;
    char ifname[32];
    cm_can_ctrl_rx_t rx;
    cm_can_tx_t tx;
    cm_can_ident_t ident; /* sent in every answer; set after node_can_open */
    uint32_t error_frames;
    uint32_t ticks;
} node_can_io_t;

/* 0 ok; -1 with a message in err. */
int node_can_open(node_can_io_t *n, const char *ifname, char *err, size_t err_len);
/* Waits up to timeout_ms (-1: forever) for a complete valid tick.
 * 1: *s and *op hold it; 0: timeout (nothing acted on); -1: socket error or
 * bus-off (message in err). Rejected frames are counted in n->rx.rejects and
 * never delivered; error frames are reported on stderr and counted. */
int node_can_recv(node_can_io_t *n, int timeout_ms, cm_sensor_t *s, cm_operator_t *op, char *err,
                  size_t err_len);
/* Sends the answer to cmd->seq (watchdog = 0) or a watchdog command
 * (watchdog = 1), and the heartbeat. 0 ok; -1 with err. */
int node_can_send(node_can_io_t *n, const cm_command_t *cmd, int watchdog, char *err, size_t err_len);
void node_can_close(node_can_io_t *n);

#endif
