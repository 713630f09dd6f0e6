/* The supervisor: operator commands, sensor validation and faults, modes,
 * goal states, and the law's outputs limited by the winch's protections. */
#include "cablemgr/cablemgr.h"
#include "cablemgr/cm_fixed.h"
#include "cablemgr/cm_law.h"

/* The goals keep two more digits than the fields (LSB 1e-5 m, 1e-4 N) in
 * int32: the signal table's ranges (cm_signals.h) must leave room for them. */
typedef char
    cm_goal_digits_fit_int32[(CM_SCOPE_MAX_MM <= INT32_MAX / 100 && CM_TENSION_MAX_CN <= INT32_MAX / 100 &&
                              CM_SIG_MAX(CM_SIG_OP_SCOPE_GOAL_MM) <= INT32_MAX / 100 &&
                              CM_SIG_MAX(CM_SIG_OP_TENSION_GOAL_CN) <= INT32_MAX / 100)
                                 ? 1
                                 : -1];

int cm_init(cm_ctrl_t *c, const cm_params_t *p)
{
    if (!c)
        return CM_E_NULL;
    cm_ctrl_t z = {0};
    *c = z;
    c->mode = CM_MODE_OFF;
    c->faults = CM_ST_TENSION_STALE;     /* no tension sample yet */
    c->faults_ext = CM_STX_SHEAVE_STALE; /* nor a sheave sample */
    int err = cm_params_check(p);
    if (err != CM_OK)
        return err;
    c->p = p;
    c->scope_goal_10um = p->goal.scope_mm[0] * 100;
    c->tension_goal_100un = p->goal.tension_cn[0] * 100;
    return CM_OK;
}

uint32_t cm_status_count(const cm_ctrl_t *c, unsigned bit)
{
    if (!c || bit >= CM_STB_COUNT)
        return 0;
    return c->count[bit];
}

uint32_t cm_status_ext_count(const cm_ctrl_t *c, unsigned bit)
{
    if (!c || bit >= CM_STXB_COUNT)
        return 0;
    return c->count_ext[bit];
}

static uint16_t inc16(uint16_t x)
{
    return x == UINT16_MAX ? x : (uint16_t)(x + 1u);
}

/* The ship's speed as a vehicle command. The input range (cm_signals.h) is
 * wider than the output's: the clamp is flagged. */
static int32_t ship_umps(int32_t ship_mmps, uint16_t *st)
{
    int32_t v = cm_sat32((int64_t)ship_mmps * 1000);
    int32_t out = cm_clamp32(v, CM_VEHICLE_SPEED_MIN_UMPS, CM_VEHICLE_SPEED_MAX_UMPS);
    if (out != v)
        *st |= CM_ST_OUTPUT_SAT;
    return out;
}

/* An operator command is accepted whole or not at all. */
static int op_valid(const cm_params_t *p, const cm_operator_t *op)
{
    if (op->mode_request > CM_MODE_ESTOP)
        return 0;
    if (op->override_scope > 1 || op->override_tension > 1 || op->fault_reset > 1)
        return 0;
    if (op->override_scope && (op->scope_goal_mm < p->scope_min_mm || op->scope_goal_mm > p->scope_max_mm))
        return 0;
    if (op->override_tension &&
        (op->tension_goal_cn < 1 || op->tension_goal_cn >= p->render_cn - p->render_hyst_cn))
        return 0;
    if (op->manual_payout_umps < CM_MANUAL_PAYOUT_MIN_UMPS ||
        op->manual_payout_umps > CM_MANUAL_PAYOUT_MAX_UMPS)
        return 0;
    return 1;
}

/* Tension: invalid samples and staleness. Returns 1 if c->tension_cn is usable. */
static int supervise_tension(cm_ctrl_t *c, const cm_sensor_t *s)
{
    const cm_params_t *p = c->p;
    if (s->tension_fresh) {
        c->stale_count = 0;
        /* both flags are 0/1; anything else is a corrupt sample */
        if (s->tension_valid != 1 || s->tension_fresh != 1 || s->tension_cn < CM_TENSION_MIN_CN ||
            s->tension_cn > CM_TENSION_MAX_CN) {
            c->faults |= CM_ST_TENSION_INVALID;
            c->good_count = 0;
        } else {
            c->tension_cn = s->tension_cn;
            c->good_count = inc16(c->good_count);
            c->faults &= (uint16_t)~CM_ST_TENSION_STALE;
            if (c->good_count >= p->clear_periods)
                c->faults &= (uint16_t)~CM_ST_TENSION_INVALID;
        }
    } else {
        c->stale_count = inc16(c->stale_count);
        if (c->stale_count >= p->stale_periods)
            c->faults |= CM_ST_TENSION_STALE;
    }
    return !(c->faults & (CM_ST_TENSION_INVALID | CM_ST_TENSION_STALE));
}

/* Payout counter: range and per-period jump; latched until a fault reset. */
static int supervise_scope(cm_ctrl_t *c, const cm_sensor_t *s, int reset)
{
    const cm_params_t *p = c->p;
    int in_range = s->scope_mm >= CM_SCOPE_MIN_MM && s->scope_mm <= CM_SCOPE_MAX_MM;
    int bad = !in_range;
    if (!bad && c->have_scope && cm_abs32(cm_sub32(s->scope_mm, c->prev_scope_mm)) > p->scope_jump_max_mm)
        bad = 1;
    if (in_range) {
        /* the next jump is judged against this reading */
        c->prev_scope_mm = s->scope_mm;
        c->have_scope = 1;
    }
    if (bad)
        c->faults |= CM_ST_SCOPE_IMPLAUSIBLE;
    else if (reset)
        c->faults &= (uint16_t)~CM_ST_SCOPE_IMPLAUSIBLE;
    return !(c->faults & CM_ST_SCOPE_IMPLAUSIBLE);
}

/* The sheave's load cell, as the tension (invalid, stale), and stuck: at sea
 * a load cell always moves, so a sample that has not changed by one LSB in
 * sheave_stuck_periods fresh samples is a dead cell (judged only in tension
 * mode: in calm water a steady tow may hold a reading). Every accepted
 * sample feeds the running mean the set-point rides on. Returns 1 if
 * c->sheave_dn is usable. */
static int supervise_sheave(cm_ctrl_t *c, const cm_sensor_t *s)
{
    const cm_params_t *p = c->p;
    if (s->sheave_tension_fresh) {
        c->sheave_stale = 0;
        if (s->sheave_tension_valid != 1 || s->sheave_tension_fresh != 1 ||
            s->sheave_tension_dn < CM_SHEAVE_MIN_DN || s->sheave_tension_dn > CM_SHEAVE_MAX_DN) {
            c->faults_ext |= CM_STX_SHEAVE_INVALID;
            c->sheave_good = 0;
        } else {
            int moved = !c->have_sheave_mean || s->sheave_tension_dn != c->sheave_dn;
            c->sheave_same = moved ? 0 : inc16(c->sheave_same);
            if (p->tension_mode && c->sheave_same >= p->sheave_stuck_periods)
                c->faults_ext |= CM_STX_SHEAVE_STUCK;
            else
                c->faults_ext &= (uint16_t)~CM_STX_SHEAVE_STUCK;
            c->sheave_dn = s->sheave_tension_dn;
            /* mean * N, N <= 1000 and the sample <= 2^20: fits int32 */
            if (!c->have_sheave_mean)
                c->sheave_sum_dn = c->sheave_dn * (int32_t)p->sheave_filter_periods;
            else
                c->sheave_sum_dn += c->sheave_dn - cm_div_round32(c->sheave_sum_dn, p->sheave_filter_periods);
            c->have_sheave_mean = 1;
            c->sheave_good = inc16(c->sheave_good);
            c->faults_ext &= (uint16_t)~CM_STX_SHEAVE_STALE;
            if (c->sheave_good >= p->clear_periods)
                c->faults_ext &= (uint16_t)~CM_STX_SHEAVE_INVALID;
        }
    } else {
        c->sheave_stale = inc16(c->sheave_stale);
        if (c->sheave_stale >= p->stale_periods)
            c->faults_ext |= CM_STX_SHEAVE_STALE;
    }
    return !(c->faults_ext & (CM_STX_SHEAVE_INVALID | CM_STX_SHEAVE_STALE | CM_STX_SHEAVE_STUCK));
}

/* The drive's rate and power: in range, or the last good rate stands and the
 * tension mode falls back. Returns 1 if they are usable. */
static int supervise_drive(cm_ctrl_t *c, const cm_sensor_t *s)
{
    if (s->drive_rate_umps < CM_SIG_MIN(CM_SIG_DRIVE_RATE_UMPS) ||
        s->drive_rate_umps > CM_SIG_MAX(CM_SIG_DRIVE_RATE_UMPS) ||
        s->drive_power_w < CM_SIG_MIN(CM_SIG_DRIVE_POWER_W) ||
        s->drive_power_w > CM_SIG_MAX(CM_SIG_DRIVE_POWER_W))
        return 0;
    c->drive_rate_umps = s->drive_rate_umps;
    return 1;
}

/* The drive at one of its limits in tension mode: +1 paying out, -1 hauling
 * in, 0 free. The law's integrator then does not integrate further in that
 * direction (the drive's limit is the law's limit). At a limit means the
 * limit clips the drive's rate command, k (T_sheave - T_set) with the
 * set-point in force (last period's) and this period's sheave tension: beyond
 * rate_max, or beyond the power limit's drive_power_max_w / T_sheave (what a
 * drive's "limit active" reports). The measured rate or power would not do:
 * through the drive's lag they only approach the limit, never reach it. */
static int drive_sat(const cm_ctrl_t *c)
{
    const cm_params_t *p = c->p;
    if (!c->tension_mode_on)
        return 0;
    /* Exact, and without a division (on the M0+ a 64-bit one costs ~560
     * instructions a period): k [1e-9 (m/s)/N] x dT [0.1 N] in 1e-10 m/s,
     * |k dT| < 2^30 x 2^21; the power |k dT| T in 1e-11 W, tested only
     * below rate_max (|k dT| <= 2^24 x 10^4 < 2^38) so that with T < 2^20
     * it fits int64, as drive_power_max_w x 10^11 < 2^23 x 2^37 does. */
    int64_t want = (int64_t)p->drive_gain_nmps_per_n * (c->sheave_dn - c->sheave_cmd_dn);
    int64_t mag = want < 0 ? -want : want;
    if (mag <= (int64_t)p->rate_max_umps * 10000 &&
        mag * c->sheave_dn <= (int64_t)p->drive_power_max_w * 100000000000)
        return 0;
    return want > 0 ? 1 : -1;
}

static uint8_t next_mode(const cm_ctrl_t *c, int reset)
{
    uint8_t req = c->op.op_seq ? c->op.mode_request : (uint8_t)CM_MODE_OFF;
    if (req == CM_MODE_ESTOP)
        return CM_MODE_ESTOP;
    if (c->mode == CM_MODE_ESTOP && !reset)
        return CM_MODE_ESTOP; /* latched: only a fault reset leaves it */
    return req;
}

/* The winch's protections on a payout command u, in priority order: render
 * (pay out at full rate), then the scope window. */
static int32_t protect(const cm_params_t *p, int32_t u, int render, int scope_ok, int32_t scope_mm,
                       uint16_t *st)
{
    int32_t v = u;
    if (render)
        v = p->rate_max_umps;
    if (scope_ok && scope_mm < p->scope_min_mm) {
        *st |= CM_ST_SCOPE_MIN;
        if (v < 0)
            v = 0;
    }
    if (scope_ok && scope_mm > p->scope_max_mm) {
        *st |= CM_ST_SCOPE_MAX;
        if (v > 0 && !render)
            v = 0;
    }
    return v;
}

/* The auto law's payout command (tension loop, the turn feed-forward ff,
 * limits, protections, conditional integration). */
static int32_t auto_payout(cm_ctrl_t *c, int32_t tension_goal_100un, int render, int32_t scope_mm, int sat,
                           int32_t ff_umps, uint16_t *st)
{
    const cm_params_t *p = c->p;
    int32_t e = cm_sat32((int64_t)c->tension_cn * 100 - tension_goal_100un); /* LSB 1e-4 N */
    if (!c->law_running) {
        /* bumpless transfer: preload I so that P + I equals the last command,
         * remainder cleared. I stays inside +-L_s; what the preload needs
         * beyond it (bump) is added to the output and fades out linearly in
         * CM_BUMP_PERIODS, so the output has no step (INT_AT_LIMIT shows it). */
        /* The preload is exact in int64: |u_prev - P| reaches 0.84 + 21.5 m/s
         * (P saturates), beyond an int32 in 1e-8 m/s. Saturating it instead
         * cost the transfer its bumplessness and, with L_s = 0, left
         * bump = INT32_MIN for the fade to negate. |bump| < 2^32. */
        int64_t want_e8 = (int64_t)c->payout_umps * 100 - cm_law_p_e8(p, e);
        int32_t lim_e8 = p->int_limit_umps * 100;
        c->integ = (int32_t)(want_e8 < -lim_e8 ? -lim_e8 : (want_e8 > lim_e8 ? lim_e8 : want_e8));
        c->integ_rem = 0;
        c->bump_e8 = want_e8 - c->integ;
        int64_t mag = c->bump_e8 < 0 ? -c->bump_e8 : c->bump_e8;
        /* rounded up; in unsigned 64 bits because the core already needs
         * that division (an M0+ would otherwise link a second one, ~460 B) */
        c->bump_step_e8 = (int32_t)(((uint64_t)mag + CM_BUMP_PERIODS - 1) / CM_BUMP_PERIODS);
    }
    /* the turn feed-forward joins before the limits, so that they, the
     * protections and the conditional integration see it as the law's */
    int32_t u_raw =
        cm_add32(cm_div_round32((int64_t)cm_law_p_e8(p, e) + c->integ + c->bump_e8, 100), ff_umps);
    /* the excess fades toward 0 */
    if (c->bump_e8 > 0)
        c->bump_e8 = c->bump_e8 > c->bump_step_e8 ? c->bump_e8 - c->bump_step_e8 : 0;
    else if (c->bump_e8 < 0)
        c->bump_e8 = c->bump_e8 < -(int64_t)c->bump_step_e8 ? c->bump_e8 + c->bump_step_e8 : 0;
    uint8_t rate_held = 0;
    int32_t u = cm_law_limit(u_raw, p->rate_max_umps, &rate_held);
    if (rate_held)
        *st |= CM_ST_RATE_LIMIT;
    int32_t payout = protect(p, u, render, 1, scope_mm, st);
    /* Conditional integration: while a limit holds the output the integrator
     * is frozen if integrating would drive the law further into that limit;
     * it may unwind (integrate back toward the command in force). During
     * render the law is overridden and I is frozen outright. In tension mode
     * the drive's own limits (sat, drive_sat) count as the law's. */
    int freeze = render || (payout < u_raw && e > 0) || (payout > u_raw && e < 0) || (sat > 0 && e > 0) ||
                 (sat < 0 && e < 0);
    if (freeze)
        *st |= CM_ST_INT_FROZEN;
    else
        cm_law_integrate(p, &c->integ, &c->integ_rem, e);
    if (cm_abs32(c->integ) >= cm_sat32((int64_t)p->int_limit_umps * 100))
        *st |= CM_ST_INT_AT_LIMIT;
    return payout;
}

static void step_safe(const cm_ctrl_t *c, const cm_sensor_t *s, cm_command_t *out)
{
    /* not initialised, or no sample: the one safe command; e-stop stays latched */
    cm_safe_command(s, out);
    if (c && c->mode == CM_MODE_ESTOP)
        out->mode = CM_MODE_ESTOP;
}

/* What one period has decided so far, handed from phase to phase. */
typedef struct {
    int32_t scope_goal;   /* L_c in force, LSB 1e-5 m */
    int32_t tension_goal; /* T_c in force, LSB 1e-4 N */
    int32_t payout;       /* payout command, LSB 1e-6 m/s */
    int32_t vehicle;      /* vehicle speed command, LSB 1e-6 m/s */
    uint16_t st;          /* status bits of this period */
    /* flags, 0 or 1 (bytes: cm_step's frame is on the M0+ image's 696 B stack) */
    uint8_t reset;      /* a newly accepted operator command asks for a fault reset */
    uint8_t tension_ok; /* c->tension_cn is usable */
    uint8_t scope_ok;   /* the payout counter is trusted */
    uint8_t aux_ok;     /* ship speed, depth and lateral offset in range */
    uint8_t render;     /* render is latched (a trusted over-tension) */
    uint8_t running;    /* the mode's own output is in force (not the safe hold) */
    uint8_t rendering;  /* the mode is held by a fault but render pays out */
    uint8_t law;        /* the auto law produced the payout command */
    uint8_t sheave_ok;  /* c->sheave_dn is usable */
    uint8_t drive_ok;   /* the drive's rate and power are in range */
    uint8_t drive_mode; /* the drive holds the sheave tension at sheave_cmd */
    uint8_t turning;    /* the turn mode set the payout and the vehicle (a padding byte before stx) */
    uint16_t stx;       /* status_ext bits of this period */
    int32_t sheave_cmd; /* sheave tension set-point, LSB 0.1 N */
} period_t;

/* Intake: a new op_seq is validated once; fault_reset acts on that edge only. */
static void intake(cm_ctrl_t *c, const cm_operator_t *op, period_t *t)
{
    if (op && op->op_seq != c->last_op_seq) {
        c->last_op_seq = op->op_seq;
        if (op_valid(c->p, op)) {
            c->op = *op;
            c->op_rejected = 0;
            t->reset = op->fault_reset;
        } else {
            c->op_rejected = 1;
        }
    }
    if (c->op_rejected)
        t->st |= CM_ST_OP_REJECTED;
}

/* Supervise: the sensors' faults, the operating point's range, and render
 * with hysteresis, only on a tension we trust. */
static void supervise(cm_ctrl_t *c, const cm_sensor_t *s, period_t *t)
{
    const cm_params_t *p = c->p;
    t->tension_ok = (uint8_t)supervise_tension(c, s);
    t->sheave_ok = (uint8_t)supervise_sheave(c, s);
    t->drive_ok = (uint8_t)supervise_drive(c, s);
    if (!t->drive_ok)
        t->stx |= CM_STX_DRIVE_INVALID;
    t->scope_ok = (uint8_t)supervise_scope(c, s, t->reset);
    t->aux_ok =
        (uint8_t)(s->ship_speed_mmps >= CM_SHIP_SPEED_MIN_MMPS &&
                  s->ship_speed_mmps <= CM_SHIP_SPEED_MAX_MMPS && s->vehicle_depth_cm >= CM_DEPTH_MIN_CM &&
                  s->vehicle_depth_cm <= CM_DEPTH_MAX_CM && s->lateral_offset_dm >= CM_LATERAL_MIN_DM &&
                  s->lateral_offset_dm <= CM_LATERAL_MAX_DM);
    if (t->aux_ok)
        c->ship_mmps = s->ship_speed_mmps;
    else
        t->st |= CM_ST_AUX_INVALID;
    if (!t->tension_ok)
        c->faults &= (uint16_t)~CM_ST_RENDER;
    else if (c->tension_cn >= p->render_cn)
        c->faults |= CM_ST_RENDER;
    else if (c->tension_cn < p->render_cn - p->render_hyst_cn)
        c->faults &= (uint16_t)~CM_ST_RENDER;
    t->render = (uint8_t)((c->faults & CM_ST_RENDER) != 0);
}

/* Goals: the table's at an operating point in range (else the last ones),
 * and the goals in force, with the table's two extra digits (overrides are
 * exact). */
static void goals(cm_ctrl_t *c, const cm_sensor_t *s, period_t *t)
{
    if (t->aux_ok) {
        cm_goal_t g =
            cm_goal_lookup(&c->p->goal, s->ship_speed_mmps, s->vehicle_depth_cm, s->lateral_offset_dm);
        c->scope_goal_10um = g.scope_10um;
        c->tension_goal_100un = g.tension_100un;
        if (g.clamped)
            t->st |= CM_ST_GOAL_CLAMPED;
    }
    t->scope_goal = c->op.override_scope ? c->op.scope_goal_mm * 100 : c->scope_goal_10um;
    t->tension_goal = c->op.override_tension ? c->op.tension_goal_cn * 100 : c->tension_goal_100un;
    if (c->op.override_scope || c->op.override_tension)
        t->st |= CM_ST_OVERRIDE;
}

/* base + add held to the vehicle command's range, OUTPUT_SAT when held;
 * |base + add| < 2^26 for every caller (the ship's speed below 2^15 mm/s,
 * the turn mode's term within [-|V|, +margin]). */
static __attribute__((noinline)) int32_t vehicle_plus(int32_t base_umps, int32_t add_umps, uint16_t *st)
{
    int32_t v = base_umps + add_umps;
    int32_t out = cm_clamp32(v, CM_VEHICLE_SPEED_MIN_UMPS, CM_VEHICLE_SPEED_MAX_UMPS);
    if (out != v)
        *st |= CM_ST_OUTPUT_SAT;
    return out;
}

/* The turn mode (firmware/README.md "Turns"), in AUTO with the law's
 * sensors good: while the formation bends by CM_TURN_BEND_MIN_CDEG or more
 * (in the signal's range) the winch holds the scope and the vehicle the
 * tension, and the payout is not the tension law's (t->law = 0), so that the
 * law re-enters bumpless (its I preloaded) when the bend is gone. Returns 1
 * if it set the payout and the vehicle. Not inlined: see mode(). */
static __attribute__((noinline)) int turn(cm_ctrl_t *c, const cm_sensor_t *s, period_t *t)
{
    const cm_params_t *p = c->p;
    /* the bend + 180 deg in unsigned arithmetic (no overflow for any int32):
     * above 36000 the bend is out of its range, 17901..18099 is |bend| < 1 deg */
    uint32_t b = (uint32_t)s->vehicle_bend_cdeg + 18000u;
    if (b > 36000u || b - (18000u - CM_TURN_BEND_MIN_CDEG + 1u) < 2u * CM_TURN_BEND_MIN_CDEG - 1u)
        return 0;
    uint8_t held = 0;
    int32_t u = cm_law_turn_winch_umps(p, t->scope_goal, s->scope_mm, &held);
    if (held)
        t->st |= CM_ST_RATE_LIMIT;
    t->payout = protect(p, u, t->render, 1, s->scope_mm, &t->st);
    /* T_c - T in 1e-4 N: both within 0..16777215 cN * 100 < 2^31 */
    int32_t slack = t->tension_goal - c->tension_cn * 100;
    uint8_t lim = 0;
    int32_t term = cm_law_turn_term_umps(p, c->ship_mmps, slack, &c->turn.i_umps, &lim);
    if (lim)
        t->st |= CM_ST_SPEED_LIMIT;
    t->vehicle = vehicle_plus(c->ship_mmps * 1000, term, &t->st);
    t->law = 0;
    t->turning = 1;
    t->stx |= CM_STX_TURN_MODE;
    return 1;
}

/* Mode: the mode in force and its outputs. Not inlined: in cm_step's frame
 * its locals (the auto law's) would sit under the goal lookup's call chain,
 * the deepest of the image, and the M0+ image's 696 B stack would overflow
 * (make arm measures it); in a frame of its own they never meet. */
static __attribute__((noinline)) void mode(cm_ctrl_t *c, const cm_sensor_t *s, period_t *t)
{
    const cm_params_t *p = c->p;
    c->mode = next_mode(c, t->reset);
    if (c->mode == CM_MODE_AUTO && t->tension_ok && t->scope_ok && t->aux_ok) {
        t->running = t->law = 1;
        int sat = drive_sat(c);
        if (sat)
            t->stx |= CM_STX_DRIVE_SAT;
        if (!(p->turn_margin_mmps && turn(c, s, t))) {
            /* the turn feed-forward (0 unless turn_ff_gain is set and the turn mode is not) */
            int32_t ff =
                p->turn_ff_permille && !p->turn_margin_mmps
                    ? cm_law_turn_ff_umps(p, c->ship_mmps, s->vehicle_bend_cdeg, t->scope_goal, &c->turn.x_mm)
                    : 0;
            t->payout = auto_payout(c, t->tension_goal, t->render, s->scope_mm, sat, ff, &t->st);
        }
    } else if (c->mode == CM_MODE_MANUAL && t->aux_ok) {
        /* the operator's fallback: runs on faulted sensors, with the
         * protections whose sensor is still trusted */
        t->running = 1;
        uint8_t rate_held = 0;
        int32_t u = cm_law_limit(c->op.manual_payout_umps, p->rate_max_umps, &rate_held);
        if (rate_held)
            t->st |= CM_ST_RATE_LIMIT;
        t->payout = protect(p, u, t->render, t->scope_ok, s->scope_mm, &t->st);
    } else if ((c->mode == CM_MODE_AUTO || c->mode == CM_MODE_MANUAL) && t->render) {
        /* a trusted over-tension beats the faults that hold the mode (scope,
         * aux): the cable is not allowed to part because a counter jumped */
        t->rendering = 1;
        t->payout = protect(p, 0, 1, t->scope_ok, s->scope_mm, &t->st);
    }
    if (p->turn_margin_mmps && !t->law && !t->turning)
        c->turn.i_umps = 0; /* a hold or manual ends the turn mode's term */
    if (t->turning) {
        /* turn() set the vehicle's speed */
    } else if (t->running && t->scope_ok) {
        uint8_t lim = 0, sat = 0;
        t->vehicle = cm_law_vehicle_umps(p, c->ship_mmps, t->scope_goal, s->scope_mm, &lim, &sat);
        int32_t f = p->turn_margin_mmps ? c->turn.i_umps : 0;
        if (f) {
            /* after a turn its term fades out on top of the scope loop */
            t->vehicle = vehicle_plus(t->vehicle, f, &t->st);
            c->turn.i_umps = cm_clamp32(0, f - CM_TURN_FADE_UMPS, f + CM_TURN_FADE_UMPS);
        }
        if (lim)
            t->st |= CM_ST_SPEED_LIMIT;
        if (sat)
            t->st |= CM_ST_OUTPUT_SAT;
    } else {
        t->vehicle = ship_umps(c->ship_mmps, &t->st);
    }
}

/* The tension mode (firmware/README.md "At sea"): with the law running and
 * no protection acting, the drive holds the sheave tension at
 *   T_set = mean(T_sheave) - u / k,
 * so that its own fast loop, payout = k (T_sheave - T_set), pays out
 *   u + k (T_sheave - mean(T_sheave)):
 * the law's command u at low frequency (the mean follows the sheave) and the
 * sheave's tension held through the waves. A sheave or drive fault falls
 * back to the paper's rate command (FALLBACK); render, the scope window,
 * holds and e-stop are rate mode too. Leaving tension mode the rate command
 * starts at the drive's measured rate and moves at most accel_max per
 * second, so the drive sees no step. Not inlined: see mode(). */
static __attribute__((noinline)) void sea(cm_ctrl_t *c, period_t *t)
{
    const cm_params_t *p = c->p;
    if (!p->tension_mode)
        return;
    int protecting = t->render || (t->st & (CM_ST_SCOPE_MIN | CM_ST_SCOPE_MAX));
    if (t->law && !protecting) {
        if (t->sheave_ok && t->drive_ok && c->have_sheave_mean) {
            /* u [1e-6 m/s] / k [1e-9 (m/s)/N] = u/k 1e3 N = u/k 1e4 dN */
            int32_t mean_dn = cm_div_round32(c->sheave_sum_dn, p->sheave_filter_periods);
            int32_t sp =
                cm_sub32(mean_dn, cm_div_round32(cm_mul64(t->payout, 10000), p->drive_gain_nmps_per_n));
            t->sheave_cmd = cm_clamp32(sp, 1, CM_SHEAVE_MAX_DN);
            t->drive_mode = 1;
            t->stx |= CM_STX_TENSION_MODE;
            return;
        }
        t->stx |= CM_STX_FALLBACK;
    }
    if (t->running || t->rendering) {
        /* the drive's rate moves by at most accel_max per second */
        int32_t from = c->tension_mode_on ? c->drive_rate_umps : c->payout_umps;
        int32_t dv = cm_div_round32((int64_t)p->accel_max_umps2 * CM_PERIOD_MS, 1000);
        int32_t v = cm_clamp32(t->payout, cm_sub32(from, dv), cm_add32(from, dv));
        if (v != t->payout)
            t->st |= CM_ST_RATE_LIMIT;
        t->payout = v;
    }
}

/* Status: the period's status word and counts, the state the next period
 * needs, and the command. */
static void status(cm_ctrl_t *c, const cm_sensor_t *s, const period_t *t, cm_command_t *out)
{
    uint16_t st = t->st;
    if ((t->running || t->rendering) && t->render)
        st |= CM_ST_RENDER;
    if (!t->running && !t->rendering && (c->mode == CM_MODE_AUTO || c->mode == CM_MODE_MANUAL))
        st |= CM_ST_SAFE_HOLD;
    st |= (uint16_t)(c->faults & (CM_ST_TENSION_INVALID | CM_ST_TENSION_STALE | CM_ST_SCOPE_IMPLAUSIBLE));

    uint16_t stx = (uint16_t)(t->stx | (c->faults_ext &
                                        (CM_STX_SHEAVE_INVALID | CM_STX_SHEAVE_STALE | CM_STX_SHEAVE_STUCK)));
    c->tension_mode_on = t->drive_mode;
    c->sheave_cmd_dn = t->drive_mode ? t->sheave_cmd : 0;
    c->status_ext = stx;
    for (unsigned b = 0; b < CM_STXB_COUNT; b++) {
        if ((stx & CM_STX(b)) && c->count_ext[b] != UINT32_MAX)
            c->count_ext[b]++;
    }
    out->sheave_tension_cmd_dn = t->drive_mode ? t->sheave_cmd : 0;
    out->drive_tension_mode = t->drive_mode;
    out->status_ext = stx;

    c->law_running = (uint8_t)t->law;
    c->payout_umps = t->payout;
    c->status = st;
    for (unsigned b = 0; b < CM_STB_COUNT; b++) {
        if ((st & CM_ST(b)) && c->count[b] != UINT32_MAX)
            c->count[b]++;
    }

    out->seq = s->seq;
    out->payout_rate_cmd_umps = t->payout;
    out->vehicle_speed_cmd_umps = t->vehicle;
    out->mode = c->mode;
    out->status = st;
    out->scope_goal_mm = cm_div_round32(t->scope_goal, 100);
    out->tension_goal_cn = cm_div_round32(t->tension_goal, 100);
}

void cm_step(cm_ctrl_t *c, const cm_sensor_t *s, const cm_operator_t *op, cm_command_t *out)
{
    if (!out)
        return;
    if (!c || !c->p || !s) {
        step_safe(c, s, out);
        return;
    }
    period_t t = {0};
    intake(c, op, &t);
    supervise(c, s, &t);
    goals(c, s, &t);
    mode(c, s, &t);
    sea(c, &t);
    status(c, s, &t, out);
}
