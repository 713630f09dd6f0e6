#include "step_rule.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cablesim/sys_part.h"

#include "cablesim/system.h"
#include "goal_check.h"

#define PERIOD_S 0.1

/* The largest step the parser takes at or below dt that prints exactly:
 * 0.1 s / k with k = 2^a 5^b (0.02, 0.0125, 0.01, 0.008, ...). */
static double accepted_step_below(double dt)
{
    char why[200];
    for (int k = 1; k <= 1000; k++) {
        int m = k;
        while (m % 2 == 0)
            m /= 2;
        while (m % 5 == 0)
            m /= 5;
        double snapped;
        if (m == 1 && PERIOD_S / k <= dt * (1.0 + 1e-12) &&
            cs_system_dt_check(PERIOD_S / k, &snapped, why, sizeof why) == 0)
            return snapped;
    }
    return CS_DT_MIN_S;
}

void cs_rk4_step_rule(const cs_scenario_t *sc, const cm_params_t *p, cs_step_rule_t *r)
{
    /* the shortest rods and the highest tension of the run: its start and
     * every goal it commands in AUTO */
    double scope = sc->initial_scope_m, tension = sc->initial_tension_n;
    cs_goal_use_t g[CS_SCENARIO_MAX_EVENTS];
    const int n = cs_goals_in_auto(sc, p, g, CS_SCENARIO_MAX_EVENTS);
    for (int i = 0; i < n && i < CS_SCENARIO_MAX_EVENTS; i++) {
        scope = fmin(scope, g[i].scope_goal_m);
        tension = fmax(tension, g[i].tension_goal_n);
    }
    const cs_cable_model_t *c = &sc->model.cable;
    const double mu_n = (c->cable_density_kgpm3 + c->added_mass_coeff * c->water_density_kgpm3) *
                        3.14159265358979 * c->diameter_m * c->diameter_m / 4.0;
    r->rod_m = scope / c->n;
    r->tension_n = tension;
    r->wave_speed_mps = sqrt(fmax(tension, 1e-9) / mu_n);
    r->dt_max_s = fmin(RK4_DRAG_DT_MAX_S, RK4_WAVE_RULE * r->rod_m / r->wave_speed_mps);
    r->dt_suggested_s = accepted_step_below(r->dt_max_s);
    r->n_max = (int)floor(RK4_WAVE_RULE * scope / (r->wave_speed_mps * sc->model.dt_s));
}

/* The fast winch's tension mode is the drive's own loop, k (T_line -
 * T_set), and the simulator samples it at its step (the winch is explicit in
 * it): a sampled integrator on the cable's spring EA/L, stable only while
 * k (EA/L) dt < 2 (firmware/README.md, "At sea"). At k = 0.03 on 1600 ft of
 * the 1 MN tether that is dt < 32.5 ms; at dt 0.1 s the drive swung the
 * tension 2..870 N within 3 s and the run faulted. The least scope of the
 * run is the stiffest. */
static int drive_rule_check(const cs_scenario_t *sc, const cm_params_t *p, char *err, size_t err_len)
{
    const cs_system_model_t *m = &sc->model;
    const cs_part_t *w = cs_part_of(m, CS_PART_WINCH);
    if (!p->tension_mode || !w || strcmp(w->name, "fast") != 0 || !isfinite(m->cable.ea_n))
        return 0;
    double scope = sc->initial_scope_m;
    cs_goal_use_t g[CS_SCENARIO_MAX_EVENTS];
    const int n = cs_goals_in_auto(sc, p, g, CS_SCENARIO_MAX_EVENTS);
    for (int i = 0; i < n && i < CS_SCENARIO_MAX_EVENTS; i++)
        scope = fmin(scope, g[i].scope_goal_m);
    const double k = m->winch_fast.tension_gain_mps_per_n, gain = k * m->cable.ea_n / scope * m->dt_s;
    if (gain < DRIVE_LOOP_RULE)
        return 0;
    snprintf(
        err, err_len,
        "[winch] model = fast in tension mode at dt = %g s: the drive's loop k (T - T_set) is sampled at "
        "the step, and k (EA/L) dt = %.3g x %.3g N / %.1f m x %g s = %.2f must stay below %.1f (stable "
        "below 2, firmware/README.md \"At sea\"): use dt <= %.3g s (dividing 0.1 s, e.g. 0.02)",
        m->dt_s, k, m->cable.ea_n, scope, m->dt_s, gain, DRIVE_LOOP_RULE,
        DRIVE_LOOP_RULE * scope / (k * m->cable.ea_n));
    return -1;
}

int cs_step_rule_check(const cs_scenario_t *sc, const cm_params_t *p, char *err, size_t err_len)
{
    if (drive_rule_check(sc, p, err, err_len) != 0)
        return -1;
    if (sc->model.integrator != CS_INTEGRATOR_RK4)
        return 0; /* stable at any step the parser accepts */
    cs_step_rule_t r;
    cs_rk4_step_rule(sc, p, &r);
    const double dt = sc->model.dt_s;
    if (dt <= r.dt_max_s * (1.0 + 1e-9))
        return 0;
    if (dt > RK4_DRAG_DT_MAX_S * (1.0 + 1e-9) && r.dt_max_s >= RK4_DRAG_DT_MAX_S * (1.0 - 1e-9))
        snprintf(
            err, err_len,
            "integrator rk4 at dt = %g s: the explicit reference needs dt <= %g s (the drag relaxation of "
            "the towed cable, sim/PARAMETERS.md); use dt %g s, or integrator extrapolated (stable at any "
            "step)",
            dt, RK4_DRAG_DT_MAX_S, r.dt_suggested_s);
    else
        snprintf(
            err, err_len,
            "integrator rk4 at dt = %g s: the explicit reference needs dt <= %.3g s here: rods of %.3g m "
            "(the least scope / n = %d) under %.1f N carry waves at %.1f m/s, and RK4 is stable for "
            "dt c / L <= %.2f (sim/PARAMETERS.md); use dt %g s, n <= %d, or integrator extrapolated "
            "(stable at any step)",
            dt, r.dt_max_s, r.rod_m, sc->model.cable.n, r.tension_n, r.wave_speed_mps, RK4_WAVE_RULE,
            r.dt_suggested_s, r.n_max);
    return -1;
}
