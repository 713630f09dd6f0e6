/* can_socket_send on a transmit queue that stays full: it must give up at its
 * deadline with a clear message, not retry forever. A full non-blocking
 * datagram socket (real kernel back-pressure, EAGAIN) stands in for a CAN
 * controller's full queue (ENOBUFS): both take the same bounded retry path. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include <errno.h>
#include <fcntl.h>
#include <sys/socket.h>
#include <unistd.h>

#include "cmhost/can_socket.h"
#include "cmhost/cm_clock.h"

static void full_queue_fails_at_deadline(void **state)
{
    int sv[2];
    char buf[16] = {0};
    char err[256] = "";
    cm_can_frame_t f = {0x123, 8, {1, 2, 3, 4, 5, 6, 7, 8}};
    int64_t t0;
    int r;
    (void)state;
    assert_int_equal(socketpair(AF_UNIX, SOCK_DGRAM, 0, sv), 0);
    assert_int_equal(fcntl(sv[0], F_SETFL, O_NONBLOCK), 0);
    while (write(sv[0], buf, sizeof buf) > 0) {
    }
    assert_true(errno == EAGAIN || errno == EWOULDBLOCK);
    t0 = cm_clock_ms();
    r = can_socket_send(sv[0], &f, 50, err, sizeof err);
    assert_int_equal(r, -1);
    assert_true(cm_clock_ms() - t0 >= 50); /* it did retry until the deadline */
    assert_non_null(strstr(err, "0x123"));
    assert_non_null(strstr(err, "transmit queue still full after 50 ms"));
    /* Once the reader drains the queue, the same send goes through. */
    assert_int_equal(fcntl(sv[1], F_SETFL, O_NONBLOCK), 0);
    while (read(sv[1], buf, sizeof buf) > 0) {
    }
    assert_int_equal(can_socket_send(sv[0], &f, 50, err, sizeof err), 0);
    close(sv[0]);
    close(sv[1]);
}

/* The one classification of an error frame both ends use: an error-active
 * or -passive frame is reported and the loop goes on (err as it was); bus-off
 * stops it, err naming the interface and the frame. */
static void bus_off_alone_stops_the_loop(void **state)
{
    (void)state;
    char err[160] = "CAN error frame 0x00000004 controller";
    assert_int_equal(can_socket_error_frame("test", "vcan9", 0, err, sizeof err), 0);
    assert_string_equal(err, "CAN error frame 0x00000004 controller");
    snprintf(err, sizeof err, "CAN error frame 0x00000040 bus-off");
    assert_int_equal(can_socket_error_frame("test", "vcan9", 1, err, sizeof err), -1);
    assert_string_equal(err, "CAN vcan9: CAN error frame 0x00000040 bus-off, stopping");
    char small[12] = "CAN error f";
    assert_int_equal(can_socket_error_frame("test", "vcan9", 1, small, sizeof small), -1);
    assert_int_equal(strlen(small), sizeof small - 1); /* truncated, terminated */
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(full_queue_fails_at_deadline),
                                       cmocka_unit_test(bus_off_alone_stops_the_loop)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
