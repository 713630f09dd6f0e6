/* `cablesim envelope SCENARIO --out DIR`: the steady tow over a grid of ship
 * speeds and vehicle depths from the scenario's cable, vehicle, ship and
 * current (cs_steady_solve, the solver of the steady start), each point's
 * feasible tension range, and the goals a policy picks: DIR/envelope.csv,
 * DIR/goal_table.ini (a [goal_table] the controller loads as it is) and
 * DIR/envelope.png (tools/plot/plot_envelope.py). */
#ifndef CABLESIM_ENVELOPE_H
#define CABLESIM_ENVELOPE_H

#include "cablesim/system.h"

typedef struct {
    int fixed_tension; /* 1: tension_n at every point; 0: the largest the thrust margin allows */
    double tension_n;
    double thrust_margin; /* fraction of the vehicle's thrust kept in reserve, [0, 1) */
    double tension_cap_n; /* > 0: the margin policy's tension at most this */
    int fixed_scope;      /* 1: scope_m at every point; 0: the scope that gives standoff_m */
    double scope_m, standoff_m;
    double min_ship_angle_deg;
    double tension_max_n; /* the controller's ceiling (render - hysteresis - 0.01 N) */
} cs_envelope_policy_t;

typedef struct {
    double ship_speed_mps, depth_m;
    int feasible;
    int have_state; /* the numbers below describe a steady tow (else none exists at the goal) */
    double scope_goal_m, tension_goal_n;
    double tension_min_n, tension_max_n; /* the feasible range at scope_goal_m (0, 0: none) */
    double standoff_m, lateral_m, thrust_n, vertical_force_n, tip_angle_deg, ship_angle_deg,
        ship_depression_deg, tow_tension_n;
    char reason[240];
} cs_envelope_point_t;

/* One grid point under the policy (every number from cs_steady_solve). */
void cs_envelope_point(const cs_system_model_t *m, const cs_envelope_policy_t *pol, double speed_mps,
                       double depth_m, cs_envelope_point_t *pt);

/* The subcommand; argv[0] is "envelope". Exit status. */
int cs_envelope_main(int argc, char **argv);

#endif
