/* Default parameters (the paper's, in SI) and their validation, both
 * expanded from the parameter table (CM_PARAMS, cm_params.h). */
#include "cablemgr/cablemgr.h"
#include "cablemgr/cm_fixed.h"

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

/* One period of winch travel at rate_umps, rounded up to whole mm: the
 * payout-counter step the winch at full speed makes (cm_div_trunc64: the
 * core's one 64-bit division, cm_fixed.h). */
static int32_t travel_mm(int32_t rate_umps)
{
    return (int32_t)cm_div_trunc64((int64_t)rate_umps * CM_PERIOD_MS + 999999, 1000000);
}

/* The rules of the table's rule column: x the row's value, v the value of
 * its on column. */
#define RULE_ANY(x, v) 1
#define RULE_AT_MOST(x, v) ((x) <= (v))
#define RULE_BELOW(x, v) ((x) < (v))
#define RULE_ABOVE_TRAVEL(x, v) ((x) > travel_mm(v))

/* check_FIELD(p): CM_OK if the row's value is within min..max and its rule,
 * else the row's error. */
#define CHECK_FN(f, t, d, k, n, den, u, lo, hi, rule, on, e, doc)                                            \
    static int check_##f(const cm_params_t *p)                                                               \
    {                                                                                                        \
        return in_range(p->f, lo, hi) && RULE_##rule(p->f, p->on) ? CM_OK : e;                               \
    }
CM_PARAMS(CHECK_FN)
#undef CHECK_FN

int cm_params_check(const cm_params_t *p)
{
    if (!p)
        return CM_E_NULL;
    int e;
    /* rows in order; a row whose rule reads a parameter that is itself out
     * of range names that one (check_on is the row itself under ANY) */
#define CHECK_ROW(f, t, d, k, n, den, u, lo, hi, rule, on, err, doc)                                         \
    if ((e = check_##f(p)) != CM_OK)                                                                         \
        return check_##on(p) != CM_OK ? check_##on(p) : e;
    CM_PARAMS(CHECK_ROW)
#undef CHECK_ROW
    /* goals must sit strictly below the render release so the law can hold them */
    return cm_goal_check(&p->goal, p->scope_min_mm, p->scope_max_mm, p->render_cn - p->render_hyst_cn - 1);
}

/* A row's message, by its rule: "kt_nmps_per_n out of range 1..1000000000". */
#define STR_(x) #x
#define STR(x) STR_(x)
#define MSG_ANY(f, lo, hi, on) #f " out of range " STR(lo) ".." STR(hi)
#define MSG_AT_MOST(f, lo, hi, on) #f " out of range " STR(lo) ".." #on
#define MSG_BELOW(f, lo, hi, on) #f " out of range " STR(lo) ".." #on "-1"
#define MSG_ABOVE_TRAVEL(f, lo, hi, on) #f " below one period of winch travel + 1 mm, or above " STR(hi)

const char *cm_strerror(int err)
{
    switch (err) {
    case CM_OK:
        return "ok";
    case CM_E_NULL:
        return "no parameters or controller";
#define MSG_ROW(f, t, d, k, n, den, u, lo, hi, rule, on, e, doc)                                             \
    case e:                                                                                                  \
        return MSG_##rule(f, lo, hi, on);
        CM_PARAMS(MSG_ROW)
#undef MSG_ROW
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
