#include "summary.h"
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

static const char *mode_name(int mode)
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
#define FAULT_BITS (CM_ST_TENSION_INVALID | CM_ST_TENSION_STALE | CM_ST_SCOPE_IMPLAUSIBLE | CM_ST_AUX_INVALID)
static const struct {
    unsigned bit;
    const char *name, *kind, *cleared;
} WATCHED[] = {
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
        add_event(s, "mode", "%s at the first tick", mode_name(mode));
    else if (mode != s->mode)
        add_event(s, "mode", "%s -> %s", mode_name(s->mode), mode_name(mode));
    if ((status & CM_ST_OP_REJECTED) && !(prev & CM_ST_OP_REJECTED)) {
        s->commands_rejected++;
        s->last_rejected_t_s = s->t_s;
        add_event(s, "command_rejected",
                  "the controller rejected the operator command%s%s (OP_REJECTED); %s in force",
                  last_command ? " " : "", last_command ? last_command : "",
                  s->ctrl_ticks ? "the previous command stays" : "no command is");
    }
    for (size_t i = 0; i < sizeof WATCHED / sizeof WATCHED[0]; i++) {
        const unsigned b = WATCHED[i].bit;
        if ((status & b) && !(prev & b))
            add_event(s, WATCHED[i].kind, "%s set", WATCHED[i].name);
        else if (!(status & b) && (prev & b))
            add_event(s, WATCHED[i].cleared, "%s cleared", WATCHED[i].name);
    }
    if (mode == CM_MODE_AUTO && s->first_auto_t_s < 0)
        s->first_auto_t_s = s->t_s;
    const int doing_as_asked = mode == CM_MODE_AUTO && on_goal &&
                               !(status & (FAULT_BITS | CM_ST_SAFE_HOLD | CM_ST_RENDER | CM_ST_OP_REJECTED));
    if (!doing_as_asked) {
        s->last_out_of_band_s = s->t_s;
        s->ever_out_of_band = 1;
    }
    s->mode = mode;
    s->status = status;
    s->on_goal = on_goal;
    s->ctrl_ticks++;
}

cs_verdict_t cs_summary_verdict(const cs_summary_t *s, const cs_summary_meta_t *m)
{
    if (m->error)
        return CS_VERDICT_FAILED;
    if (m->interrupted_by)
        return CS_VERDICT_INTERRUPTED;
    if (s->ticks == 0)
        return CS_VERDICT_FAILED;
    if (cs_summary_settling_time(s) >= 0)
        return CS_VERDICT_SETTLED;
    if (s->ctrl_ticks && (s->status & CM_ST_OP_REJECTED))
        return CS_VERDICT_COMMAND_REJECTED;
    if (s->first_auto_t_s < 0)
        return CS_VERDICT_NEVER_AUTO;
    if (s->status & (FAULT_BITS | CM_ST_SAFE_HOLD | CM_ST_RENDER))
        return CS_VERDICT_FAULT;
    return CS_VERDICT_NOT_SETTLED;
}

static const char *const VERDICT_NAMES[CS_VERDICT_COUNT] = {
    "settled", "not_settled", "never_auto", "command_rejected", "fault", "interrupted", "failed"};

const char *cs_verdict_name(cs_verdict_t v)
{
    return v < CS_VERDICT_COUNT ? VERDICT_NAMES[v] : "unknown";
}

int cs_verdict_parse(const char *name)
{
    for (int i = 0; i < CS_VERDICT_COUNT; i++)
        if (!strcmp(name, VERDICT_NAMES[i]))
            return i;
    return -1;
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

int cs_summary_diverged(const cs_summary_t *s, const cs_summary_meta_t *m)
{
    return m->error && s->stiff_onset_t_s >= 0;
}

void cs_summary_count(cs_summary_t *s, int lambda_failures, long stiff_steps)
{
    s->lambda_failures = lambda_failures;
    s->stiff_steps = stiff_steps;
}

double cs_summary_settling_time(const cs_summary_t *s)
{
    /* never in AUTO: whatever the cable did, the controller did not do it */
    if (s->ticks == 0 || s->first_auto_t_s < 0 || s->last_out_of_band_s >= s->t_s)
        return -1;
    if (!s->ever_out_of_band)
        return s->first_t_s;
    /* the first tick after the last one outside the bands (one control period) */
    return s->last_out_of_band_s + CM_PERIOD_MS / 1000.0;
}

typedef struct {
    char *p;
    size_t left;
} out_t;

static void put(out_t *o, const char *fmt, ...)
{
    if (o->left <= 1)
        return;
    va_list ap;
    va_start(ap, fmt);
    int k = vsnprintf(o->p, o->left, fmt, ap);
    va_end(ap);
    if (k < 0)
        return;
    size_t n = (size_t)k < o->left ? (size_t)k : o->left - 1;
    o->p += n;
    o->left -= n;
}

static double pct(double x, double ref)
{
    return ref != 0 ? 100.0 * (x - ref) / ref : 0.0;
}

double cs_summary_safe_dt_s(const cs_summary_t *s, const cs_summary_meta_t *m)
{
    /* after a blow-up only the rates before it tell the step needed */
    const double rate_per_s =
        cs_summary_diverged(s, m) ? s->bounded_drag_rate_per_s : s->peak_drag_rate_per_s;
    if (s->stiff_steps <= 0 || rate_per_s <= 0)
        return -1;
    /* a step the parser accepts (a divisor of 0.1 s that prints exactly),
     * 0 when none from CS_DT_MIN_S up is inside the limit */
    return cs_system_dt_advice(CS_RK4_STABLE_RATE_DT / rate_per_s);
}

/* The drag rate the advice is for (after a blow-up, the rates before it). */
static double advice_rate_per_s(const cs_summary_t *s, const cs_summary_meta_t *m)
{
    return cs_summary_diverged(s, m) ? s->bounded_drag_rate_per_s : s->peak_drag_rate_per_s;
}

static void put_status_bits(out_t *o, unsigned status)
{
    int n = 0;
    for (size_t i = 0; i < sizeof WATCHED / sizeof WATCHED[0]; i++)
        if (status & WATCHED[i].bit)
            put(o, "%s%s", n++ ? ", " : "", WATCHED[i].name);
}

static void put_verdict(out_t *o, const cs_summary_t *s, cs_verdict_t v)
{
    put(o, "Verdict: %s", cs_verdict_name(v));
    switch (v) {
    case CS_VERDICT_NOT_SETTLED:
        put(o, " (the controller was in AUTO from t = %.1f s, but the run did not end settled)",
            s->first_auto_t_s);
        break;
    case CS_VERDICT_NEVER_AUTO:
        put(o, " (the controller was never in AUTO; it ended in %s)", mode_name(s->mode));
        break;
    case CS_VERDICT_COMMAND_REJECTED:
        put(o, " (the controller rejected the operator's last command at t = %.1f s and ended in %s%s)",
            s->last_rejected_t_s, mode_name(s->mode), s->first_auto_t_s < 0 ? ", never in AUTO" : "");
        break;
    case CS_VERDICT_FAULT:
        put(o, " (at the end: ");
        put_status_bits(o, s->status);
        put(o, ", in %s)", mode_name(s->mode));
        break;
    default:
        break;
    }
    put(o, ". ");
}

#define TEXT_MAX_EVENTS 12

static void put_events(out_t *o, const cs_summary_t *s)
{
    if (s->n_events == 0)
        return;
    put(o, "Controller: ");
    int shown = s->n_events < TEXT_MAX_EVENTS ? s->n_events : TEXT_MAX_EVENTS;
    for (int i = 0; i < shown; i++)
        put(o, "%st = %.1f s %s: %s", i ? "; " : "", s->events[i].t_s, s->events[i].kind,
            s->events[i].detail);
    const int more = s->n_events - shown + s->events_dropped;
    if (more > 0)
        put(o, "; and %d more event(s)%s", more, s->n_events > shown ? " (in summary.json)" : "");
    if (s->events_dropped)
        put(o, " (%d not recorded: more than %d)", s->events_dropped, CS_SUMMARY_MAX_EVENTS);
    put(o, ". ");
}

void cs_summary_format(const cs_summary_t *s, const cs_summary_meta_t *m, char *buf, size_t len)
{
    out_t o = {buf, len};
    buf[0] = '\0';
    put(&o, "%s: ", m->scenario);
    if (m->error)
        put(&o, "STOPPED BY AN ERROR at t = %.1f s of %.1f s (%s). ", s->t_s, m->duration_s, m->error);
    else if (m->interrupted_by)
        put(&o, "INTERRUPTED by %s at t = %.1f s of %.1f s. ",
            m->interrupted_by == SIGINT ? "SIGINT" : "SIGTERM", s->t_s, m->duration_s);
    else
        put(&o, "completed %.1f s. ", s->t_s);
    put_verdict(&o, s, cs_summary_verdict(s, m));
    if (s->ticks == 0) {
        put(&o, "No control tick was completed. Wall time %.2f s.", m->wall_s);
        return;
    }
    const int diverged = cs_summary_diverged(s, m);
    if (diverged)
        put(&o,
            "DIVERGED: explicit RK4 went past its drag-stiffness limit at t = %.1f s and the state blew up "
            "(last tension %.3g N): the values after t = %.1f s are not physical. ",
            s->stiff_onset_t_s, s->tension_n, s->stiff_onset_t_s);
    else {
        put(&o,
            "Final scope %.2f m (%.1f ft) vs goal %.2f m (%.1f ft), %+.3f %%; final tension %.1f N (%.2f lb) "
            "vs goal %.1f N (%.2f lb), %+.2f %%. ",
            s->scope_m, s->scope_m / M_PER_FT, s->scope_goal_m, s->scope_goal_m / M_PER_FT,
            pct(s->scope_m, s->scope_goal_m), s->tension_n, s->tension_n / N_PER_LBF, s->tension_goal_n,
            s->tension_goal_n / N_PER_LBF, pct(s->tension_n, s->tension_goal_n));
        double ts = cs_summary_settling_time(s);
        if (ts >= 0) {
            put(&o,
                "Settled (scope within %.1f %%, tension within %.0f %%, in AUTO on the commanded goals) at t "
                "= %.1f s",
                100 * CS_SETTLE_SCOPE_FRAC, 100 * CS_SETTLE_TENSION_FRAC, ts);
            if (s->step_t_s > s->first_t_s)
                put(&o, ", %.1f s after the scope goal changed at t = %.1f s", ts - s->step_t_s, s->step_t_s);
            put(&o, ". ");
        } else
            put(&o,
                "Not settled (scope within %.1f %%, tension within %.0f %%, in AUTO on the commanded goals) "
                "by the "
                "end. ",
                100 * CS_SETTLE_SCOPE_FRAC, 100 * CS_SETTLE_TENSION_FRAC);
        put(&o, "Tension %.1f..%.1f N, RMS error %.2f N. ", s->tension_min_n, s->tension_max_n,
            sqrt(s->tension_sq_error_sum_n2 / s->ticks));
        if (s->stat_ticks > 0) {
            int waves = 0;
            const double sig = cs_summary_significant_tension(s, &waves);
            put(&o, "Tension from t = %.1f s: mean %.1f N, standard deviation %.2f N, maximum %.1f N",
                s->stat_from_t_s, s->stat_mean_n, cs_summary_tension_std(s), s->stat_max_n);
            if (isfinite(sig))
                put(&o, ", significant %.1f N (mean of the highest third of %d wave peaks%s)", sig, waves,
                    s->peaks_dropped ? ", later waves not kept" : "");
            else
                put(&o, ", significant: none (%d wave(s) about the goal, fewer than 3)", waves);
            put(&o, ". ");
        }
        if (s->cross_track_ticks > 0)
            put(&o, "Cross-track error after t = %.0f s: at most %.2f m. ", CS_CROSS_TRACK_FROM_S,
                s->cross_track_max_m);
        double step = fabs(s->step_goal_m - s->step_start_scope_m);
        put(&o, "Scope overshoot %.3f m", s->overshoot_m);
        if (step > 1.0)
            put(&o, " (%.2f %% of the %.1f m step)", 100 * s->overshoot_m / step, step);
        put(&o, ". ");
        if (s->peak_constraint_error_t_s >= 0)
            put(&o, "Peak constraint error after t = %.1f s: %.3g mm (at t = %.1f s). ", s->transient_s,
                1e3 * s->peak_constraint_error_m, s->peak_constraint_error_t_s);
    }
    put_events(&o, s);
    if (m->commands_unused > 0)
        put(&o, "%d [commands] line(s) after the end of the run were not used. ", m->commands_unused);
    put(&o, "Lambda solve: %ld iterations (%.2f per tick, max %d), %d failures. ", s->lambda_iterations,
        (double)s->lambda_iterations / s->ticks, s->max_lambda_iterations, s->lambda_failures);
    const double safe_dt_s = cs_summary_safe_dt_s(s, m);
    if (safe_dt_s >= 0) {
        /* The step goes on past the limit (RK4 may stay bounded for a while),
         * so the user must be told that the numbers are not to be trusted. */
        /* Only RK4 counts stiff steps. The advice is a step the parser
         * accepts (a divisor of 0.1 s that prints exactly), or none. */
        const double rate_per_s = advice_rate_per_s(s, m);
        const double advice_dt_s = safe_dt_s;
        put(&o,
            "WARNING: %ld steps exceeded explicit RK4's drag-stiffness limit (%s drag rate %.1f /s x dt "
            "%.4g s = %.2f > %.3f): results after them are not accurate and may diverge; ",
            s->stiff_steps, diverged ? "peak before the blow-up," : "peak", rate_per_s, s->dt_s,
            rate_per_s * s->dt_s, CS_RK4_STABLE_RATE_DT);
        if (advice_dt_s > 0)
            put(&o, "use integrator = extrapolated (stable at any step), or RK4 with dt_s = %g s. ",
                advice_dt_s);
        else
            put(&o,
                "use integrator = extrapolated (stable at any step): no RK4 step from %g s up is stable. ",
                CS_DT_MIN_S);
    }
    double sim_s = s->t_s - s->first_t_s;
    put(&o, "Wall time %.2f s (CPU %.2f s; initial state %.2f s before)", m->wall_s, m->cpu_s,
        m->init_wall_s);
    if (m->wall_s >= CS_SUMMARY_MIN_WALL_S && m->cpu_s >= CS_SUMMARY_MIN_WALL_S)
        put(&o, ", real-time factor %.1fx (%.1fx on CPU time).", sim_s / m->wall_s, sim_s / m->cpu_s);
    else
        put(&o, " (too short to measure a real-time factor).");
}
