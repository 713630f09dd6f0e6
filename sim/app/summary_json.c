/* summary.json: the summary's numbers for programs (sweeps, CI), one flat
 * object, the unit in every key. Written by hand: a flat object of numbers,
 * strings and one list needs only string escaping and finite checks. */
#include <math.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "cablemgr/cm_status.h"
#include "outcome.h"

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

static void bare_num(json_t *j, double v)
{
    if (isfinite(v))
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

/* PREFIX_intervals, _total_s, _longest_s, _longest_t_s, _max_snap_n,
 * _max_snap_t_s, _not_kept, _at_end_since_t_s and PREFIX_events: a list of
 * {"t_s", "duration_s", "snap_n", "snap_t_s"}. */
static void slack(json_t *j, const char *prefix, const cs_slack_track_t *k)
{
    char name[64];
#define SLACK_KEY(suffix) (snprintf(name, sizeof name, "%s_%s", prefix, suffix), name)
    integer(j, SLACK_KEY("intervals"), k->n + k->not_kept);
    num(j, SLACK_KEY("total_s"), k->total_s, 1);
    num(j, SLACK_KEY("longest_s"), k->longest_s, k->n + k->not_kept > 0);
    num(j, SLACK_KEY("longest_t_s"), k->longest_t_s, k->n + k->not_kept > 0);
    num(j, SLACK_KEY("max_snap_n"), k->max_snap_n, k->max_snap_n >= 0);
    num(j, SLACK_KEY("max_snap_t_s"), k->max_snap_t_s, k->max_snap_n >= 0);
    integer(j, SLACK_KEY("not_kept"), k->not_kept);
    num(j, SLACK_KEY("at_end_since_t_s"), k->start_t_s, k->in_slack);
    key(j, SLACK_KEY("events"));
#undef SLACK_KEY
    raw(j, "[");
    for (int i = 0; i < k->n; i++)
        raw(j, "%s{\"t_s\": %.17g, \"duration_s\": %.17g, \"snap_n\": %.17g, \"snap_t_s\": %.17g}",
            i ? ", " : "", k->ev[i].t_s, k->ev[i].duration_s, k->ev[i].snap_n, k->ev[i].snap_t_s);
    raw(j, "]");
}

size_t cs_outcome_json(const cs_outcome_t *o, int exit_status, char *buf, size_t len)
{
    const cs_summary_t *s = o->acc;
    const cs_summary_meta_t *m = o->meta;
    json_t j = {buf, len, 0, 1};
    if (len)
        buf[0] = '\0';
    const int ticks = o->has_ticks, values = o->values;
    const double settle_s = o->settle_s;
    const int rtf = o->rtf && ticks;

    raw(&j, "{");
    key(&j, "verdict");
    str(&j, cs_verdict_name(o->verdict));
    boolean(&j, "settled", o->verdict == CS_VERDICT_SETTLED);
    integer(&j, "exit_status", exit_status);
    string_or_null(&j, "scenario", m->scenario);
    string_or_null(&j, "error", m->error);
    string_or_null(&j, "interrupted_by",
                   m->interrupted_by ? (m->interrupted_by == SIGINT ? "SIGINT" : "SIGTERM") : NULL);
    boolean(&j, "diverged", o->diverged);
    /* a settling time only in calm water, for a stay long enough to show it
     * (a sea state is judged on its statistics, not on a last entry into
     * the bands); an interrupted run keeps the one it had */
    const int settled_calm = o->verdict != CS_VERDICT_TOO_SHORT && !s->rule.sea && settle_s >= 0;
    num(&j, "settle_time_s", settle_s, settled_calm);
    num(&j, "settle_after_goal_change_s", settle_s - s->step_t_s, settled_calm && o->goal_changed);
    num(&j, "goal_change_t_s", s->step_t_s, o->goal_changed);
    num(&j, "settle_scope_band_pct", 100 * CS_SETTLE_SCOPE_FRAC, 1);
    num(&j, "settle_tension_band_pct", 100 * CS_SETTLE_TENSION_FRAC, 1);
    /* the rule the verdict applied, and how the run met it */
    num(&j, "in_bands_from_t_s", settle_s, !s->rule.sea && settle_s >= 0);
    num(&j, "dwell_s", o->dwell_s, !s->rule.sea && settle_s >= 0);
    num(&j, "rule_dwell_s", s->rule.dwell_s, 1);
    num(&j, "rule_slowest_time_constant_s", s->rule.slowest_s, s->rule.slowest_s > 0);
    string_or_null(&j, "rule_slowest_time_constant", s->rule.slowest_what[0] ? s->rule.slowest_what : NULL);
    boolean(&j, "sea_state", s->rule.sea);
    const int win = s->rule.sea && o->win_to_t_s > 0;
    num(&j, "judged_from_t_s", s->win.from_t_s, win);
    num(&j, "judged_scope_mean_m", o->win_scope_mean_m, win);
    num(&j, "judged_tension_mean_n", o->win_tension_mean_n, win);
    num(&j, "judged_tension_std_n", o->win_tension_std_n, win);
    num(&j, "judged_tension_std_pct", 100 * o->win_tension_std_n / s->win.tension_goal_n, win);
    num(&j, "judged_tension_min_n", s->win.tension_min_n, win);
    num(&j, "judged_tension_max_n", s->win.tension_max_n, win);
    num(&j, "judged_tension_std_limit_pct", 100 * s->rule.tension_std_max_frac, s->rule.sea);
    num(&j, "slack_level_frac", s->rule.slack_frac, s->rule.slack_frac > 0);
    key(&j, "criteria");
    raw(&j, "[");
    for (int i = 0; i < o->n_checks; i++) {
        const cs_check_t *c = &o->checks[i];
        raw(&j, "%s\n    {\"name\": ", i ? "," : "");
        str(&j, c->name);
        raw(&j, ", \"pass\": %s, \"value\": ", c->pass ? "true" : "false");
        bare_num(&j, c->value);
        raw(&j, ", \"limit\": ");
        bare_num(&j, c->limit);
        raw(&j, ", \"detail\": ");
        str(&j, c->text);
        raw(&j, "}");
    }
    raw(&j, "%s]", o->n_checks ? "\n  " : "");
    num(&j, "scope_step_m", o->scope_step_m, ticks);
    num(&j, "scope_overshoot_m", s->overshoot_m, values);
    num(&j, "scope_overshoot_pct", o->overshoot_pct, values && o->scope_step_m > 1.0);
    num(&j, "final_scope_m", s->scope_m, values);
    num(&j, "scope_goal_m", s->scope_goal_m, ticks);
    num(&j, "scope_error_m", s->scope_m - s->scope_goal_m, values);
    num(&j, "scope_error_pct", o->scope_error_pct, values);
    num(&j, "final_tension_n", s->tension_n, values);
    num(&j, "tension_goal_n", s->tension_goal_n, ticks);
    num(&j, "tension_error_n", s->tension_n - s->tension_goal_n, values);
    num(&j, "tension_error_pct", o->tension_error_pct, values);
    num(&j, "tension_min_n", s->tension_min_n, values);
    num(&j, "tension_max_n", s->tension_max_n, values);
    num(&j, "tension_rms_error_n", o->tension_rms_error_n, values);
    /* the tension statistics over the ticks from transient_s on (README: "3-D runs") */
    const int stats = values && s->stat.ticks > 0;
    num(&j, "tension_stats_from_t_s", s->stat.from_t_s, stats);
    num(&j, "tension_mean_n", s->stat.mean_n, stats);
    num(&j, "tension_std_n", o->tension_std_n, stats);
    num(&j, "tension_stats_max_n", s->stat.max_n, stats);
    num(&j, "tension_significant_n", o->tension_sig_n, stats);
    integer(&j, "tension_waves", o->tension_waves);
    integer(&j, "tension_waves_not_kept", s->stat.peaks_dropped);
    /* the plant at the end */
    num(&j, "final_standoff_m", s->standoff_m, values && s->geometry_ticks > 0);
    num(&j, "final_departure_angle_deg", s->departure_deg, values && s->geometry_ticks > 0);
    num(&j, "final_tow_tension_n", s->tow_tension_n, values);
    if (s->stretch_ticks > 0) { /* an elastic cable's only: the inextensible summary keeps its keys */
        num(&j, "final_stretched_length_m", s->stretched_length_m, values);
        num(&j, "final_stretch_m", s->stretch_m, values);
        num(&j, "stretch_max_m", s->stretch_max_m, values);
        num(&j, "stretch_max_t_s", s->stretch_max_t_s, values);
    }
    num(&j, "final_thrust_n", s->thrust_n, values && s->thrust_available_n > 0);
    num(&j, "thrust_available_n", s->thrust_available_n, s->thrust_available_n > 0);
    num(&j, "final_thrust_pct", s->thrust_available_n > 0 ? 100 * s->thrust_n / s->thrust_available_n : 0,
        values && s->thrust_available_n > 0);
    num(&j, "thrust_max_n", s->thrust_max_n, values && s->thrust_available_n > 0);
    string_or_null(&j, "goals_in_force",
                   !s->ctrl_ticks                 ? NULL
                   : (s->status & CM_ST_OVERRIDE) ? "operator_override"
                                                  : "goal_table");
    /* the ship end's (the tow point's) statistics, as the vehicle's */
    const int tow = values && s->tow_stat.ticks > 0;
    num(&j, "tow_tension_mean_n", s->tow_stat.mean_n, tow);
    num(&j, "tow_tension_std_n", o->tow_std_n, tow);
    num(&j, "tow_tension_stats_max_n", s->tow_stat.max_n, tow);
    num(&j, "tow_tension_significant_n", o->tow_sig_n, tow);
    integer(&j, "tow_tension_waves", o->tow_waves);
    /* slack intervals and their snap loads, at each end */
    num(&j, "slack_snap_window_s", CS_SNAP_WINDOW_S, 1);
    slack(&j, "slack_vehicle", &s->slack);
    slack(&j, "slack_ship", &s->tow_slack);
    num(&j, "cross_track_max_after_120s_m", s->cross_track_max_m, values && s->cross_track_ticks > 0);
    num(&j, "cross_track_abs_max_m", s->cross_track_abs_max_all_m, values);
    num(&j, "constraint_error_max_m", s->peak_constraint_error_m,
        values && s->peak_constraint_error_t_s >= 0);
    num(&j, "constraint_error_max_t_s", s->peak_constraint_error_t_s,
        values && s->peak_constraint_error_t_s >= 0);
    num(&j, "transient_s", s->transient_s, 1);
    integer(&j, "lambda_iterations", s->lambda_iterations);
    num(&j, "lambda_iterations_per_tick", o->lambda_per_tick, ticks);
    integer(&j, "lambda_iterations_max", s->max_lambda_iterations);
    integer(&j, "lambda_failures", s->lambda_failures);
    integer(&j, "stiff_steps", s->stiff_steps);
    num(&j, "peak_drag_rate_per_s", s->peak_drag_rate_per_s, ticks);
    num(&j, "stiff_onset_t_s", s->stiff_onset_t_s, s->stiff_onset_t_s >= 0);
    num(&j, "safe_dt_s", o->safe_dt_s, o->safe_dt_s > 0);
    num(&j, "dt_s", s->dt_s, s->dt_s > 0);
    integer(&j, "ticks", s->ticks);
    num(&j, "end_t_s", s->t_s, ticks);
    num(&j, "sim_time_s", o->sim_s, 1);
    num(&j, "duration_s", m->duration_s, 1);
    num(&j, "wall_time_s", m->wall_s, 1);
    num(&j, "cpu_time_s", m->cpu_s, 1);
    num(&j, "init_wall_time_s", m->init_wall_s, 1);
    num(&j, "real_time_factor", o->rtf_wall, rtf);
    num(&j, "real_time_factor_cpu", o->rtf_cpu, rtf);
    string_or_null(&j, "final_mode",
                   s->ctrl_ticks && s->mode >= 0 && s->mode < 4 ? cs_mode_name(s->mode) : NULL);
    integer(&j, "final_status", s->ctrl_ticks ? (long)s->status : 0);
    boolean(&j, "final_on_goal", s->ctrl_ticks && s->on_goal);
    boolean(&j, "never_auto", s->first_auto_t_s < 0);
    num(&j, "first_auto_t_s", s->first_auto_t_s, s->first_auto_t_s >= 0);
    integer(&j, "commands_rejected", s->commands_rejected);
    integer(&j, "commands_unused", m->commands_unused);
    integer(&j, "events_dropped", s->events_dropped);
    key(&j, "causes");
    raw(&j, "[");
    for (int i = 0; i < o->n_causes; i++) {
        const cs_cause_t *c = &o->causes[i];
        raw(&j, "%s\n    {\"name\": ", i ? "," : "");
        str(&j, cs_limit_name(c->lim));
        raw(&j,
            ", \"fraction\": %.17g, \"first_t_s\": %.17g, \"last_t_s\": %.17g, \"at_end\": %s, "
            "\"since_t_s\": ",
            c->frac, c->k->first_t_s, c->k->last_t_s, c->k->on ? "true" : "false");
        bare_num(&j, c->k->on ? c->k->since_t_s : NAN);
        raw(&j, ", \"stretches\": %d, \"detail\": ", c->k->stretches);
        str(&j, c->text);
        raw(&j, "}");
    }
    raw(&j, "%s]", o->n_causes ? "\n  " : "");
    /* the controller's events, then each cause as an event at its start */
    key(&j, "events");
    raw(&j, "[");
    int n = 0;
    for (int i = 0; i < s->n_events; i++, n++) {
        raw(&j, "%s\n    {\"t_s\": %.17g, \"kind\": ", n ? "," : "", s->events[i].t_s);
        str(&j, s->events[i].kind);
        raw(&j, ", \"detail\": ");
        str(&j, s->events[i].detail);
        raw(&j, "}");
    }
    for (int i = 0; i < o->n_causes; i++, n++) {
        raw(&j, "%s\n    {\"t_s\": %.17g, \"kind\": \"cause\", \"name\": ", n ? "," : "",
            o->causes[i].k->first_t_s);
        str(&j, cs_limit_name(o->causes[i].lim));
        raw(&j, ", \"detail\": ");
        str(&j, o->causes[i].text);
        raw(&j, "}");
    }
    raw(&j, "%s]\n}\n", n ? "\n  " : "");
    return j.total;
}

size_t cs_summary_json(const cs_summary_t *s, const cs_summary_meta_t *m, int exit_status, char *buf,
                       size_t len)
{
    cs_outcome_t o;
    cs_outcome_compute(s, m, &o);
    return cs_outcome_json(&o, exit_status, buf, len);
}
