/* The parts of the system behind one interface (plain C, as MuJoCo's
 * model/data split): the ship, the vehicle and the winch are each a
 * descriptor cs_part_t, registered in one list (sys_part_list.h). The system
 * (sim/src/system/system.c, the one file that knows the state layout)
 * composes the parts in force, hands each its slice of the state vector and
 * exchanges the rest through cs_part_io_t, one per evaluation of the
 * derivative:
 *
 *   load      each part reads its slice, writes what the others need (the
 *             ship its tow point's motion, the winch the scope's
 *             acceleration, the vehicle its state);
 *   (the system: guidance, current, cable recursion, lambda solve, calling
 *    the vehicle's tip_accel with its Jacobian)
 *   deriv     each part writes the derivative of its slice;
 *   advance   the linearly implicit step's update of its slice (velocities
 *             first, positions from the new velocities).
 *
 * A part's parameters are the model's member of its name (cs_system_model_t),
 * its scenario keys the rows it lists (section, key, range, its default from
 * defaults()), checked as a whole by check(). */
#ifndef CABLESIM_SYS_PART_H
#define CABLESIM_SYS_PART_H

#include <stddef.h>

#include "cablesim/sys_parts.h"
#include "cablesim/system.h"

/* A scenario key a part adds to the key table: [section] key, the value's
 * kind, where it goes in cs_system_model_t and its range. */
enum cs_key_kind {
    CS_KEY_DOUBLE, /* a number in the range */
    CS_KEY_INT,    /* an integer in the range */
    CS_KEY_VEC3,   /* three numbers, each in the range */
    CS_KEY_DEG,    /* degrees (or degrees per second) in the range, stored in radians */
    CS_KEY_PART,   /* the name of a registered part of role `role`, stored as its index (int) */
};
typedef struct {
    const char *section, *key;
    int kind;      /* enum cs_key_kind */
    size_t offset; /* of the value in cs_system_model_t */
    double min, max;
    int min_open; /* the minimum itself is refused */
    int role;     /* CS_KEY_PART: whose parts */
} cs_key_row_t;

/* What the parts and the system exchange in one evaluation. */
typedef struct {
    double t_s;
    const cs_system_cmd_t *cmd;
    double ship_heading_cmd_rad; /* the guidance's, for the ship's autopilot */
    double line_tension_n;       /* at the tow point, as last observed (the winch's power limit) */
    /* the ship's: its state and accelerations under the commands */
    const cs_waves_t *waves; /* the sea moving the ship; NULL: calm (or the calm start's search) */
    cs_ship_state_t ship;
    double ship_speed_acc_mps2, ship_yaw_acc_rps2;
    /* the ship's: its tow point, the cable's root (the sea's motion included) */
    double tow_pos_m[3], tow_vel_mps[3], tow_acc_mps2[3];
    double wave_elevation_m; /* the sea surface at the ship's reference point */
    /* the winch's: the cable's length and its rates */
    double scope_m, scope_rate_mps, scope_acc_mps2;
    /* the vehicle's state; its references (guidance, current) the system's */
    cs_uuv_state_t uuv;
    cs_uuv_ref_t uuv_ref;
    cs_uuv_out_t uuv_out; /* the vehicle's response at the solved lambda */
} cs_part_io_t;

/* What a steady start asks of a part (trim). */
typedef struct {
    double ship_speed_mps, scope_m;
    const double *lambda_n;      /* the vehicle: the tip force to carry; NULL: the cable not yet felt */
    const cs_uuv_ref_t *uuv_ref; /* the vehicle: its references at the start */
} cs_part_trim_t;

/* What the steady tow asks of the vehicle: hold its place moving with the
 * ship at ship_speed_mps, depth_m deep, lateral_offset_m to port of the
 * ship's track, in the water's velocity water_mps, against the tip force
 * (the result's lambda_n, of magnitude tension_n, and its tip_angle_deg). */
typedef struct {
    double ship_speed_mps, depth_m, lateral_offset_m, tension_n;
    double water_mps[3];
} cs_part_steady_t;

/* One CSV column a part adds (declared; the app writes them later). */
typedef struct {
    const char *name; /* with its unit: "winch_power_w" */
    double (*value)(const cs_system_model_t *m, const cs_system_obs_t *o);
} cs_part_column_t;

typedef struct cs_part {
    const char *name; /* the model's name ([section] model = name): "paper", "fast" */
    int role;         /* enum cs_part_role */
    const char *section;
    size_t params_offset; /* of its parameters in cs_system_model_t */
    const cs_key_row_t *keys;
    size_t n_keys;
    /* its parameters' documented defaults (sim/PARAMETERS.md) */
    void (*defaults)(cs_system_model_t *m);
    /* 0, or -1 with a message naming the field (sys_err.h's contract) */
    int (*check)(const cs_system_model_t *m, char *err, size_t err_len);
    /* the size of its slice of the state vector */
    int (*n_states)(const cs_system_model_t *m);
    void (*load)(const cs_system_model_t *m, const double *x, cs_part_io_t *io);
    /* io's state of the part back into its slice (the start turns and moves it) */
    void (*store)(const cs_system_model_t *m, const cs_part_io_t *io, double *x);
    void (*deriv)(const cs_system_model_t *m, const double *x, const cs_part_io_t *io, double *dx);
    void (*advance)(double *x, const double *dx, double h_s);
    /* Its contribution to the Jacobian of the linearly implicit step: the
     * vehicle role's acceleration at the tip for lambda with d a / d lambda
     * (cs_uuv_out_t), at the step's end for h_s > 0. NULL for a part taken
     * explicitly in the step (ship, winch). */
    void (*tip_accel)(const cs_system_model_t *m, const cs_part_io_t *io, const double lambda_n[3],
                      double h_s, cs_uuv_out_t *out);
    /* Its slice for the steady start (0; or -1 with a message: the vehicle
     * cannot carry the tip force). */
    int (*trim)(const cs_system_model_t *m, const cs_part_trim_t *t, double *x, char *err, size_t err_len);
    /* The ship role: its tow point in the ship's frame (the steady tow). */
    void (*tow_point)(const cs_system_model_t *m, double tow_point_m[3]);
    /* The vehicle role: whether it holds its track sideways; what its steady
     * tow takes (thrust_n, sway_force_n, vertical_force_n, heading_deg,
     * holds_track of r): 0, or 1 with r->reason when it cannot. */
    int (*holds_track)(const cs_system_model_t *m);
    double (*inertia_kg)(const cs_system_model_t *m); /* its mass with added mass */
    int (*steady)(const cs_system_model_t *m, const cs_part_steady_t *in, cs_steady_result_t *r);
    /* Outputs (declared; the app writes them later): CSV columns, and a
     * summary line (the characters written, as snprintf). */
    const cs_part_column_t *columns;
    size_t n_columns;
    int (*summary)(const cs_system_model_t *m, const cs_system_obs_t *o, char *buf, size_t len);
} cs_part_t;

#define CS_PART_DECLARE(name, role, type, section) extern const cs_part_t cs_part_##name;
CS_PARTS(CS_PART_DECLARE)
#undef CS_PART_DECLARE

/* The registry, in the order of sys_part_list.h. */
size_t cs_parts_count(void);
const cs_part_t *cs_parts_at(size_t i);
/* The part playing `role` in the model (its [section] model), NULL for an
 * index out of range. */
const cs_part_t *cs_part_of(const cs_system_model_t *m, int role);
/* The index-th registered part of a role (the value of [section] model),
 * NULL past the last. */
const cs_part_t *cs_part_of_role(int role, int index);
/* The registry's own rows: [ship|uuv|winch] model = <name>. */
size_t cs_parts_model_rows(const cs_key_row_t **rows);

#endif
