#include "cablesim/link_lcm.h"

#include <errno.h>
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/random.h>
#include <sys/select.h>
#include <time.h>
#include <unistd.h>

#include "cablesim/link_ident.h"
#include "cmhost/cm_clock.h"
#include "cmhost/cm_lcm.h"
#include "cmhost/cm_rtt.h"

typedef struct {
    cs_link_t link;
    cs_link_lcm_opts_t o;
    char url[256];
    lcm_t *lcm;
    cablemgr_command_t_subscription_t *sub;
    uint64_t run_id;
    /* the exchange in progress */
    uint32_t want_seq;
    int waiting, got;
    cm_command_t cmd;
    char reject[256];
    cs_ident_t ident;
    cm_sensor_t sensor; /* of the exchange in progress */
    int have_sensor;
    int fatal; /* a reply that stops the run: message in fatal_err */
    char fatal_err[512];
    /* counters */
    uint64_t retransmits, stale_replies, foreign_replies, watchdog_cmds, bad_replies, undecodable;
    uint64_t foreign_run_id; /* of the last reply to another run */
    /* state_t buffers */
    double *xyz[3];
    int cap_nodes;
    uint32_t last_seq;
    /* round trip of each exchange, us (only with rtt_out) */
    cm_rtt_log_t rtt;
} link_lcm_t;

static void on_command(const lcm_recv_buf_t *rbuf, const char *channel, const cablemgr_command_t *msg,
                       void *user)
{
    link_lcm_t *l = user;
    if (!msg) {
        if (cm_lcm_decode_error_due(&l->undecodable) && !l->o.quiet)
            fprintf(stderr,
                    "cablesim: a %d-byte datagram on %s does not decode as command_t (%" PRIu64
                    " so far; logged at the first and every %dth)\n",
                    (int)rbuf->data_size, channel, l->undecodable, CM_LCM_DECODE_LOG_EVERY);
        return;
    }
    uint64_t run_id;
    int watchdog;
    cm_can_ident_t ident;
    cm_command_t c;
    char err[256];
    if (cm_lcm_command_from_msg(msg, &run_id, &watchdog, &ident, &c, err, sizeof err) < 0) {
        if (l->bad_replies++ == 0)
            snprintf(l->reject, sizeof l->reject, "%s", err);
        if (!l->o.quiet && l->bad_replies <= 10)
            fprintf(stderr, "cablesim: rejected a command: %s\n", err);
        return;
    }
    if (run_id != l->run_id) {
        l->foreign_replies++;
        l->foreign_run_id = run_id;
        return;
    }
    if (l->have_sensor && !l->fatal &&
        cs_ident_on_reply(&l->ident, &ident, &l->sensor, cm_clock_ms(), l->o.timeout_ms, l->fatal_err,
                          sizeof l->fatal_err) != 0) {
        l->fatal = 1;
        return;
    }
    if (watchdog) {
        l->watchdog_cmds++;
        return;
    }
    if (!l->waiting || l->got || c.seq != l->want_seq) {
        l->stale_replies++; /* a duplicate, or the late answer to a retransmission */
        return;
    }
    l->cmd = c;
    l->got = 1;
}

static int lcm_exchange(void *ctx, const cm_sensor_t *s, const cm_operator_t *op, cm_command_t *cmd,
                        char *err, size_t err_len)
{
    link_lcm_t *l = ctx;
    cablemgr_sensor_t m;
    cm_lcm_sensor_to_msg(l->run_id, l->ident.digest, s, op, &m);
    l->sensor = *s;
    l->have_sensor = 1;
    l->want_seq = s->seq;
    l->last_seq = s->seq;
    l->waiting = 1;
    l->got = 0;
    int fd = lcm_get_fileno(l->lcm);
    const int64_t t0_us = cm_clock_us();
    for (int attempt = 0; attempt <= l->o.max_retries && !l->got && !l->fatal; attempt++) {
        if (attempt > 0) {
            l->retransmits++;
            cs_ident_on_resend(&l->ident);
        }
        if (cablemgr_sensor_t_publish(l->lcm, CM_LCM_SENSOR_CHANNEL, &m) != 0) {
            snprintf(err, err_len, "seq %" PRIu32 ": cannot publish on %s channel %s", s->seq, l->url,
                     CM_LCM_SENSOR_CHANNEL);
            l->waiting = 0;
            return -1;
        }
        int64_t deadline = cm_clock_ms() + l->o.timeout_ms;
        for (int64_t left; !l->got && !l->fatal && (left = deadline - cm_clock_ms()) > 0;) {
            if (l->o.stop && *l->o.stop) {
                snprintf(err, err_len,
                         "seq %" PRIu32 ": stopped by signal %d while waiting for the controller", s->seq,
                         (int)*l->o.stop);
                l->waiting = 0;
                return -1;
            }
            fd_set fds;
            FD_ZERO(&fds);
            FD_SET(fd, &fds);
            struct timeval tv = {(time_t)(left / 1000), (suseconds_t)(left % 1000) * 1000};
            int r = select(fd + 1, &fds, NULL, NULL, &tv);
            if (r < 0 && errno != EINTR) {
                snprintf(err, err_len, "seq %" PRIu32 ": waiting on the LCM socket: %s", s->seq,
                         strerror(errno));
                l->waiting = 0;
                return -1;
            }
            if (r > 0 && lcm_handle(l->lcm) != 0) {
                snprintf(err, err_len, "seq %" PRIu32 ": lcm_handle failed", s->seq);
                l->waiting = 0;
                return -1;
            }
        }
    }
    l->waiting = 0;
    if (l->fatal) {
        snprintf(err, err_len, "%s", l->fatal_err);
        return -1;
    }
    if (!l->got) {
        /* A controller serving another run ignores this one: say so, it is
         * a second simulator on the bus, not a dead controller. */
        char held[200] = "";
        if (l->foreign_replies)
            snprintf(held, sizeof held,
                     "; the bus is held by another run: %" PRIu64 " replies to run %016" PRIx64
                     " heard (a second cablesim on this URL? stop it or use another --lcm-url)",
                     l->foreign_replies, l->foreign_run_id);
        snprintf(err, err_len,
                 "no command for seq %" PRIu32 " from the controller (cablemgr-node on %s, channel %s) "
                 "after %d tries %d ms apart%s%s%s",
                 s->seq, l->url, CM_LCM_COMMAND_CHANNEL, l->o.max_retries + 1, l->o.timeout_ms,
                 l->bad_replies ? "; rejected replies: " : "", l->bad_replies ? l->reject : "", held);
        return -1;
    }
    if (l->o.rtt_out)
        cm_rtt_record(&l->rtt, cm_clock_us() - t0_us);
    *cmd = l->cmd;
    cs_ident_apply(&l->ident, s, op, cmd);
    return 0;
}

static void lcm_publish_state(void *ctx, const cs_link_state_t *st)
{
    link_lcm_t *l = ctx;
    if (st->n_nodes < 0)
        return;
    if (st->n_nodes > l->cap_nodes) {
        for (int i = 0; i < 3; i++) {
            double *p = realloc(l->xyz[i], (size_t)st->n_nodes * sizeof(double));
            if (!p)
                return; /* a viewer's message is not worth failing the run */
            l->xyz[i] = p;
        }
        l->cap_nodes = st->n_nodes;
    }
    for (int j = 0; j < st->n_nodes; j++)
        for (int i = 0; i < 3; i++)
            l->xyz[i][j] = st->node_xyz_m[3 * j + i];
    cablemgr_state_t m = {
        .run_id = (int64_t)l->run_id,
        .seq = l->last_seq,
        .t_s = st->t_s,
        .n_nodes = st->n_nodes,
        .node_x_m = l->xyz[0],
        .node_y_m = l->xyz[1],
        .node_z_m = l->xyz[2],
        .lambda_n = {st->lambda_n[0], st->lambda_n[1], st->lambda_n[2]},
        .constraint_error_m = st->constraint_error_m,
        .lambda_iterations = st->lambda_iterations,
        .mode = st->mode,
        .status = (int32_t)st->status,
    };
#define CS_STATE_TO_MSG(name) m.name = st->name;
    CS_LINK_STATE_VALUES(CS_STATE_TO_MSG)
#undef CS_STATE_TO_MSG
    cablemgr_state_t_publish(l->lcm, CM_LCM_STATE_CHANNEL, &m);
}

static void lcm_close(void *ctx)
{
    link_lcm_t *l = ctx;
    if (!l->o.quiet && (l->retransmits || l->stale_replies || l->foreign_replies || l->watchdog_cmds ||
                        l->bad_replies || l->undecodable || l->ident.restarts))
        fprintf(stderr,
                "cablesim: LCM link: %" PRIu64 " retransmissions, %" PRIu64
                " stale/duplicate replies, %" PRIu64 " replies of other runs, %" PRIu64
                " watchdog commands, %" PRIu64 " rejected replies, %" PRIu64
                " undecodable datagrams, %" PRIu64 " controller restart(s), %" PRIu64
                " ticks on the safe command after them\n",
                l->retransmits, l->stale_replies, l->foreign_replies, l->watchdog_cmds, l->bad_replies,
                l->undecodable, l->ident.restarts, l->ident.held_ticks);
    if (l->o.rtt_out) {
        if (cm_rtt_write(&l->rtt, l->o.rtt_out) != 0)
            fprintf(stderr, "cablesim: %s: cannot write the round-trip times\n", l->o.rtt_out);
    }
    cm_rtt_free(&l->rtt);
    if (l->sub)
        cablemgr_command_t_unsubscribe(l->lcm, l->sub);
    lcm_destroy(l->lcm);
    for (int i = 0; i < 3; i++)
        free(l->xyz[i]);
    free((char *)l->o.rtt_out);
    free(l);
}

static uint64_t new_run_id(void)
{
    uint64_t id;
    if (getrandom(&id, sizeof id, 0) == (ssize_t)sizeof id)
        return id;
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    return ((uint64_t)ts.tv_sec << 32) ^ (uint64_t)ts.tv_nsec ^ ((uint64_t)getpid() << 16);
}

cs_link_t *cs_link_lcm_open(const cs_link_lcm_opts_t *o, char *err, size_t err_len)
{
    if (o->timeout_ms < 1 || o->timeout_ms > 60000) {
        snprintf(err, err_len, "LCM reply timeout %d ms: need 1..60000", o->timeout_ms);
        return NULL;
    }
    if (o->max_retries < 0 || o->max_retries > 60000) {
        snprintf(err, err_len, "LCM retries %d: need 0..60000", o->max_retries);
        return NULL;
    }
    link_lcm_t *l = calloc(1, sizeof *l);
    if (!l) {
        snprintf(err, err_len, "out of memory");
        return NULL;
    }
    l->o = *o;
    snprintf(l->url, sizeof l->url, "%s", cm_lcm_resolve_url(o->url));
    l->o.url = l->url;
    l->o.rtt_out = NULL;
    if (o->rtt_out && !(l->o.rtt_out = strdup(o->rtt_out))) {
        snprintf(err, err_len, "out of memory");
        free(l);
        return NULL;
    }
    l->lcm = cm_lcm_open_command(l->url, CM_LCM_COMMAND_CHANNEL, on_command, l, &l->sub, err, err_len);
    if (!l->lcm) {
        free((char *)l->o.rtt_out);
        free(l);
        return NULL;
    }
    l->run_id = new_run_id();
    cs_ident_init(&l->ident, o->params, o->params_source);
    l->ident.by_resends = 1;
    l->link.ctx = l;
    l->link.exchange = lcm_exchange;
    l->link.publish_state = lcm_publish_state;
    l->link.close = lcm_close;
    return &l->link;
}
