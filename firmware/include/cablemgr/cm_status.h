/* The status word (cm_command_t.status): one bit per fault or active limit.
 * Each bit has a counter (cm_status_count) of the control periods in which it
 * was set. Clear rules are in firmware/README.md and repeated here. */
#ifndef CABLEMGR_CM_STATUS_H
#define CABLEMGR_CM_STATUS_H

enum cm_status_bit {
    /* Tension sample flagged bad (tension_valid != 1, or tension_fresh > 1) or
     * outside 0..CM_TENSION_MAX_CN. Auto holds.
     * Clears after clear_periods consecutive good fresh samples. */
    CM_STB_TENSION_INVALID = 0,
    /* No fresh tension sample for stale_periods periods (also set from reset
     * until the first sample). Auto holds. Clears on the next good fresh sample. */
    CM_STB_TENSION_STALE = 1,
    /* Payout counter outside 0..CM_SCOPE_MAX_MM or a jump larger than
     * scope_jump_max_mm in one period. Latched: clears on an operator fault
     * reset (a new op_seq with fault_reset = 1) with a plausible sample. */
    CM_STB_SCOPE_IMPLAUSIBLE = 2,
    /* Ship speed, depth or lateral offset outside its cm_io.h range. Auto
     * holds, goals keep their last value. Clears with the first sample in range. */
    CM_STB_AUX_INVALID = 3,
    /* Tension >= render_cn: pay out at rate_max_umps whatever the law says
     * (auto and manual), also while a scope or aux fault holds the rest; only
     * an untrusted tension (invalid, stale) disables it. Clears below
     * render_cn - render_hyst_cn. */
    CM_STB_RENDER = 4,
    /* Scope below scope_min_mm: reel-in blocked. Clears at scope >= scope_min_mm. */
    CM_STB_SCOPE_MIN = 5,
    /* Scope above scope_max_mm: payout blocked (render excepted). */
    CM_STB_SCOPE_MAX = 6,
    /* The payout command is held at +-rate_max_umps. */
    CM_STB_RATE_LIMIT = 7,
    /* The tension-loop integrator did not integrate: a limit held the payout
     * and integrating would have pushed the law further into it (it may still
     * unwind), or render overrode the law. */
    CM_STB_INT_FROZEN = 8,
    /* The scope-loop limiter (+-speed_limit_umps) is active. */
    CM_STB_SPEED_LIMIT = 9,
    /* The operating point is outside the goal table; goals clamped at the edge. */
    CM_STB_GOAL_CLAMPED = 10,
    /* The vehicle speed command saturated at its signal's range
     * (cm_signals.h), in every mode: the scope loop's sum, or a ship speed
     * (accepted over its wider sensor range) passed through by OFF, e-stop or
     * a hold. */
    CM_STB_OUTPUT_SAT = 11,
    /* The outputs are the safe state (winch held, vehicle speed = ship speed)
     * because a fault prevents the requested mode from running (not while a
     * trusted render pays out instead). */
    CM_STB_SAFE_HOLD = 12,
    /* The latest operator command was rejected (bad mode or goal or rate); the
     * previous accepted command stays in force. Clears with an accepted one. */
    CM_STB_OP_REJECTED = 13,
    /* An operator goal override (scope or tension) is in force. */
    CM_STB_OVERRIDE = 14,
    /* The auto law ran and its integrator is at +-int_limit_umps after this
     * period: integration clamped it, or a bumpless preload needed more than
     * +-L_s (the first auto output then differs from the last command by the
     * excess; the bit makes that visible). */
    CM_STB_INT_AT_LIMIT = 15,
    CM_STB_COUNT = 16
};

#define CM_ST(bit) ((uint16_t)(1u << (bit)))
#define CM_ST_TENSION_INVALID CM_ST(CM_STB_TENSION_INVALID)
#define CM_ST_TENSION_STALE CM_ST(CM_STB_TENSION_STALE)
#define CM_ST_SCOPE_IMPLAUSIBLE CM_ST(CM_STB_SCOPE_IMPLAUSIBLE)
#define CM_ST_AUX_INVALID CM_ST(CM_STB_AUX_INVALID)
#define CM_ST_RENDER CM_ST(CM_STB_RENDER)
#define CM_ST_SCOPE_MIN CM_ST(CM_STB_SCOPE_MIN)
#define CM_ST_SCOPE_MAX CM_ST(CM_STB_SCOPE_MAX)
#define CM_ST_RATE_LIMIT CM_ST(CM_STB_RATE_LIMIT)
#define CM_ST_INT_FROZEN CM_ST(CM_STB_INT_FROZEN)
#define CM_ST_SPEED_LIMIT CM_ST(CM_STB_SPEED_LIMIT)
#define CM_ST_GOAL_CLAMPED CM_ST(CM_STB_GOAL_CLAMPED)
#define CM_ST_OUTPUT_SAT CM_ST(CM_STB_OUTPUT_SAT)
#define CM_ST_SAFE_HOLD CM_ST(CM_STB_SAFE_HOLD)
#define CM_ST_OP_REJECTED CM_ST(CM_STB_OP_REJECTED)
#define CM_ST_OVERRIDE CM_ST(CM_STB_OVERRIDE)
#define CM_ST_INT_AT_LIMIT CM_ST(CM_STB_INT_AT_LIMIT)

/* The second status word (cm_command_t.status_ext): the sheave's load cell,
 * the drive's state and the tension-regulating mode ([controller]
 * tension_mode, firmware/README.md "At sea"), and the turn mode. All 16 bits of the first word
 * are taken; this one has its own counters (cm_status_ext_count). */
enum cm_status_ext_bit {
    /* A fresh sheave sample flagged bad (sheave_tension_valid != 1 or
     * sheave_tension_fresh > 1) or outside its signal's range. Clears after
     * clear_periods consecutive good fresh samples. */
    CM_STXB_SHEAVE_INVALID = 0,
    /* No fresh sheave sample for stale_periods periods (also from reset until
     * the first one). Clears on the next good fresh sample. */
    CM_STXB_SHEAVE_STALE = 1,
    /* The sheave sample has not changed by one LSB in sheave_stuck_periods
     * fresh samples: a load cell at sea always moves. Only judged while the
     * tension mode is configured. Clears with the first sample that moves. */
    CM_STXB_SHEAVE_STUCK = 2,
    /* The drive's rate or power outside its signal's range. Clears with the
     * first sample in range. */
    CM_STXB_DRIVE_INVALID = 3,
    /* The tension mode is configured and AUTO runs, but a sheave or drive
     * fault holds the drive in rate mode: the paper's law drives the winch
     * alone. Clears with the fault (the law's state carries over: no step). */
    CM_STXB_FALLBACK = 4,
    /* The drive holds the sheave tension (drive_tension_mode = 1). */
    CM_STXB_TENSION_MODE = 5,
    /* The drive reports its rate at rate_max_umps: the outer loop's
     * integrator does not integrate further into it. */
    CM_STXB_DRIVE_SAT = 6,
    /* The turn mode ([controller] turn_speed_margin_mps, firmware/README.md
     * "Turns") holds the formation: the winch the scope, the vehicle's speed
     * the tension. Clears when the bend is gone, or the law stops. */
    CM_STXB_TURN_MODE = 7,
    CM_STXB_COUNT = 8
};

#define CM_STX(bit) ((uint16_t)(1u << (bit)))
#define CM_STX_SHEAVE_INVALID CM_STX(CM_STXB_SHEAVE_INVALID)
#define CM_STX_SHEAVE_STALE CM_STX(CM_STXB_SHEAVE_STALE)
#define CM_STX_SHEAVE_STUCK CM_STX(CM_STXB_SHEAVE_STUCK)
#define CM_STX_DRIVE_INVALID CM_STX(CM_STXB_DRIVE_INVALID)
#define CM_STX_FALLBACK CM_STX(CM_STXB_FALLBACK)
#define CM_STX_TENSION_MODE CM_STX(CM_STXB_TENSION_MODE)
#define CM_STX_DRIVE_SAT CM_STX(CM_STXB_DRIVE_SAT)
#define CM_STX_TURN_MODE CM_STX(CM_STXB_TURN_MODE)

#endif
