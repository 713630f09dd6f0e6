/* The system's internals shared by its files (step, initial conditions).
 * Functions shared between an area's files only are named cs__* (as in
 * sim/src/cable/cable_internal.h). */
#ifndef CABLESIM_SYSTEM_INTERNAL_H
#define CABLESIM_SYSTEM_INTERNAL_H

#include <stdarg.h>
#include <stdio.h>

#include "cablesim/sys_parts.h"
#include "cablesim/system.h"

/* Internal tip mode of the relaxation: the tip on a point mass with the
 * vehicle's inertia, moored by a spring-damper to a point moving with the
 * ship. A rigid hold of a taut cable leaves lambda along the cable
 * ill-conditioned (H nearly singular); the mass's compliance keeps the solve
 * as well conditioned as with the vehicle. */
#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#define CS_TIP_MOORED_ 3
#define CS_MOOR_OMEGA_RADPS 2.0

/* State layout. */
enum { IX_SHIP_X = 0, IX_SHIP_V = 1, IX_SCOPE = 2, IX_RATE = 3, IX_Q = 4 };
#define IX_QD(n) (IX_Q + 2 * (n))
#define IX_UPOS(n) (IX_Q + 4 * (n))
#define IX_UVEL(n) (IX_UPOS(n) + 3)
#define IX_SINT(n) (IX_UPOS(n) + 6)
#define IX_DINT(n) (IX_UPOS(n) + 7)
#define IX_EINT(n) (IX_UPOS(n) + 8)
/* the 3-D operations' states after today's (ship y, heading, yaw rate; the
 * vehicle's heading and the integral of its cross-track error) */
#define IX_SHIP_Y(n) (IX_UPOS(n) + 11)
#define IX_SHIP_PSI(n) (IX_UPOS(n) + 12)
#define IX_SHIP_R(n) (IX_UPOS(n) + 13)
#define IX_UPSI(n) (IX_UPOS(n) + 14)
#define IX_YINT(n) (IX_UPOS(n) + 15)
#define NX(n) (IX_UPOS(n) + 16)
/* an elastic cable's strains and their rates after everything else, so that
 * the inextensible layout is what it was */
#define IX_EPS(n) NX(n)
#define IX_EPSD(n) (NX(n) + (n))

/* The formation's references (formation.c, sim/src/system/README.md "Turns"):
 * the vehicle's track is the formation's current line (through origin_m along
 * heading_rad) shifted by the commanded offset; the ship holds its heading
 * command until it reaches each pending turn point, then turns. */
#define CS_MAX_PENDING_TURNS 16
#define CS_TURN_PATH_MAX 256
typedef struct {
    double point_m[2];       /* where the vehicle turned (on the line it left) */
    double from_rad, to_rad; /* the ship's heading before and after */
} cs_turn_t;
typedef struct {
    double origin_m[2], heading_rad; /* the formation's line (after its latest turn) */
    /* the latest turn's path (the ship's own, predicted), from the turn
     * point: x, y, heading; the reference runs along the line it left up to
     * there, then this, then the line above. n_path 0: the line alone. */
    int n_path;
    double path[3 * CS_TURN_PATH_MAX];
    double from_rad;
    double heading_cmd_rad;      /* the last heading command seen */
    double ship_heading_cmd_rad; /* what the ship's autopilot holds now */
    int n_pending;
    cs_turn_t pending[CS_MAX_PENDING_TURNS];
} cs_formation_t;

struct cs_system {
    cs_system_model_t m;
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
    double stiff_step, last_stiff_step; /* max drag rate * dt over a step's evaluations */
    long stiff_steps;
    cs_system_cmd_t cmd;
    cs_formation_t form;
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

/* Evaluates the derivative at the current state and keeps it as the next
 * step's first stage; updates lambda, e, node positions. */
int cs__system_eval_here(cs_system_t *s);
/* The cable model and work in force (the inextensible ones while an elastic
 * cable's initial state is found). */
const cs_cable_model_t *cs__system_cable(const cs_system_t *s);
cs_cable_work_t *cs__system_work(const cs_system_t *s);
/* An elastic cable: each rod's strain from the inextensible cable's rod
 * tension at the current state and lambda, T_j / EA (rates 0), the vehicle (or
 * the held point) moved onto the stretched cable's tip, and the elastic model
 * in force again. 0, or -1 with s->fail_msg. */
int cs__system_prestrain(cs_system_t *s);
void cs__system_current_at(void *ctx, const double pos[3], double t_s, double vel[3]);

/* The vehicle's state and references at x (time t: the current at it). */
void cs__system_uuv_at(const cs_system_t *s, const double *x, double t, cs_uuv_state_t *u, cs_uuv_ref_t *r);

/* formation.c: a fresh formation on the ship's current line and heading */
void cs__formation_reset(cs_system_t *s);
/* a new command: a changed heading sets the vehicle's new line and queues
 * the ship's turn */
void cs__formation_command(cs_system_t *s, const cs_system_cmd_t *cmd);
/* at a step's start: the ship turns at each turn point it has reached;
 * 1 when its heading command changed */
int cs__formation_advance(cs_system_t *s);
/* the vehicle's signed distance (+ to port) from the formation's track (its
 * line, or the path through its latest turn), and the track's heading there */
double cs__formation_lateral(const cs_system_t *s, const double pos[3], double *heading_rad);

/* The system layer's error convention: a message into err (err may be NULL
 * or len 0: none wanted) with set_err, and -1 returned by the caller;
 * system.c's CHECK(cond, ...) is the two in one. */
static inline void set_err(char *err, size_t len, const char *fmt, ...)
{
    if (!err || !len)
        return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err, len, fmt, ap);
    va_end(ap);
}

#endif
