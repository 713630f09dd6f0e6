/* The cable management law (paper Section III-B, Fig. 3) in fixed point. */
#include "cablemgr/cablemgr.h"
#include "cablemgr/cm_fixed.h"
#include "cablemgr/cm_law.h"

int32_t cm_div_round32(int64_t n, int64_t d)
{
    return cm_sat32(cm_div_round64(n, d));
}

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

/* n / d rounded half up, n >= 0, d > 0, in unsigned 64 bits: the turn
 * feed-forward's bounds (below) need no saturation, so none is paid for. */
static uint64_t udiv_round(uint64_t n, uint64_t d)
{
    return (n + d / 2) / d;
}

/* 1 - cos(phi) = 2 sin^2(phi / 2) in Q15 (0..65536), phi in 0.01 deg
 * (|phi| <= 180 deg), with Bhaskara's sine, sin t = 4 t (180 - t) /
 * (40500 - t (180 - t)) for t in degrees in [0, 180] (within 0.0017):
 * integer only, no table. */
static uint32_t one_minus_cos_q15(int32_t bend_cdeg)
{
    uint32_t t = (uint32_t)cm_abs32(bend_cdeg) / 2; /* phi / 2, 0..9000 cdeg */
    uint32_t q = t * (18000u - t);                  /* <= 8.1e7 cdeg^2 */
    uint32_t sin_q15 = (uint32_t)udiv_round((uint64_t)q * 4 * 32768, 405000000u - q); /* <= 32768 */
    return (sin_q15 * sin_q15) >> 14;                                                 /* 2 sin^2, <= 2^16 */
}

/* c' [1e-6 m/s] = V [1e-3 m/s] 1000 (1 - cos phi) [2^-15] (b - a) / s
 *              = V (1 - cos phi) |b - a| 125 / (4096 s), the sign of b - a:
 * V (1 - cos phi) <= 32767 * 2^16 < 2^31, times |b - a| <= s < 2^23 and 125
 * stays below 2^61; c' <= 2000 V <= 6.6e7, times g <= 2000 below 2^37. */
int32_t cm_law_turn_ff_umps(const cm_params_t *p, int32_t ship_mmps, int32_t bend_cdeg,
                            int32_t scope_goal_10um, int32_t *x_mm)
{
    int32_t s_mm = cm_div_round32(scope_goal_10um, 100);
    if (s_mm < 1 || bend_cdeg < CM_SIG_MIN(CM_SIG_VEHICLE_BEND_CDEG) ||
        bend_cdeg > CM_SIG_MAX(CM_SIG_VEHICLE_BEND_CDEG) || cm_abs32(bend_cdeg) < CM_TURN_BEND_MIN_CDEG) {
        *x_mm = -s_mm; /* no bend: the next one starts with the vehicle at its corner */
        return 0;
    }
    /* a falls and b grows at the ship's speed: b - a by 2 V T per period */
    uint32_t v_mmps = (uint32_t)cm_abs32(ship_mmps);
    if (v_mmps > (uint32_t)CM_SIG_MAX(CM_SIG_SHIP_SPEED_MMPS))
        v_mmps = (uint32_t)CM_SIG_MAX(CM_SIG_SHIP_SPEED_MMPS);
    *x_mm = cm_clamp32(cm_add32(*x_mm, (int32_t)udiv_round((uint64_t)v_mmps * 2 * CM_PERIOD_MS, 1000)), -s_mm,
                       s_mm);
    uint32_t x_mag = (uint32_t)cm_abs32(*x_mm);
    uint64_t cdot_umps =
        udiv_round((uint64_t)(v_mmps * one_minus_cos_q15(bend_cdeg)) * x_mag * 125, (uint64_t)s_mm * 4096);
    int32_t ff = (int32_t)udiv_round(cdot_umps * p->turn_ff_permille, 1000);
    ff = cm_clamp32(ff, 0, p->rate_max_umps);
    return *x_mm < 0 ? -ff : ff;
}

/* The turn mode (firmware/README.md "Turns"): while the formation bends, the
 * winch holds the scope and the vehicle the tension. Its gains are powers of
 * two, so that it needs no division (an M0+ has none; the core's 64-bit one
 * costs an inlined call per use and the flash is at its budget). */

/* x / 2^k rounded half away from zero, on the magnitude (>> of a negative
 * value is implementation-defined in C); |x| < 2^31 - 2^(k-1). */
static int32_t shr_round(int32_t x, unsigned k)
{
    uint32_t m = ((x < 0 ? 0u - (uint32_t)x : (uint32_t)x) + (1u << (k - 1))) >> k;
    return x < 0 ? -(int32_t)m : (int32_t)m;
}

/* K_L = 0.05 /s: 1e-5 m * 0.05 /s = 0.5e-6 m/s, the error halved. Both
 * L_c (1e-5 m) and L * 100 are below 2^23 * 100 < 2^30, so their
 * difference fits an int32. */
int32_t cm_law_turn_winch_umps(const cm_params_t *p, int32_t scope_goal_10um, int32_t scope_mm, uint8_t *held)
{
    return cm_law_limit(shr_round(scope_goal_10um - scope_mm * 100, 1), p->rate_max_umps, held);
}

/* e [1e-4 N] is held to +-2^24 (+-1677.7 N, 6x the 70 lb goal), so that
 * e * CM_PERIOD_MS < 2^31:
 *   K_TV e = e / 8 [1e-6 m/s]           K_TV = 1.25e-3 (m/s)/N
 *   K_TI e T = e T_ms / 4096 [1e-6 m/s]  K_TI = 2.44e-3 (m/s)/(N s)
 * I and the term stay within [-|V| * 1000, margin * 1000], |V| <= 32767
 * mm/s: every sum is below 2^26. */
int32_t cm_law_turn_term_umps(const cm_params_t *p, int32_t ship_mmps, int32_t slack_100un, int32_t *i_umps,
                              uint8_t *limited)
{
    int32_t lo = (ship_mmps < 0 ? ship_mmps : -ship_mmps) * 1000, hi = (int32_t)p->turn_margin_mmps * 1000;
    int32_t e = cm_clamp32(slack_100un, -(1 << 24), 1 << 24);
    *i_umps = cm_clamp32(*i_umps + shr_round(e * CM_PERIOD_MS, 12), lo, hi);
    int32_t x = *i_umps + shr_round(e, 3);
    int32_t term = cm_clamp32(x, lo, hi);
    *limited = (uint8_t)(term != x);
    return term;
}
