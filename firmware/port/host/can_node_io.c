/* The controller end of the CAN loop: frames in, ticks out, answers back. */
#include "can_node_io.h"
#include "cmhost/cm_fail.h"

#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "cmhost/can_socket.h"
#include "cmhost/cm_clock.h"

int node_can_open(node_can_io_t *n, const char *ifname, char *err, size_t err_len)
{
    memset(n, 0, sizeof *n);
    if (strlen(ifname) >= sizeof n->ifname) {
        return cm_fail(err, err_len, "CAN interface name too long: %s", ifname);
    }
    snprintf(n->ifname, sizeof n->ifname, "%s", ifname);
    cm_can_ctrl_rx_init(&n->rx);
    cm_can_tx_init(&n->tx);
    n->fd = can_socket_open(ifname, err, err_len);
    return n->fd < 0 ? -1 : 0;
}

int node_can_recv(node_can_io_t *n, int timeout_ms, cm_sensor_t *s, cm_operator_t *op, char *err,
                  size_t err_len)
{
    int64_t deadline = cm_clock_ms() + timeout_ms;
    for (;;) {
        cm_can_frame_t f;
        int bus_off;
        int left = -1;
        int r;
        if (timeout_ms >= 0) {
            int64_t d = deadline - cm_clock_ms();
            left = d < 0 ? 0 : (int)d;
        }
        r = can_socket_recv(n->fd, left, &f, &bus_off, err, err_len);
        if (r < 0) {
            return -1;
        }
        if (r == 0) {
            return 0;
        }
        if (r == 2) {
            n->error_frames++;
            if (can_socket_error_frame("cablemgr-node", n->ifname, bus_off, err, err_len) != 0)
                return -1;
            continue;
        }
        if (cm_can_ctrl_rx(&n->rx, &f, s, op, NULL) == CM_CAN_RX_TICK) {
            n->ticks++;
            return 1;
        }
    }
}

int node_can_send(node_can_io_t *n, const cm_command_t *cmd, int watchdog, char *err, size_t err_len)
{
    cm_can_frame_t f[CM_CAN_CTRL_FRAMES];
    if (cm_can_encode_ctrl(&n->tx, cmd, watchdog, &n->ident, n->rx.rejects, f) != 0) {
        return cm_fail(
            err, err_len,
            "seq %u: a command value is outside its CAN signal's range (payout %d um/s, vehicle %d "
            "um/s, scope goal %d mm, tension goal %d cN)",
            (unsigned)cmd->seq, (int)cmd->payout_rate_cmd_umps, (int)cmd->vehicle_speed_cmd_umps,
            (int)cmd->scope_goal_mm, (int)cmd->tension_goal_cn);
    }
    for (unsigned i = 0; i < CM_CAN_CTRL_FRAMES; i++) {
        if (can_socket_send(n->fd, &f[i], CM_CAN_NODE_SEND_TIMEOUT_MS, err, err_len) != 0) {
            return -1;
        }
    }
    return 0;
}

void node_can_close(node_can_io_t *n)
{
    if (n->fd >= 0) {
        close(n->fd);
        n->fd = -1;
    }
}
