/* Feasibility of every goal a run commands in AUTO, checked before the run
 * with the simulator's steady-tow solver (cs_steady_solve, the one behind the
 * steady start and `cablesim envelope`): each operator goal, and the goal
 * table's at each commanded ship speed and vehicle depth. The controller's
 * own window checks of a goal (scope window, render) are not repeated here. */
#ifndef CABLESIM_GOAL_CHECK_H
#define CABLESIM_GOAL_CHECK_H

#include <stdio.h>

#include "cablemgr/cablemgr.h"
#include "scenario.h"

typedef struct {
    double t_s;
    int line; /* the [commands] line it takes effect at (0: the scenario's initial commands) */
    double ship_speed_mps, depth_m;
    double lateral_offset_m; /* the vehicle's track, to port of the ship's */
    double scope_goal_m, tension_goal_n;
    int scope_from_table, tension_from_table;
} cs_goal_use_t;

/* The distinct goals in force while the operator asks for AUTO, in time
 * order (the table's looked up as the controller does, cm_goal_lookup).
 * Returns how many were found (at most max are stored). */
int cs_goals_in_auto(const cs_scenario_t *sc, const cm_params_t *p, cs_goal_use_t *out, int max);

/* Checks them; one line on f per infeasible goal ("PATH:LINE: goal ...:
 * reason"), each prefixed by prefix. Returns the number infeasible. */
int cs_goals_check(const char *path, const cs_scenario_t *sc, const cm_params_t *p, FILE *f,
                   const char *prefix);

/* Each heading change whose turn (at the ship's turn rate in force) has a
 * radius below the vehicle's stand-off in the steady tow: one warning line
 * on f each ("PATH:LINE: a turn at ..."), prefixed by prefix. Returns how
 * many. */
int cs_turns_check(const char *path, const cs_scenario_t *sc, const cm_params_t *p, FILE *f,
                   const char *prefix);

#endif
