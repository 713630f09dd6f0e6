/* Controller identity and parameter digest on the simulator's side (see
 * cablesim/link_ident.h). */
#include "cablesim/link_ident.h"

#include <inttypes.h>
#include <stdio.h>
#include <string.h>

#include "cablemgr/cablemgr.h"
#include "cablemgr/cm_digest.h"

void cs_ident_init(cs_ident_t *id, const cm_params_t *params, const char *source)
{
    memset(id, 0, sizeof *id);
    id->params = params;
    id->check_digest = params != NULL;
    id->digest = params ? cm_params_digest(params) : 0;
    snprintf(id->source, sizeof id->source, "%s", source && *source ? source : "the scenario");
}

static double tick_s(const cm_sensor_t *s)
{
    return (double)s->seq * CM_PERIOD_MS / 1000.0;
}

static void list_param(void *ctx, const char *name, unsigned index, int32_t value)
{
    (void)ctx;
    if (index == CM_PARAMS_SCALAR)
        fprintf(stderr, "cablesim:   %s = %" PRId32 "\n", name, value);
    else
        fprintf(stderr, "cablesim:   %s[%u] = %" PRId32 "\n", name, index, value);
}

int cs_ident_on_reply(cs_ident_t *id, const cm_can_ident_t *ident, const cm_sensor_t *s, int64_t now_ms,
                      int64_t live_ms, char *err, size_t err_len)
{
    if (id->check_digest && ident->params_digest != id->digest) {
        fprintf(stderr, "cablesim: the simulator's controller parameters (%s):\n", id->source);
        cm_params_visit(id->params, list_param, NULL);
        snprintf(err, err_len,
                 "controller parameters differ at seq %" PRIu32 ": cablesim runs %s (digest %08" PRIx32
                 "), cablemgr-node instance %08" PRIx32 " runs other ones (digest %08" PRIx32
                 "; its parameters are in its log). Start cablemgr-node with --scenario %s",
                 s->seq, id->source, id->digest, ident->instance_id, ident->params_digest, id->source);
        return -1;
    }
    if (id->bound == 0) {
        id->bound = ident->instance_id;
        id->bound_last_ms = now_ms;
        return 0;
    }
    if (ident->instance_id == id->bound) {
        id->bound_last_ms = now_ms;
        return 0;
    }
    for (unsigned i = 0; i < id->n_retired; i++) {
        if (id->retired[i] == ident->instance_id) {
            snprintf(err, err_len,
                     "two controllers at seq %" PRIu32 " (t = %.1f s): instance %08" PRIx32
                     " answers again after instance %08" PRIx32 " took over; stopping",
                     s->seq, tick_s(s), ident->instance_id, id->bound);
            return -1;
        }
    }
    if (now_ms - id->bound_last_ms < live_ms) {
        snprintf(err, err_len,
                 "two controllers at seq %" PRIu32 " (t = %.1f s): instance %08" PRIx32
                 " answers while instance %08" PRIx32 " is live (its last reply %" PRId64 " ms ago); stopping",
                 s->seq, tick_s(s), ident->instance_id, id->bound, now_ms - id->bound_last_ms);
        return -1;
    }
    if (id->n_retired < CS_IDENT_RETIRED_MAX)
        id->retired[id->n_retired++] = id->bound;
    fprintf(stderr,
            "cablesim: controller restarted at t = %.1f s (seq %" PRIu32 "): instance %08" PRIx32
            " silent for %" PRId64 " ms, instance %08" PRIx32
            " answers; the safe command applies until a new AUTO command re-arms it\n",
            tick_s(s), s->seq, id->bound, now_ms - id->bound_last_ms, ident->instance_id);
    id->bound = ident->instance_id;
    id->bound_last_ms = now_ms;
    id->hold = 1;
    id->hold_op_seq = 0xFFFFFFFFu; /* set from the first tick's operator command in cs_ident_apply */
    id->restarts++;
    return 0;
}

void cs_ident_apply(cs_ident_t *id, const cm_sensor_t *s, const cm_operator_t *op, cm_command_t *cmd)
{
    if (!id->hold)
        return;
    if (id->hold_op_seq == 0xFFFFFFFFu) {
        id->hold_op_seq = op->op_seq; /* the command in force at the restart does not re-arm */
    } else if (op->op_seq != id->hold_op_seq && op->mode_request == CM_MODE_AUTO) {
        fprintf(stderr,
                "cablesim: controller %08" PRIx32 " re-armed at t = %.1f s (seq %" PRIu32
                ") by AUTO command %" PRIu32 " after %" PRIu64 " ticks on the safe command\n",
                id->bound, tick_s(s), s->seq, op->op_seq, id->held_ticks);
        id->hold = 0;
        return;
    }
    id->held_ticks++;
    cm_safe_command(s, cmd);
}
