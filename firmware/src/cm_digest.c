/* The canonical listing of cm_params_t and its CRC-32 (see cm_digest.h). */
#include "cablemgr/cm_digest.h"

uint32_t cm_crc32(uint32_t crc, const uint8_t *bytes, uint32_t len)
{
    uint32_t i;
    unsigned b;
    crc = ~crc;
    for (i = 0; i < len; i++) {
        crc ^= bytes[i];
        for (b = 0; b < 8u; b++) {
            crc = (crc & 1u) ? (crc >> 1) ^ 0xEDB88320u : crc >> 1;
        }
    }
    return ~crc;
}

static void visit_array(const char *name, const int32_t *v, unsigned n, unsigned cap, cm_params_visit_fn fn,
                        void *ctx, unsigned *count)
{
    unsigned i;
    if (n > cap) {
        n = cap;
    }
    for (i = 0; i < n; i++) {
        fn(ctx, name, i, v[i]);
        (*count)++;
    }
}

unsigned cm_params_visit(const cm_params_t *p, cm_params_visit_fn fn, void *ctx)
{
    const cm_goal_table_t *g = &p->goal;
    unsigned count = 0;
#define SCALAR(name, expr)                                                                                   \
    do {                                                                                                     \
        fn(ctx, name, CM_PARAMS_SCALAR, (int32_t)(expr));                                                    \
        count++;                                                                                             \
    } while (0)
#define ROW(f, t, d, k, n, den, u, lo, hi, r, on, e, doc) SCALAR(#f, p->f);
    CM_PARAMS(ROW) /* the table's rows, in its order */
#undef ROW
    SCALAR("goal.n_speed", g->n_speed);
    SCALAR("goal.n_depth", g->n_depth);
    SCALAR("goal.n_lateral", g->n_lateral);
    SCALAR("goal.n_scope", g->n_scope);
    SCALAR("goal.n_tension", g->n_tension);
#undef SCALAR
    visit_array("goal.speed_mmps", g->speed_mmps, g->n_speed, CM_GOAL_MAX_AXIS, fn, ctx, &count);
    visit_array("goal.depth_cm", g->depth_cm, g->n_depth, CM_GOAL_MAX_AXIS, fn, ctx, &count);
    visit_array("goal.lateral_dm", g->lateral_dm, g->n_lateral, CM_GOAL_MAX_LATERAL, fn, ctx, &count);
    visit_array("goal.scope_mm", g->scope_mm, g->n_scope, CM_GOAL_MAX_POINTS, fn, ctx, &count);
    visit_array("goal.tension_cn", g->tension_cn, g->n_tension, CM_GOAL_MAX_POINTS, fn, ctx, &count);
    return count;
}

static void crc_item(void *ctx, const char *name, unsigned index, int32_t value)
{
    uint32_t *crc = ctx;
    uint32_t u = (uint32_t)value;
    uint8_t le[4];
    (void)name;
    (void)index;
    le[0] = (uint8_t)(u & 0xFFu);
    le[1] = (uint8_t)((u >> 8) & 0xFFu);
    le[2] = (uint8_t)((u >> 16) & 0xFFu);
    le[3] = (uint8_t)((u >> 24) & 0xFFu);
    *crc = cm_crc32(*crc, le, 4u);
}

uint32_t cm_params_digest(const cm_params_t *p)
{
    uint32_t crc = 0;
    cm_params_visit(p, crc_item, &crc);
    return crc;
}
