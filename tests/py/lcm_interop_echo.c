/* Interop peer built from the C types of Debian's lcm-gen (1.3.1): prints the
 * fingerprint of every type, then decodes each message it hears on
 * INTEROP_<type> and republishes it, re-encoded from the decoded struct, on
 * INTEROP_<type>_ECHO. Exits after `count` messages or `timeout_ms` of quiet,
 * saying how many it heard and how many did not decode.
 * usage: lcm_interop_echo URL COUNT TIMEOUT_MS */
#include <stdio.h>
#include <stdlib.h>
#include <sys/select.h>

#include "cablemgr_command_t.h"
#include "cablemgr_operator_t.h"
#include "cablemgr_sensor_t.h"
#include "cablemgr_state_t.h"

static int heard, undecodable;

static void on_sensor(const lcm_recv_buf_t *rbuf, const char *channel, const cablemgr_sensor_t *msg,
                      void *user)
{
    (void)rbuf;
    (void)channel;
    if (!msg) { /* does not decode (tools/gen/bound_lcm_decode.py): counted, not echoed */
        undecodable++;
        return;
    }
    cablemgr_sensor_t_publish(user, "INTEROP_SENSOR_ECHO", msg);
    heard++;
}

static void on_command(const lcm_recv_buf_t *rbuf, const char *channel, const cablemgr_command_t *msg,
                       void *user)
{
    (void)rbuf;
    (void)channel;
    if (!msg) { /* does not decode (tools/gen/bound_lcm_decode.py): counted, not echoed */
        undecodable++;
        return;
    }
    cablemgr_command_t_publish(user, "INTEROP_COMMAND_ECHO", msg);
    heard++;
}

static void on_operator(const lcm_recv_buf_t *rbuf, const char *channel, const cablemgr_operator_t *msg,
                        void *user)
{
    (void)rbuf;
    (void)channel;
    if (!msg) { /* does not decode (tools/gen/bound_lcm_decode.py): counted, not echoed */
        undecodable++;
        return;
    }
    cablemgr_operator_t_publish(user, "INTEROP_OPERATOR_ECHO", msg);
    heard++;
}

static void on_state(const lcm_recv_buf_t *rbuf, const char *channel, const cablemgr_state_t *msg, void *user)
{
    (void)rbuf;
    (void)channel;
    if (!msg) { /* does not decode (tools/gen/bound_lcm_decode.py): counted, not echoed */
        undecodable++;
        return;
    }
    cablemgr_state_t_publish(user, "INTEROP_STATE_ECHO", msg);
    heard++;
}

int main(int argc, char **argv)
{
    if (argc != 4) {
        fprintf(stderr, "usage: %s URL COUNT TIMEOUT_MS\n", argv[0]);
        return 2;
    }
    int count = atoi(argv[2]);
    int timeout_ms = atoi(argv[3]);
    lcm_t *lcm = lcm_create(argv[1]);
    if (!lcm) {
        fprintf(stderr, "lcm_interop_echo: lcm_create(%s) failed\n", argv[1]);
        return 1;
    }
    cablemgr_sensor_t_subscribe(lcm, "INTEROP_SENSOR", on_sensor, lcm);
    cablemgr_command_t_subscribe(lcm, "INTEROP_COMMAND", on_command, lcm);
    cablemgr_operator_t_subscribe(lcm, "INTEROP_OPERATOR", on_operator, lcm);
    cablemgr_state_t_subscribe(lcm, "INTEROP_STATE", on_state, lcm);
    printf("sensor_t %016llx\n", (unsigned long long)__cablemgr_sensor_t_get_hash());
    printf("command_t %016llx\n", (unsigned long long)__cablemgr_command_t_get_hash());
    printf("operator_t %016llx\n", (unsigned long long)__cablemgr_operator_t_get_hash());
    printf("state_t %016llx\n", (unsigned long long)__cablemgr_state_t_get_hash());
    /* the receive socket is set up (bound, in the group) before "ready":
     * whatever is published after it is heard */
    int fd = lcm_get_fileno(lcm);
    if (fd < 0) {
        fprintf(stderr, "lcm_interop_echo: no receive socket on %s\n", argv[1]);
        lcm_destroy(lcm);
        return 1;
    }
    printf("ready\n");
    fflush(stdout);
    while (heard < count) {
        fd_set fds;
        FD_ZERO(&fds);
        FD_SET(fd, &fds);
        struct timeval tv = {timeout_ms / 1000, (timeout_ms % 1000) * 1000};
        int r = select(fd + 1, &fds, NULL, NULL, &tv);
        if (r <= 0) {
            fprintf(stderr, "lcm_interop_echo: heard %d of %d messages before the timeout (%d undecodable)\n",
                    heard, count, undecodable);
            lcm_destroy(lcm);
            return 1;
        }
        lcm_handle(lcm);
    }
    fprintf(stderr, "lcm_interop_echo: heard %d of %d messages (%d undecodable)\n", heard, count,
            undecodable);
    lcm_destroy(lcm);
    return 0;
}
