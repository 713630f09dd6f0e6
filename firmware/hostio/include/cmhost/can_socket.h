/* Raw SocketCAN sockets for the lockstep loop's two ends (host only). */
#ifndef CABLEMGR_CAN_SOCKET_H
#define CABLEMGR_CAN_SOCKET_H

#include <stddef.h>
#include <stdint.h>

#include "cablemgr/cm_can.h"

/* Opens a raw CAN socket on ifname that receives the project's identifier
 * range (CM_CAN_ID_RANGE_BASE/MASK, 0x100..0x1FF, standard frames) and the
 * error frames. Returns the fd or -1 with a message in err. */
int can_socket_open(const char *ifname, char *err, size_t err_len);
/* Writes one frame; 0 or -1 with err. While the transmit queue is full
 * (ENOBUFS; EAGAIN on a non-blocking fd) it retries for up to timeout_ms, then
 * fails with a message saying so. */
int can_socket_send(int fd, const cm_can_frame_t *f, int timeout_ms, char *err, size_t err_len);
/* Waits up to timeout_ms (-1 forever, 0 poll) for one frame.
 * 1: a data frame in *f; 2: an error frame (description in err, *bus_off set
 * when the controller went bus-off); 0: timeout or a signal arrived; -1: error
 * with err. */
int can_socket_recv(int fd, int timeout_ms, cm_can_frame_t *f, int *bus_off, char *err, size_t err_len);
/* What an end of the loop does with the error frame can_socket_recv just
 * returned (2, its description in err, bus_off as it set it): the one
 * classification both ends share. Prints "PROG: DESCRIPTION on IFNAME" to
 * stderr (an error frame is worth a line, never silence). Returns 0 when the
 * loop goes on (error-active or error-passive: the controller still takes part
 * in the bus), -1 when the controller went bus-off: it has left the bus, so
 * the run cannot go on, and err says "CAN IFNAME: DESCRIPTION, stopping". */
int can_socket_error_frame(const char *prog, const char *ifname, int bus_off, char *err, size_t err_len);

#endif
