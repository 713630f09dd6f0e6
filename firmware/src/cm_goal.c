/* Goal-state table: validation and clamped multilinear interpolation. */
#include "cablemgr/cablemgr.h"
#include "cablemgr/cm_fixed.h"

static int axis_ok(const int32_t *ax, unsigned n, int32_t lo, int32_t hi)
{
    for (unsigned i = 0; i < n; i++) {
        if (ax[i] < lo || ax[i] > hi)
            return 0;
        if (i > 0 && ax[i] <= ax[i - 1])
            return 0;
    }
    return 1;
}

int cm_goal_check(const cm_goal_table_t *t, int32_t scope_min_mm, int32_t scope_max_mm,
                  int32_t tension_max_cn)
{
    if (!t)
        return CM_E_NULL;
    unsigned ns = t->n_speed, nd = t->n_depth, nl = t->n_lateral;
    if (ns < 1 || ns > CM_GOAL_MAX_AXIS || nd < 1 || nd > CM_GOAL_MAX_AXIS || nl < 1 ||
        nl > CM_GOAL_MAX_LATERAL || ns * nd * nl > CM_GOAL_MAX_POINTS)
        return CM_E_GOAL_DIMS;
    unsigned n = ns * nd * nl;
    if (t->n_scope != n || t->n_tension != n)
        return CM_E_GOAL_COUNT;
    if (!axis_ok(t->speed_mmps, ns, CM_SHIP_SPEED_MIN_MMPS, CM_SHIP_SPEED_MAX_MMPS))
        return CM_E_GOAL_SPEED;
    if (!axis_ok(t->depth_cm, nd, CM_DEPTH_MIN_CM, CM_DEPTH_MAX_CM))
        return CM_E_GOAL_DEPTH;
    if (!axis_ok(t->lateral_dm, nl, CM_LATERAL_MIN_DM, CM_LATERAL_MAX_DM))
        return CM_E_GOAL_LATERAL;
    for (unsigned i = 0; i < n; i++) {
        if (t->scope_mm[i] < scope_min_mm || t->scope_mm[i] > scope_max_mm)
            return CM_E_GOAL_SCOPE;
        if (t->tension_cn[i] < 1 || t->tension_cn[i] > tension_max_cn)
            return CM_E_GOAL_TENSION;
    }
    return CM_OK;
}

/* One axis: the bracketing indices i0 <= i1, the weights w0 = ax[i1] - x and
 * w1 = x - ax[i0] (both >= 0) and their sum den > 0. A point outside the axis
 * is clamped to its end (w1 = 0). */
typedef struct {
    uint8_t i0, i1, clamped;
    int32_t w0, w1, den; /* at most the span of the axis' sensor range */
} bracket_t;

/* The bounds bilinear() and lookup() rely on, from the signal table's ranges
 * (cm_signals.h): a table value times the speed and depth spans, times the
 * 100 of the two extra digits, and an interpolated value times the lateral
 * span, stay in int64. A range widened beyond them fails to compile here
 * instead of overflowing. */
#define SPAN(lo, hi) ((int64_t)(hi) - (lo))
typedef char cm_goal_products_fit_int64
    [((int64_t)(CM_TENSION_MAX_CN > CM_SCOPE_MAX_MM ? CM_TENSION_MAX_CN : CM_SCOPE_MAX_MM) *
              SPAN(CM_SHIP_SPEED_MIN_MMPS, CM_SHIP_SPEED_MAX_MMPS) * SPAN(CM_DEPTH_MIN_CM, CM_DEPTH_MAX_CM) <=
          INT64_MAX / 100 &&
      (int64_t)INT32_MAX * SPAN(CM_LATERAL_MIN_DM, CM_LATERAL_MAX_DM) <= INT64_MAX / 2)
         ? 1
         : -1];

static bracket_t bracket(const int32_t *ax, unsigned n, int32_t x)
{
    bracket_t b = {0, 0, 0, 1, 0, 1};
    if (x < ax[0]) {
        b.clamped = 1;
        return b;
    }
    if (x > ax[n - 1]) {
        b.i0 = b.i1 = (uint8_t)(n - 1);
        b.clamped = 1;
        return b;
    }
    if (n == 1)
        return b;
    unsigned i = 0;
    while (i + 2 < n && x > ax[i + 1])
        i++;
    b.i0 = (uint8_t)i;
    b.i1 = (uint8_t)(i + 1);
    b.w0 = ax[i + 1] - x;
    b.w1 = x - ax[i];
    b.den = ax[i + 1] - ax[i];
    return b;
}

/* Bilinear in (speed, depth) on lateral slice l, in 1/100 of the value's LSB
 * (one rounding, half up). num >= 0 (table values and weights are) and
 * num * 100 < 2^63 (cm_goal_products_fit_int64), so one unsigned division
 * rounds it, here rather than in cm_div_round64: this is the image's deepest
 * call chain, and a frame less in it keeps the M0+ stack's margin. */
static int32_t bilinear(const cm_goal_table_t *t, const int32_t *v, const bracket_t *bs, const bracket_t *bd,
                        unsigned l)
{
    unsigned nd = t->n_depth, nl = t->n_lateral;
#define V(i, j) ((int64_t)v[((i)*nd + (j)) * nl + l])
    int64_t num = (V(bs->i0, bd->i0) * bs->w0 + V(bs->i1, bd->i0) * bs->w1) * bd->w0 +
                  (V(bs->i0, bd->i1) * bs->w0 + V(bs->i1, bd->i1) * bs->w1) * bd->w1;
#undef V
    uint64_t x = (uint64_t)num * 100, den = (uint64_t)bs->den * (uint64_t)bd->den;
    uint64_t q = x / den, r = x % den;
    return cm_sat32((int64_t)(q + (r >= den - r)));
}

static int32_t lookup(const cm_goal_table_t *t, const int32_t *v, const bracket_t *bs, const bracket_t *bd,
                      const bracket_t *bl)
{
    int64_t a = bilinear(t, v, bs, bd, bl->i0);
    if (bl->i1 == bl->i0)
        return (int32_t)a;
    int64_t b = bilinear(t, v, bs, bd, bl->i1);
    return cm_div_round32(a * bl->w0 + b * bl->w1, bl->den);
}

cm_goal_t cm_goal_lookup(const cm_goal_table_t *t, int32_t speed_mmps, int32_t depth_cm, int32_t lateral_dm)
{
    bracket_t bs = bracket(t->speed_mmps, t->n_speed, speed_mmps);
    bracket_t bd = bracket(t->depth_cm, t->n_depth, depth_cm);
    bracket_t bl = bracket(t->lateral_dm, t->n_lateral, lateral_dm);
    cm_goal_t g;
    g.scope_10um = lookup(t, t->scope_mm, &bs, &bd, &bl);
    g.tension_100un = lookup(t, t->tension_cn, &bs, &bd, &bl);
    g.scope_mm = cm_div_round32(g.scope_10um, 100);
    g.tension_cn = cm_div_round32(g.tension_100un, 100);
    g.clamped = (uint8_t)(bs.clamped | bd.clamped | bl.clamped);
    return g;
}
