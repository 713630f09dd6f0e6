/* What would work: for a goal the steady tow cannot hold (cs_steady_solve),
 * the nearest goals it can, each found by bracketing and bisection on the
 * same solver: the tension range at the goal's speed, depth and scope; the
 * highest speed at the goal's tension; the thrust the goal needs; the
 * scope nearest the goal's at its tension. `cablesim feasible SCENARIO` asks it
 * of every goal a run commands in AUTO. */
#ifndef CABLESIM_APP_FEASIBLE_H
#define CABLESIM_APP_FEASIBLE_H

#include <stddef.h>

#include "cablemgr/cablemgr.h"
#include "cablesim/sys_parts.h"
#include "cablesim/system.h"

/* The window the answers must also fit: the controller's. */
typedef struct {
    double scope_min_m, scope_max_m; /* [controller] scope_min_m, scope_max_m */
    double tension_max_n;            /* below render_n - render_hysteresis_n */
    double thrust_limit_n;           /* > 0: usable thrust (a margin kept); 0: the vehicle's max_thrust_n */
} cs_feasible_limits_t;

/* The controller's window from its parameters (no thrust margin). */
void cs_feasible_limits_from(const cm_params_t *params, cs_feasible_limits_t *lim);

typedef struct {
    int feasible; /* the goal itself */
    char reason[240];
    int have_tension; /* a feasible tension exists at the goal's speed, depth and scope */
    double tension_lo_n, tension_hi_n;
    int have_speed; /* a feasible speed between 0 and the goal's, at its tension and scope */
    double speed_max_mps;
    int have_thrust; /* the steady tow exists and only the thrust is short */
    double thrust_needed_n;
    int have_scope;           /* a feasible scope at the goal's tension (within the payout counter's range) */
    double scope_m;           /* the nearest to the goal's: the shortest above it or the longest below */
    double scope_window_m[2]; /* the controller's, which the answer is compared with */
} cs_feasible_answer_t;

/* Answers for goal (speed, depth, scope, tension, lateral offset). 0, or -1
 * on bad input (why in a->reason). About 60 steady-tow solves when the goal is
 * infeasible, one when it is feasible. */
int cs_feasible_nearest(const cs_system_model_t *m, const cs_steady_req_t *goal,
                        const cs_feasible_limits_t *lim, cs_feasible_answer_t *a);

/* "what would work: ..." on one line (no newline); "" for a feasible goal. */
void cs_feasible_format(const cs_feasible_answer_t *a, const cs_steady_req_t *goal, char *buf, size_t len);

/* `cablesim feasible SCENARIO`; argv[0] is "feasible". Exit status: 0 every
 * goal feasible, 3 one is not (the answers on stdout), 1 error, 2 bad command
 * line. */
int cs_feasible_main(int argc, char **argv);

#endif
