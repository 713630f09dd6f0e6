/* The run's outcome, computed once: every view (summary.txt, summary.json,
 * --expect) reads the verdict, the settling time, the divergence and the
 * step advice from here. */
#include "outcome.h"
#include "cablesim/system.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cablemgr/cablemgr.h"
#include "cablemgr/cm_status.h"

cs_verdict_t cs_summary_verdict(const cs_summary_t *s, const cs_summary_meta_t *m)
{
    cs_outcome_t o;
    cs_outcome_compute(s, m, &o);
    return o.verdict;
}

static const char *const VERDICT_NAMES[CS_VERDICT_COUNT] = {
    "settled",          "not_settled", "too_short",   "never_auto",
    "command_rejected", "fault",       "interrupted", "failed"};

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

int cs_summary_diverged(const cs_summary_t *s, const cs_summary_meta_t *m)
{
    return m->error && s->stiff_onset_t_s >= 0;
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

void cs_outcome_rule(const cs_system_model_t *model, const cm_params_t *p, double duration_s,
                     cs_summary_rule_t *rule)
{
    memset(rule, 0, sizeof *rule);
    /* the law's time constants (cm_params.h: K_V in 1e-6 /s, K_T in 1e-9
     * (m/s)/N, K_I in 1e-12 (m/s)/(N s)) and the winch's lag */
    const struct {
        double s;
        const char *what;
    } tau[] = {
        {p->kv_uhz > 0 ? 1e6 / p->kv_uhz : 0, "the scope loop's 1/K_V"},
        {p->ki_pmps_per_ns > 0 ? 1e3 * p->kt_nmps_per_n / p->ki_pmps_per_ns : 0,
         "the tension loop's integral time K_T/K_I"},
        {model->winch.time_constant_s, "the winch's rate lag"},
    };
    for (size_t i = 0; i < sizeof tau / sizeof tau[0]; i++)
        if (tau[i].s > rule->slowest_s) {
            rule->slowest_s = tau[i].s;
            snprintf(rule->slowest_what, sizeof rule->slowest_what, "%s", tau[i].what);
        }
    rule->dwell_s = rule->slowest_s;
    rule->slack_frac = CS_SLACK_FRAC;
    if (model->waves.hs_m > 0) {
        rule->sea = 1;
        rule->wave_groups_s = CS_SEA_WAVE_GROUPS * CS_WAVES_PER_GROUP * model->waves.tp_s;
        if (rule->wave_groups_s > rule->dwell_s)
            rule->dwell_s = rule->wave_groups_s;
        rule->tension_std_max_frac = CS_SEA_TENSION_STD_MAX_FRAC;
    }
    rule->judge_from_t_s = duration_s - rule->dwell_s;
}

static double pct(double x, double ref)
{
    return ref != 0 ? 100.0 * (x - ref) / ref : 0.0;
}

static int check(cs_outcome_t *o, const char *name, int pass, double value, double limit, const char *fmt,
                 ...)
{
    if (o->n_checks >= CS_OUTCOME_MAX_CHECKS)
        return pass;
    cs_check_t *c = &o->checks[o->n_checks++];
    c->name = name;
    c->pass = pass;
    c->value = value;
    c->limit = limit;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(c->text, sizeof c->text, fmt, ap);
    va_end(ap);
    return pass;
}

/* What the controller shows when it did not do as asked: a rejected
 * command, never AUTO, a fault or hold at the end; else 0. */
static cs_verdict_t controller_verdict(const cs_summary_t *s)
{
    if (s->ctrl_ticks && (s->status & CM_ST_OP_REJECTED))
        return CS_VERDICT_COMMAND_REJECTED;
    if (s->first_auto_t_s < 0)
        return CS_VERDICT_NEVER_AUTO;
    if (s->status & (CS_FAULT_BITS | CM_ST_SAFE_HOLD | CM_ST_RENDER))
        return CS_VERDICT_FAULT;
    return CS_VERDICT_SETTLED;
}

/* Calm water: the bands at the end, held for the rule's dwell. */
static cs_verdict_t judge_calm(const cs_summary_t *s, cs_outcome_t *o)
{
    const cs_summary_rule_t *r = &s->rule;
    const double run_s = s->t_s - s->first_t_s;
    /* the settling tick counts: a stay from t = a to the end t = b dwells b - a */
    o->dwell_s = o->settle_s >= 0 ? s->t_s - o->settle_s : -1;
    const int held = o->dwell_s >= r->dwell_s - 1e-6;
    if (o->settle_s >= 0)
        check(o, "dwell", held, o->dwell_s, r->dwell_s,
              "in the bands from t = %.1f s to the end, %.1f s (the rule: at least %.1f s, %s)", o->settle_s,
              o->dwell_s, r->dwell_s, r->slowest_what[0] ? r->slowest_what : "no rule");
    else
        check(o, "dwell", 0, 0, r->dwell_s, "not in the bands, in AUTO on the commanded goals, at the end");
    if (o->settle_s >= 0)
        return held ? CS_VERDICT_SETTLED : CS_VERDICT_TOO_SHORT;
    const cs_verdict_t c = controller_verdict(s);
    if (c != CS_VERDICT_SETTLED)
        return c;
    if (run_s < r->dwell_s - 1e-6) {
        check(o, "run_length", 0, run_s, r->dwell_s, "the run is %.1f s, shorter than the %.1f s dwell",
              run_s, r->dwell_s);
        return CS_VERDICT_TOO_SHORT;
    }
    return CS_VERDICT_NOT_SETTLED;
}

/* A sea state: the judged window's statistics against their limits. */
static cs_verdict_t judge_sea(const cs_summary_t *s, const cs_summary_meta_t *m, cs_outcome_t *o)
{
    const cs_summary_rule_t *r = &s->rule;
    const cs_window_t *w = &s->win;
    const double from_s = r->judge_from_t_s;
    /* the window must be the statistics' (after the transient) and complete */
    if (from_s < s->transient_s - 1e-6 || w->ticks == 0) {
        check(o, "run_length", 0, m->duration_s, s->transient_s + r->dwell_s,
              "the run is %.1f s; a sea-state verdict needs the %.1f s transient and then %.1f s (%d wave "
              "groups of %d waves at the peak period, or %s, whichever is longer)",
              m->duration_s, s->transient_s, r->dwell_s, CS_SEA_WAVE_GROUPS, CS_WAVES_PER_GROUP,
              r->slowest_what);
        const cs_verdict_t c = controller_verdict(s);
        return c != CS_VERDICT_SETTLED ? c : CS_VERDICT_TOO_SHORT;
    }
    o->win_to_t_s = s->t_s;
    o->win_scope_mean_m = w->scope_sum_m / (double)w->ticks;
    o->win_tension_mean_n = w->tension_mean_n;
    o->win_tension_std_n = sqrt(w->tension_m2_n2 / (double)w->ticks);
    const double sg = w->scope_goal_m, tg = w->tension_goal_n;
    int ok = 1;
    if (w->not_asked_ticks)
        ok &= check(
            o, "controller", 0, (double)w->not_asked_ticks, 0,
            "not in AUTO on the commanded goals, or a fault, hold or rejection, in %ld tick(s) from t = "
            "%.1f s",
            w->not_asked_ticks, w->first_not_asked_t_s);
    else
        check(o, "controller", 1, 0, 0, "in AUTO on the commanded goals with no fault, hold or rejection");
    ok &= check(o, "goals", !w->goal_changed, NAN, NAN, "the goals %s inside the window",
                w->goal_changed ? "changed" : "held");
    const double se = 100 * (o->win_scope_mean_m - sg) / sg, te = 100 * (o->win_tension_mean_n - tg) / tg;
    ok &= check(o, "scope_mean", fabs(se) <= 100 * CS_SETTLE_SCOPE_FRAC, se, 100 * CS_SETTLE_SCOPE_FRAC,
                "mean scope %.2f m, %+.3f %% of the goal %.2f m (band %.1f %%)", o->win_scope_mean_m, se, sg,
                100 * CS_SETTLE_SCOPE_FRAC);
    ok &= check(o, "tension_mean", fabs(te) <= 100 * CS_SETTLE_TENSION_FRAC, te, 100 * CS_SETTLE_TENSION_FRAC,
                "mean tension %.1f N, %+.2f %% of the goal %.1f N (band %.0f %%)", o->win_tension_mean_n, te,
                tg, 100 * CS_SETTLE_TENSION_FRAC);
    const double sd_pct = 100 * o->win_tension_std_n / tg;
    ok &= check(o, "tension_std", sd_pct <= 100 * r->tension_std_max_frac, sd_pct,
                100 * r->tension_std_max_frac,
                "tension standard deviation %.1f N, %.1f %% of the goal (limit %.0f %%)",
                o->win_tension_std_n, sd_pct, 100 * r->tension_std_max_frac);
    ok &= check(o, "over_tension", w->render_ticks == 0, (double)w->render_ticks, 0,
                "over-tension (RENDER): %ld tick(s), maximum tension %.1f N", w->render_ticks,
                w->tension_max_n);
    ok &=
        check(o, "slack", w->slack_ticks == 0 && w->tow_slack_ticks == 0,
              (double)(w->slack_ticks + w->tow_slack_ticks), 0,
              "slack (below %.1f N): %ld tick(s) at the vehicle, %ld at the ship end; minimum tension %.1f N",
              r->slack_frac * tg, w->slack_ticks, w->tow_slack_ticks, w->tension_min_n);
    if (ok)
        return CS_VERDICT_SETTLED;
    const cs_verdict_t c = controller_verdict(s);
    return c != CS_VERDICT_SETTLED ? c : CS_VERDICT_NOT_SETTLED;
}

static cs_verdict_t judge(const cs_summary_t *s, const cs_summary_meta_t *m, cs_outcome_t *o)
{
    if (m->error)
        return CS_VERDICT_FAILED;
    if (m->interrupted_by)
        return CS_VERDICT_INTERRUPTED;
    if (s->ticks == 0)
        return CS_VERDICT_FAILED;
    return s->rule.sea ? judge_sea(s, m, o) : judge_calm(s, o);
}

static int cause_order(const void *pa, const void *pb)
{
    const cs_cause_t *a = pa, *b = pb;
    if (a->k->on != b->k->on)
        return b->k->on - a->k->on;
    if (a->k->on && a->k->since_t_s != b->k->since_t_s)
        return a->k->since_t_s < b->k->since_t_s ? -1 : 1;
    if (a->frac != b->frac)
        return a->frac > b->frac ? -1 : 1;
    return (int)a->lim - (int)b->lim;
}

/* Every limit or condition the run spent a tick in, with its times. */
static void find_causes(const cs_summary_t *s, cs_outcome_t *o)
{
    for (int l = 0; l < CS_LIM_COUNT; l++) {
        const cs_limit_track_t *k = &s->limits[l];
        if (k->ticks == 0)
            continue;
        cs_cause_t *c = &o->causes[o->n_causes++];
        c->lim = (cs_limit_t)l;
        c->k = k;
        c->frac = (double)k->ticks / s->ticks;
    }
    qsort(o->causes, (size_t)o->n_causes, sizeof o->causes[0], cause_order);
    for (int i = 0; i < o->n_causes; i++) {
        cs_cause_t *c = &o->causes[i];
        const cs_limit_track_t *k = c->k;
        int n = snprintf(c->text, sizeof c->text, "%s for %.1f %% of the run, from t = %.1f s",
                         cs_limit_text(c->lim), 100 * c->frac, k->first_t_s);
        if (n < 0 || (size_t)n >= sizeof c->text)
            continue;
        if (k->on && k->stretches == 1)
            snprintf(c->text + n, sizeof c->text - n, " to the end");
        else if (k->on)
            snprintf(c->text + n, sizeof c->text - n,
                     ", in %d stretches, the last from t = %.1f s to the end", k->stretches, k->since_t_s);
        else
            snprintf(c->text + n, sizeof c->text - n, "%s to t = %.1f s",
                     k->stretches > 1 ? " in stretches" : "", k->last_t_s);
    }
}

void cs_outcome_compute(const cs_summary_t *s, const cs_summary_meta_t *m, cs_outcome_t *o)
{
    memset(o, 0, sizeof *o);
    o->acc = s;
    o->meta = m;
    o->has_ticks = s->ticks > 0;
    o->diverged = cs_summary_diverged(s, m);
    o->values = o->has_ticks && !o->diverged; /* a blown-up state's values are not physical */
    o->settle_s = cs_summary_settling_time(s);
    o->goal_changed = o->has_ticks && s->step_t_s > s->first_t_s;
    o->scope_step_m = fabs(s->step_goal_m - s->step_start_scope_m);
    o->overshoot_pct = o->scope_step_m > 1.0 ? 100 * s->overshoot_m / o->scope_step_m : 0;
    o->scope_error_pct = pct(s->scope_m, s->scope_goal_m);
    o->tension_error_pct = pct(s->tension_n, s->tension_goal_n);
    o->tension_rms_error_n = o->has_ticks ? sqrt(s->tension_sq_error_sum_n2 / s->ticks) : 0;
    o->tension_std_n = cs_summary_tension_std(s);
    o->tension_sig_n = cs_summary_significant_tension(s, &o->tension_waves);
    o->tow_std_n = cs_tension_stats_std(&s->tow_stat);
    o->tow_sig_n = cs_tension_stats_significant(&s->tow_stat, &o->tow_waves);
    o->safe_dt_s = cs_summary_safe_dt_s(s, m);
    o->advice_rate_per_s = o->diverged ? s->bounded_drag_rate_per_s : s->peak_drag_rate_per_s;
    o->advice_axial = o->diverged ? s->bounded_axial : s->peak_axial;
    o->lambda_per_tick = o->has_ticks ? (double)s->lambda_iterations / s->ticks : 0;
    o->sim_s = o->has_ticks ? s->t_s - s->first_t_s : 0;
    o->rtf = m->wall_s >= CS_SUMMARY_MIN_WALL_S && m->cpu_s >= CS_SUMMARY_MIN_WALL_S;
    o->rtf_wall = o->rtf ? o->sim_s / m->wall_s : 0;
    o->rtf_cpu = o->rtf ? o->sim_s / m->cpu_s : 0;
    o->verdict = judge(s, m, o);
    if (o->verdict != CS_VERDICT_SETTLED && o->has_ticks)
        find_causes(s, o);
}
