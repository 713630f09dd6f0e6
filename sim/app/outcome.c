/* The run's outcome, computed once: every view (summary.txt, summary.json,
 * --expect) reads the verdict, the settling time, the divergence and the
 * step advice from here. */
#include "cablesim/outcome.h"
#include "cablesim/system.h"

#include <math.h>
#include <string.h>

#include "cablemgr/cablemgr.h"
#include "cablemgr/cm_status.h"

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
    if (s->status & (CS_FAULT_BITS | CM_ST_SAFE_HOLD | CM_ST_RENDER))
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

static double pct(double x, double ref)
{
    return ref != 0 ? 100.0 * (x - ref) / ref : 0.0;
}

void cs_outcome_compute(const cs_summary_t *s, const cs_summary_meta_t *m, cs_outcome_t *o)
{
    memset(o, 0, sizeof *o);
    o->acc = s;
    o->meta = m;
    o->verdict = cs_summary_verdict(s, m);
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
    o->safe_dt_s = cs_summary_safe_dt_s(s, m);
    o->advice_rate_per_s = o->diverged ? s->bounded_drag_rate_per_s : s->peak_drag_rate_per_s;
    o->lambda_per_tick = o->has_ticks ? (double)s->lambda_iterations / s->ticks : 0;
    o->sim_s = o->has_ticks ? s->t_s - s->first_t_s : 0;
    o->rtf = m->wall_s >= CS_SUMMARY_MIN_WALL_S && m->cpu_s >= CS_SUMMARY_MIN_WALL_S;
    o->rtf_wall = o->rtf ? o->sim_s / m->wall_s : 0;
    o->rtf_cpu = o->rtf ? o->sim_s / m->cpu_s : 0;
}
