/* Controller parameters (the model): immutable after cm_init. Every field is
 * an integer with its LSB in the name; the SI value is LSB * field. Ranges are
 * the ones cm_init accepts (anything else is rejected with the error code in
 * brackets). The goal table is held by value (fixed maximum size) so that a
 * cm_params_t is self-contained: no pointers, no storage owned elsewhere. */
#ifndef CABLEMGR_CM_PARAMS_H
#define CABLEMGR_CM_PARAMS_H

#include <stdint.h>

/* Goal table capacity: each axis holds up to CM_GOAL_MAX_AXIS points and the
 * whole grid up to CM_GOAL_MAX_POINTS, which keeps cm_params_t at 440 bytes
 * (the M0+ RAM budget is 1 KiB for the whole image). */
#define CM_GOAL_MAX_AXIS 8
#define CM_GOAL_MAX_LATERAL 4
#define CM_GOAL_MAX_POINTS 36

/* Goal states (L_c, T_c) over operating points. Grid values are row-major with
 * speed the slowest index, then depth, then lateral offset:
 *   idx = (i_speed * n_depth + i_depth) * n_lateral + i_lateral.
 * n_lateral = 1 makes the table independent of the lateral offset. Axes use the
 * sensor LSBs of cm_io.h so lookups need no conversion. */
typedef struct {
    uint8_t n_speed;                      /* 1..CM_GOAL_MAX_AXIS */
    uint8_t n_depth;                      /* 1..CM_GOAL_MAX_AXIS */
    uint8_t n_lateral;                    /* 1..CM_GOAL_MAX_LATERAL */
    uint8_t n_scope;                      /* values given, must be the grid size */
    uint8_t n_tension;                    /* values given, must be the grid size */
    int32_t speed_mmps[CM_GOAL_MAX_AXIS]; /* ship speed, LSB 1 mm/s, -32768..32767, strictly increasing */
    int32_t depth_cm[CM_GOAL_MAX_AXIS];   /* vehicle depth, LSB 0.01 m, 0..65535, strictly increasing */
    int32_t
        lateral_dm[CM_GOAL_MAX_LATERAL];  /* lateral offset, LSB 0.1 m, -32768..32767, strictly increasing */
    int32_t scope_mm[CM_GOAL_MAX_POINTS]; /* L_c, LSB 1 mm, scope_min_mm..scope_max_mm */
    int32_t tension_cn[CM_GOAL_MAX_POINTS]; /* T_c, LSB 0.01 N, 1..render_cn - render_hyst_cn - 1 */
} cm_goal_table_t;

typedef struct {
    /* Tension loop: payout = K_T (T - T_c) + I, dI/dt = K_I (T - T_c), |I| <= L_s */
    int32_t kt_nmps_per_n;  /* K_T, LSB 1e-9 (m/s)/N, 1..1e9                 [CM_E_KT] */
    int32_t ki_pmps_per_ns; /* K_I, LSB 1e-12 (m/s)/(N s), 0..1e9            [CM_E_KI] */
    int32_t int_limit_umps; /* L_s, LSB 1e-6 m/s, 0..rate_max_umps            [CM_E_INT_LIMIT] */
    int32_t rate_max_umps;  /* max winch rate, LSB 1e-6 m/s, 1..8388607       [CM_E_RATE_MAX] */
    /* Scope loop: vehicle speed = ship speed + limit(K_V (L_c - L), +-limit) */
    int32_t kv_uhz;           /* K_V, LSB 1e-6 1/s, 1..1e6                      [CM_E_KV] */
    int32_t speed_limit_umps; /* scope limiter, LSB 1e-6 m/s, 1..8388607        [CM_E_SPEED_LIMIT] */
    /* Supervision */
    int32_t render_cn;         /* auto render threshold, LSB 0.01 N, 1..16777215 [CM_E_RENDER] */
    int32_t render_hyst_cn;    /* render release hysteresis, 0..render_cn-1      [CM_E_RENDER_HYST] */
    int32_t scope_min_mm;      /* below: no reel-in, LSB 1 mm, 0..scope_max_mm-1 [CM_E_SCOPE_MIN] */
    int32_t scope_max_mm;      /* above: no payout, LSB 1 mm, ..8388607          [CM_E_SCOPE_MAX] */
    int32_t scope_jump_max_mm; /* largest plausible scope change in one period,
                                  rate_max_umps * period + 1 mm .. 8388607      [CM_E_SCOPE_JUMP] */
    uint16_t stale_periods;    /* periods without a fresh tension -> stale, 1..1000 [CM_E_STALE] */
    uint16_t clear_periods;    /* good samples that clear TENSION_INVALID, 1..1000 [CM_E_CLEAR] */
    cm_goal_table_t goal;      /*                                   [CM_E_GOAL_*] */
} cm_params_t;

/* cm_init / cm_params_check results: 0 ok, < 0 names the offending parameter. */
enum cm_err {
    CM_OK = 0,
    CM_E_NULL = -1,
    CM_E_KT = -2,
    CM_E_KI = -3,
    CM_E_INT_LIMIT = -4,
    CM_E_RATE_MAX = -5,
    CM_E_KV = -6,
    CM_E_SPEED_LIMIT = -7,
    CM_E_RENDER = -8,
    CM_E_RENDER_HYST = -9,
    CM_E_SCOPE_MIN = -10,
    CM_E_SCOPE_MAX = -11,
    CM_E_SCOPE_JUMP = -12,
    CM_E_STALE = -13,
    CM_E_CLEAR = -14,
    CM_E_GOAL_DIMS = -15,    /* an axis length out of range, or the grid too large */
    CM_E_GOAL_COUNT = -16,   /* scope or tension value count != grid size */
    CM_E_GOAL_SPEED = -17,   /* speed axis not strictly increasing or out of range */
    CM_E_GOAL_DEPTH = -18,   /* depth axis not strictly increasing or out of range */
    CM_E_GOAL_LATERAL = -19, /* lateral axis not strictly increasing or out of range */
    CM_E_GOAL_SCOPE = -20,   /* a scope value outside scope_min_mm..scope_max_mm */
    CM_E_GOAL_TENSION = -21, /* a tension value <= 0 or not below the render release */
};

#endif
