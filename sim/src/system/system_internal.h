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
#define NX(n) (IX_UPOS(n) + 11)

struct cs_system {
    cs_system_model_t m;
    int n, nx;
    int tip_mode; /* in force (relaxation switches VEHICLE to HELD) */
    double t;
    double *x, *xs, *k[4];
    double *node_pos, *node_vel, *rod_dir;
    cs_cable_work_t *w;
    cs_cable_dense_t *dense;            /* NULL unless model.dense_oracle */
    double tow_force[3];                /* ship on cable at the tow point, at x */
    double stiff_step, last_stiff_step; /* max drag rate * dt over a step's evaluations */
    long stiff_steps;
    cs_system_cmd_t cmd;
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
};

/* Evaluates the derivative at the current state and keeps it as the next
 * step's first stage; updates lambda, e, node positions. */
int cs__system_eval_here(cs_system_t *s);
void cs__system_current_at(void *ctx, const double pos[3], double t_s, double vel[3]);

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
