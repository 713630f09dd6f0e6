/* Default parameters (the paper's, in SI) and their validation. */
#include "cablemgr/cablemgr.h"

/* The values and their derivation are in cm_params.h (CM_PARAMS_DEFAULT). */
void cm_params_default(cm_params_t *p)
{
    if (p)
        *p = (cm_params_t)CM_PARAMS_DEFAULT;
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
    if (!in_range(p->ki_pmps_per_ns, 0, 2000000000))
        return CM_E_KI;
    if (!in_range(p->rate_max_umps, 1, CM_PAYOUT_RATE_MAX_UMPS))
        return CM_E_RATE_MAX;
    if (!in_range(p->int_limit_umps, 0, p->rate_max_umps))
        return CM_E_INT_LIMIT;
    if (!in_range(p->kv_uhz, 1, 1000000))
        return CM_E_KV;
    if (!in_range(p->speed_limit_umps, 1, CM_VEHICLE_SPEED_MAX_UMPS))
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
        return "ki_pmps_per_ns out of range 0..2e9";
    case CM_E_INT_LIMIT:
        return "int_limit_umps out of range 0..rate_max_umps";
    case CM_E_RATE_MAX:
        return "rate_max_umps out of range 1.." CM_SIG_MAX_STR(CM_SIG_PAYOUT_RATE_CMD_UMPS);
    case CM_E_KV:
        return "kv_uhz out of range 1..1e6";
    case CM_E_SPEED_LIMIT:
        return "speed_limit_umps out of range 1.." CM_SIG_MAX_STR(CM_SIG_VEHICLE_SPEED_CMD_UMPS);
    case CM_E_RENDER:
        return "render_cn out of range 1.." CM_SIG_MAX_STR(CM_SIG_TENSION_CN);
    case CM_E_RENDER_HYST:
        return "render_hyst_cn out of range 0..render_cn-1";
    case CM_E_SCOPE_MIN:
        return "scope_min_mm out of range 0..scope_max_mm-1";
    case CM_E_SCOPE_MAX:
        return "scope_max_mm out of range 1.." CM_SIG_MAX_STR(CM_SIG_SCOPE_MM);
    case CM_E_SCOPE_JUMP:
        return "scope_jump_max_mm below one period of winch travel + 1 mm, or above " CM_SIG_MAX_STR(
            CM_SIG_SCOPE_MM);
    case CM_E_STALE:
        return "stale_periods out of range 1..1000";
    case CM_E_CLEAR:
        return "clear_periods out of range 1..1000";
    case CM_E_GOAL_DIMS:
        return "goal table axis length out of range or grid larger than 36 points";
    case CM_E_GOAL_COUNT:
        return "goal table value count differs from the grid size";
    case CM_E_GOAL_SPEED:
        return "goal table speed axis not strictly increasing or out of " CM_SIG_RANGE_STR(
            CM_SIG_SHIP_SPEED_MMPS) " mm/s";
    case CM_E_GOAL_DEPTH:
        return "goal table depth axis not strictly increasing or out of " CM_SIG_RANGE_STR(
            CM_SIG_VEHICLE_DEPTH_CM) " cm";
    case CM_E_GOAL_LATERAL:
        return "goal table lateral axis not strictly increasing or out of " CM_SIG_RANGE_STR(
            CM_SIG_LATERAL_OFFSET_DM) " dm";
    case CM_E_GOAL_SCOPE:
        return "goal table scope value outside scope_min..scope_max";
    case CM_E_GOAL_TENSION:
        return "goal table tension value not in 1..(render - hysteresis - 1)";
    default:
        return "unknown error";
    }
}
