/* Each integrator's step rule, checked before a run (sim/PARAMETERS.md,
 * "Step size and its limits"). The stiff-stable integrators (extrapolated,
 * semi-implicit) take any accepted step; the explicit RK4 reference needs
 * dt <= 0.02 s (the drag relaxation of a towed cable) and
 * dt <= RK4_WAVE_RULE * L / c, with L the shortest rods the run has (its
 * least scope / n) and c = sqrt(T / mu_n) the speed of transverse waves at the
 * highest tension it starts at or commands. Measured on the deployment
 * (sim/PARAMETERS.md): 10 s runs diverge from dt c / L = 0.80 (n = 188 at
 * 20 ms, 2.7 s in) and run at 0.79 and below; the rule keeps 0.70, room for
 * the tension's rise in a transient (c grows with its square root). */
#ifndef CABLESIM_APP_STEP_RULE_H
#define CABLESIM_APP_STEP_RULE_H

#include <stddef.h>

#include "cablemgr/cablemgr.h"
#include "scenario.h"

#define RK4_DRAG_DT_MAX_S 0.02
#define RK4_WAVE_RULE 0.70
/* the fast winch's tension mode: k (EA/L) dt below it (2 is the bound: a
 * margin for the lag and the tension's spread at sea) */
#define DRIVE_LOOP_RULE 1.5

typedef struct {
    double rod_m, tension_n, wave_speed_mps;
    double dt_max_s;       /* the rule's bound */
    double dt_suggested_s; /* the largest step the parser accepts within it */
    int n_max;             /* the most rods at the scenario's step within it */
} cs_step_rule_t;

/* The RK4 bound for the scenario's cable, scopes and tensions. */
void cs_rk4_step_rule(const cs_scenario_t *sc, const cm_params_t *p, cs_step_rule_t *r);

/* 0 when the scenario's integrator and step keep their rule, else -1 with
 * the bound, the numbers and what to change in err. */
int cs_step_rule_check(const cs_scenario_t *sc, const cm_params_t *p, char *err, size_t err_len);

#endif
