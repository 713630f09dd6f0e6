#include "cmhost/cm_lcm.h"
#include "cmhost/cm_fail.h"

#include <arpa/inet.h>
#include <errno.h>
#include <netinet/in.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <unistd.h>

#include "cablemgr/cablemgr.h"

const char *cm_lcm_resolve_url(const char *url)
{
    if (url && *url)
        return url;
    const char *env = getenv("LCM_DEFAULT_URL");
    return env && *env ? env : CM_LCM_FALLBACK_URL;
}

/* For udpm://ADDR:PORT?...: can a datagram to the group be routed? */
static int udpm_route_ok(const char *url, char *why, size_t why_len)
{
    const char *p = strstr(url, "://");
    if (strncmp(url, "udpm", 4) != 0 || !p)
        return 1; /* another provider: let LCM judge it */
    p += 3;
    char host[64];
    size_t n = strcspn(p, ":?");
    if (n == 0 || n >= sizeof host)
        return 1;
    memcpy(host, p, n);
    host[n] = 0;
    int port = p[n] == ':' ? atoi(p + n + 1) : 7667;
    struct sockaddr_in a = {.sin_family = AF_INET, .sin_port = htons((uint16_t)port)};
    if (inet_pton(AF_INET, host, &a.sin_addr) != 1)
        return 1;
    int fd = socket(AF_INET, SOCK_DGRAM, 0);
    if (fd < 0)
        return 1;
    int ok = connect(fd, (struct sockaddr *)&a, sizeof a) == 0;
    if (!ok)
        cm_fail(why, why_len, "%s", strerror(errno));
    close(fd);
    return ok;
}

lcm_t *cm_lcm_open(const char *url, char *err, size_t err_len)
{
    url = cm_lcm_resolve_url(url);
    char why[128];
    if (!udpm_route_ok(url, why, sizeof why)) {
        cm_fail(err, err_len,
                "cannot use LCM URL %s: no route to its multicast group (%s). Run inside "
                "tools/run/netns_run.sh, or add a route: ip route add 224.0.0.0/4 dev lo",
                url, why);
        return NULL;
    }
    lcm_t *lcm = lcm_create(url);
    if (!lcm)
        cm_fail(err, err_len,
                "cannot open LCM URL %s (bad URL, or no multicast route: run inside "
                "tools/run/netns_run.sh, or ip route add 224.0.0.0/4 dev lo)",
                url);
    return lcm;
}

/* cm_lcm_open_sensor / cm_lcm_open_command: one body for the generated
 * TYPE_subscribe and TYPE_subscription_set_queue_capacity of each type. */
#define OPEN_SUBSCRIBED(TYPE, NAME)                                                                          \
    lcm_t *NAME(const char *url, const char *channel, TYPE##_handler_t handler, void *ctx,                   \
                TYPE##_subscription_t **sub, char *err, size_t err_len)                                      \
    {                                                                                                        \
        url = cm_lcm_resolve_url(url);                                                                       \
        lcm_t *lcm = cm_lcm_open(url, err, err_len);                                                         \
        *sub = NULL;                                                                                         \
        if (!lcm)                                                                                            \
            return NULL;                                                                                     \
        *sub = TYPE##_subscribe(lcm, channel, handler, ctx);                                                 \
        if (!*sub) {                                                                                         \
            cm_fail(err, err_len, "cannot subscribe to %s on %s", channel, url);                             \
            lcm_destroy(lcm);                                                                                \
            return NULL;                                                                                     \
        }                                                                                                    \
        TYPE##_subscription_set_queue_capacity(*sub, CM_LCM_QUEUE_CAPACITY);                                 \
        return lcm;                                                                                          \
    }
OPEN_SUBSCRIBED(cablemgr_sensor_t, cm_lcm_open_sensor)
OPEN_SUBSCRIBED(cablemgr_command_t, cm_lcm_open_command)
#undef OPEN_SUBSCRIBED

/* The fields that cm_io.h and the LCM types share by name and LSB: the signal
 * table's rows (cm_signals.h), one list for both directions, so encoder and
 * decoder cannot drift apart. seq, op_seq, status and status_ext change width and are
 * range checked on their own. */
#define TO_MSG(k, f, ...) m->f = s->f;
#define FROM_MSG(k, f, ...) s->f = m->f;
#define OP_TO_MSG(k, f, ...) m->op.f = op->f;
#define OP_FROM_MSG(k, f, ...) op->f = m->op.f;
#define CMD_TO_MSG(k, f, ...) m->f = c->f;
#define CMD_FROM_MSG(k, f, ...) t.f = m->f;

int cm_lcm_decode_error_due(uint64_t *count)
{
    ++*count;
    return *count == 1 || *count % CM_LCM_DECODE_LOG_EVERY == 0;
}

void cm_lcm_sensor_to_msg(uint64_t run_id, uint32_t params_digest, const cm_sensor_t *s,
                          const cm_operator_t *op, cablemgr_sensor_t *m)
{
    memset(m, 0, sizeof *m);
    m->run_id = (int64_t)run_id;
    m->params_digest = params_digest;
    CM_SENSOR_SIGNALS(TO_MSG)
    /* The simulator ticks at the control period: tick k is at k periods. */
    m->sim_time_us = (int64_t)s->seq * CM_PERIOD_MS * 1000;
    CM_OPERATOR_SIGNALS(OP_TO_MSG)
}

static int u32_ok(int64_t v)
{
    return v >= 0 && v <= (int64_t)UINT32_MAX;
}

int cm_lcm_sensor_from_msg(const cablemgr_sensor_t *m, uint64_t *run_id, uint32_t *params_digest,
                           cm_sensor_t *s, cm_operator_t *op, char *err, size_t err_len)
{
    if (!u32_ok(m->seq) || !u32_ok(m->op.op_seq) || !u32_ok(m->params_digest)) {
        return cm_fail(err, err_len,
                       "sensor_t seq %lld / op_seq %lld / params_digest %lld outside 0..4294967295",
                       (long long)m->seq, (long long)m->op.op_seq, (long long)m->params_digest);
    }
    *params_digest = (uint32_t)m->params_digest;
    if (m->sim_time_us != m->seq * CM_PERIOD_MS * 1000) {
        return cm_fail(err, err_len, "sensor_t seq %lld: sim_time_us %lld is not seq * %d ms",
                       (long long)m->seq, (long long)m->sim_time_us, CM_PERIOD_MS);
    }
    *run_id = (uint64_t)m->run_id;
    /* Field values are the firmware's to judge (it rejects and reports);
     * here only what the cm_io types can hold is checked. */
    CM_SENSOR_SIGNALS(FROM_MSG)
    CM_OPERATOR_SIGNALS(OP_FROM_MSG)
    return 0;
}

void cm_lcm_command_to_msg(uint64_t run_id, int watchdog, const cm_can_ident_t *ident, const cm_command_t *c,
                           cablemgr_command_t *m)
{
    memset(m, 0, sizeof *m);
    m->run_id = (int64_t)run_id;
    m->instance_id = ident->instance_id;
    m->params_digest = ident->params_digest;
    m->watchdog = watchdog ? 1 : 0;
    CM_COMMAND_SIGNALS(CMD_TO_MSG)
}

int cm_lcm_command_from_msg(const cablemgr_command_t *m, uint64_t *run_id, int *watchdog,
                            cm_can_ident_t *ident, cm_command_t *c, char *err, size_t err_len)
{
    const char *field = NULL;
    cm_command_t t;
    if (!u32_ok(m->seq) || m->status < 0 || m->status > UINT16_MAX || m->status_ext < 0 ||
        m->status_ext > UINT16_MAX || m->watchdog > 1 || !u32_ok(m->instance_id) || m->instance_id == 0 ||
        !u32_ok(m->params_digest)) {
        snprintf(err, err_len,
                 "command_t seq %lld: seq, status %ld, watchdog %u, instance_id %lld or params_digest %lld "
                 "out of range",
                 (long long)m->seq, (long)m->status, m->watchdog, (long long)m->instance_id,
                 (long long)m->params_digest);
        return -1;
    }
    CM_COMMAND_SIGNALS(CMD_FROM_MSG)
    /* The LCM integers are wider than cm_command_t's fields: check before the
     * narrowing copy, with the ranges the CAN path uses. */
    if (cm_can_command_check(&t, &field) != 0) {
        snprintf(
            err, err_len,
            "command_t seq %lld: %s out of range (payout %ld um/s, vehicle %ld um/s, mode %u, scope goal "
            "%ld mm, tension goal %ld cN)",
            (long long)m->seq, field, (long)m->payout_rate_cmd_umps, (long)m->vehicle_speed_cmd_umps, m->mode,
            (long)m->scope_goal_mm, (long)m->tension_goal_cn);
        return -1;
    }
    *run_id = (uint64_t)m->run_id;
    *watchdog = m->watchdog;
    ident->instance_id = (uint32_t)m->instance_id;
    ident->params_digest = (uint32_t)m->params_digest;
    *c = t;
    return 0;
}
