/* The system's internals shared by its files (the composer system.c, its
 * steps system_step.c, the starts init.c). The state layout is system.c's
 * alone: the others reach the parts' states through the parts' own
 * structures (cs__system_load / cs__system_store) and the cable through its
 * view. Functions shared between an area's files only are named cs__* (as
 * in sim/src/cable/cable_internal.h). */
#ifndef CABLESIM_SYSTEM_INTERNAL_H
#define CABLESIM_SYSTEM_INTERNAL_H

#include <stdio.h>

#include "cablesim/sys_part.h"
#include "cablesim/sys_parts.h"
#include "cablesim/system.h"
#include "guidance.h"
#include "sys_err.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* Internal tip mode of the relaxation: the tip on a point mass with the
 * vehicle's inertia, moored by a spring-damper to a point moving with the
 * ship. A rigid hold of a taut cable leaves lambda along the cable
 * ill-conditioned (H nearly singular); the mass's compliance keeps the solve
 * as well conditioned as with the vehicle. */
#define CS_TIP_MOORED_ 3
#define CS_MOOR_OMEGA_RADPS 2.0

/* Where each slice sits in the state vector (system.c's alone). */
typedef struct {
    int part[CS_PART_ROLES]; /* each part's slice */
    int cable;               /* the cable's slice (cable_slice in system.c) */
    int eint;                /* the integral of the tip constraint's error, 3 */
    int nx;
} cs_layout_t;

struct cs_system {
    cs_system_model_t m;
    const cs_part_t *part[CS_PART_ROLES]; /* the parts in force */
    cs_layout_t lay;
    int n, nx;
    int tip_mode; /* in force (relaxation switches VEHICLE to HELD) */
    double t;
    double *x, *xs, *k[4];
    double *node_pos, *node_vel, *rod_dir;
    cs_cable_work_t *w;
    cs_cable_dense_t *dense; /* NULL unless model.dense_oracle */
    /* the elastic cable: the initial state is found on the inextensible one
     * (m_rigid, w_rigid: rigid_init set) and then prestrained (init.c) */
    int elastic, rigid_init;
    cs_cable_model_t m_rigid;
    cs_cable_work_t *w_rigid;
    double *t_used;      /* n: the tensions a step's geometric stiffness was folded with */
    long relinearized;   /* evaluations repeated with the step's own tensions */
    int slack_seen;      /* rods on the slack branch, summed over the step's evaluations */
    long unextrapolated; /* extrapolated steps that kept their half steps' result (a slack rod) */
    double tow_force[3]; /* ship on cable at the tow point, at x */
    double stiff_step, last_stiff_step; /* max stiffness rate * dt over a step's evaluations */
    int stiff_axial, last_stiff_axial;  /* the elastic cable's axial rate set it (RK4) */
    long stiff_steps;
    cs_system_cmd_t cmd;
    cs_guidance_t guide; /* the vehicle's guidance (the formation's references) */
    double tip_offset[3];
    double lambda_warm[3];
    int have_k1;
    /* results of the evaluation at x (end of the last step) */
    double lambda[3], e[3];
    double e_pred[3];        /* the semi-implicit step's e at its end, linearized */
    double lambda_static[3]; /* at the end of the last relaxation */
    cs_uuv_out_t uuv;
    int iters_step, failures;
    long solves, roundoff_solves;
    char fail_msg[200];
    volatile sig_atomic_t *cancel; /* NULL, or nonzero: stop relaxing */
    cs_progress_fn progress;       /* NULL, or told how the steady start goes */
    void *progress_ctx;
    cs_cable_state_t cview; /* cable view of x for callers */
    cs_waves_t waves;       /* the model's sea state, realised once */
    int waves_paused;       /* 1 while relaxing to the initial state (calm water) */
};

/* system_model.c: the model's check (the parts' included); the current. */
int cs__system_model_check(const cs_system_model_t *m, char *err, size_t err_len);
void cs__system_current_at(void *ctx, const double pos[3], double t_s, double vel[3]);

/* system.c, the composer. */
/* Every part's state at the current x (and what it gives the others, in
 * calm water; the vehicle's references are cs__system_uuv_at's). */
void cs__system_load(const cs_system_t *s, cs_part_io_t *io);
/* io's state of the part playing `role` back into x. */
void cs__system_store(cs_system_t *s, int role, const cs_part_io_t *io);
/* The part playing `role` sets its slice for a start. */
int cs__system_trim(cs_system_t *s, int role, const cs_part_trim_t *t, char *err, size_t err_len);
/* The whole state zeroed; the cable's rates zeroed (at rest in the frame of
 * its hinge angles); the integral of the constraint error. */
void cs__system_clear_state(cs_system_t *s);
void cs__system_cable_stop(cs_system_t *s);
double *cs__system_eint(cs_system_t *s);
/* The vehicle's state and references at the current x (time t: the current at it). */
void cs__system_uuv_at(const cs_system_t *s, double t, cs_uuv_state_t *u, cs_uuv_ref_t *r);
/* The vehicle placed on the cable's tip (node positions and velocities of
 * the last observation). */
void cs__system_vehicle_on_tip(cs_system_t *s);
/* A fresh guidance on the ship's line and heading. */
void cs__system_guidance_reset(cs_system_t *s);
/* Evaluates the derivative at the current state and keeps it as the next
 * step's first stage; updates lambda, e, node positions. */
int cs__system_eval_here(cs_system_t *s);
/* The cable model and work in force (the inextensible ones while an elastic
 * cable's initial state is found); an elastic cable's strains in x (n, then
 * their rates; NULL when inextensible). */
const cs_cable_model_t *cs__system_cable(const cs_system_t *s);
cs_cable_work_t *cs__system_work(const cs_system_t *s);
double *cs__system_strains(cs_system_t *s);
/* An elastic cable: each rod's strain from the inextensible cable's rod
 * tension at the current state and lambda, T_j / EA (rates 0), the vehicle (or
 * the held point) moved onto the stretched cable's tip, and the elastic model
 * in force again. 0, or -1 with s->fail_msg. */
int cs__system_prestrain(cs_system_t *s);

/* system.c, for the steps (system_step.c). */
/* dx = f(t, x); h > 0: the linearly implicit step of that length instead
 * (system.c says how). -1 with s->fail_msg. */
int cs__system_deriv(cs_system_t *s, double t, double *x, double *dx, double lambda[3], double e[3],
                     int *iters, cs_uuv_out_t *uo, double h);
/* One linearly implicit Euler step of length h on s->x (-1 with s->fail_msg). */
int cs__system_euler_substep(cs_system_t *s, double h);
/* The observation at the current x: node positions, the vehicle on the tip
 * outside the vehicle modes, the constraint error. */
void cs__system_observe_state(cs_system_t *s);
/* The run's end conditions after a step: the scope below its minimum, a
 * non-finite state. */
int cs__system_check_after_step(cs_system_t *s, char *err, size_t err_len);
/* At a step's start: the ship's turns the guidance releases; 1 when its
 * heading command changed. */
int cs__system_guidance_advance(cs_system_t *s);

#endif
