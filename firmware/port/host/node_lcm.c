/* cablemgr-node over LCM: sensor_t in on CABLEMGR_SENSOR, command_t out on
 * CABLEMGR_COMMAND (replies, and the watchdog's commands flagged as such). */
#include <errno.h>
#include <inttypes.h>
#include <stdio.h>
#include <string.h>
#include <sys/select.h>

#include "cmhost/cm_clock.h"
#include "cmhost/cm_lcm.h"
#include "node_transport.h"

typedef struct {
    node_core_t *nc;
    lcm_t *lcm;
    uint64_t rejected, undecodable;
} node_lcm_t;

static void publish(node_lcm_t *nl, int watchdog, const cm_command_t *c)
{
    cablemgr_command_t m;
    const cm_can_ident_t ident = {nl->nc->instance_id, nl->nc->params_digest};
    cm_lcm_command_to_msg(nl->nc->run_id, watchdog, &ident, c, &m);
    if (cablemgr_command_t_publish(nl->lcm, CM_LCM_COMMAND_CHANNEL, &m) != 0)
        fprintf(stderr, "cablemgr-node: publishing the command of seq %" PRIu32 " failed\n", c->seq);
}

static void on_sensor(const lcm_recv_buf_t *rbuf, const char *channel, const cablemgr_sensor_t *msg,
                      void *user)
{
    node_lcm_t *nl = user;
    if (!msg) {
        if (cm_lcm_decode_error_due(&nl->undecodable))
            fprintf(stderr,
                    "cablemgr-node: a %d-byte datagram on %s does not decode as sensor_t (%" PRIu64
                    " so far; logged at the first and every %dth)\n",
                    (int)rbuf->data_size, channel, nl->undecodable, CM_LCM_DECODE_LOG_EVERY);
        return;
    }
    uint64_t run_id;
    uint32_t sim_digest;
    cm_sensor_t s;
    cm_operator_t op;
    char err[160];
    if (cm_lcm_sensor_from_msg(msg, &run_id, &sim_digest, &s, &op, err, sizeof err) < 0) {
        /* Report the first few, then only count: a flood must not flood the log. */
        if (nl->rejected++ < 10)
            fprintf(stderr, "cablemgr-node: rejected a sensor message: %s\n", err);
        return;
    }
    cm_command_t out;
    enum node_verdict v = node_core_on_sensor(nl->nc, run_id, &s, &op, sim_digest, cm_clock_ms(), &out);
    if (v == NODE_REPLY_NEW || v == NODE_REPLY_CACHED)
        publish(nl, 0, &out);
}

int node_lcm_run(node_core_t *nc, const node_opts_t *o, volatile sig_atomic_t *stop)
{
    char err[256];
    node_lcm_t nl = {.nc = nc};
    /* LCM run ids are the simulator's own: a different one while a run is
     * live is another simulator on this bus, not a restart. */
    nc->exclusive_runs = 1;
    cablemgr_sensor_t_subscription_t *sub;
    nl.lcm = cm_lcm_open_sensor(o->lcm_url, CM_LCM_SENSOR_CHANNEL, on_sensor, &nl, &sub, err, sizeof err);
    if (!nl.lcm) {
        fprintf(stderr, "cablemgr-node: %s\n", err);
        return -1;
    }
    fprintf(stderr,
            "cablemgr-node: listening on %s channel %s, stale after %" PRId64 " ms; instance %08" PRIx32
            ", parameter digest %08" PRIx32 " (%s)\n",
            cm_lcm_resolve_url(o->lcm_url), CM_LCM_SENSOR_CHANNEL, nc->stale_ms, nc->instance_id,
            nc->params_digest, nc->params_source);
    fflush(stderr);

    int fd = lcm_get_fileno(nl.lcm);
    int rc = 0;
    while (!*stop) {
        int64_t now = cm_clock_ms();
        int64_t wait_ms = node_core_next_deadline_ms(nc) - now;
        if (wait_ms > 200)
            wait_ms = 200; /* bounded so a stop request is seen promptly */
        if (wait_ms < 0)
            wait_ms = 0;
        fd_set fds;
        FD_ZERO(&fds);
        FD_SET(fd, &fds);
        struct timeval tv = {(time_t)(wait_ms / 1000), (suseconds_t)(wait_ms % 1000) * 1000};
        int r = select(fd + 1, &fds, NULL, NULL, &tv);
        if (r < 0 && errno != EINTR) {
            fprintf(stderr, "cablemgr-node: select on the LCM socket: %s\n", strerror(errno));
            rc = -1;
            break;
        }
        if (r > 0 && lcm_handle(nl.lcm) != 0) {
            fprintf(stderr, "cablemgr-node: lcm_handle failed\n");
            rc = -1;
            break;
        }
        cm_command_t out;
        if (node_core_poll(nc, cm_clock_ms(), &out))
            publish(&nl, 1, &out);
    }
    if (nl.rejected || nl.undecodable)
        fprintf(stderr,
                "cablemgr-node: %" PRIu64 " sensor messages rejected, %" PRIu64 " undecodable datagrams\n",
                nl.rejected, nl.undecodable);
    cablemgr_sensor_t_unsubscribe(nl.lcm, sub);
    lcm_destroy(nl.lcm);
    return rc;
}
