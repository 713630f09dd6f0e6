#include "summary.h"
#include "outcome.h"
#include "cablesim/system.h"

#include <math.h>
#include <signal.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cablemgr/cablemgr.h"
#include "cablemgr/cm_io.h"
#include "cablemgr/cm_status.h"

#define M_PER_FT 0.3048
#define N_PER_LBF 4.448222

void cs_summary_init(cs_summary_t *s, double transient_s)
{
    memset(s, 0, sizeof *s);
    s->transient_s = transient_s;
    s->last_out_of_band_s = -1;
    s->peak_constraint_error_t_s = -1;
    s->stiff_onset_t_s = -1;
    s->first_auto_t_s = -1;
    s->mode = -1;
    s->rule.judge_from_t_s = -INFINITY;
    s->rule.slack_frac = CS_SLACK_FRAC;
    s->slack.max_snap_n = s->tow_slack.max_snap_n = -1;
    s->slack.snap_idx = s->tow_slack.snap_idx = -1;
}

static const struct {
    const char *name, *text;
} LIMITS[CS_LIM_COUNT] = {
    [CS_LIM_SCOPE_BAND] = {"scope_out_of_band", "the scope outside its band"},
    [CS_LIM_TENSION_BAND] = {"tension_out_of_band", "the tension outside its band"},
    [CS_LIM_NOT_AUTO] = {"not_auto", "the controller not in AUTO"},
    [CS_LIM_OFF_GOAL] = {"off_goal", "the goals in force not the operator's"},
    [CS_LIM_SCOPE_MIN] = {"scope_min", "the scope below its minimum, reel-in blocked (SCOPE_MIN)"},
    [CS_LIM_SCOPE_MAX] = {"scope_max", "the scope above its maximum, payout blocked (SCOPE_MAX)"},
    [CS_LIM_RATE_LIMIT] = {"payout_rate_limited",
                           "the payout command at the controller's rate limit (RATE_LIMIT)"},
    [CS_LIM_SPEED_LIMIT] = {"speed_limited", "the scope loop's speed limiter active (SPEED_LIMIT)"},
    [CS_LIM_OUTPUT_SAT] = {"vehicle_speed_saturated", "the vehicle speed command saturated (OUTPUT_SAT)"},
    [CS_LIM_INT_AT_LIMIT] = {"integrator_at_limit",
                             "the tension loop's integrator at its limit (INT_AT_LIMIT)"},
    [CS_LIM_INT_FROZEN] = {"integrator_frozen",
                           "the tension loop's integrator frozen by a limit (INT_FROZEN)"},
    [CS_LIM_GOAL_CLAMPED] = {"goal_clamped", "the operating point outside the goal table (GOAL_CLAMPED)"},
    [CS_LIM_RENDER] = {"render", "over-tension: the winch rendering (RENDER)"},
    [CS_LIM_SAFE_HOLD] = {"safe_hold", "the outputs held safe (SAFE_HOLD)"},
    [CS_LIM_FAULT] = {"fault",
                      "a sensor fault (TENSION_INVALID, TENSION_STALE, SCOPE_IMPLAUSIBLE or AUX_INVALID)"},
    [CS_LIM_OP_REJECTED] = {"command_rejected", "the operator's command rejected (OP_REJECTED)"},
    [CS_LIM_THRUST_MAX] = {"thrust_saturated", "the vehicle's thrust at its maximum"},
    [CS_LIM_THRUST_REVERSE] = {"reverse_thrust_saturated", "the vehicle's astern thrust at its maximum"},
    [CS_LIM_VERTICAL_SAT] = {"vertical_force_saturated", "the vehicle's vertical force at its limit"},
    [CS_LIM_SWAY_SAT] = {"sway_force_saturated", "the vehicle's sway force at its limit"},
    [CS_LIM_WINCH_RATE] = {"winch_rate_limited", "the winch at its rate limit"},
    [CS_LIM_WINCH_ACCEL] = {"winch_accel_limited", "the winch at its acceleration limit"},
};

const char *cs_limit_name(cs_limit_t l)
{
    return l < CS_LIM_COUNT ? LIMITS[l].name : "unknown";
}

const char *cs_limit_text(cs_limit_t l)
{
    return l < CS_LIM_COUNT ? LIMITS[l].text : "unknown";
}

static void track(cs_summary_t *s, cs_limit_t l, int on)
{
    cs_limit_track_t *k = &s->limits[l];
    if (on) {
        if (!k->on) {
            k->stretches++;
            k->since_t_s = s->t_s;
        }
        if (k->ticks++ == 0)
            k->first_t_s = s->t_s;
        k->last_t_s = s->t_s;
    }
    k->on = on;
}

/* An actuator at its limit: the saturated output equals the limit (the
 * limiter clamps exactly), within round-off. */
static int at_limit(double x, double limit)
{
    return limit > 0 && x >= limit * (1 - 1e-9);
}

void cs_summary_add_plant(cs_summary_t *s, double thrust_n, double vertical_force_n, double sway_force_n,
                          double payout_rate_mps, const cs_system_model_t *model)
{
    const cs_uuv_model_t *u = &model->uuv;
    track(s, CS_LIM_THRUST_MAX, at_limit(thrust_n, u->max_thrust_n));
    track(s, CS_LIM_THRUST_REVERSE, at_limit(-thrust_n, u->max_reverse_thrust_n));
    track(s, CS_LIM_VERTICAL_SAT, at_limit(fabs(vertical_force_n), u->max_vertical_force_n));
    track(s, CS_LIM_SWAY_SAT, at_limit(fabs(sway_force_n), u->max_sway_force_n));
    /* the rate approaches its limit through the lag: 0.1 % short of it counts */
    track(s, CS_LIM_WINCH_RATE, fabs(payout_rate_mps) >= (1 - 1e-3) * model->winch.max_rate_mps);
    /* the acceleration over the tick (the state is sampled once a tick): at
     * the limit when the rate changed by 99 % of what the limit allows */
    const double dt_s = s->t_s - s->prev_plant_t_s;
    const int accel =
        s->plant_ticks > 0 && dt_s > 0 &&
        fabs(payout_rate_mps - s->prev_payout_rate_mps) >= 0.99 * model->winch.max_accel_mps2 * dt_s;
    track(s, CS_LIM_WINCH_ACCEL, accel);
    s->thrust_n = thrust_n;
    s->thrust_available_n = u->max_thrust_n;
    if (fabs(thrust_n) > s->thrust_max_n)
        s->thrust_max_n = fabs(thrust_n);
    s->prev_payout_rate_mps = payout_rate_mps;
    s->prev_plant_t_s = s->t_s;
    s->plant_ticks++;
}

void cs_summary_set_rule(cs_summary_t *s, const cs_summary_rule_t *rule)
{
    s->rule = *rule;
}

static void add_stat(cs_tension_stats_t *st, double t_s, double tension_n, double ref_n);
static void add_slack(cs_slack_track_t *k, double t_s, double tension_n, double level_n);

/* t_s is a sum of steps: a tick at a round time may print a hair below it */
static int in_window(const cs_summary_t *s, double t_s)
{
    return t_s >= s->rule.judge_from_t_s - 1e-6;
}

static double slack_level_n(const cs_summary_t *s)
{
    return s->rule.slack_frac * fabs(s->tension_goal_n);
}

/* The judged window's scope and tension statistics (Welford for the
 * tension's variance). */
static void add_window(cs_summary_t *s, double t_s, double scope_m, double tension_n)
{
    cs_window_t *w = &s->win;
    if (w->ticks == 0) {
        w->from_t_s = t_s;
        w->scope_goal_m = s->scope_goal_m;
        w->tension_goal_n = s->tension_goal_n;
        w->tension_min_n = w->tension_max_n = tension_n;
        w->first_render_t_s = w->first_slack_t_s = w->first_tow_slack_t_s = w->first_not_asked_t_s = -1;
    } else if (s->scope_goal_m != w->scope_goal_m || s->tension_goal_n != w->tension_goal_n)
        w->goal_changed = 1;
    w->ticks++;
    w->scope_sum_m += scope_m;
    const double d = tension_n - w->tension_mean_n;
    w->tension_mean_n += d / (double)w->ticks;
    w->tension_m2_n2 += d * (tension_n - w->tension_mean_n);
    if (tension_n < w->tension_min_n)
        w->tension_min_n = tension_n;
    if (tension_n > w->tension_max_n)
        w->tension_max_n = tension_n;
    if (tension_n < slack_level_n(s)) {
        if (w->slack_ticks++ == 0)
            w->first_slack_t_s = t_s;
    }
}

void cs_summary_add_geometry(cs_summary_t *s, double standoff_m, double departure_deg)
{
    s->standoff_m = standoff_m;
    s->departure_deg = departure_deg;
    s->geometry_ticks++;
}

void cs_summary_add_tow(cs_summary_t *s, double tow_tension_n)
{
    s->tow_tension_n = tow_tension_n;
    if (s->t_s >= s->transient_s - 1e-6)
        add_stat(&s->tow_stat, s->t_s, tow_tension_n, s->tow_stat.ticks ? s->tow_stat.mean_n : tow_tension_n);
    add_slack(&s->tow_slack, s->t_s, tow_tension_n, slack_level_n(s));
    cs_window_t *w = &s->win;
    if (in_window(s, s->t_s) && w->ticks > 0 && tow_tension_n < slack_level_n(s)) {
        if (w->tow_slack_ticks++ == 0)
            w->first_tow_slack_t_s = s->t_s;
    }
}

void cs_summary_add_stretch(cs_summary_t *s, double stretched_length_m)
{
    s->stretched_length_m = stretched_length_m;
    s->stretch_m = stretched_length_m - s->scope_m;
    if (s->stretch_ticks++ == 0 || s->stretch_m > s->stretch_max_m) {
        s->stretch_max_m = s->stretch_m;
        s->stretch_max_t_s = s->t_s;
    }
}

/* Welford's mean and variance, and the waves about the reference. */
static void add_stat(cs_tension_stats_t *st, double t_s, double tension_n, double ref_n)
{
    const double excess = tension_n - ref_n;
    if (st->ticks == 0) {
        st->from_t_s = t_s;
        st->max_n = tension_n;
    } else if (st->prev_excess_n < 0.0 && excess >= 0.0) {
        if (st->in_wave) {
            if (st->n_peaks < CS_SUMMARY_MAX_PEAKS)
                st->peaks_n[st->n_peaks++] = st->wave_peak_n;
            else
                st->peaks_dropped++;
        }
        st->in_wave = 1;
        st->wave_peak_n = tension_n;
    }
    if (st->in_wave && tension_n > st->wave_peak_n)
        st->wave_peak_n = tension_n;
    if (tension_n > st->max_n)
        st->max_n = tension_n;
    st->prev_excess_n = excess;
    st->ticks++;
    const double d = tension_n - st->mean_n;
    st->mean_n += d / (double)st->ticks;
    st->m2_n2 += d * (tension_n - st->mean_n);
}

/* One tick of an end's slack intervals and snap loads. */
static void add_slack(cs_slack_track_t *k, double t_s, double tension_n, double level_n)
{
    if (k->snap_open) {
        if (t_s <= k->snap_until_t_s + 1e-6) {
            if (tension_n > k->cur_snap_n) {
                k->cur_snap_n = tension_n;
                if (k->snap_idx >= 0) {
                    k->ev[k->snap_idx].snap_n = tension_n;
                    k->ev[k->snap_idx].snap_t_s = t_s;
                }
                if (tension_n > k->max_snap_n) {
                    k->max_snap_n = tension_n;
                    k->max_snap_t_s = t_s;
                }
            }
        } else
            k->snap_open = 0;
    }
    if (tension_n < level_n) {
        if (!k->in_slack) {
            k->in_slack = 1;
            k->start_t_s = t_s;
            k->snap_open = 0; /* a new interval ends the last one's window */
        }
        return;
    }
    if (!k->in_slack)
        return;
    k->in_slack = 0;
    const double d = t_s - k->start_t_s;
    k->total_s += d;
    if (d > k->longest_s) {
        k->longest_s = d;
        k->longest_t_s = k->start_t_s;
    }
    k->snap_idx = -1;
    if (k->n < CS_SLACK_MAX_EVENTS) {
        k->snap_idx = k->n++;
        k->ev[k->snap_idx] = (cs_slack_event_t){k->start_t_s, d, tension_n, t_s};
    } else
        k->not_kept++;
    k->snap_open = 1;
    k->snap_until_t_s = t_s + CS_SNAP_WINDOW_S;
    k->cur_snap_n = tension_n;
    if (tension_n > k->max_snap_n) {
        k->max_snap_n = tension_n;
        k->max_snap_t_s = t_s;
    }
}

void cs_summary_add_track(cs_summary_t *s, double t_s, double cross_track_m)
{
    const double a = fabs(cross_track_m);
    if (a > s->cross_track_abs_max_all_m)
        s->cross_track_abs_max_all_m = a;
    if (t_s >= CS_CROSS_TRACK_FROM_S - 1e-9) {
        if (s->cross_track_ticks == 0 || a > s->cross_track_max_m)
            s->cross_track_max_m = a;
        s->cross_track_ticks++;
    }
}

static int descending(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x < y) - (x > y);
}

double cs_tension_stats_significant(const cs_tension_stats_t *st, int *n_waves)
{
    if (n_waves)
        *n_waves = st->n_peaks;
    const int third = st->n_peaks / 3;
    if (third == 0)
        return NAN;
    double p[CS_SUMMARY_MAX_PEAKS];
    memcpy(p, st->peaks_n, (size_t)st->n_peaks * sizeof p[0]);
    qsort(p, (size_t)st->n_peaks, sizeof p[0], descending);
    double sum = 0.0;
    for (int i = 0; i < third; i++)
        sum += p[i];
    return sum / third;
}

double cs_tension_stats_std(const cs_tension_stats_t *st)
{
    return st->ticks > 0 ? sqrt(st->m2_n2 / (double)st->ticks) : NAN;
}

double cs_summary_significant_tension(const cs_summary_t *s, int *n_waves)
{
    return cs_tension_stats_significant(&s->stat, n_waves);
}

double cs_summary_tension_std(const cs_summary_t *s)
{
    return cs_tension_stats_std(&s->stat);
}

void cs_summary_add(cs_summary_t *s, double t_s, double scope_m, double scope_goal_m, double tension_n,
                    double tension_goal_n, double constraint_error_m, int lambda_iterations,
                    int lambda_failures)
{
    if (s->ticks == 0 || scope_goal_m != s->scope_goal_m) {
        s->step_start_scope_m = scope_m;
        s->step_goal_m = scope_goal_m;
        s->step_t_s = t_s;
        s->overshoot_m = 0;
    }
    if (s->ticks == 0)
        s->first_t_s = t_s;
    s->ticks++;
    s->t_s = t_s;
    s->scope_m = scope_m;
    s->scope_goal_m = scope_goal_m;
    s->tension_n = tension_n;
    s->tension_goal_n = tension_goal_n;
    if (s->ticks == 1 || tension_n < s->tension_min_n)
        s->tension_min_n = tension_n;
    if (s->ticks == 1 || tension_n > s->tension_max_n)
        s->tension_max_n = tension_n;
    s->tension_sq_error_sum_n2 += (tension_n - tension_goal_n) * (tension_n - tension_goal_n);
    /* t_s is a sum of steps: the tick at transient_s may print a hair below it */
    if (t_s >= s->transient_s - 1e-6)
        add_stat(&s->stat, t_s, tension_n, tension_goal_n);
    add_slack(&s->slack, t_s, tension_n, slack_level_n(s));
    if (in_window(s, t_s))
        add_window(s, t_s, scope_m, tension_n);
    const int scope_in = fabs(scope_m - scope_goal_m) <= CS_SETTLE_SCOPE_FRAC * fabs(scope_goal_m);
    const int tension_in = fabs(tension_n - tension_goal_n) <= CS_SETTLE_TENSION_FRAC * fabs(tension_goal_n);
    const int in_band = scope_in && tension_in;
    track(s, CS_LIM_SCOPE_BAND, !scope_in);
    track(s, CS_LIM_TENSION_BAND, !tension_in);
    if (!in_band) {
        s->last_out_of_band_s = t_s;
        s->ever_out_of_band = 1;
    }
    double dir = s->step_goal_m >= s->step_start_scope_m ? 1.0 : -1.0;
    double past = dir * (scope_m - s->step_goal_m);
    if (past > s->overshoot_m)
        s->overshoot_m = past;
    if (t_s >= s->transient_s && constraint_error_m > s->peak_constraint_error_m) {
        s->peak_constraint_error_m = constraint_error_m;
        s->peak_constraint_error_t_s = t_s;
    }
    s->lambda_iterations += lambda_iterations;
    if (lambda_iterations > s->max_lambda_iterations)
        s->max_lambda_iterations = lambda_iterations;
    s->lambda_failures = lambda_failures;
}

const char *cs_mode_name(int mode)
{
    static const char *const names[] = {"OFF", "AUTO", "MANUAL", "ESTOP"};
    return mode >= 0 && mode < 4 ? names[mode] : "UNKNOWN";
}

static void add_event(cs_summary_t *s, const char *kind, const char *fmt, ...)
{
    if (s->n_events >= CS_SUMMARY_MAX_EVENTS) {
        s->events_dropped++;
        return;
    }
    cs_event_t *e = &s->events[s->n_events++];
    e->t_s = s->t_s;
    snprintf(e->kind, sizeof e->kind, "%s", kind);
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(e->detail, sizeof e->detail, fmt, ap);
    va_end(ap);
}

/* The status bits that stop the law doing what it was asked, and the names
 * the events give them. */
const cs_watched_bit_t CS_WATCHED[CS_N_WATCHED] = {
    {CM_ST_TENSION_INVALID, "TENSION_INVALID", "fault", "fault_cleared"},
    {CM_ST_TENSION_STALE, "TENSION_STALE", "fault", "fault_cleared"},
    {CM_ST_SCOPE_IMPLAUSIBLE, "SCOPE_IMPLAUSIBLE", "fault", "fault_cleared"},
    {CM_ST_AUX_INVALID, "AUX_INVALID", "fault", "fault_cleared"},
    {CM_ST_SAFE_HOLD, "SAFE_HOLD", "safe_hold", "safe_hold_cleared"},
    {CM_ST_RENDER, "RENDER", "render", "render_cleared"},
};

void cs_summary_add_controller(cs_summary_t *s, int mode, unsigned status, int on_goal,
                               const char *last_command)
{
    const unsigned prev = s->ctrl_ticks ? s->status : 0;
    if (s->ctrl_ticks == 0)
        add_event(s, "mode", "%s at the first tick", cs_mode_name(mode));
    else if (mode != s->mode)
        add_event(s, "mode", "%s -> %s", cs_mode_name(s->mode), cs_mode_name(mode));
    if ((status & CM_ST_OP_REJECTED) && !(prev & CM_ST_OP_REJECTED)) {
        s->commands_rejected++;
        s->last_rejected_t_s = s->t_s;
        add_event(s, "command_rejected",
                  "the controller rejected the operator command%s%s (OP_REJECTED); %s in force",
                  last_command ? " " : "", last_command ? last_command : "",
                  s->ctrl_ticks ? "the previous command stays" : "no command is");
    }
    for (size_t i = 0; i < CS_N_WATCHED; i++) {
        const unsigned b = CS_WATCHED[i].bit;
        if ((status & b) && !(prev & b))
            add_event(s, CS_WATCHED[i].kind, "%s set", CS_WATCHED[i].name);
        else if (!(status & b) && (prev & b))
            add_event(s, CS_WATCHED[i].cleared, "%s cleared", CS_WATCHED[i].name);
    }
    if (mode == CM_MODE_AUTO && s->first_auto_t_s < 0)
        s->first_auto_t_s = s->t_s;
    const int doing_as_asked =
        mode == CM_MODE_AUTO && on_goal &&
        !(status & (CS_FAULT_BITS | CM_ST_SAFE_HOLD | CM_ST_RENDER | CM_ST_OP_REJECTED));
    static const struct {
        cs_limit_t lim;
        unsigned bits;
    } BITS[] = {
        {CS_LIM_SCOPE_MIN, CM_ST_SCOPE_MIN},   {CS_LIM_SCOPE_MAX, CM_ST_SCOPE_MAX},
        {CS_LIM_RATE_LIMIT, CM_ST_RATE_LIMIT}, {CS_LIM_SPEED_LIMIT, CM_ST_SPEED_LIMIT},
        {CS_LIM_OUTPUT_SAT, CM_ST_OUTPUT_SAT}, {CS_LIM_INT_AT_LIMIT, CM_ST_INT_AT_LIMIT},
        {CS_LIM_INT_FROZEN, CM_ST_INT_FROZEN}, {CS_LIM_GOAL_CLAMPED, CM_ST_GOAL_CLAMPED},
        {CS_LIM_RENDER, CM_ST_RENDER},         {CS_LIM_SAFE_HOLD, CM_ST_SAFE_HOLD},
        {CS_LIM_FAULT, CS_FAULT_BITS},         {CS_LIM_OP_REJECTED, CM_ST_OP_REJECTED},
    };
    for (size_t i = 0; i < sizeof BITS / sizeof BITS[0]; i++)
        track(s, BITS[i].lim, (status & BITS[i].bits) != 0);
    track(s, CS_LIM_NOT_AUTO, mode != CM_MODE_AUTO);
    track(s, CS_LIM_OFF_GOAL, !on_goal);
    cs_window_t *w = &s->win;
    if (in_window(s, s->t_s) && w->ticks > 0) {
        /* in a sea state an over-tension is judged as such (render), the
         * rest as the controller not doing what it was asked */
        if (status & CM_ST_RENDER) {
            if (w->render_ticks++ == 0)
                w->first_render_t_s = s->t_s;
        }
        const int asked_but_render = mode == CM_MODE_AUTO && on_goal &&
                                     !(status & (CS_FAULT_BITS | CM_ST_SAFE_HOLD | CM_ST_OP_REJECTED));
        if (!asked_but_render && w->not_asked_ticks++ == 0)
            w->first_not_asked_t_s = s->t_s;
    }
    if (!doing_as_asked) {
        s->last_out_of_band_s = s->t_s;
        s->ever_out_of_band = 1;
    }
    s->mode = mode;
    s->status = status;
    s->on_goal = on_goal;
    s->ctrl_ticks++;
}

void cs_summary_add_stiffness(cs_summary_t *s, double dt_s, double rate_dt, int axial, long stiff_steps)
{
    s->dt_s = dt_s;
    if (dt_s > 0 && rate_dt / dt_s > s->peak_drag_rate_per_s) {
        s->peak_drag_rate_per_s = rate_dt / dt_s;
        s->peak_axial = axial;
    }
    s->stiff_steps = stiff_steps;
    if (stiff_steps > 0 && s->stiff_onset_t_s < 0)
        s->stiff_onset_t_s = s->t_s;
    if (dt_s > 0 && rate_dt <= CS_BLOWN_UP_RATE_DT && rate_dt / dt_s > s->bounded_drag_rate_per_s) {
        s->bounded_drag_rate_per_s = rate_dt / dt_s;
        s->bounded_axial = axial;
    }
}

void cs_summary_count(cs_summary_t *s, int lambda_failures, long stiff_steps)
{
    s->lambda_failures = lambda_failures;
    s->stiff_steps = stiff_steps;
}
