/* The pieces of the system that do not need the cable: ship (Fig. 4), winch
 * (Fig. 6) and UUV (Fig. 5) right-hand sides, the lambda solve of the tip
 * constraint (Eqs. 30-33) on a given G, H, and the continuum steady-tow shape
 * used to start the steady-state relaxation. Pure functions, no allocation. */
#ifndef CABLESIM_SYS_PARTS_H
#define CABLESIM_SYS_PARTS_H

#include "cablesim/system.h"

/* Ship speed derivative: first-order lag to the command. */
double cs_ship_accel(const cs_ship_model_t *m, double speed_mps, double speed_cmd_mps);

typedef struct {
    double pos_m[2]; /* ship's reference point, x-y */
    double heading_rad, yaw_rate_rps;
    double speed_mps; /* over ground, along the heading */
} cs_ship_state_t;

/* The turn-rate limit in force for a commanded limit (0 or above the model's:
 * the model's). */
double cs_ship_turn_limit(const cs_ship_model_t *m, double turn_rate_cmd_rps);
/* Yaw acceleration: the autopilot's rate command heading_gain x (command -
 * heading), limited to +-turn_limit_rps, followed through the first-order
 * lag yaw_time_constant_s. Headings are not wrapped: a command of -180 deg
 * from 0 turns to starboard, +180 deg to port. */
double cs_ship_yaw_accel(const cs_ship_model_t *m, double heading_rad, double yaw_rate_rps,
                         double heading_cmd_rad, double turn_limit_rps);
/* The tow point (model tow_point_m, ship frame) on the turning hull: its
 * inertial position, velocity (V e + w x r) and acceleration (V' e + V r n +
 * r' z x r - r^2 r: the speed's, the turning track's, the lever arm's
 * tangential and centripetal terms), for the ship's speed and yaw
 * accelerations. */
void cs_ship_tow_kinematics(const cs_ship_model_t *m, const cs_ship_state_t *s, double speed_acc_mps2,
                            double yaw_acc_rps2, double pos[3], double vel[3], double acc[3]);
/* Where a turn takes the ship: from a steady heading heading_from_rad at a
 * steady speed, the displacement (x, y) of its reference point until the
 * heading has settled on heading_to_rad (the yaw model integrated in small
 * steps). With path (3 max_samples doubles, max_samples >= 2): the path
 * itself, at most max_samples points (x, y, heading) from (0, 0) to the
 * settled point, evenly in time, their number in n_samples. 0, or -1 if it
 * did not settle (displacement so far). */
int cs_ship_turn_path(const cs_ship_model_t *m, double speed_mps, double heading_from_rad,
                      double heading_to_rad, double turn_limit_rps, double disp_m[2], double *path,
                      int max_samples, int *n_samples);

/* Winch: payout acceleration for the current rate and command; the command is
 * limited to the rate limit, the lag's output to the acceleration limit. */
double cs_winch_accel(const cs_winch_model_t *m, double rate_mps, double rate_cmd_mps);

typedef struct {
    double pos_m[3], vel_mps[3]; /* over ground */
    double speed_int_m;          /* integral of the speed error */
    double depth_int_ms;         /* integral of the depth error */
    double heading_rad;          /* from +x, + toward +y; not wrapped */
    double sway_int_ms;          /* integral of the cross-track error */
} cs_uuv_state_t;

/* What the vehicle is told and what it measures of its track. */
typedef struct {
    double speed_cmd_mps;     /* ground speed along its track (the path), not its heading */
    double depth_cmd_m;       /* > 0 below the surface */
    double track_heading_rad; /* its track's direction */
    double cross_track_m;     /* its signed distance from the track, + to port */
    double current_mps[3];    /* the water's velocity at the vehicle */
} cs_uuv_ref_t;

typedef struct {
    double acc_mps2[3];                              /* vehicle acceleration */
    double dacc_dlambda[9];                          /* d acc / d lambda, row-major, inertial axes */
    double speed_int_rate;                           /* d speed_int_m / dt (anti-reset windup included) */
    double depth_int_rate;                           /* d depth_int_ms / dt */
    double sway_int_rate;                            /* d sway_int_ms / dt */
    double heading_rate_rps;                         /* d heading / dt */
    double thrust_n, vertical_force_n, sway_force_n; /* after saturation */
    int thrust_saturated, vertical_saturated, sway_saturated;
} cs_uuv_out_t;

/* The vehicle's response to the cable force lambda (the force of the vehicle
 * on the cable; the vehicle feels -lambda). Horizontally it works in its own
 * axes: thrust along the heading (the speed channel, on the ground speed along
 * the track at the vehicle, so that crabbed it keeps pace with the path), a
 * sway force across it (the cross-track channel), hull drag
 * on its velocity through the water along and across the heading. */
void cs_uuv_eval(const cs_uuv_model_t *m, const cs_uuv_state_t *s, const cs_uuv_ref_t *r,
                 const double lambda_n[3], cs_uuv_out_t *out);

/* The same for a linearly implicit step of h_s (h_s <= 0: cs_uuv_eval): the
 * acceleration a at the step's end velocity, m a = F(lambda, v + h_s a), with
 * the drag linearized and each limiter on the branch of the demand at the
 * step's end, so that a(lambda) is continuous and piecewise linear and
 * dacc_dlambda is its slope on the active branches. thrust_n,
 * vertical_force_n, sway_force_n and the saturation flags are the step's end;
 * the integrator and heading rates are the start's (cs_uuv_eval: explicit). */
void cs_uuv_eval_implicit(const cs_uuv_model_t *m, const cs_uuv_state_t *s, const cs_uuv_ref_t *r,
                          const double lambda_n[3], double h_s, cs_uuv_out_t *out);

/* The heading the vehicle steers for: the track's, plus the crab angle
 * that makes good the track against the current, plus the line-of-sight
 * intercept -atan(cross_track / los_lookahead_m). */
double cs_uuv_heading_ref(const cs_uuv_model_t *m, const cs_uuv_ref_t *r);

/* Sets the integrators of s so that, at lambda and s's velocity, every
 * channel is in equilibrium (the steady start). force_n: the thrust, sway and
 * vertical force that takes. 0; or 1, 2, 3 when the thrust, vertical or sway
 * force is past its limit, 4 without integral action in speed or depth, 5 a
 * steady sway force without sway integral action (integrators untouched). */
int cs_uuv_trim(const cs_uuv_model_t *m, cs_uuv_state_t *s, const cs_uuv_ref_t *r, const double lambda_n[3],
                double force_n[3]);

/* Steady state of the speed channel alone: the speed at which the vehicle
 * settles under a constant along-track pull (N, > 0 pulls back) with full
 * thrust demand (command above reach). For the calibration check. */
double cs_uuv_top_speed(const cs_uuv_model_t *m, double pull_n);

/* The acceleration of whatever holds the tip, as a function of lambda, with
 * its Jacobian (row-major 3x3). */
typedef void (*cs_tip_accel_fn)(void *ctx, const double lambda_n[3], double acc_mps2[3],
                                double dacc_dlambda[9]);

typedef struct {
    int iterations;
    int converged;     /* 1 yes, 0 no */
    double residual_n; /* force-equivalent residual at the returned lambda */
    int at_roundoff;   /* converged to what double precision resolves, above tol_n
                          (a nearly singular problem: counted, not hidden) */
    const char *why;   /* on failure: "singular", "diverged", "max_iter", "non-finite" */
} cs_lambda_result_t;

/* Solves G + H lambda - a(lambda) + kterm = 0 for lambda (in: warm start for
 * Newton; Eq. 33 starts from lambda = 0 as the paper does). kterm = k1 e' + k2 e +
 * k3 int e. Returns 0 when converged, -1 otherwise (lambda then holds the last
 * iterate; never silently accepted by the caller). */
int cs_lambda_solve(const cs_constraint_model_t *c, const double G[3], const double H[9],
                    const double kterm[3], cs_tip_accel_fn accel, void *ctx, double lambda_n[3],
                    cs_lambda_result_t *res);

/* 3x3 solve with partial pivoting, A row-major; -1 if singular relative to
 * its own scale. */
int cs_solve3(const double A[9], const double b[3], double x[3]);

/* Continuum steady shape of a planar tow (x-z), in the ship's frame: cable of
 * length scope from the vehicle (s = 0) to the tow point, water flowing past at
 * water_vel_x (relative to the ship, < 0 when the ship moves forward), end
 * tension tension_n at the vehicle. Finds the tip angle such that the vehicle is
 * depth_below_tow_m below the tow point. Out: node positions relative to the
 * tow point for n rods (n + 1 points, tow point first, 3 doubles each) and the
 * stand-off (vehicle x ahead of the tow point) and (if not NULL) the tension at
 * the tow point. Static balance of drag (Eq. 23,
 * its continuum form), wet weight and tension. 0 ok, -1 no solution. */
int cs_steady_tow_shape(const cs_cable_model_t *cm, double scope_m, double water_vel_x_mps, double tension_n,
                        double depth_below_tow_m, int n, double *node_rel_m, double *standoff_m,
                        double *tow_tension_n);

/* The steady tow, the one solver behind the steady start, `cablesim envelope`
 * and the goal check at scenario load. In the ship's frame the cable is at
 * rest, the vehicle moves with the ship at the given depth and pulls the cable
 * with tension_n; drag (with the model's current profile), wet weight and
 * tension balance on every rod (sim/src/system/README.md, "Initial
 * conditions"). The vehicle is modelled as the time-domain one in steady
 * state: with lateral control (uuv.max_sway_force_n > 0 and a cross-track
 * loop) it sits on its track at lateral_offset_m, crabbed into the current at
 * its depth, its sway force carrying the cable's lateral pull and the hull's
 * drag through the water (within max_sway_force_n, else no steady state);
 * without, the cable cannot pull it sideways at rest (lambda_y = 0) and a
 * cross current moves it to wherever the steady tow puts it. */
#define CS_STEADY_MIN_SHIP_ANGLE_DEG                                                                         \
    5.0 /* clearance: the cable leaves the tow point at least this far                                       \
           below the horizontal (forward: the keel; aft: the propellers) */
typedef struct {
    double ship_speed_mps, depth_m, scope_m, tension_n; /* depth of the vehicle below the surface */
    double min_ship_angle_deg; /* clearance criterion; <= 0: CS_STEADY_MIN_SHIP_ANGLE_DEG */
    int n_rods;                /* 0: the continuum (2000 rods, midpoint rule); else that many rods */
    double *rod_dir;           /* if not NULL (3 n_rods): each rod's direction, tow point first */
    /* if not NULL (3 n_rods): a nearby answer (the continuum's chords and tip
     * angle) to start from instead of the scan over every tip angle */
    const double *rod_guess;
    double tip_angle_guess_deg;
    double lateral_angle_guess_deg; /* with rod_guess: the nearby answer's lateral_angle_deg */
    double lateral_offset_m;        /* the vehicle's track, to port of the ship's (with lateral control) */
} cs_steady_req_t;

typedef struct {
    int exists;       /* a steady state exists and the vehicle can hold it (thrust, vertical, sway) */
    int feasible;     /* exists and clears the ship (min_ship_angle_deg) */
    char reason[240]; /* why not, in physical terms; "" when feasible */
    double standoff_m, lateral_m; /* vehicle relative to the tow point: x ahead, y to port */
    double vehicle_rel_m[3];
    double tip_angle_deg;       /* tip force direction: cable rising this much toward the ship */
    double lateral_angle_deg;   /* and turned this much to port: lambda_y = T0 sin of it */
    double ship_angle_deg;      /* at the tow point, from the forward horizontal down (past 90: aft) */
    double ship_depression_deg; /* at the tow point, below the horizontal */
    double tow_tension_n;
    double thrust_n, vertical_force_n; /* what the vehicle must deliver */
    double sway_force_n;               /* across its heading, + to port (0 without lateral control) */
    double heading_deg;                /* the vehicle's heading (its crab), from the ship's track */
    int holds_track;                   /* the vehicle has lateral control: on its track */
    double lambda_n[3];                /* force of the vehicle on the cable */
} cs_steady_result_t;

/* Whether the vehicle holds its track sideways (a sway actuator and a loop
 * on the cross-track error): then the steady tow has it on its track. */
int cs_uuv_holds_track(const cs_uuv_model_t *m);

/* 0 with the answer in r (r->exists / r->feasible, r->reason); -1 on bad
 * input (reason in r->reason). */
int cs_steady_solve(const cs_system_model_t *m, const cs_steady_req_t *rq, cs_steady_result_t *r);

#endif
