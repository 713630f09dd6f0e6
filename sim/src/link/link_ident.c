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

/* The canonical items of a parameter set, for a key-by-key comparison. */
#define MAX_ITEMS 160
typedef struct {
    const char *name[MAX_ITEMS];
    unsigned index[MAX_ITEMS];
    int32_t value[MAX_ITEMS];
    unsigned n;
} items_t;

static void collect(void *ctx, const char *name, unsigned index, int32_t value)
{
    items_t *it = ctx;
    if (it->n < MAX_ITEMS) {
        it->name[it->n] = name;
        it->index[it->n] = index;
        it->value[it->n] = value;
        it->n++;
    }
}

static int find(const items_t *it, const char *name, unsigned index)
{
    for (unsigned i = 0; i < it->n; i++)
        if (it->index[i] == index && strcmp(it->name[i], name) == 0)
            return (int)i;
    return -1;
}

/* Appends "name[i] sim_value/node_value" of every differing key to out. */
static void diff_keys(const items_t *sim, const items_t *node, char *out, size_t out_len)
{
    size_t len = strlen(out);
    for (int pass = 0; pass < 2; pass++) {
        const items_t *a = pass ? node : sim, *b = pass ? sim : node;
        for (unsigned i = 0; i < a->n && len + 1 < out_len; i++) {
            int j = find(b, a->name[i], a->index[i]);
            if (j >= 0 && (pass || b->value[j] == a->value[i]))
                continue; /* same, or reported in the first pass */
            char key[64];
            if (a->index[i] == CM_PARAMS_SCALAR)
                snprintf(key, sizeof key, "%s", a->name[i]);
            else
                snprintf(key, sizeof key, "%s[%u]", a->name[i], a->index[i]);
            char sv[16] = "-", nv[16] = "-";
            snprintf(pass ? nv : sv, 16, "%" PRId32, a->value[i]);
            if (j >= 0)
                snprintf(pass ? sv : nv, 16, "%" PRId32, b->value[j]);
            int w = snprintf(out + len, out_len - len, " %s %s/%s", key, sv, nv);
            if (w < 0 || (size_t)w >= out_len - len) {
                out[len] = 0;
                return;
            }
            len += (size_t)w;
        }
    }
}

int cs_ident_on_reply(cs_ident_t *id, const cm_can_ident_t *ident, const cm_sensor_t *s, int64_t now_ms,
                      int64_t live_ms, char *err, size_t err_len)
{
    if (id->check_digest && ident->params_digest != id->digest) {
        fprintf(stderr, "cablesim: the simulator's controller parameters (%s):\n", id->source);
        cm_params_visit(id->params, list_param, NULL);
        cm_params_t dflt;
        cm_params_default(&dflt);
        if (ident->params_digest == cm_params_digest(&dflt)) {
            /* the node runs the built-in defaults: both sides are known */
            static items_t sim_items, node_items;
            sim_items.n = node_items.n = 0;
            cm_params_visit(id->params, collect, &sim_items);
            cm_params_visit(&dflt, collect, &node_items);
            int w = snprintf(
                err, err_len,
                "controller parameters differ at seq %" PRIu32 ": cablesim runs %s (digest %08" PRIx32
                "), cablemgr-node instance %08" PRIx32 " runs its built-in defaults (digest %08" PRIx32
                "; was it started without --scenario %s?); keys that differ (cablesim/node):",
                s->seq, id->source, id->digest, ident->instance_id, ident->params_digest, id->source);
            if (w > 0 && (size_t)w < err_len)
                diff_keys(&sim_items, &node_items, err, err_len);
        } else {
            snprintf(err, err_len,
                     "controller parameters differ at seq %" PRIu32 ": cablesim runs %s (digest %08" PRIx32
                     "), cablemgr-node instance %08" PRIx32 " runs other ones (digest %08" PRIx32
                     "; its log lists them key by key, as cablesim did above). Start cablemgr-node with "
                     "--scenario %s",
                     s->seq, id->source, id->digest, ident->instance_id, ident->params_digest, id->source);
        }
        return -1;
    }
    return cs_ident_on_instance(id, ident->instance_id, s, now_ms, live_ms, err, err_len);
}

void cs_ident_on_resend(cs_ident_t *id)
{
    id->resends_since++;
}

int cs_ident_on_instance(cs_ident_t *id, uint32_t instance_id, const cm_sensor_t *s, int64_t now_ms,
                         int64_t live_ms, char *err, size_t err_len)
{
    const cm_can_ident_t one = {instance_id, 0};
    const cm_can_ident_t *ident = &one;
    if (id->bound == 0 || ident->instance_id == id->bound) {
        id->bound = ident->instance_id;
        id->bound_last_ms = now_ms;
        id->resends_since = 0;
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
    if (id->by_resends ? id->resends_since == 0 : now_ms - id->bound_last_ms < live_ms) {
        snprintf(err, err_len,
                 "two controllers at seq %" PRIu32 " (t = %.1f s): instance %08" PRIx32
                 " answers while instance %08" PRIx32 " is live (its last reply %" PRId64
                 " ms ago); stopping",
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
    id->resends_since = 0;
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

int cs_ident_encode_tick(const cs_ident_t *id, cm_can_tx_t *tx, const cm_sensor_t *s, const cm_operator_t *op,
                         cm_can_frame_t f[CM_CAN_SIM_FRAMES], char *err, size_t err_len)
{
    if (cm_can_encode_sim(tx, s, op, id->digest, f) == 0)
        return 0;
    snprintf(err, err_len,
             "seq %u: a sensor or operator value is outside its CAN signal's range "
             "(tension %d cN, scope %d mm, ship %d mm/s, depth %d cm, lateral %d dm, mode %u)",
             (unsigned)s->seq, (int)s->tension_cn, (int)s->scope_mm, (int)s->ship_speed_mmps,
             (int)s->vehicle_depth_cm, (int)s->lateral_offset_dm, op->mode_request);
    return -1;
}
