/* Controller parameters (the model): immutable after cm_init. Every scalar
 * parameter is one row of the table below (CM_PARAMS), in the style of the
 * signal table (cm_signals.h); everything else expands from it: the struct's
 * fields and their defaults (cm_params_t, CM_PARAMS_DEFAULT), the checks and
 * messages of cm_params_check / cm_strerror (cm_params.c), the [controller]
 * keys of the host configuration (cmhost/cm_config.h), the canonical listing
 * and digest both ends of a link compare (cm_digest.h), the PIL link's
 * comparison with the image's defaults; `tools/docs/doc_tables.py params` prints
 * it for the docs (which name its keys, never copy it: make test fails on a
 * doc naming a key that is not here). The goal table is held by value (fixed maximum size) so that a
 * cm_params_t is self-contained: no pointers, no storage owned elsewhere.
 *
 * Adding a parameter takes its row here (with its error code in enum cm_err
 * and its default) and its use (cm_ctrl.c, cm_law.c, ...). Rows are in
 * declaration order, which is the digest's order: a new row goes last, or
 * every digest pinned by a test moves.
 *
 * Columns of a row (one #define per row, all on one line so it reads as a
 * table):
 *   field    the cm_params_t field (its name carries the LSB)
 *   type     int32_t or uint16_t
 *   default  in LSB (CM_PARAMS_DEFAULT; their derivation is below the table)
 *   key      its [controller] key in the INI configuration: SI, the unit in
 *            the name, rounded to the nearest LSB
 *   lsb      the LSB as a rational num, den (in unit), as in cm_signals.h; an
 *            LSB of 1/1 with no unit is a count: its key takes whole numbers
 *   unit     the SI unit of lsb
 *   min max  the range in LSB; a signal's bound is CM_SIG_MIN_LIT/MAX_LIT of
 *            its row. In SI the key takes [min, max] (min 1: (0, max], any
 *            value that does not round to 0)
 *   rule     a bound on another parameter, checked once the whole set is
 *            known (cm_params_check; the INI key checks min..max alone):
 *              ANY           none
 *              AT_MOST       value <= on
 *              BELOW         value < on
 *              ABOVE_TRAVEL  value > one period of winch travel at rate on
 *                            (rounded up, mm)
 *   on       the parameter the rule reads (the row's own field for ANY). When
 *            a value breaks its rule and on is itself out of its range, the
 *            error names on: the cause, not the symptom
 *   error    the enum cm_err code cm_params_check returns for this row
 *   doc      one line for the docs (no '|': it becomes a Markdown table cell)
 * Row names: CM_PAR_<FIELD>. */
#ifndef CABLEMGR_CM_PARAMS_H
#define CABLEMGR_CM_PARAMS_H

#include <stdint.h>

#include "cablemgr/cm_signals.h"

/* clang-format off */
/*      row                    field              type      default    key                     lsb                unit         min  max                                                rule          on                 error             doc */
#define CM_PAR_KT              kt_nmps_per_n,     int32_t,  6852176,   "kt_mps_per_n",         1, 1000000000,     "(m/s)/N",   1,   1000000000,                                        ANY,          kt_nmps_per_n,     CM_E_KT,          "K_T, the tension loop's gain: payout = K_T (T - T_c) + I"
#define CM_PAR_KI              ki_pmps_per_ns,    int32_t,  342608800, "ki_mps_per_ns",        1, 1000000000000,  "(m/s)/(N s)", 0,  2000000000,                                        ANY,          ki_pmps_per_ns,    CM_E_KI,          "K_I, the tension loop's integral gain: dI/dt = K_I (T - T_c)"
#define CM_PAR_INT_LIMIT       int_limit_umps,    int32_t,  304800,    "integrator_limit_mps", 1, 1000000,        "m/s",       0,   CM_SIG_MAX_LIT(CM_SIG_PAYOUT_RATE_CMD_UMPS),       AT_MOST,      rate_max_umps,     CM_E_INT_LIMIT,   "L_s, the integrator's limit: I stays within +-L_s"
#define CM_PAR_RATE_MAX        rate_max_umps,     int32_t,  762000,    "rate_max_mps",         1, 1000000,        "m/s",       1,   CM_SIG_MAX_LIT(CM_SIG_PAYOUT_RATE_CMD_UMPS),       ANY,          rate_max_umps,     CM_E_RATE_MAX,    "the winch's rate limit"
#define CM_PAR_KV              kv_uhz,            int32_t,  10000,     "kv_per_s",             1, 1000000,        "1/s",       1,   1000000,                                           ANY,          kv_uhz,            CM_E_KV,          "K_V, the scope loop's gain: vehicle speed = ship speed + limit(K_V (L_c - L))"
#define CM_PAR_SPEED_LIMIT     speed_limit_umps,  int32_t,  457200,    "speed_limit_mps",      1, 1000000,        "m/s",       1,   CM_SIG_MAX_LIT(CM_SIG_VEHICLE_SPEED_CMD_UMPS),     ANY,          speed_limit_umps,  CM_E_SPEED_LIMIT, "the scope loop's limiter on the vehicle speed correction"
#define CM_PAR_RENDER          render_cn,         int32_t,  200000,    "render_n",             1, 100,            "N",         1,   CM_SIG_MAX_LIT(CM_SIG_TENSION_CN),                 ANY,          render_cn,         CM_E_RENDER,      "automatic render: above this tension the winch pays out"
#define CM_PAR_RENDER_HYST     render_hyst_cn,    int32_t,  20000,     "render_hysteresis_n",  1, 100,            "N",         0,   CM_SIG_MAX_LIT(CM_SIG_TENSION_CN),                 BELOW,        render_cn,         CM_E_RENDER_HYST, "render releases this far below render_cn"
#define CM_PAR_SCOPE_MIN       scope_min_mm,      int32_t,  250000,    "scope_min_m",          1, 1000,           "m",         0,   CM_SIG_MAX_LIT(CM_SIG_SCOPE_MM),                   BELOW,        scope_max_mm,      CM_E_SCOPE_MIN,   "no reel-in below this scope"
#define CM_PAR_SCOPE_MAX       scope_max_mm,      int32_t,  800000,    "scope_max_m",          1, 1000,           "m",         1,   CM_SIG_MAX_LIT(CM_SIG_SCOPE_MM),                   ANY,          scope_max_mm,      CM_E_SCOPE_MAX,   "no payout above this scope"
#define CM_PAR_SCOPE_JUMP_MAX  scope_jump_max_mm, int32_t,  150,       "scope_jump_max_m",     1, 1000,           "m",         1,   CM_SIG_MAX_LIT(CM_SIG_SCOPE_MM),                   ABOVE_TRAVEL, rate_max_umps,     CM_E_SCOPE_JUMP,  "the largest plausible payout-counter step in one period"
#define CM_PAR_STALE_PERIODS   stale_periods,     uint16_t, 5,         "stale_periods",        1, 1,              "",          1,   1000,                                              ANY,          stale_periods,     CM_E_STALE,       "periods without a fresh tension sample before it is stale"
#define CM_PAR_CLEAR_PERIODS   clear_periods,     uint16_t, 5,         "clear_periods",        1, 1,              "",          1,   1000,                                              ANY,          clear_periods,     CM_E_CLEAR,       "good fresh samples that clear an invalid-tension fault"
#define CM_PAR_TENSION_MODE    tension_mode,      uint16_t, 0,         "tension_mode",         1, 1,              "",          0,   1,                                                 ANY,          tension_mode,      CM_E_TENSION_MODE, "1: in AUTO the drive holds the sheave tension at the set-point the law gives it (firmware/README.md At sea); 0: the paper's rate command"
#define CM_PAR_DRIVE_GAIN      drive_gain_nmps_per_n, int32_t, 30000000, "drive_gain_mps_per_n", 1, 1000000000,   "(m/s)/N",   1,   1000000000,                                        ANY,          drive_gain_nmps_per_n, CM_E_DRIVE_GAIN, "k, the drive's tension-mode gain: payout = k (T_sheave - T_set); stable while k (EA/L) T_drive < 2"
#define CM_PAR_SHEAVE_FILTER   sheave_filter_periods, uint16_t, 200,     "sheave_filter_periods", 1, 1,             "",          1,   1000,                                              ANY,          sheave_filter_periods, CM_E_SHEAVE_FILTER, "periods of the sheave tension's running mean that the set-point rides on (several wave periods)"
#define CM_PAR_SHEAVE_STUCK    sheave_stuck_periods, uint16_t, 50,       "sheave_stuck_periods", 1, 1,              "",          1,   1000,                                              ANY,          sheave_stuck_periods, CM_E_SHEAVE_STUCK, "fresh sheave samples without a change of one LSB before the load cell is stuck (tension mode only)"
#define CM_PAR_ACCEL_MAX       accel_max_umps2,   int32_t,  500000,    "accel_max_mps2",       1, 1000000,        "m/s^2",     1,   100000000,                                         ANY,          accel_max_umps2,   CM_E_ACCEL_MAX,   "the drive's acceleration limit: leaving tension mode the rate command starts at the drive's rate and moves at most this fast"
#define CM_PAR_DRIVE_POWER_MAX drive_power_max_w, int32_t,  8388607,   "drive_power_max_w",    1, 1,              "W",         1,   CM_SIG_MAX_LIT(CM_SIG_DRIVE_POWER_W),              ANY,          drive_power_max_w, CM_E_DRIVE_POWER, "the drive's power limit, in tension mode: while the drive's rate command k (T_sheave - T_set) times T_sheave is beyond it (or the command beyond rate_max), the law's integrator does not integrate further into the limit (DRIVE_SAT; not the measured power); the default, the signal's maximum, never binds"
#define CM_PAR_TURN_FF         turn_ff_permille,  uint16_t, 0,         "turn_ff_gain",         1, 1000,           "",          0,   2000,                                              ANY,          turn_ff_permille,  CM_E_TURN_FF,     "g, the turn feed-forward: the law's payout plus g times the chord rate the formation's bend predicts (firmware/README.md Turns); 0: off, the paper's law"
#define CM_PAR_TURN_MARGIN     turn_margin_mmps,  uint16_t, 0,         "turn_speed_margin_mps", 1, 1000,          "m/s",       0,   8388,                                              ANY,          turn_margin_mmps,  CM_E_TURN_MARGIN, "the turn mode: while the bend is 1 deg or more the vehicle holds the tension (its speed at most this far above the ship's) and the winch the scope (firmware/README.md Turns); turn_ff_gain is not used then; 0: off, the paper's law"

/* The rows in declaration (and digest) order: X(field, type, default, key,
 * lsb_num, lsb_den, unit, min, max, rule, on, error, doc) once per row. */
#define CM_PARAMS(X)                                                                                         \
    CM_PAR_ROW(X, CM_PAR_KT) CM_PAR_ROW(X, CM_PAR_KI) CM_PAR_ROW(X, CM_PAR_INT_LIMIT)                        \
    CM_PAR_ROW(X, CM_PAR_RATE_MAX) CM_PAR_ROW(X, CM_PAR_KV) CM_PAR_ROW(X, CM_PAR_SPEED_LIMIT)                \
    CM_PAR_ROW(X, CM_PAR_RENDER) CM_PAR_ROW(X, CM_PAR_RENDER_HYST) CM_PAR_ROW(X, CM_PAR_SCOPE_MIN)           \
    CM_PAR_ROW(X, CM_PAR_SCOPE_MAX) CM_PAR_ROW(X, CM_PAR_SCOPE_JUMP_MAX) CM_PAR_ROW(X, CM_PAR_STALE_PERIODS) \
    CM_PAR_ROW(X, CM_PAR_CLEAR_PERIODS) CM_PAR_ROW(X, CM_PAR_TENSION_MODE) CM_PAR_ROW(X, CM_PAR_DRIVE_GAIN)   \
    CM_PAR_ROW(X, CM_PAR_SHEAVE_FILTER) CM_PAR_ROW(X, CM_PAR_SHEAVE_STUCK) CM_PAR_ROW(X, CM_PAR_ACCEL_MAX)   \
    CM_PAR_ROW(X, CM_PAR_DRIVE_POWER_MAX) CM_PAR_ROW(X, CM_PAR_TURN_FF)       \
    CM_PAR_ROW(X, CM_PAR_TURN_MARGIN)
/* clang-format on */

/* X applied to the columns of one row (the row name expands to its columns
 * first; a macro of its own so that a row may use CM_SIG_... inside). */
#define CM_PAR_ROW(X, ...) CM_PAR_ROW_(X, __VA_ARGS__)
#define CM_PAR_ROW_(X, ...) X(__VA_ARGS__)

/* The number of rows. */
#define CM_PAR_ONE_(f, t, d, k, n, den, u, lo, hi, r, on, e, doc) +1
#define CM_PARAMS_COUNT (0 CM_PARAMS(CM_PAR_ONE_))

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

#define CM_PAR_FIELD_(f, t, d, k, n, den, u, lo, hi, r, on, e, doc) t f;
typedef struct {
    CM_PARAMS(CM_PAR_FIELD_) /* the rows, in their order */
    cm_goal_table_t goal;    /* the goal table: cm_goal.h, its own checks       [CM_E_GOAL_*] */
} cm_params_t;

/* The defaults, as a constant initializer so that a target can keep its
 * parameters in flash (static const cm_params_t p = CM_PARAMS_DEFAULT;): the
 * rows' default column, then the goal table.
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
#define CM_PAR_DEFAULT_(f, t, d, k, n, den, u, lo, hi, r, on, e, doc) .f = d,
#define CM_PARAMS_DEFAULT                                                                                    \
    {                                                                                                        \
        CM_PARAMS(CM_PAR_DEFAULT_).goal = {                                                                  \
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
    CM_E_TENSION_MODE = -22,
    CM_E_DRIVE_GAIN = -23,
    CM_E_SHEAVE_FILTER = -24,
    CM_E_SHEAVE_STUCK = -25,
    CM_E_ACCEL_MAX = -26,
    CM_E_DRIVE_POWER = -27,
    CM_E_TURN_FF = -28,
    CM_E_TURN_MARGIN = -29,
};

#endif
