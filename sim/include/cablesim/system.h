/* Ship + winch + cable + UUV, integrated together at a fixed step. The cable's
 * tip is constrained to the UUV with stabilization (paper Eq. 30); lambda is
 * solved each derivative evaluation (Newton on the 3x3 system by default, the
 * paper's Eq. 33 fixed-point iteration as an option). SI units, inertial frame
 * x forward, y to port, z up (depth = -z). */
#ifndef CABLESIM_SYSTEM_H
#define CABLESIM_SYSTEM_H

#include <stddef.h>

#include "cablesim/cable.h"

typedef struct {
    double speed_time_constant_s; /* first-order response of speed to its command (Fig. 4) */
    double tow_point_m[3];        /* tow point relative to the ship's reference point */
} cs_ship_model_t;

typedef struct {
    double mass_kg, added_mass_kg;       /* surge/heave inertia */
    double max_thrust_n;                 /* propulsion saturation (speed channel) */
    double drag_coeff_n_per_mps2;        /* quadratic hull drag along track */
    double speed_kp, speed_ki;           /* speed loop (N per m/s, N per m) with anti-reset windup */
    double max_vertical_force_n;         /* depth channel saturation */
    double depth_kp, depth_kd, depth_ki; /* depth loop */
    double vertical_drag_coeff_n_per_mps2;
} cs_uuv_model_t;

typedef struct {
    double max_rate_mps;      /* 2.5 ft/s in the paper */
    double max_accel_mps2;
    double time_constant_s;   /* rate follows its command through first-order lag */
} cs_winch_model_t;

typedef struct {
    int n_points;             /* piecewise-linear current profile vs depth; 0 = still water */
    double depth_m[16];
    double vel_mps[16][3];
} cs_current_model_t;

enum cs_lambda_solver { CS_LAMBDA_NEWTON = 0, CS_LAMBDA_EQ33 = 1 };

typedef struct {
    double k1, k2, k3;        /* e'' + k1 e' + k2 e + k3 int e = 0 */
    int solver;               /* enum cs_lambda_solver */
    double tol_n;             /* convergence on lambda (and residual) */
    int max_iter;
} cs_constraint_model_t;

typedef struct {
    cs_cable_model_t cable;
    cs_ship_model_t ship;
    cs_uuv_model_t uuv;
    cs_winch_model_t winch;
    cs_current_model_t current;
    cs_constraint_model_t constraint;
    double dt_s;              /* fixed integration step */
} cs_system_model_t;

/* Commands held between controller ticks (zero-order hold). */
typedef struct {
    double ship_speed_cmd_mps;
    double payout_rate_cmd_mps;
    double vehicle_speed_cmd_mps;
    double vehicle_depth_cmd_m;
} cs_system_cmd_t;

/* What loggers and the controller's sensors see. */
typedef struct {
    double t_s;
    double scope_m, payout_rate_mps;
    double tension_n;              /* |lambda| at the vehicle end */
    double lambda_n[3];
    double ship_pos_m[3], ship_speed_mps;
    double uuv_pos_m[3], uuv_vel_mps[3];
    double constraint_error_m;     /* |e| of Eq. 29 */
    int lambda_iterations;         /* in the last step (sum over its evaluations) */
    int lambda_failures;           /* cumulative non-converged solves */
    int n_nodes;
    const double *node_pos_m;      /* 3 * n_nodes, valid until the next step */
} cs_system_obs_t;

typedef struct cs_system cs_system_t;

/* Validates the model (message names the field); NULL on error. */
cs_system_t *cs_system_new(const cs_system_model_t *m, char *err, size_t err_len);
void cs_system_free(cs_system_t *s);

/* Initial condition: ship at the origin moving at ship_speed, cable of the given
 * scope, vehicle at the cable's tip. straight: rods along the given direction;
 * steady: the simulator relaxes to the steady shape for these commands first. */
int cs_system_init_straight(cs_system_t *s, double scope_m, double ship_speed_mps, const double dir[3]);
int cs_system_init_steady(cs_system_t *s, double scope_m, double ship_speed_mps, double depth_m,
                          double tension_n, char *err, size_t err_len);

void cs_system_set_cmd(cs_system_t *s, const cs_system_cmd_t *cmd);
/* One fixed step; < 0 on a failure that ends the run (message in err). */
int cs_system_step(cs_system_t *s, char *err, size_t err_len);
void cs_system_observe(const cs_system_t *s, cs_system_obs_t *obs);

#endif
