/* Raw SocketCAN I/O shared by cablemgr-node and cablesim. */
#include "cmhost/can_socket.h"
#include "cmhost/cm_fail.h"

#include <errno.h>
#include <net/if.h>
#include <poll.h>
#include <stdio.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include "cmhost/cm_clock.h"

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>

int can_socket_open(const char *ifname, char *err, size_t err_len)
{
    struct sockaddr_can addr;
    /* The project's whole range, standard frames only: a frame of it that this
     * side does not receive reaches the codec, which counts it as unknown
     * (raw sockets never see their own frames: CAN_RAW_RECV_OWN_MSGS is off). */
    struct can_filter filter = {CM_CAN_ID_RANGE_BASE, CM_CAN_ID_RANGE_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG};
    can_err_mask_t err_mask = CAN_ERR_MASK;
    unsigned ifindex;
    int fd;

    fd = socket(PF_CAN, SOCK_RAW, CAN_RAW);
    if (fd < 0) {
        return cm_fail(err, err_len,
                       "cannot open a CAN socket: %s (no SocketCAN in this kernel? try tools/can/vm_run.sh)",
                       strerror(errno));
    }
    ifindex = if_nametoindex(ifname);
    if (ifindex == 0) {
        cm_fail(err, err_len, "no CAN interface '%s': %s (ip link add dev %s type vcan)", ifname,
                strerror(errno), ifname);
        close(fd);
        return -1;
    }
    if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, &filter, (socklen_t)sizeof filter) != 0 ||
        setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask) != 0) {
        cm_fail(err, err_len, "cannot set CAN filters on %s: %s", ifname, strerror(errno));
        close(fd);
        return -1;
    }
    memset(&addr, 0, sizeof addr);
    addr.can_family = AF_CAN;
    addr.can_ifindex = (int)ifindex;
    if (bind(fd, (struct sockaddr *)&addr, sizeof addr) != 0) {
        cm_fail(err, err_len, "cannot bind to CAN interface %s: %s", ifname, strerror(errno));
        close(fd);
        return -1;
    }
    return fd;
}

int can_socket_send(int fd, const cm_can_frame_t *f, int timeout_ms, char *err, size_t err_len)
{
    struct can_frame cf;
    const int64_t deadline = cm_clock_ms() + (timeout_ms > 0 ? timeout_ms : 0);
    ssize_t n;
    memset(&cf, 0, sizeof cf);
    cf.can_id = f->id;
    cf.can_dlc = f->dlc;
    memcpy(cf.data, f->data, 8);
    for (;;) {
        n = write(fd, &cf, sizeof cf);
        if (n == (ssize_t)sizeof cf) {
            return 0;
        }
        if (n < 0 && errno == EINTR) {
            continue;
        }
        if (n < 0 && (errno == ENOBUFS || errno == EAGAIN || errno == EWOULDBLOCK)) {
            /* Transmit queue full (a bus under load, or no one acknowledging):
             * wait for room, but only until the link's deadline, so a dead bus
             * is reported instead of hanging the loop. */
            const int saved = errno;
            const int64_t left = deadline - cm_clock_ms();
            struct pollfd p = {fd, POLLOUT, 0};
            if (left <= 0) {
                return cm_fail(err, err_len,
                               "CAN write of 0x%03X failed: transmit queue still full after %d ms (%s): "
                               "bus overloaded, disconnected or no node acknowledging",
                               f->id, timeout_ms, strerror(saved));
            }
            /* ENOBUFS does not wake poll when room appears: cap each wait. */
            if (poll(&p, 1, left < 10 ? (int)left : 10) >= 0 || errno == EINTR) {
                continue;
            }
        }
        return cm_fail(err, err_len, "CAN write of 0x%03X failed: %s", f->id,
                       n < 0 ? strerror(errno) : "short write");
    }
}

/* An error frame in words ("CAN error frame 0x00000040 bus-off"), and whether
 * it is bus-off: what can_socket_error_frame classifies. */
static void describe_error(const struct can_frame *cf, int *bus_off, char *err, size_t err_len)
{
    *bus_off = (cf->can_id & CAN_ERR_BUSOFF) != 0;
    cm_fail(err, err_len, "CAN error frame 0x%08X%s%s%s%s%s", (unsigned)(cf->can_id & CAN_ERR_MASK),
            *bus_off ? " bus-off" : "", (cf->can_id & CAN_ERR_CRTL) ? " controller" : "",
            (cf->can_id & CAN_ERR_PROT) ? " protocol" : "", (cf->can_id & CAN_ERR_ACK) ? " no-ack" : "",
            (cf->can_id & CAN_ERR_TX_TIMEOUT) ? " tx-timeout" : "");
}

int can_socket_error_frame(const char *prog, const char *ifname, int bus_off, char *err, size_t err_len)
{
    fprintf(stderr, "%s: %s on %s\n", prog, err, ifname);
    if (!bus_off)
        return 0;
    char what[160];
    snprintf(what, sizeof what, "%s", err);
    return cm_fail(err, err_len, "CAN %s: %s, stopping", ifname, what);
}

int can_socket_recv(int fd, int timeout_ms, cm_can_frame_t *f, int *bus_off, char *err, size_t err_len)
{
    struct pollfd p = {fd, POLLIN, 0};
    struct can_frame cf;
    ssize_t n;
    int r;
    *bus_off = 0;
    /* A signal ends the wait as a timeout would, so that callers see their
     * stop flag now rather than after the rest of timeout_ms. */
    r = poll(&p, 1, timeout_ms);
    if (r < 0 && errno == EINTR) {
        return 0;
    }
    if (r < 0) {
        return cm_fail(err, err_len, "poll on CAN socket: %s", strerror(errno));
    }
    if (r == 0) {
        return 0;
    }
    n = read(fd, &cf, sizeof cf);
    if (n < 0) {
        if (errno == EINTR || errno == EAGAIN) {
            return 0;
        }
        return cm_fail(err, err_len, "CAN read: %s", strerror(errno));
    }
    if (n != (ssize_t)sizeof cf) {
        return cm_fail(err, err_len, "CAN read: short frame (%zd bytes)", n);
    }
    if (cf.can_id & CAN_ERR_FLAG) {
        describe_error(&cf, bus_off, err, err_len);
        return 2;
    }
    f->id = (uint16_t)(cf.can_id & ((cf.can_id & CAN_EFF_FLAG) ? 0xFFFFu : CAN_SFF_MASK));
    if (cf.can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG)) {
        f->id = 0xFFFF; /* not one of ours: the codec counts it as unknown */
    }
    f->dlc = cf.can_dlc;
    memset(f->data, 0, 8);
    memcpy(f->data, cf.data, cf.can_dlc > 8 ? 8 : cf.can_dlc);
    return 1;
}
