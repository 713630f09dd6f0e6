/* Controller parameters (the model): immutable after cm_init. Every field is
 * an integer with its LSB in the name; the SI value is LSB * field. Ranges are
 * the ones cm_init accepts (anything else is rejected with the error code in
 * brackets); "its signal's range", "tension max" etc. are the signal table's
 * (cm_signals.h). The goal table is held by value (fixed maximum size) so that a
 * cm_params_t is self-contained: no pointers, no storage owned elsewhere. */
#ifndef CABLEMGR_CM_PARAMS_H
#define CABLEMGR_CM_PARAMS_H

#include <stdint.h>

/* Goal table capacity: each axis holds up to CM_GOAL_MAX_AXIS points and the
 * whole grid up to CM_GOAL_MAX_POINTS: cm_params_t is 424 bytes (a target
 * keeps it in flash, see CM_PARAMS_DEFAULT). */
#define CM_GOAL_MAX_AXIS 8
#define CM_GOAL_MAX_LATERAL 4
#define CM_GOAL_MAX_POINTS 36

/* Goal states (L_c, T_c) over operating points. Grid values are row-major with
 * speed the slowest index, then depth, then lateral offset:
 *   idx = (i_speed * n_depth + i_depth) * n_lateral + i_lateral.
 * n_lateral = 1 makes the table independent of the lateral offset. Axes use the
 * sensor LSBs of cm_io.h so lookups need no conversion. */
typedef struct {
    uint8_t n_speed;   /* 1..CM_GOAL_MAX_AXIS */
    uint8_t n_depth;   /* 1..CM_GOAL_MAX_AXIS */
    uint8_t n_lateral; /* 1..CM_GOAL_MAX_LATERAL */
    uint8_t n_scope;   /* values given, must be the grid size */
    uint8_t n_tension; /* values given, must be the grid size */
    int32_t
        speed_mmps[CM_GOAL_MAX_AXIS]; /* ship speed, LSB 1 mm/s, its signal's range, strictly increasing */
    int32_t
        depth_cm[CM_GOAL_MAX_AXIS]; /* vehicle depth, LSB 0.01 m, its signal's range, strictly increasing */
    int32_t lateral_dm[CM_GOAL_MAX_LATERAL]; /* lateral offset, LSB 0.1 m, its signal's range, increasing */
    int32_t scope_mm[CM_GOAL_MAX_POINTS];    /* L_c, LSB 1 mm, scope_min_mm..scope_max_mm */
    int32_t tension_cn[CM_GOAL_MAX_POINTS];  /* T_c, LSB 0.01 N, 1..render_cn - render_hyst_cn - 1 */
} cm_goal_table_t;

typedef struct {
    /* Tension loop: payout = K_T (T - T_c) + I, dI/dt = K_I (T - T_c), |I| <= L_s */
    int32_t kt_nmps_per_n;  /* K_T, LSB 1e-9 (m/s)/N, 1..1e9                 [CM_E_KT] */
    int32_t ki_pmps_per_ns; /* K_I, LSB 1e-12 (m/s)/(N s), 0..2e9            [CM_E_KI] */
    int32_t int_limit_umps; /* L_s, LSB 1e-6 m/s, 0..rate_max_umps            [CM_E_INT_LIMIT] */
    int32_t rate_max_umps;  /* max winch rate, LSB 1e-6 m/s, 1..payout max  [CM_E_RATE_MAX] */
    /* Scope loop: vehicle speed = ship speed + limit(K_V (L_c - L), +-limit) */
    int32_t kv_uhz;           /* K_V, LSB 1e-6 1/s, 1..1e6                      [CM_E_KV] */
    int32_t speed_limit_umps; /* scope limiter, LSB 1e-6 m/s, 1..vehicle max  [CM_E_SPEED_LIMIT] */
    /* Supervision */
    int32_t render_cn;         /* auto render threshold, LSB 0.01 N, 1..tension max [CM_E_RENDER] */
    int32_t render_hyst_cn;    /* render release hysteresis, 0..render_cn-1      [CM_E_RENDER_HYST] */
    int32_t scope_min_mm;      /* below: no reel-in, LSB 1 mm, 0..scope_max_mm-1 [CM_E_SCOPE_MIN] */
    int32_t scope_max_mm;      /* above: no payout, LSB 1 mm, ..scope max        [CM_E_SCOPE_MAX] */
    int32_t scope_jump_max_mm; /* largest plausible scope change in one period,
                                  rate_max_umps * period + 1 mm .. scope max    [CM_E_SCOPE_JUMP] */
    uint16_t stale_periods;    /* periods without a fresh tension -> stale, 1..1000 [CM_E_STALE] */
    uint16_t clear_periods;    /* good samples that clear TENSION_INVALID, 1..1000 [CM_E_CLEAR] */
    cm_goal_table_t goal;      /*                                   [CM_E_GOAL_*] */
} cm_params_t;

/* The defaults, as a constant initializer so that a target can keep its
 * parameters in flash (static const cm_params_t p = CM_PARAMS_DEFAULT;).
 * 1 ft = 0.3048 m, 1 lbf = 4.448222 N. The paper's values, converted:
 *   K_T  0.1 ft/s per lb       = 0.00685217599 (m/s)/N     -> 6852176 nm/s per N
 *   K_I  0.005 ft/s per lb s   = 3.42608800e-4 (m/s)/(N s) -> 342608800 pm/s per N s
 *   L_s  1 ft/s = 0.3048 m/s; winch limit 2.5 ft/s = 0.762 m/s;
 *   scope limiter 1.5 ft/s = 0.4572 m/s; K_V 0.01 1/s.
 * Supervision (the paper is silent): render at 2000 N (~450 lbf, 6.4x the
 * 70 lbf operating tension), released 200 N lower; scope kept in 250..800 m
 * (820..2625 ft, around the paper's 1000..2200 ft runs); a payout-counter
 * step above 150 mm in one period (1.5 m/s, twice the winch's top speed) is
 * implausible; 5 periods (0.5 s) without a fresh tension sample is stale;
 * 5 good samples clear an invalid-tension fault.
 * Goal table: generated from the simulator's steady tow of the default model
 * (sim/PARAMETERS.md) by
 *   cablesim envelope sim/scenarios/deploy.ini --out DIR --tension-cap 311.38
 * (DIR/goal_table.ini, values in the firmware's LSBs): ship speed 2..8 ft/s in
 * 1 ft/s steps (mm/s), vehicle depth 10, 25, 50, 75, 90 m; scope 1600 ft
 * everywhere; tension the paper's 70 lbf (31138 cN) wherever the vehicle holds
 * it with 13 % of its thrust in reserve (the paper's operating point) and the
 * cable leaves the tow point at least 5 deg below the horizontal, else the
 * largest tension that does: less near the surface (a taut shallow cable runs
 * forward under the hull) and at 7-8 ft/s (hull drag takes the thrust).
 * Every entry is a feasible steady tow (tests/sim_app/test_goal_table.c checks
 * them with the same solver); 8 ft/s at 100 m is not, so the depth axis ends
 * at 90 m. */
#define CM_PARAMS_DEFAULT                                                                                    \
    {                                                                                                        \
        .kt_nmps_per_n = 6852176, .ki_pmps_per_ns = 342608800, .int_limit_umps = 304800,                     \
        .rate_max_umps = 762000, .kv_uhz = 10000, .speed_limit_umps = 457200, .render_cn = 200000,           \
        .render_hyst_cn = 20000, .scope_min_mm = 250000, .scope_max_mm = 800000, .scope_jump_max_mm = 150,   \
        .stale_periods = 5, .clear_periods = 5,                                                              \
        .goal = {                                                                                            \
            .n_speed = 7,                                                                                    \
            .n_depth = 5,                                                                                    \
            .n_lateral = 1,                                                                                  \
            .n_scope = 35,                                                                                   \
            .n_tension = 35,                                                                                 \
            .speed_mmps = {610, 914, 1219, 1524, 1829, 2134, 2438},                                          \
            .depth_cm = {1000, 2500, 5000, 7500, 9000},                                                      \
            .lateral_dm = {0},                                                                               \
            .scope_mm = {487680, 487680, 487680, 487680, 487680, 487680, 487680, 487680, 487680,             \
                         487680, 487680, 487680, 487680, 487680, 487680, 487680, 487680, 487680,             \
                         487680, 487680, 487680, 487680, 487680, 487680, 487680, 487680, 487680,             \
                         487680, 487680, 487680, 487680, 487680, 487680, 487680, 487680},                    \
            .tension_cn =                                                                                    \
                {13433, 25706, 31138, 31138, 31138, 14750, 29224, 31138, 31138, 31138, 16523, 31138,         \
                 31138, 31138, 31138, 18628, 31138, 31138, 31138, 31138, 21024, 31138, 31138, 31138,         \
                 31138, 23795, 27069, 27072, 27074, 27076, 22337, 22333, 22331, 22330, 22335},               \
        },                                                                                                   \
    }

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
