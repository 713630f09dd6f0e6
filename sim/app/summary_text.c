/* summary.txt: the outcome (outcome.h) as one paragraph. */
#include "outcome.h"
#include "cablesim/system.h"

#include <math.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>

#include "cablemgr/cm_status.h"

#define M_PER_FT 0.3048
#define N_PER_LBF 4.448222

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

static void put_status_bits(out_t *o, unsigned status)
{
    int n = 0;
    for (size_t i = 0; i < CS_N_WATCHED; i++)
        if (status & CS_WATCHED[i].bit)
            put(o, "%s%s", n++ ? ", " : "", CS_WATCHED[i].name);
}

static void put_verdict(out_t *o, const cs_outcome_t *oc)
{
    const cs_summary_t *s = oc->acc;
    const cs_verdict_t v = oc->verdict;
    put(o, "Verdict: %s", cs_verdict_name(v));
    switch (v) {
    case CS_VERDICT_NOT_SETTLED:
        put(o, " (the controller was in AUTO from t = %.1f s, but the run did not end settled",
            s->first_auto_t_s);
        if (s->rule.sea) {
            /* the sea-state criteria that failed, by name (each with its numbers below) */
            int n = 0;
            for (int i = 0; i < oc->n_checks; i++)
                if (!oc->checks[i].pass)
                    put(o, "%s%s", n++ ? ", " : "; failed: ", oc->checks[i].name);
        }
        put(o, ")");
        break;
    case CS_VERDICT_TOO_SHORT:
        put(o, s->rule.sea
                   ? " (the run ended before the window a sea-state verdict is judged over)"
                   : " (the run ended before it could show the stay in the bands that settled needs)");
        break;
    case CS_VERDICT_NEVER_AUTO:
        put(o, " (the controller was never in AUTO; it ended in %s)", cs_mode_name(s->mode));
        break;
    case CS_VERDICT_COMMAND_REJECTED:
        put(o, " (the controller rejected the operator's last command at t = %.1f s and ended in %s%s)",
            s->last_rejected_t_s, cs_mode_name(s->mode), s->first_auto_t_s < 0 ? ", never in AUTO" : "");
        break;
    case CS_VERDICT_FAULT:
        put(o, " (at the end: ");
        put_status_bits(o, s->status);
        put(o, ", in %s)", cs_mode_name(s->mode));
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

/* A sea state's verdict: the judged window's criteria, each with its
 * numbers, the failed ones named. */
static void put_sea(out_t *w, const cs_outcome_t *o)
{
    const cs_summary_t *s = o->acc;
    const cs_summary_rule_t *r = &s->rule;
    if (o->win_to_t_s <= 0) {
        for (int i = 0; i < o->n_checks; i++)
            put(w, "Too short to judge a sea state: %s. ", o->checks[i].text);
        return;
    }
    put(w,
        "Judged statistically (a sea state) over t = %.1f..%.1f s, the last %.1f s (%d wave groups of %d "
        "waves "
        "at the peak period, or %s, whichever is longer): ",
        s->win.from_t_s, o->win_to_t_s, r->dwell_s, CS_SEA_WAVE_GROUPS, CS_WAVES_PER_GROUP, r->slowest_what);
    for (int i = 0; i < o->n_checks; i++)
        put(w, "%s%s%s", i ? "; " : "", o->checks[i].text, o->checks[i].pass ? "" : " FAILED");
    put(w, ". ");
}

#define TEXT_MAX_CAUSES 8

/* Why the run did not settle: the limits and conditions, the ones set at
 * the end first. */
static void put_causes(out_t *w, const cs_outcome_t *o)
{
    if (o->n_causes == 0)
        return;
    put(w, "Causes: ");
    const int shown = o->n_causes < TEXT_MAX_CAUSES ? o->n_causes : TEXT_MAX_CAUSES;
    for (int i = 0; i < shown; i++)
        put(w, "%s%s", i ? "; " : "", o->causes[i].text);
    if (o->n_causes > shown)
        put(w, "; and %d more (in summary.json)", o->n_causes - shown);
    put(w, ". ");
}

/* A tension's statistics from transient_s on. */
static void put_stats(out_t *w, const char *where, const cs_tension_stats_t *st, double std_n, double sig_n,
                      int waves, const char *about)
{
    put(w, "%s from t = %.1f s: mean %.1f N, standard deviation %.2f N, maximum %.1f N", where, st->from_t_s,
        st->mean_n, std_n, st->max_n);
    if (isfinite(sig_n))
        put(w, ", significant %.1f N (mean of the highest third of %d wave peaks%s)", sig_n, waves,
            st->peaks_dropped ? ", later waves not kept" : "");
    else
        put(w, ", significant: none (%d wave(s) about %s, fewer than 3)", waves, about);
    put(w, ". ");
}

#define TEXT_MAX_SLACK 5

/* An end's slack intervals and the snap loads that ended them (nothing
 * when the cable never went slack there). */
static void put_slack(out_t *w, const char *where, const cs_slack_track_t *k)
{
    const int n = k->n + k->not_kept;
    if (n == 0 && !k->in_slack)
        return;
    put(w,
        "Slack at %s (tension below %.0f %% of the goal): %d interval(s), %.1f s in all, the longest %.1f s "
        "from "
        "t = %.1f s",
        where, 100 * CS_SLACK_FRAC, n, k->total_s, k->longest_s, k->longest_t_s);
    if (k->max_snap_n >= 0)
        put(w, ", the largest snap load %.1f N at t = %.1f s (the peak within %.0f s after a slack ends)",
            k->max_snap_n, k->max_snap_t_s, CS_SNAP_WINDOW_S);
    const int shown = k->n < TEXT_MAX_SLACK ? k->n : TEXT_MAX_SLACK;
    for (int i = 0; i < shown; i++)
        put(w, "%s t = %.1f s for %.1f s, snap %.1f N", i ? ";" : ":", k->ev[i].t_s, k->ev[i].duration_s,
            k->ev[i].snap_n);
    if (n > shown)
        put(w, "; and %d more%s", n - shown, k->n > shown ? " (in summary.json)" : "");
    if (k->in_slack)
        put(w, "; slack at the end, from t = %.1f s", k->start_t_s);
    put(w, ". ");
}

/* Whose goals the controller held at the end. */
static const char *goals_source(const cs_summary_t *s)
{
    return s->ctrl_ticks && (s->status & CM_ST_OVERRIDE) ? "the operator's override" : "the goal table's";
}

/* The plant at the end: the geometry, the ship end's tension and the
 * thrust used against the thrust available. */
static void put_plant(out_t *w, const cs_summary_t *s)
{
    if (s->geometry_ticks > 0)
        put(w,
            "At the end: stand-off %.1f m, the cable leaving the tow point %.1f deg below the horizontal, ",
            s->standoff_m, s->departure_deg);
    else
        put(w, "At the end: ");
    put(w, "tension at the ship end %.1f N", s->tow_tension_n);
    if (s->stretch_ticks > 0)
        put(w,
            "; the elastic cable stretched to %.3f m, %.3f m (%.3f %%) over its unstretched scope, "
            "at most %.3f m (t = %.1f s)",
            s->stretched_length_m, s->stretch_m, 100 * s->stretch_m / s->scope_m, s->stretch_max_m,
            s->stretch_max_t_s);
    if (s->thrust_available_n > 0)
        put(w, "; the vehicle's thrust %.1f N of the %.1f N it has (%.0f %%), at most %.1f N over the run",
            s->thrust_n, s->thrust_available_n, 100 * s->thrust_n / s->thrust_available_n, s->thrust_max_n);
    put(w, ". ");
}

/* The final values against the goals, the settling and the statistics (a
 * run that did not diverge). */
static void put_values(out_t *w, const cs_outcome_t *o)
{
    const cs_summary_t *s = o->acc;
    const int rejected = o->verdict == CS_VERDICT_COMMAND_REJECTED;
    if (rejected)
        /* the goals in force are not the operator's: nothing to compare with */
        put(w,
            "Final scope %.2f m (%.1f ft), final tension %.1f N (%.2f lb); the goals in force (%.2f m, %.1f "
            "N) "
            "are not the operator's: the controller rejected the command. ",
            s->scope_m, s->scope_m / M_PER_FT, s->tension_n, s->tension_n / N_PER_LBF, s->scope_goal_m,
            s->tension_goal_n);
    else
        put(w,
            "Final scope %.2f m (%.1f ft) vs goal %.2f m (%.1f ft), %+.3f %%; final tension %.1f N (%.2f lb) "
            "vs goal %.1f N (%.2f lb), %+.2f %% (the goals in force: %s). ",
            s->scope_m, s->scope_m / M_PER_FT, s->scope_goal_m, s->scope_goal_m / M_PER_FT,
            o->scope_error_pct, s->tension_n, s->tension_n / N_PER_LBF, s->tension_goal_n,
            s->tension_goal_n / N_PER_LBF, o->tension_error_pct, goals_source(s));
    put_plant(w, s);
    if (rejected) {
        put(w, "Tension %.1f..%.1f N. ", s->tension_min_n, s->tension_max_n);
        put_slack(w, "the vehicle", &s->slack);
        put_slack(w, "the ship end", &s->tow_slack);
        return;
    }
    if (s->rule.sea)
        put_sea(w, o);
    else if (o->settle_s >= 0 && o->verdict != CS_VERDICT_TOO_SHORT) {
        put(w,
            "Settled (scope within %.1f %%, tension within %.0f %%, in AUTO on the commanded goals) at t "
            "= %.1f s",
            100 * CS_SETTLE_SCOPE_FRAC, 100 * CS_SETTLE_TENSION_FRAC, o->settle_s);
        if (o->goal_changed)
            put(w, ", %.1f s after the scope goal changed at t = %.1f s", o->settle_s - s->step_t_s,
                s->step_t_s);
        if (s->rule.dwell_s > 0 && o->verdict == CS_VERDICT_SETTLED)
            put(w, "; held for the last %.1f s (the rule: at least %.1f s, %s)", o->dwell_s, s->rule.dwell_s,
                s->rule.slowest_what);
        put(w, ". ");
    } else if (o->settle_s >= 0)
        put(w,
            "In the bands (scope within %.1f %%, tension within %.0f %%, in AUTO on the commanded goals) "
            "from t "
            "= %.1f s, only %.1f s before the end: settled needs them held for %.1f s (%s), to t = %.1f s at "
            "least. ",
            100 * CS_SETTLE_SCOPE_FRAC, 100 * CS_SETTLE_TENSION_FRAC, o->settle_s, o->dwell_s,
            s->rule.dwell_s, s->rule.slowest_what, o->settle_s + s->rule.dwell_s);
    else {
        put(w,
            "Not settled (scope within %.1f %%, tension within %.0f %%, in AUTO on the commanded goals) "
            "by the "
            "end. ",
            100 * CS_SETTLE_SCOPE_FRAC, 100 * CS_SETTLE_TENSION_FRAC);
        if (o->verdict == CS_VERDICT_TOO_SHORT)
            put(w, "The run is %.1f s; settled needs the bands held for %.1f s (%s). ", o->sim_s,
                s->rule.dwell_s, s->rule.slowest_what);
    }
    put(w, "Tension %.1f..%.1f N, RMS error %.2f N. ", s->tension_min_n, s->tension_max_n,
        o->tension_rms_error_n);
    /* the wave statistics only where there are waves, the cross-track
     * error only where the vehicle moved off the track's line */
    if (s->stat.ticks > 0 && s->rule.sea)
        put_stats(w, "Tension", &s->stat, o->tension_std_n, o->tension_sig_n, o->tension_waves, "the goal");
    if (s->tow_stat.ticks > 0 && s->rule.sea)
        put_stats(w, "At the ship end (the tow point)", &s->tow_stat, o->tow_std_n, o->tow_sig_n,
                  o->tow_waves, "its running mean");
    put_slack(w, "the vehicle", &s->slack);
    put_slack(w, "the ship end", &s->tow_slack);
    if (s->cross_track_ticks > 0 && s->cross_track_abs_max_all_m > 0)
        put(w, "Cross-track error after t = %.0f s: at most %.2f m. ", CS_CROSS_TRACK_FROM_S,
            s->cross_track_max_m);
    put(w, "Scope overshoot %.3f m", s->overshoot_m);
    if (o->scope_step_m > 1.0)
        put(w, " (%.2f %% of the %.1f m step)", o->overshoot_pct, o->scope_step_m);
    put(w, ". ");
    if (s->peak_constraint_error_t_s >= 0)
        put(w, "Peak constraint error after t = %.1f s: %.3g mm (at t = %.1f s). ", s->transient_s,
            1e3 * s->peak_constraint_error_m, s->peak_constraint_error_t_s);
}

/* The step went on past RK4's limit (RK4 may stay bounded for a while), so
 * the user must be told that the numbers are not to be trusted. Only RK4
 * counts stiff steps; the advice is a step the parser accepts (a divisor of
 * 0.1 s that prints exactly), or none. */
static void put_stiff_warning(out_t *w, const cs_outcome_t *o)
{
    const cs_summary_t *s = o->acc;
    /* which rate bound it: the drag's, or the elastic cable's highest axial
     * mode (sim/src/cable/README.md, "The elastic cable's axial modes") */
    const char *what = o->advice_axial ? "axial" : "drag";
    put(w,
        "WARNING: %ld steps exceeded explicit RK4's %s-stiffness limit (%s %s rate %.1f /s x dt "
        "%.4g s = %.2f > %.3f): results after them are not accurate and may diverge; ",
        s->stiff_steps, what, o->diverged ? "peak before the blow-up," : "peak", what, o->advice_rate_per_s,
        s->dt_s, o->advice_rate_per_s * s->dt_s, CS_RK4_STABLE_RATE_DT);
    if (o->safe_dt_s > 0)
        put(w, "use integrator = extrapolated (stable at any step), or RK4 with dt_s = %g s. ", o->safe_dt_s);
    else
        put(w, "use integrator = extrapolated (stable at any step): no RK4 step from %g s up is stable. ",
            CS_DT_MIN_S);
}

void cs_outcome_text(const cs_outcome_t *o, char *buf, size_t len)
{
    const cs_summary_t *s = o->acc;
    const cs_summary_meta_t *m = o->meta;
    out_t out = {buf, len};
    out_t *const w = &out;
    buf[0] = '\0';
    put(w, "%s: ", m->scenario);
    if (m->error)
        put(w, "STOPPED BY AN ERROR at t = %.1f s of %.1f s (%s). ", s->t_s, m->duration_s, m->error);
    else if (m->interrupted_by)
        put(w, "INTERRUPTED by %s at t = %.1f s of %.1f s. ",
            m->interrupted_by == SIGINT ? "SIGINT" : "SIGTERM", s->t_s, m->duration_s);
    else
        put(w, "completed %.1f s. ", s->t_s);
    put_verdict(w, o);
    if (!o->has_ticks) {
        put(w, "No control tick was completed. Wall time %.2f s.", m->wall_s);
        return;
    }
    if (o->diverged)
        put(w,
            "DIVERGED: explicit RK4 went past its %s-stiffness limit at t = %.1f s and the state blew up "
            "(last tension %.3g N): the values after t = %.1f s are not physical. ",
            o->advice_axial ? "axial" : "drag", s->stiff_onset_t_s, s->tension_n, s->stiff_onset_t_s);
    else
        put_values(w, o);
    put_causes(w, o);
    put_events(w, s);
    if (m->commands_unused > 0)
        put(w, "%d [commands] line(s) after the end of the run were not used. ", m->commands_unused);
    put(w, "Lambda solve: %ld iterations (%.2f per tick, max %d), %d failures. ", s->lambda_iterations,
        o->lambda_per_tick, s->max_lambda_iterations, s->lambda_failures);
    if (o->safe_dt_s >= 0)
        put_stiff_warning(w, o);
    put(w, "Wall time %.2f s (CPU %.2f s; initial state %.2f s before)", m->wall_s, m->cpu_s, m->init_wall_s);
    if (o->rtf)
        put(w, ", real-time factor %.1fx (%.1fx on CPU time).", o->rtf_wall, o->rtf_cpu);
    else
        put(w, " (too short to measure a real-time factor).");
}

void cs_summary_format(const cs_summary_t *s, const cs_summary_meta_t *m, char *buf, size_t len)
{
    cs_outcome_t o;
    cs_outcome_compute(s, m, &o);
    cs_outcome_text(&o, buf, len);
}
