/* Default parameters (the paper's, in SI) and their validation. */
#include "cablemgr/cablemgr.h"

/* 1 ft = 0.3048 m, 1 lbf = 4.448222 N. Paper values and their conversions:
 *   K_T  0.1 ft/s per lb        = 0.00685217599 (m/s)/N   -> 6852176 nm/s per N
 *   K_I  0.005 ft/s per lb s    = 3.42608800e-4 (m/s)/(N s) -> 342609 pm/s per N s
 *   L_s  1 ft/s                 = 0.3048 m/s
 *   winch limit 2.5 ft/s        = 0.762 m/s
 *   scope limiter 1.5 ft/s      = 0.4572 m/s
 *   K_V  0.01 1/s */
void cm_params_default(cm_params_t *p)
{
    if (!p)
        return;
    cm_params_t d = {0};
    d.kt_nmps_per_n = 6852176;
    d.ki_pmps_per_ns = 342609;
    d.int_limit_umps = 304800;
    d.rate_max_umps = 762000;
    d.kv_uhz = 10000;
    d.speed_limit_umps = 457200;
    /* Supervision defaults (the paper is silent): render at 2000 N (~450 lb,
     * 6.4x the 70 lb operating tension), released 200 N lower; scope kept in
     * 250..800 m (820..2625 ft, around the paper's 1000..2200 ft runs);
     * a payout-counter step above 150 mm in 100 ms (1.5 m/s, twice the winch's
     * top speed) is implausible; 5 periods (0.5 s) without a fresh tension
     * sample is stale, 5 good samples clear an invalid-tension fault. */
    d.render_cn = 200000;
    d.render_hyst_cn = 20000;
    d.scope_min_mm = 250000;
    d.scope_max_mm = 800000;
    d.scope_jump_max_mm = 150;
    d.stale_periods = 5;
    d.clear_periods = 5;

    /* Default goal table: the paper gives one operating point, 6 ft/s ->
     * L_c 1600 ft, T_c 70 lb. Spread linearly to 4 and 8 ft/s (200 ft and
     * 20 lb per 2 ft/s: a faster system needs more scope and tension for fin
     * authority and drag), flat in depth over 10..100 m. Speeds are rounded to
     * the 1 mm/s sensor LSB (6 ft/s = 1828.8 mm/s -> 1829). */
    cm_goal_table_t *g = &d.goal;
    g->n_speed = 3;
    g->n_depth = 2;
    g->n_lateral = 1;
    g->n_scope = 6;
    g->n_tension = 6;
    g->speed_mmps[0] = 1219; /* 4 ft/s */
    g->speed_mmps[1] = 1829; /* 6 ft/s */
    g->speed_mmps[2] = 2438; /* 8 ft/s */
    g->depth_cm[0] = 1000;   /* 10 m */
    g->depth_cm[1] = 10000;  /* 100 m */
    g->lateral_dm[0] = 0;
    const int32_t scope_row_mm[3] = {426720, 487680, 548640}; /* 1400, 1600, 1800 ft */
    const int32_t tension_row_cn[3] = {22241, 31138, 40034};  /* 50, 70, 90 lbf */
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 2; j++) {
            g->scope_mm[i * 2 + j] = scope_row_mm[i];
            g->tension_cn[i * 2 + j] = tension_row_cn[i];
        }
    }
    *p = d;
}

static int in_range(int32_t x, int32_t lo, int32_t hi)
{
    return x >= lo && x <= hi;
}

int cm_params_check(const cm_params_t *p)
{
    if (!p)
        return CM_E_NULL;
    if (!in_range(p->kt_nmps_per_n, 1, 1000000000))
        return CM_E_KT;
    if (!in_range(p->ki_pmps_per_ns, 0, 1000000000))
        return CM_E_KI;
    if (!in_range(p->rate_max_umps, 1, CM_RATE_MAX_UMPS))
        return CM_E_RATE_MAX;
    if (!in_range(p->int_limit_umps, 0, p->rate_max_umps))
        return CM_E_INT_LIMIT;
    if (!in_range(p->kv_uhz, 1, 1000000))
        return CM_E_KV;
    if (!in_range(p->speed_limit_umps, 1, CM_RATE_MAX_UMPS))
        return CM_E_SPEED_LIMIT;
    if (!in_range(p->render_cn, 1, CM_TENSION_MAX_CN))
        return CM_E_RENDER;
    if (!in_range(p->render_hyst_cn, 0, p->render_cn - 1))
        return CM_E_RENDER_HYST;
    if (!in_range(p->scope_max_mm, 1, CM_SCOPE_MAX_MM))
        return CM_E_SCOPE_MAX;
    if (!in_range(p->scope_min_mm, 0, p->scope_max_mm - 1))
        return CM_E_SCOPE_MIN;
    /* the winch at full speed must not look implausible: rate * period + 1 mm */
    int32_t travel_mm = (int32_t)(((int64_t)p->rate_max_umps * CM_PERIOD_MS + 999999) / 1000000);
    if (!in_range(p->scope_jump_max_mm, travel_mm + 1, CM_SCOPE_MAX_MM))
        return CM_E_SCOPE_JUMP;
    if (!in_range(p->stale_periods, 1, 1000))
        return CM_E_STALE;
    if (!in_range(p->clear_periods, 1, 1000))
        return CM_E_CLEAR;
    /* goals must sit strictly below the render release so the law can hold them */
    return cm_goal_check(&p->goal, p->scope_min_mm, p->scope_max_mm, p->render_cn - p->render_hyst_cn - 1);
}

const char *cm_strerror(int err)
{
    switch (err) {
    case CM_OK:
        return "ok";
    case CM_E_NULL:
        return "no parameters or controller";
    case CM_E_KT:
        return "kt_nmps_per_n out of range 1..1e9";
    case CM_E_KI:
        return "ki_pmps_per_ns out of range 0..1e9";
    case CM_E_INT_LIMIT:
        return "int_limit_umps out of range 0..rate_max_umps";
    case CM_E_RATE_MAX:
        return "rate_max_umps out of range 1..8388607";
    case CM_E_KV:
        return "kv_uhz out of range 1..1e6";
    case CM_E_SPEED_LIMIT:
        return "speed_limit_umps out of range 1..8388607";
    case CM_E_RENDER:
        return "render_cn out of range 1..16777215";
    case CM_E_RENDER_HYST:
        return "render_hyst_cn out of range 0..render_cn-1";
    case CM_E_SCOPE_MIN:
        return "scope_min_mm out of range 0..scope_max_mm-1";
    case CM_E_SCOPE_MAX:
        return "scope_max_mm out of range 1..8388607";
    case CM_E_SCOPE_JUMP:
        return "scope_jump_max_mm below one period of winch travel + 1 mm, or above 8388607";
    case CM_E_STALE:
        return "stale_periods out of range 1..1000";
    case CM_E_CLEAR:
        return "clear_periods out of range 1..1000";
    case CM_E_GOAL_DIMS:
        return "goal table axis length out of range or grid larger than 36 points";
    case CM_E_GOAL_COUNT:
        return "goal table value count differs from the grid size";
    case CM_E_GOAL_SPEED:
        return "goal table speed axis not strictly increasing or out of -32768..32767 mm/s";
    case CM_E_GOAL_DEPTH:
        return "goal table depth axis not strictly increasing or out of 0..65535 cm";
    case CM_E_GOAL_LATERAL:
        return "goal table lateral axis not strictly increasing or out of -32768..32767 dm";
    case CM_E_GOAL_SCOPE:
        return "goal table scope value outside scope_min..scope_max";
    case CM_E_GOAL_TENSION:
        return "goal table tension value not in 1..(render - hysteresis - 1)";
    default:
        return "unknown error";
    }
}
