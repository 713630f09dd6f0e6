/* Shared pieces of the cable model: small 3-vector helpers, the quantities
 * derived from model + state, the hinge frame update and the external force
 * on one rod. The recursion (cable_aba.c) and the dense oracle (cable_dense.c)
 * both use the force model, so they solve the same equations; they do not
 * share kinematics or inertia code. */
#ifndef CABLESIM_CABLE_INTERNAL_H
#define CABLESIM_CABLE_INTERNAL_H

#include "cablesim/cable.h"

#define CS_PI 3.14159265358979323846

static inline double v3_dot(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static inline void v3_cross(const double a[3], const double b[3], double out[3])
{
    double x = a[1] * b[2] - a[2] * b[1];
    double y = a[2] * b[0] - a[0] * b[2];
    double z = a[0] * b[1] - a[1] * b[0];
    out[0] = x;
    out[1] = y;
    out[2] = z;
}

/* out = a + s b (out may alias a) */
static inline void v3_axpy(const double a[3], double s, const double b[3], double out[3])
{
    out[0] = a[0] + s * b[0];
    out[1] = a[1] + s * b[1];
    out[2] = a[2] + s * b[2];
}

static inline void v3_copy(const double a[3], double out[3])
{
    out[0] = a[0];
    out[1] = a[1];
    out[2] = a[2];
}

/* One zeroed allocation carved into count arrays: *slots[i] gets lens[i]
 * doubles. Returns the block to free(), or NULL (slots untouched) when memory
 * is short. The work structs of the recursion and of the oracle use it so that
 * an evaluation never allocates. */
double *cs__block_alloc(double **const slots[], const size_t lens[], size_t count);

/* Quantities that every evaluation derives from the model and the state. */
typedef struct {
    double len_m, len_rate_mps, len_acc_mps2; /* L, L', L'' of every rod */
    double scope_rate_mps;
    double mu_kgpm;          /* cable mass per length */
    double mu_axial_kgpm;    /* inertia per length along the rod (cable, + added if isotropic) */
    double mu_normal_kgpm;   /* inertia per length normal to the rod (cable + added) */
    double wet_weight_npm;   /* net downward force per length */
    double hinge_k, hinge_c; /* springs/dampers of hinges 2..n */
    int elastic;             /* ea_n finite: a strain per rod */
    double ea_n, axial_c_ns; /* EA, c_a */
} cs__cable_derived_t;

/* Rod j's axial force before the clip at 0, EA eps + c_a eps'. */
static inline double cs__axial_force_raw(const cs__cable_derived_t *d, double strain, double strain_rate_ps)
{
    return d->ea_n * strain + d->axial_c_ns * strain_rate_ps;
}

/* The cable layer's one error convention: "PREFIX: MESSAGE" into err (err may
 * be NULL or err_len 0: none wanted), and -1. */
int cs__cable_error(char *err, size_t err_len, const char *prefix, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));

void cs__cable_derive(const cs_cable_model_t *m, const cs_cable_state_t *s, cs__cable_derived_t *d);

/* Apparent mass per length applied to a vector v: Lambda v with
 * Lambda = mu_axial u u^T + mu_normal (I - u u^T). */
static inline void cs__lambda_apply(const cs__cable_derived_t *d, const double u[3], const double v[3],
                                    double out[3])
{
    double vu = v3_dot(u, v);
    for (int i = 0; i < 3; i++)
        out[i] = d->mu_normal_kgpm * (v[i] - vu * u[i]) + d->mu_axial_kgpm * vu * u[i];
}

/* The fixed tow frame (rod "-1"), columns e1, e2, e3 in inertial components. */
extern const double cs__tow_frame[3][3];

/* Frame of the next rod from the parent frame e[3][3] (e[k] = axis k) and the
 * two hinge angles; also returns the two hinge axes (a1 fixed in the parent,
 * a2 fixed in the intermediate frame). */
void cs__hinge_frame(const double parent[3][3], double q1, double q2, double a1[3], double a2[3],
                     double child[3][3]);

/* External force on rod j (0-based), applied at its midpoint: drag relative to
 * the water (Eq. 23), wet weight (Eq. 25), and on rod 0 the mass-flux force
 * (Eq. 26), whose velocity is that of the midpoint relative to the tow point.
 * drag_rate_per_s (may be NULL): the largest rate of the drag's linearization
 * per apparent mass, normal rho Cdn D |vn| / mu_n and axial rho pi D Cf |v1| / mu_a.
 * damping (may be NULL): -dF/dv of the drag at the midpoint, 3x3 row-major,
 * symmetric positive semidefinite: 2 ka |v1| u u^T + kn (|vn| (I - u u^T) +
 * vn vn^T / |vn|) (the implicit step folds it into the rod's inertia). */
void cs__rod_force(const cs_cable_model_t *m, const cs__cable_derived_t *d, const cs_cable_env_t *env, int j,
                   const double u[3], const double mid_pos[3], const double mid_vel[3], double force_n[3],
                   double *drag_rate_per_s, double damping[9]);

/* The implicit step's fold of the hinge dampers (cable_aba.c body_inertia):
 * on each rod's rotation normal to its axis, h * 4 c. The dampers act on the
 * hinges' relative rates, which the recursion cannot fold exactly (its
 * spherical-joint identities need each hinge to pass a moment fixed by its
 * torque); 4 c is their largest rate on one rod, that of the mode alternating
 * hinge to hinge (each of the rod's two hinges turns at twice the rod's rate),
 * so the folded matrix bounds the true one from above. Explicit, that mode's
 * rate 4 c / (mu_n L^3 / 3) grows as 1/L^3 and short rods diverged at steps
 * between 5 ms and 0.1 s (README.md). The force itself stays the true damper's,
 * evaluated explicitly: only the step's matrix is changed, which keeps it
 * consistent (first order, second after the extrapolation). */
#define CS__HINGE_DAMP_FOLD 4.0

/* Generalized hinge forces (spring + damper) of hinge j. */
static inline void cs__hinge_torque(const cs__cable_derived_t *d, int j, const double *q, const double *qd,
                                    double tau[2])
{
    if (j == 0) {
        tau[0] = tau[1] = 0.0;
        return;
    }
    tau[0] = -d->hinge_k * q[2 * j] - d->hinge_c * qd[2 * j];
    tau[1] = -d->hinge_k * q[2 * j + 1] - d->hinge_c * qd[2 * j + 1];
}

/* RK4's real-axis stability bound, the scale of every rate the work
 * reports (rate dt <= 2.785: stable); the system and the app compare
 * against the same 2.785. */
#define CS__RK4_REAL_LIMIT 2.785

/* The highest axial mode's rate of a uniform chain of n elastic rods of
 * length len_m, as the real rate RK4 bounds at the same step (README.md, "The
 * elastic cable's axial modes"); 0 for EA infinite or not positive. */
double cs__axial_rate(int n, double len_m, double mu_axial_kgpm, double ea_n, double c_ns);

#endif
