#include "cablesim/summary.h"
#include "cablesim/outcome.h"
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
}

void cs_summary_set_rule(cs_summary_t *s, const cs_summary_rule_t *rule)
{
    s->rule = *rule;
}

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

void cs_summary_add_tow(cs_summary_t *s, double tow_tension_n)
{
    cs_window_t *w = &s->win;
    if (in_window(s, s->t_s) && w->ticks > 0 && tow_tension_n < slack_level_n(s)) {
        if (w->tow_slack_ticks++ == 0)
            w->first_tow_slack_t_s = s->t_s;
    }
}

/* Welford's mean and variance, and the waves about the goal. */
static void add_tension_stat(cs_summary_t *s, double t_s, double tension_n, double goal_n)
{
    const double excess = tension_n - goal_n;
    if (s->stat_ticks == 0) {
        s->stat_from_t_s = t_s;
        s->stat_max_n = tension_n;
    } else if (s->prev_excess_n < 0.0 && excess >= 0.0) {
        if (s->in_wave) {
            if (s->n_peaks < CS_SUMMARY_MAX_PEAKS)
                s->peaks_n[s->n_peaks++] = s->wave_peak_n;
            else
                s->peaks_dropped++;
        }
        s->in_wave = 1;
        s->wave_peak_n = tension_n;
    }
    if (s->in_wave && tension_n > s->wave_peak_n)
        s->wave_peak_n = tension_n;
    if (tension_n > s->stat_max_n)
        s->stat_max_n = tension_n;
    s->prev_excess_n = excess;
    s->stat_ticks++;
    const double d = tension_n - s->stat_mean_n;
    s->stat_mean_n += d / (double)s->stat_ticks;
    s->stat_m2_n2 += d * (tension_n - s->stat_mean_n);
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

double cs_summary_significant_tension(const cs_summary_t *s, int *n_waves)
{
    if (n_waves)
        *n_waves = s->n_peaks;
    const int third = s->n_peaks / 3;
    if (third == 0)
        return NAN;
    double p[CS_SUMMARY_MAX_PEAKS];
    memcpy(p, s->peaks_n, (size_t)s->n_peaks * sizeof p[0]);
    qsort(p, (size_t)s->n_peaks, sizeof p[0], descending);
    double sum = 0.0;
    for (int i = 0; i < third; i++)
        sum += p[i];
    return sum / third;
}

double cs_summary_tension_std(const cs_summary_t *s)
{
    return s->stat_ticks > 0 ? sqrt(s->stat_m2_n2 / (double)s->stat_ticks) : NAN;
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
        add_tension_stat(s, t_s, tension_n, tension_goal_n);
    if (in_window(s, t_s))
        add_window(s, t_s, scope_m, tension_n);
    int in_band = fabs(scope_m - scope_goal_m) <= CS_SETTLE_SCOPE_FRAC * fabs(scope_goal_m) &&
                  fabs(tension_n - tension_goal_n) <= CS_SETTLE_TENSION_FRAC * fabs(tension_goal_n);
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

void cs_summary_add_stiffness(cs_summary_t *s, double dt_s, double drag_rate_dt, long stiff_steps)
{
    s->dt_s = dt_s;
    if (dt_s > 0 && drag_rate_dt / dt_s > s->peak_drag_rate_per_s)
        s->peak_drag_rate_per_s = drag_rate_dt / dt_s;
    s->stiff_steps = stiff_steps;
    if (stiff_steps > 0 && s->stiff_onset_t_s < 0)
        s->stiff_onset_t_s = s->t_s;
    if (dt_s > 0 && drag_rate_dt <= CS_BLOWN_UP_RATE_DT && drag_rate_dt / dt_s > s->bounded_drag_rate_per_s)
        s->bounded_drag_rate_per_s = drag_rate_dt / dt_s;
}

void cs_summary_count(cs_summary_t *s, int lambda_failures, long stiff_steps)
{
    s->lambda_failures = lambda_failures;
    s->stiff_steps = stiff_steps;
}
