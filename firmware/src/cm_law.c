/* The cable management law (paper Section III-B, Fig. 3) in fixed point. */
#include "cablemgr/cablemgr.h"
#include "cablemgr/cm_fixed.h"
#include "cablemgr/cm_law.h"

/* The tension error arrives in 1e-4 N (the goal's fine LSB, cm_goal.h):
 * kt [1e-9 (m/s)/N] * e [1e-4 N] = 1e-13 m/s; /1e5 -> 1e-8 m/s.
 * |kt e| <= 1e9 * 3.4e9 fits int64. */
int32_t cm_law_p_e8(const cm_params_t *p, int32_t e_100un)
{
    return cm_div_round32(cm_mul64(p->kt_nmps_per_n, e_100un), 100000);
}

/* ki [1e-12 (m/s)/(N s)] * e [1e-4 N] * dt [s] = ki e dt_ms 1e-19 m/s, i.e.
 * ki e (dt_ms / 100) in 1e-17 m/s; 1e9 of them make one integrator LSB. The
 * quotient goes to I, the remainder is kept, so the sum of all steps is
 * exact (no drift over a long run). |ki e| <= 2e9 * 3.4e9 fits int64. */
typedef char cm_period_is_a_multiple_of_100ms[(CM_PERIOD_MS % 100 == 0 && CM_PERIOD_MS <= 200) ? 1 : -1];
#define REM_PER_LSB 1000000000
void cm_law_integrate(const cm_params_t *p, int32_t *integ_e8, int32_t *rem, int32_t e_100un)
{
    int64_t acc = cm_add64(cm_mul64(cm_mul64(p->ki_pmps_per_ns, e_100un), CM_PERIOD_MS / 100), *rem);
    int64_t q = cm_div_trunc64(acc, REM_PER_LSB);
    int32_t r = (int32_t)(acc - q * REM_PER_LSB);
    int32_t lim = cm_sat32((int64_t)p->int_limit_umps * 100);
    int64_t i = (int64_t)*integ_e8 + q;
    if (i >= lim) {
        i = lim;
        r = r > 0 ? 0 : r; /* at the limit only a remainder pointing inward survives */
    } else if (i <= -lim) {
        i = -lim;
        r = r < 0 ? 0 : r;
    }
    *integ_e8 = (int32_t)i;
    *rem = r;
}

int32_t cm_law_pi_umps(const cm_params_t *p, int32_t integ_e8, int32_t e_100un)
{
    int64_t sum_e8 = (int64_t)cm_law_p_e8(p, e_100un) + integ_e8;
    return cm_div_round32(sum_e8, 100);
}

int32_t cm_law_limit(int32_t x, int32_t lim, uint8_t *held)
{
    int32_t y = cm_clamp32(x, -lim, lim);
    *held = (uint8_t)(y != x);
    return y;
}

/* kv [1e-6 1/s] * dL [1e-5 m] = 1e-11 m/s; /1e5 -> 1e-6 m/s. */
int32_t cm_law_vehicle_umps(const cm_params_t *p, int32_t ship_mmps, int32_t scope_goal_10um,
                            int32_t scope_mm, uint8_t *limited, uint8_t *saturated)
{
    int32_t err_10um = cm_sat32((int64_t)scope_goal_10um - (int64_t)scope_mm * 100);
    int32_t corr = cm_div_round32(cm_mul64(p->kv_uhz, err_10um), 100000);
    corr = cm_law_limit(corr, p->speed_limit_umps, limited);
    int64_t v = (int64_t)ship_mmps * 1000 + corr;
    int32_t out = cm_sat32(v);
    out = cm_clamp32(out, CM_VEHICLE_SPEED_MIN_UMPS, CM_VEHICLE_SPEED_MAX_UMPS);
    *saturated = (uint8_t)(out != v);
    return out;
}
