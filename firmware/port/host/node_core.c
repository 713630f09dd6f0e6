#include "node_core.h"
#include "cmhost/cm_fail.h"

#include <inttypes.h>
#include <stdarg.h>
#include <string.h>
#include <sys/random.h>
#include <time.h>
#include <unistd.h>

#include "cablemgr/cm_digest.h"

/* The node's log: one line "cablemgr-node: MESSAGE" (formatted as printf
 * does, no newline in fmt) into nc->log, flushed at once; nothing when the
 * node has no log. For what the node does (runs, restarts, stale streams);
 * an error a caller must act on goes into its err buffer (cm_fail) instead. */
static void logf_line(const node_core_t *nc, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void logf_line(const node_core_t *nc, const char *fmt, ...)
{
    if (!nc->log)
        return;
    va_list ap;
    va_start(ap, fmt);
    fputs("cablemgr-node: ", nc->log);
    vfprintf(nc->log, fmt, ap);
    fputc('\n', nc->log);
    va_end(ap);
    /* The log is how an operator (and the tests) learn of a stale stream. */
    fflush(nc->log);
}

int node_core_init(node_core_t *nc, const cm_params_t *p, int64_t stale_ms, FILE *log, char *err,
                   size_t err_len)
{
    memset(nc, 0, sizeof *nc);
    nc->params = *p;
    nc->stale_ms = stale_ms;
    nc->log = log;
    if (cm_init(&nc->ctrl, &nc->params) < 0) {
        return cm_fail(err, err_len, "the controller parameters are invalid (cm_init refused them)");
    }
    nc->params_digest = cm_params_digest(&nc->params);
    nc->params_source = "built-in defaults";
    while (nc->instance_id == 0) {
        uint32_t id;
        if (getrandom(&id, sizeof id, 0) != (ssize_t)sizeof id) {
            struct timespec ts;
            clock_gettime(CLOCK_REALTIME, &ts);
            id = (uint32_t)ts.tv_nsec ^ ((uint32_t)getpid() << 12) ^ (uint32_t)ts.tv_sec;
        }
        nc->instance_id = id;
    }
    return 0;
}

static void log_param(void *ctx, const char *name, unsigned index, int32_t value)
{
    FILE *f = ctx;
    if (index == CM_PARAMS_SCALAR)
        fprintf(f, "cablemgr-node:   %s = %" PRId32 "\n", name, value);
    else
        fprintf(f, "cablemgr-node:   %s[%u] = %" PRId32 "\n", name, index, value);
}

void node_core_log_params(const node_core_t *nc, FILE *f)
{
    cm_params_visit(&nc->params, log_param, f);
    fflush(f);
}

enum node_verdict node_core_on_sensor(node_core_t *nc, uint64_t run_id, const cm_sensor_t *s,
                                      const cm_operator_t *op, uint32_t sim_digest, int64_t now_ms,
                                      cm_command_t *out)
{
    if (sim_digest != nc->params_digest && nc->n.digest_mismatches++ == 0 && nc->log) {
        logf_line(nc,
                  "parameter digest %08" PRIx32 " of the simulator differs from this node's %08" PRIx32
                  " (%s); the simulator stops the run. This node's parameters:",
                  sim_digest, nc->params_digest, nc->params_source);
        node_core_log_params(nc, nc->log);
    }
    if (nc->exclusive_runs && nc->have_run && run_id != nc->run_id &&
        now_ms - nc->last_sample_ms < nc->stale_ms) {
        if (nc->n.foreign++ == 0 || run_id != nc->last_foreign_run)
            logf_line(nc,
                      "ignoring run %016" PRIx64 ": run %016" PRIx64 " is live (last sample %" PRId64
                      " ms ago)",
                      run_id, nc->run_id, now_ms - nc->last_sample_ms);
        nc->last_foreign_run = run_id;
        return NODE_DROP_FOREIGN;
    }
    if (!nc->have_run || run_id != nc->run_id) {
        if (nc->have_run) {
            logf_line(nc, "new run %016" PRIx64 " (previous %016" PRIx64 "): controller re-initialized",
                      run_id, nc->run_id);
            cm_init(&nc->ctrl, &nc->params); /* accepted once already */
        } else {
            logf_line(nc, "run %016" PRIx64 ": first sample, seq %" PRIu32, run_id, s->seq);
        }
        nc->have_run = 1;
        nc->run_id = run_id;
        nc->n.runs++;
        nc->stale = 0;
    } else if (s->seq == nc->last_sensor.seq) {
        nc->n.cached_replies++;
        nc->last_sample_ms = now_ms;
        *out = nc->last_reply;
        return NODE_REPLY_CACHED;
    } else if (s->seq < nc->last_sensor.seq) {
        nc->n.dropped_old++;
        return NODE_DROP_OLD;
    } else if (s->seq - nc->last_sensor.seq > NODE_SEQ_WINDOW && now_ms - nc->last_sample_ms < nc->stale_ms) {
        if (nc->n.dropped_future++ == 0)
            logf_line(nc,
                      "dropping seq %" PRIu32 ": more than %u ahead of the live run's seq %" PRIu32
                      " (counted; taken only once the run has been silent for %" PRId64 " ms)",
                      s->seq, NODE_SEQ_WINDOW, nc->last_sensor.seq, nc->stale_ms);
        return NODE_DROP_FUTURE;
    } else if (s->seq != nc->last_sensor.seq + 1) {
        nc->n.skipped_seqs += s->seq - nc->last_sensor.seq - 1;
    }
    if (nc->stale) {
        /* The simulator owns time: while it was silent its clock stood still,
         * so the run goes on from the controller state of its last sample.
         * The watchdog's steps protected the winch in wall time only. */
        nc->ctrl = nc->saved_ctrl;
        logf_line(nc,
                  "sensor samples resumed at seq %" PRIu32 " after %" PRIu64
                  " stale periods; controller state of seq %" PRIu32 " restored",
                  s->seq, nc->stale_periods, nc->last_sensor.seq);
        nc->stale = 0;
    }
    cm_step(&nc->ctrl, s, op, out);
    nc->n.steps++;
    nc->last_sensor = *s;
    nc->last_op = *op;
    nc->last_reply = *out;
    nc->last_sample_ms = now_ms;
    return NODE_REPLY_NEW;
}

int64_t node_core_next_deadline_ms(const node_core_t *nc)
{
    if (!nc->have_run || nc->stale_ms <= 0)
        return INT64_MAX;
    return nc->stale ? nc->next_watchdog_ms : nc->last_sample_ms + nc->stale_ms;
}

int node_core_poll(node_core_t *nc, int64_t now_ms, cm_command_t *out)
{
    if (now_ms < node_core_next_deadline_ms(nc))
        return 0;
    if (!nc->stale) {
        nc->stale = 1;
        nc->stale_periods = 0;
        nc->n.stale_episodes++;
        nc->next_watchdog_ms = now_ms;
        nc->saved_ctrl = nc->ctrl;
        logf_line(nc,
                  "stale sensors: no sample for %" PRId64 " ms after seq %" PRIu32
                  "; stepping every %d ms with tension_fresh=0",
                  now_ms - nc->last_sample_ms, nc->last_sensor.seq, CM_PERIOD_MS);
    }
    cm_sensor_t s = nc->last_sensor;
    s.tension_fresh = 0;
    s.sheave_tension_fresh = 0;
    cm_step(&nc->ctrl, &s, &nc->last_op, out);
    nc->n.watchdog_steps++;
    nc->stale_periods++;
    const cm_command_t *prev = nc->stale_periods > 1 ? &nc->last_watchdog_cmd : &nc->last_reply;
    if (out->mode != prev->mode || out->status != prev->status ||
        (out->payout_rate_cmd_umps == 0) != (prev->payout_rate_cmd_umps == 0))
        logf_line(nc,
                  "stale period %" PRIu64 ": mode %u status 0x%04x payout_rate_cmd_umps %" PRId32
                  " vehicle_speed_cmd_umps %" PRId32 "%s",
                  nc->stale_periods, out->mode, out->status, out->payout_rate_cmd_umps,
                  out->vehicle_speed_cmd_umps, out->payout_rate_cmd_umps == 0 ? " (winch held)" : "");
    nc->last_watchdog_cmd = *out;
    /* Fixed cadence from the first stale step, not from whenever poll ran. */
    nc->next_watchdog_ms += CM_PERIOD_MS;
    if (nc->next_watchdog_ms <= now_ms)
        nc->next_watchdog_ms = now_ms + CM_PERIOD_MS;
    return 1;
}

void node_core_report(const node_core_t *nc, FILE *f)
{
    fprintf(f,
            "cablemgr-node: runs %" PRIu64 ", steps %" PRIu64 ", cached replies %" PRIu64
            ", dropped out-of-order %" PRIu64 ", skipped seqs %" PRIu64 ", stale episodes %" PRIu64
            ", watchdog steps %" PRIu64 ", samples of other runs ignored %" PRIu64
            ", beyond the seq window %" PRIu64 ", parameter digest mismatches %" PRIu64
            "; instance %08" PRIx32 "\n",
            nc->n.runs, nc->n.steps, nc->n.cached_replies, nc->n.dropped_old, nc->n.skipped_seqs,
            nc->n.stale_episodes, nc->n.watchdog_steps, nc->n.foreign, nc->n.dropped_future,
            nc->n.digest_mismatches, nc->instance_id);
    fflush(f);
}
