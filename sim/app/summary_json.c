/* summary.json: the summary's numbers for programs (sweeps, CI), one flat
 * object, the unit in every key. Written by hand: a flat object of numbers,
 * strings and one list needs only string escaping and finite checks. */
#include <math.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "summary.h"

typedef struct {
    char *p;
    size_t left, total;
    int first;
} json_t;

static void raw(json_t *j, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int k = vsnprintf(j->p, j->left, fmt, ap);
    va_end(ap);
    if (k < 0)
        return;
    j->total += (size_t)k;
    size_t n = (size_t)k < j->left ? (size_t)k : (j->left ? j->left - 1 : 0);
    j->p += n;
    j->left -= n;
}

static void str(json_t *j, const char *s)
{
    raw(j, "\"");
    for (; *s; s++) {
        unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\')
            raw(j, "\\%c", c);
        else if (c < 0x20)
            raw(j, "\\u%04x", c);
        else
            raw(j, "%c", c);
    }
    raw(j, "\"");
}

static void key(json_t *j, const char *k)
{
    raw(j, "%s\n  ", j->first ? "" : ",");
    j->first = 0;
    str(j, k);
    raw(j, ": ");
}

/* A number, or null when it does not exist (not finite, or flagged absent). */
static void num(json_t *j, const char *k, double v, int present)
{
    key(j, k);
    if (present && isfinite(v))
        raw(j, "%.17g", v);
    else
        raw(j, "null");
}

static void integer(json_t *j, const char *k, long v)
{
    key(j, k);
    raw(j, "%ld", v);
}

static void boolean(json_t *j, const char *k, int v)
{
    key(j, k);
    raw(j, v ? "true" : "false");
}

static void string_or_null(json_t *j, const char *k, const char *v)
{
    key(j, k);
    if (v)
        str(j, v);
    else
        raw(j, "null");
}

static double pct(double x, double ref)
{
    return ref != 0 ? 100.0 * (x - ref) / ref : 0.0;
}

size_t cs_summary_json(const cs_summary_t *s, const cs_summary_meta_t *m, int exit_status, char *buf,
                       size_t len)
{
    json_t j = {buf, len, 0, 1};
    if (len)
        buf[0] = '\0';
    const cs_verdict_t v = cs_summary_verdict(s, m);
    const int ticks = s->ticks > 0;
    const int values = ticks && !cs_summary_diverged(s, m); /* a blown-up state's values are not physical */
    const double settle_s = cs_summary_settling_time(s);
    const double step_m = fabs(s->step_goal_m - s->step_start_scope_m);
    const double sim_s = ticks ? s->t_s - s->first_t_s : 0;
    const int rtf = m->wall_s >= CS_SUMMARY_MIN_WALL_S && m->cpu_s >= CS_SUMMARY_MIN_WALL_S && ticks;
    const double safe_dt_s = cs_summary_safe_dt_s(s, m);
    static const char *const modes[] = {"OFF", "AUTO", "MANUAL", "ESTOP"};

    raw(&j, "{");
    key(&j, "verdict");
    str(&j, cs_verdict_name(v));
    boolean(&j, "settled", v == CS_VERDICT_SETTLED);
    integer(&j, "exit_status", exit_status);
    string_or_null(&j, "scenario", m->scenario);
    string_or_null(&j, "error", m->error);
    string_or_null(&j, "interrupted_by",
                   m->interrupted_by ? (m->interrupted_by == SIGINT ? "SIGINT" : "SIGTERM") : NULL);
    boolean(&j, "diverged", cs_summary_diverged(s, m));
    num(&j, "settle_time_s", settle_s, settle_s >= 0);
    num(&j, "settle_after_goal_change_s", settle_s - s->step_t_s,
        settle_s >= 0 && s->step_t_s > s->first_t_s);
    num(&j, "goal_change_t_s", s->step_t_s, ticks && s->step_t_s > s->first_t_s);
    num(&j, "settle_scope_band_pct", 100 * CS_SETTLE_SCOPE_FRAC, 1);
    num(&j, "settle_tension_band_pct", 100 * CS_SETTLE_TENSION_FRAC, 1);
    num(&j, "scope_step_m", step_m, ticks);
    num(&j, "scope_overshoot_m", s->overshoot_m, values);
    num(&j, "scope_overshoot_pct", step_m > 1.0 ? 100 * s->overshoot_m / step_m : 0, values && step_m > 1.0);
    num(&j, "final_scope_m", s->scope_m, values);
    num(&j, "scope_goal_m", s->scope_goal_m, ticks);
    num(&j, "scope_error_m", s->scope_m - s->scope_goal_m, values);
    num(&j, "scope_error_pct", pct(s->scope_m, s->scope_goal_m), values);
    num(&j, "final_tension_n", s->tension_n, values);
    num(&j, "tension_goal_n", s->tension_goal_n, ticks);
    num(&j, "tension_error_n", s->tension_n - s->tension_goal_n, values);
    num(&j, "tension_error_pct", pct(s->tension_n, s->tension_goal_n), values);
    num(&j, "tension_min_n", s->tension_min_n, values);
    num(&j, "tension_max_n", s->tension_max_n, values);
    num(&j, "tension_rms_error_n", ticks ? sqrt(s->tension_sq_error_sum_n2 / s->ticks) : 0, values);
    /* the tension statistics over the ticks from transient_s on (README: "3-D runs") */
    const int stats = values && s->stat_ticks > 0;
    int waves = 0;
    const double sig = cs_summary_significant_tension(s, &waves);
    num(&j, "tension_stats_from_t_s", s->stat_from_t_s, stats);
    num(&j, "tension_mean_n", s->stat_mean_n, stats);
    num(&j, "tension_std_n", cs_summary_tension_std(s), stats);
    num(&j, "tension_stats_max_n", s->stat_max_n, stats);
    num(&j, "tension_significant_n", sig, stats);
    integer(&j, "tension_waves", waves);
    integer(&j, "tension_waves_not_kept", s->peaks_dropped);
    num(&j, "cross_track_max_after_120s_m", s->cross_track_max_m, values && s->cross_track_ticks > 0);
    num(&j, "cross_track_abs_max_m", s->cross_track_abs_max_all_m, values);
    num(&j, "constraint_error_max_m", s->peak_constraint_error_m,
        values && s->peak_constraint_error_t_s >= 0);
    num(&j, "constraint_error_max_t_s", s->peak_constraint_error_t_s,
        values && s->peak_constraint_error_t_s >= 0);
    num(&j, "transient_s", s->transient_s, 1);
    integer(&j, "lambda_iterations", s->lambda_iterations);
    num(&j, "lambda_iterations_per_tick", ticks ? (double)s->lambda_iterations / s->ticks : 0, ticks);
    integer(&j, "lambda_iterations_max", s->max_lambda_iterations);
    integer(&j, "lambda_failures", s->lambda_failures);
    integer(&j, "stiff_steps", s->stiff_steps);
    num(&j, "peak_drag_rate_per_s", s->peak_drag_rate_per_s, ticks);
    num(&j, "stiff_onset_t_s", s->stiff_onset_t_s, s->stiff_onset_t_s >= 0);
    num(&j, "safe_dt_s", safe_dt_s, safe_dt_s > 0);
    num(&j, "dt_s", s->dt_s, s->dt_s > 0);
    integer(&j, "ticks", s->ticks);
    num(&j, "end_t_s", s->t_s, ticks);
    num(&j, "sim_time_s", sim_s, 1);
    num(&j, "duration_s", m->duration_s, 1);
    num(&j, "wall_time_s", m->wall_s, 1);
    num(&j, "cpu_time_s", m->cpu_s, 1);
    num(&j, "init_wall_time_s", m->init_wall_s, 1);
    num(&j, "real_time_factor", rtf ? sim_s / m->wall_s : 0, rtf);
    num(&j, "real_time_factor_cpu", rtf ? sim_s / m->cpu_s : 0, rtf);
    string_or_null(&j, "final_mode", s->ctrl_ticks && s->mode >= 0 && s->mode < 4 ? modes[s->mode] : NULL);
    integer(&j, "final_status", s->ctrl_ticks ? (long)s->status : 0);
    boolean(&j, "final_on_goal", s->ctrl_ticks && s->on_goal);
    boolean(&j, "never_auto", s->first_auto_t_s < 0);
    num(&j, "first_auto_t_s", s->first_auto_t_s, s->first_auto_t_s >= 0);
    integer(&j, "commands_rejected", s->commands_rejected);
    integer(&j, "commands_unused", m->commands_unused);
    integer(&j, "events_dropped", s->events_dropped);
    key(&j, "events");
    raw(&j, "[");
    for (int i = 0; i < s->n_events; i++) {
        raw(&j, "%s\n    {\"t_s\": %.17g, \"kind\": ", i ? "," : "", s->events[i].t_s);
        str(&j, s->events[i].kind);
        raw(&j, ", \"detail\": ");
        str(&j, s->events[i].detail);
        raw(&j, "}");
    }
    raw(&j, "%s]\n}\n", s->n_events ? "\n  " : "");
    return j.total;
}
