/* cablemgr firmware core: the cable management law of Section III of the
 * reference paper (PI tension loop on the winch payout rate, proportional
 * scope loop on the vehicle speed) and the supervisor a winch needs.
 *
 * One step function at a fixed period; C99, freestanding, integer only, no
 * heap, no globals. The core knows nothing about LCM or CAN: a HAL fills
 * cm_sensor_t / cm_operator_t and carries cm_command_t (cm_io.h).
 *
 * Scaling of the internal signals (inputs/outputs: see cm_io.h):
 *   goals L_c, T_c (internal)    LSB 1e-5 m, 1e-4 N: the interpolation keeps
 *                                two more digits than the outputs (cm_goal.h)
 *   tension error e = T - T_c    LSB 1e-4 N,      |e| <= 1677721500
 *   P = K_T e, u = P + I         LSB 1e-8 m/s,    saturating int32 (+-21 m/s)
 *   integrator I                 LSB 1e-8 m/s,    |I| <= L_s <= 8.388607 m/s,
 *                                plus a remainder (LSB 1e-17 m/s) so that the
 *                                integration K_I e dt loses nothing
 *   payout command               LSB 1e-6 m/s,    |u| <= rate_max_umps
 *   scope error L_c - L          LSB 1e-5 m,      |.| <= 838860700
 *   scope-loop correction        LSB 1e-6 m/s,    |.| <= speed_limit_umps
 *   vehicle speed command        LSB 1e-6 m/s,    its signal's range (saturates)
 */
#ifndef CABLEMGR_CABLEMGR_H
#define CABLEMGR_CABLEMGR_H

#include <stdint.h>
#include "cablemgr/cm_io.h"
#include "cablemgr/cm_signals.h"
#include "cablemgr/cm_params.h"
#include "cablemgr/cm_status.h"
#include "cablemgr/cm_goal.h"

/* Control period: 10 Hz. The scope loop's time constant is 1/K_V = 100 s and
 * the tension loop, the faster one, brings the tension within 5 % of T_c in
 * about 20 s from a slack start (sim/scenarios/stationkeep.ini): 100 ms is far
 * below both, so sampling adds no noticeable lag. The winch moves at most 76 mm (2.5 ft/s) per period, small
 * against a 1600 ft scope, and render reacts within one period. A faster rate would only multiply bus traffic
 * and MCU load (an M0+ spends < 1 % of the period in cm_step). The integration step K_I e dt uses this
 * constant. */
#define CM_PERIOD_MS 100

/* The ranges of cm_io.h the validation uses, from the signal table
 * (cm_signals.h). The vehicle speed command has its own row: equal to the
 * payout rate's today, but a separate signal. */
#define CM_TENSION_MIN_CN CM_SIG_MIN(CM_SIG_TENSION_CN)
#define CM_TENSION_MAX_CN CM_SIG_MAX(CM_SIG_TENSION_CN)
#define CM_SCOPE_MIN_MM CM_SIG_MIN(CM_SIG_SCOPE_MM)
#define CM_SCOPE_MAX_MM CM_SIG_MAX(CM_SIG_SCOPE_MM)
#define CM_PAYOUT_RATE_MIN_UMPS CM_SIG_MIN(CM_SIG_PAYOUT_RATE_CMD_UMPS)
#define CM_PAYOUT_RATE_MAX_UMPS CM_SIG_MAX(CM_SIG_PAYOUT_RATE_CMD_UMPS)
#define CM_MANUAL_PAYOUT_MIN_UMPS CM_SIG_MIN(CM_SIG_MANUAL_PAYOUT_UMPS)
#define CM_MANUAL_PAYOUT_MAX_UMPS CM_SIG_MAX(CM_SIG_MANUAL_PAYOUT_UMPS)
#define CM_VEHICLE_SPEED_MIN_UMPS CM_SIG_MIN(CM_SIG_VEHICLE_SPEED_CMD_UMPS)
#define CM_VEHICLE_SPEED_MAX_UMPS CM_SIG_MAX(CM_SIG_VEHICLE_SPEED_CMD_UMPS)
#define CM_SHIP_SPEED_MIN_MMPS CM_SIG_MIN(CM_SIG_SHIP_SPEED_MMPS)
#define CM_SHIP_SPEED_MAX_MMPS CM_SIG_MAX(CM_SIG_SHIP_SPEED_MMPS)
#define CM_DEPTH_MIN_CM CM_SIG_MIN(CM_SIG_VEHICLE_DEPTH_CM)
#define CM_DEPTH_MAX_CM CM_SIG_MAX(CM_SIG_VEHICLE_DEPTH_CM)
#define CM_LATERAL_MIN_DM CM_SIG_MIN(CM_SIG_LATERAL_OFFSET_DM)
#define CM_LATERAL_MAX_DM CM_SIG_MAX(CM_SIG_LATERAL_OFFSET_DM)
#define CM_SHEAVE_MIN_DN CM_SIG_MIN(CM_SIG_SHEAVE_TENSION_DN)
#define CM_SHEAVE_MAX_DN CM_SIG_MAX(CM_SIG_SHEAVE_TENSION_DN)

/* Controller state (the data). Treat as opaque; read through the accessors. */
typedef struct {
    const cm_params_t *p; /* the model; must outlive the controller, unchanged */
    uint32_t last_op_seq; /* op_seq of the last operator command seen */
    cm_operator_t op;     /* last accepted operator command */
    int32_t integ;        /* I, LSB 1e-8 m/s */
    int32_t integ_rem;    /* integration remainder, LSB 1e-17 m/s, |.| < 1e9 */
    union {               /* one of the two turn designs runs (turn_speed_margin_mps set or not): */
        int32_t x_mm;     /*   the feed-forward's b - a (cm_law_turn_ff_umps), LSB 1 mm */
        int32_t i_umps;   /*   the turn mode's vehicle integral, then its fading term, LSB 1e-6 m/s */
    } turn;
    int64_t bump_e8;         /* preload excess beyond +-L_s still in the output, LSB 1e-8 m/s, |.| < 2^32 */
    int32_t bump_step_e8;    /* its decrement per period (it fades in CM_BUMP_PERIODS), < 2^29 */
    int32_t tension_cn;      /* last accepted tension sample */
    int32_t prev_scope_mm;   /* last in-range payout counter reading */
    int32_t ship_mmps;       /* last in-range ship speed */
    int32_t payout_umps;     /* payout command of the previous period */
    int32_t scope_goal_10um; /* table L_c, LSB 1e-5 m */
    int32_t tension_goal_100un;   /* table T_c, LSB 1e-4 N */
    uint16_t stale_count;         /* periods since the last fresh tension sample */
    uint16_t good_count;          /* consecutive good fresh samples */
    uint16_t faults;              /* fault bits kept between periods */
    uint16_t status;              /* status word of the last period */
    uint8_t mode;                 /* enum cm_mode in force */
    uint8_t law_running;          /* 1 if the auto law produced the last payout command */
    uint8_t have_scope;           /* prev_scope_mm is valid */
    uint8_t op_rejected;          /* the latest operator command was rejected */
    uint32_t count[CM_STB_COUNT]; /* periods each status bit was set (saturating) */
    /* The sheave's load cell and the drive (At sea, firmware/README.md). */
    int32_t sheave_dn;                 /* last accepted sheave tension, LSB 0.1 N */
    int32_t sheave_sum_dn;             /* running mean * sheave_filter_periods, LSB 0.1 N */
    int32_t drive_rate_umps;           /* last in-range drive rate */
    int32_t drive_power_w;             /* last in-range drive power */
    uint16_t sheave_stale;             /* periods since the last fresh sheave sample */
    uint16_t sheave_good;              /* consecutive good fresh sheave samples */
    uint16_t sheave_same;              /* consecutive fresh sheave samples equal to the last */
    uint16_t faults_ext;               /* status_ext fault bits kept between periods */
    uint16_t status_ext;               /* status_ext of the last period */
    uint8_t have_sheave_mean;          /* sheave_sum_dn holds a mean */
    uint8_t tension_mode_on;           /* the drive was in tension mode last period */
    uint32_t count_ext[CM_STXB_COUNT]; /* periods each status_ext bit was set (saturating) */
} cm_ctrl_t;

/* Periods over which a bumpless preload's excess beyond +-L_s fades out of
 * the auto output (1 s: the command moves from the last one to the law's
 * without a step). */
#define CM_BUMP_PERIODS 10

/* The paper's gains and limiters converted to SI, and the default goal table
 * (see firmware/README.md). */
void cm_params_default(cm_params_t *p);

/* Validates every parameter and the goal table: 0 if p is usable, else the
 * enum cm_err of the first offending parameter. */
int cm_params_check(const cm_params_t *p);

/* A short English name for a cm_err code ("kt_nmps_per_n out of range", ...). */
const char *cm_strerror(int err);

/* Validates p (cm_params_check) and resets c to mode OFF, no faults except
 * TENSION_STALE (no sample yet), integrator 0. c keeps a pointer to p: p must
 * stay valid and unchanged while c is used. On error c is left in mode OFF with
 * c->p = NULL and cm_step emits the safe output. */
int cm_init(cm_ctrl_t *c, const cm_params_t *p);

/* One control period. op may be NULL (no operator input this period). Always
 * writes a complete *out. */
void cm_step(cm_ctrl_t *c, const cm_sensor_t *s, const cm_operator_t *op, cm_command_t *out);

/* The safe command, the same for the core and every link: winch held (payout
 * 0), vehicle at the ship's speed when s holds one in range (clamped to the
 * output range, then OUTPUT_SAT), else 0; mode OFF, status SAFE_HOLD, goals 0,
 * seq = s->seq (0 if s is NULL). The core emits it when it cannot run (not
 * initialised, no sample; ESTOP stays ESTOP there); a link applies it when it
 * has no valid command to give the plant. */
void cm_safe_command(const cm_sensor_t *s, cm_command_t *out);

/* Periods in which status bit `bit` (enum cm_status_bit) was set since cm_init;
 * 0 for an unknown bit. */
uint32_t cm_status_count(const cm_ctrl_t *c, unsigned bit);

/* Periods in which status_ext bit `bit` (enum cm_status_ext_bit) was set since
 * cm_init; 0 for an unknown bit. */
uint32_t cm_status_ext_count(const cm_ctrl_t *c, unsigned bit);

#endif
