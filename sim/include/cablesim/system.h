/* Ship + winch + cable + UUV, integrated together at a fixed step. The cable's
 * tip is constrained to the UUV with stabilization (paper Eq. 30); lambda is
 * solved each derivative evaluation (Newton on the 3x3 system by default, the
 * paper's Eq. 33 fixed-point iteration as an option). SI units, inertial frame
 * x forward, y to port, z up (depth = -z), as cable.h. Headings are angles in
 * the x-y plane from +x (heading 0 = today's straight track along +x), positive
 * counter-clockwise seen from above (z up): a positive heading turns the track
 * from +x toward +y (to port). Parameter choices and their reasons:
 * sim/PARAMETERS.md. */
#ifndef CABLESIM_SYSTEM_H
#define CABLESIM_SYSTEM_H

#include <signal.h>
#include <stddef.h>

#include "cablesim/cable.h"
#include "cablesim/waves.h"

/* The ship moves over ground at its speed along its heading. Yaw: the yaw rate
 * follows the autopilot's rate command through a first-order lag (a first-order
 * Nomoto model), the rate command being heading_gain_per_s times the heading
 * error, limited to the turn-rate limit. */
typedef struct {
    double speed_time_constant_s; /* first-order response of speed to its command (Fig. 4) */
    double tow_point_m[3];        /* tow point in the ship's frame (x forward, y to port, z up),
                                     relative to the ship's reference point; turns with the ship */
    double yaw_time_constant_s;   /* yaw rate's first-order lag to its command (> 0) */
    double max_turn_rate_rps;     /* the ship's turn-rate limit (> 0) */
    double heading_gain_per_s;    /* autopilot: yaw-rate command per rad of heading error (> 0) */
    double heading0_rad;          /* initial heading (the init functions start the run on it) */
} cs_ship_model_t;

/* Fig. 5: a speed channel on the ground speed along the vehicle's track (its
 * path; the thrust along its heading) and a depth channel (z), each a PI(D)
 * loop whose actuator saturates, with back-calculation anti-reset windup; the
 * cable force on the vehicle (-lambda) enters each channel as a disturbance
 * and, through tension_feedforward, the demand before the limiter: that is
 * what makes the vehicle's acceleration nonlinear in lambda. The heading and
 * sway (cross-track) channels below. */
typedef struct {
    double mass_kg, added_mass_kg;       /* surge/heave/sway inertia = mass + added mass */
    double max_thrust_n;                 /* propulsion saturation (speed channel), forward */
    double max_reverse_thrust_n;         /* propulsion saturation, astern (>= 0) */
    double drag_coeff_n_per_mps2;        /* quadratic hull drag along the heading (surge) */
    double speed_kp, speed_ki;           /* speed loop (N per m/s, N per m) with anti-reset windup */
    double max_vertical_force_n;         /* depth channel saturation (symmetric) */
    double depth_kp, depth_kd, depth_ki; /* depth loop (N/m, N per m/s, N per m s) */
    double vertical_drag_coeff_n_per_mps2;
    double lateral_drag_coeff_n_per_mps2;
    double tension_feedforward; /* 0..1: fraction of the measured cable force fed forward */
    double antiwindup_time_s;   /* back-calculation tracking time constant (> 0) */
    /* Heading and sway (cross-track) channels (sim/src/system/README.md): the
     * heading turns at a limited rate toward the track's direction plus the
     * crab angle; a sway force across the heading, saturating, from a PID on
     * the cross-track error with back-calculation anti-windup. */
    double max_sway_force_n;          /* sway actuator saturation (symmetric) */
    double sway_kp, sway_kd, sway_ki; /* cross-track loop (N/m, N per m/s, N per m s) */
    double heading_gain_per_s;        /* heading-rate command per rad of heading error */
    double max_turn_rate_rps;         /* heading-rate limit */
    double max_crab_rad;              /* limit of the crab angle the heading may take (< pi/2) */
    double los_lookahead_m;           /* line-of-sight intercept: -atan(cross-track / this) (> 0) */
    /* Its track through a turn (sim/src/system/README.md, "Holding the
     * chord"): in a turn whose radius (ship's speed / turn rate) is below
     * chord_radius_ratio x the stand-off the chord to the ship is held, turned
     * at the rate a ground speed of chord_speed_ratio x the ship's allows;
     * otherwise (and with 0, the default) the ship's path is followed. */
    double chord_radius_ratio; /* [0, 10] */
    double chord_speed_ratio;  /* (1, 2] */
} cs_uuv_model_t;

typedef struct {
    double max_rate_mps; /* 2.5 ft/s in the paper */
    double max_accel_mps2;
    double time_constant_s; /* rate follows its command through first-order lag */
} cs_winch_model_t;

typedef struct {
    int n_points; /* piecewise-linear current profile vs depth; 0 = still water */
    double depth_m[16];
    double vel_mps[16][3];
} cs_current_model_t;

enum cs_lambda_solver { CS_LAMBDA_NEWTON = 0, CS_LAMBDA_EQ33 = 1 };

/* What the cable's tip is attached to. VEHICLE is the product; the other two are
 * the analytic test cases and the steady-state relaxation. */
enum cs_tip_mode {
    CS_TIP_VEHICLE = 0, /* constrained to the UUV model */
    CS_TIP_HELD = 1,    /* constrained to a point at a fixed offset from the tow point */
    CS_TIP_FREE = 2,    /* lambda = 0 */
};

typedef struct {
    double k1, k2, k3; /* e'' + k1 e' + k2 e + k3 int e = 0 */
    int solver;        /* enum cs_lambda_solver */
    double tol_n;      /* convergence: force-equivalent residual |J^-1 F| (Newton), |dlambda| (Eq. 33) */
    int max_iter;
    int tip_mode; /* enum cs_tip_mode */
} cs_constraint_model_t;

/* The fixed-step integrator of cs_system_step (sim/src/system/README.md
 * derives them).
 * - SEMI_IMPLICIT: one linearly implicit Euler step per dt, the drag's
 *   Jacobian and the rods' geometric stiffness folded into the order-n
 *   recursion, the vehicle's damping and the tip constraint taken at the
 *   step's end; stable at any n up to dt = 0.1 s; first order; one cable
 *   evaluation.
 * - EXTRAPOLATED (the default): that step Richardson-extrapolated (one step of
 *   dt, two of dt/2, 2 x_{dt/2} - x_dt); second order, as stable; three
 *   cable evaluations.
 * - RK4: classical explicit RK4 (fourth order), stable only while the cable's
 *   drag rate x dt < 2.785 and its fastest rod mode x dt < 2.8
 *   (sim/PARAMETERS.md); the reference. */
enum cs_integrator { CS_INTEGRATOR_SEMI_IMPLICIT = 0, CS_INTEGRATOR_RK4 = 1, CS_INTEGRATOR_EXTRAPOLATED = 2 };
/* "semi-implicit" / "rk4" / "extrapolated"; NULL for an unknown value. */
const char *cs_integrator_name(int integrator);
/* The enum for a name, -1 when unknown. */
int cs_integrator_from_name(const char *name);

/* The step's bounds: at most the 0.1 s control period (a step never spans two
 * commands); at least 0.1 ms: RK4 is converged to 1e-3 N of tension at 2 ms on
 * the paper's cases, and below 0.1 ms a 900 s run is more than 10^7 steps.
 * The upper bound is the control period itself, not a stability limit of the
 * integrators: the period the physics sees, CS_HOLD_PERIOD_MS, must equal the
 * controller's CM_PERIOD_MS (sim/app/loop.c asserts it at compile time; this
 * library does not include the firmware's headers). */
#define CS_HOLD_PERIOD_MS 100
#define CS_DT_MIN_S 1e-4
#define CS_DT_MAX_S (CS_HOLD_PERIOD_MS / 1000.0)

/* The rule every step must meet (scenario dt_s, --dt, a model): within
 * [CS_DT_MIN_S, CS_DT_MAX_S] and 0.1 s / dt a whole number of steps within
 * 1e-5 (so any divisor printed with 6 digits is accepted). 0 and *snapped_s =
 * exactly 0.1 s / k; -1 and a message naming the bound or the nearest
 * accepted steps. */
int cs_system_dt_check(double dt_s, double *snapped_s, char *err, size_t err_len);
/* The largest accepted step <= dt_max_s that prints exactly (0.1 s / k with k
 * = 2^a 5^b: 0.1, 0.05, 0.04, 0.025, 0.02, 0.0125, 0.01, ...), or 0 when even
 * CS_DT_MIN_S is above dt_max_s. For advice a user can paste. */
static inline double cs_system_dt_advice(double dt_max_s)
{
    double best = 0.0;
    for (int a = 1; a <= 1000; a *= 2)
        for (int b = a; b <= 1000; b *= 5)
            if (CS_DT_MAX_S / b <= dt_max_s && CS_DT_MAX_S / b > best)
                best = CS_DT_MAX_S / b;
    return best;
}

#include "cablesim/sys_part_list.h"

typedef struct cs_system_model {
    cs_cable_model_t cable;
    /* each registered part's parameters (sys_part_list.h): ship, uuv, winch, ... */
#define CS_PART_MEMBER(name, role, type, section) type name;
    CS_PARTS(CS_PART_MEMBER)
#undef CS_PART_MEMBER
    /* which registered part plays each role (enum cs_part_role): its index
     * among that role's parts, in the list's order; 0, the first, by default
     * ([ship|uuv|winch] model) */
    int part_model[CS_PART_ROLES];
    cs_current_model_t current;
    cs_constraint_model_t constraint;
    double dt_s;        /* fixed integration step, CS_DT_MIN_S..CS_DT_MAX_S */
    int integrator;     /* enum cs_integrator */
    double min_scope_m; /* the run fails below this scope (winch emptied) */
    int dense_oracle;   /* 1: G, H and the hinge accelerations from the dense O(n^3) oracle
                           (benchmarks and cross-checks; the tow tension is then not observed) */
    /* the sea state moving the tow point (hs_m = 0: calm, nothing changes) */
    cs_waves_model_t waves;
} cs_system_model_t;

/* Fills m with the documented defaults (sim/PARAMETERS.md) for n rods. */
void cs_system_model_default(cs_system_model_t *m, int n);

/* Commands held between controller ticks (zero-order hold). */
typedef struct {
    double ship_speed_cmd_mps;
    double payout_rate_cmd_mps;
    double vehicle_speed_cmd_mps; /* ground speed along the vehicle's track (its path), not its heading */
    double vehicle_depth_cmd_m;
    double ship_heading_cmd_rad;   /* the formation's heading (see the sequencing in README.md) */
    double ship_turn_rate_max_rps; /* <= model ship.max_turn_rate_rps; 0: the model's limit */
    double vehicle_offset_cmd_m;   /* the vehicle's track: this far to port of the formation's track */
    /* The drive's tension mode (the fast winch; firmware/README.md "At sea"):
     * with drive_tension_mode = 1 the drive pays out k (T_line - this) with
     * its own loop instead of following payout_rate_cmd_mps. */
    double sheave_tension_cmd_n;
    int drive_tension_mode;
} cs_system_cmd_t;

/* What loggers and the controller's sensors see. */
typedef struct {
    double t_s;
    double scope_m, payout_rate_mps;
    double tension_n; /* |lambda| at the vehicle end */
    double lambda_n[3];
    double ship_pos_m[3], ship_speed_mps;
    double uuv_pos_m[3], uuv_vel_mps[3];
    double constraint_error_m; /* |e| of Eq. 29 */
    int lambda_iterations;     /* in the last step (sum over its evaluations) */
    int lambda_failures;       /* cumulative non-converged solves */
    long lambda_solves;        /* cumulative solves */
    long lambda_roundoff;      /* cumulative solves stopped at the round-off floor above tol_n */
    double uuv_thrust_n, uuv_vertical_force_n; /* actuator outputs after saturation */
    double tow_tension_n;      /* |force of the ship on the cable| at the tow point; an elastic cable's
                                  first rod's axial force (0 when it is slack) */
    double stretched_length_m; /* the cable's stretched length (the scope is unstretched) */
    double drag_rate_dt;       /* max over the last step of the cable's stiffness rate * dt: its drag
                                  rate and, with RK4, an elastic cable's axial rate; RK4 is stable
                                  below 2.785 (see PARAMETERS.md); the semi-implicit step at any */
    int stiff_axial;           /* 1: the axial rate set drag_rate_dt (RK4 on an elastic cable) */
    long stiff_steps;          /* cumulative RK4 steps with drag_rate_dt above 2.785 (0 semi-implicit) */
    int n_nodes;
    const double *node_pos_m;                   /* 3 * n_nodes, valid until the next step */
    double ship_heading_rad, ship_yaw_rate_rps; /* heading from +x, + toward +y (to port) */
    double uuv_heading_rad;
    double cross_track_m;    /* the vehicle's signed distance from its commanded track, + to port */
    double lateral_offset_m; /* ... from the formation's track (the line the ship follows), + to port */
    double tow_pos_m[3], tow_vel_mps[3]; /* the tow point (inertial), wave motion included */
    double uuv_sway_force_n; /* sway actuator output after saturation (+ to port of the heading) */
    /* the sea surface at the ship's reference point */
    double wave_elevation_m;
} cs_system_obs_t;

typedef struct cs_system cs_system_t;

/* Validates the model (message names the field); NULL on error. */
cs_system_t *cs_system_new(const cs_system_model_t *m, char *err, size_t err_len);
void cs_system_free(cs_system_t *s);

/* Initial condition: ship at the origin moving at ship_speed, cable of the given
 * scope, vehicle at the cable's tip. shape: rods along rod_dir (3n, as
 * cs_cable_set_shape), at rest in the ship's frame; straight: all rods along dir;
 * steady: the simulator relaxes to the steady shape for these commands first
 * (tension at the vehicle end, vehicle depth below the surface). Both set the
 * commands to hold that state (winch stopped, vehicle speed = ship speed, depth
 * held). 0 ok, < 0 on error (message in err for steady). */
int cs_system_init_shape(cs_system_t *s, double scope_m, double ship_speed_mps, const double *rod_dir);
int cs_system_init_straight(cs_system_t *s, double scope_m, double ship_speed_mps, const double dir[3]);
int cs_system_init_steady(cs_system_t *s, double scope_m, double ship_speed_mps, double depth_m,
                          double tension_n, char *err, size_t err_len);

/* Like init_steady without the relaxation: the continuum steady shape
 * (drag, wet weight, tension; sys_parts.h) sampled at the rods, the vehicle
 * trimmed for the continuum's tip force. Close to, not at, the discrete
 * model's steady state; fast at any n (benchmarks, long cables). */
int cs_system_init_continuum(cs_system_t *s, double scope_m, double ship_speed_mps, double depth_m,
                             double tension_n, char *err, size_t err_len);

/* A flag (set by a signal handler, say) that, once nonzero, makes the
 * relaxation of init_steady and cs_system_relax stop within one step and
 * return < 0 with "stopped" in err; NULL (the default) for none. */
void cs_system_set_cancel(cs_system_t *s, volatile sig_atomic_t *cancel);

/* Told, during init_steady, which phase the search is in and roughly how far
 * (0..1): a progress line for a terminal. NULL (the default) for none. */
typedef void (*cs_progress_fn)(void *ctx, const char *phase, double frac);
void cs_system_set_progress(cs_system_t *s, cs_progress_fn fn, void *ctx);

/* Relaxes the cable at the current state to rest in the ship's frame with the
 * tip held where it is (kinetic damping: velocities zeroed at kinetic-energy
 * peaks). Used by init_steady and by the analytic tests. Returns the number of
 * steps taken or < 0 on error / no convergence within max_time_s. */
int cs_system_relax(cs_system_t *s, double max_time_s, double vel_tol_mps, char *err, size_t err_len);

void cs_system_set_cmd(cs_system_t *s, const cs_system_cmd_t *cmd);
/* One fixed step of the model's integrator; < 0 on a failure that ends the
 * run (message in err), including a lambda solve that did not converge. */
int cs_system_step(cs_system_t *s, char *err, size_t err_len);
void cs_system_observe(const cs_system_t *s, cs_system_obs_t *obs);

/* For tests and benchmarks. */
const cs_system_model_t *cs_system_model(const cs_system_t *s);
cs_cable_state_t *cs_system_cable_state(cs_system_t *s);
/* Tip held: the offset of the held point from the tow point. */
void cs_system_set_tip_offset(cs_system_t *s, const double offset_m[3]);
/* Everything the tip constraint sees at the current state (tests check the
 * solve against it): the cable's environment, the vehicle's state, the
 * constraint error e = P - p_UUV, its rate and integral. */
typedef struct {
    cs_cable_env_t env;
    double uuv_pos_m[3], uuv_vel_mps[3], uuv_speed_int_m, uuv_depth_int_ms;
    double uuv_heading_rad, uuv_sway_int_ms;
    double track_heading_rad, cross_track_m, current_at_uuv_mps[3]; /* the vehicle's references */
    double e[3], edot[3], eint[3];
} cs_system_tip_t;
void cs_system_tip_state(cs_system_t *s, cs_system_tip_t *tip);

/* Copies the dynamic state (time, state vector, commands, last solution) of
 * src into dst, a system of the same n whose model may differ (another
 * integrator, say): two runs from one start. 0, or -1 when n differs. */
int cs_system_copy_state(cs_system_t *dst, const cs_system_t *src);
/* Switches the integrator (enum cs_integrator) and step on the current state
 * (values as cs_system_new validates them; the initial-state relaxation and
 * tests). */
void cs_system_set_integrator(cs_system_t *s, int integrator, double dt_s);
/* Switches the lambda solver (enum cs_lambda_solver) on the current state. */
void cs_system_set_solver(cs_system_t *s, int solver);
/* One derivative evaluation at the current state (bench: per-evaluation time). */
int cs_system_eval(cs_system_t *s, char *err, size_t err_len);

#endif
