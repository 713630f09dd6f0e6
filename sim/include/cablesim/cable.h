/* The variable-length cable: n rigid rods of equal length L = scope/n, 2-DOF
 * hinges (no torsion), first hinge at the ship's tow point, tip P at the end of
 * rod n. Model (immutable) and state (evolving) are separate structs; all
 * scratch memory lives in a work struct allocated once per n, so a derivative
 * evaluation never allocates. SI units, inertial frame x forward along the
 * ship's track, y to port, z up.
 *
 * The order-n recursion (paper Eqs. 1-22) is split in two so that the tip force
 * lambda (force of the vehicle on the cable, applied at P) stays symbolic:
 *   cs_cable_aba()     backward + forward pass: a_P = G + H lambda
 *   cs_cable_aba_qdd() the hinge accelerations for a given lambda.
 * cs_cable_dense_qdd() is the O(n^3) oracle (assembled mass matrix, Cholesky)
 * for tests and benchmarks only. */
#ifndef CABLESIM_CABLE_H
#define CABLESIM_CABLE_H

#include <stddef.h>

/* Flags that switch force terms off (analytic test cases). */
enum {
    CS_CABLE_NO_DRAG = 1u << 0,
    CS_CABLE_NO_ADDED_MASS = 1u << 1,
    CS_CABLE_NO_WEIGHT = 1u << 2, /* neither gravity nor buoyancy */
    CS_CABLE_NO_MASS_FLUX = 1u << 3,
    CS_CABLE_NO_BUOYANCY = 1u << 4, /* in vacuum: full weight, no buoyancy */
    /* Eq. 24 taken literally: the added mass accelerates with the whole rod
     * acceleration. Default: only the acceleration normal to the rod carries
     * added mass (slender-body strip theory; the paper notes Eq. 24's
     * simplification itself). */
    CS_CABLE_ISOTROPIC_ADDED_MASS = 1u << 5,
};
#define CS_CABLE_FLAGS_ALL 0x3fu

typedef struct {
    int n;                             /* number of rods, 1..1000 */
    double diameter_m;                 /* D */
    double cable_density_kgpm3;        /* rho_c: mass per length m = rho_c pi D^2 / 4 */
    double water_density_kgpm3;        /* rho_w */
    double gravity_mps2;               /* g, acting along -z */
    double axial_friction_coeff;       /* C_f, Eq. 23 */
    double normal_drag_coeff;          /* C_dn, Eq. 23 */
    double added_mass_coeff;           /* C_m, Eq. 24 */
    double hinge_stiffness_nm_per_rad; /* soft rotational spring at each hinge (not the first) */
    double hinge_damping_nms_per_rad;  /* rotational damper at each hinge (not the first) */
    unsigned flags;                    /* CS_CABLE_NO_* */
    /* Axial stiffness EA and damping c_a of the cable: each rod's axial force
     * N = EA eps + c_a eps', clipped at 0 (a cable cannot push), eps its
     * strain. INFINITY (cs_cable_model_default) is the inextensible cable:
     * 2 hinge angles per rod and nothing else, the code path of before. */
    double ea_n;
    double axial_damping_ns;
} cs_cable_model_t;

/* 1 when the model stretches (ea_n finite): the state then carries a strain
 * and its rate per rod. */
int cs_cable_is_elastic(const cs_cable_model_t *m);

/* Generalized coordinates: 2 hinge angles per rod, q[2j], q[2j+1] for rod j
 * (0-based), plus the scope and its rate and acceleration, which come from the
 * winch (prescribed, not dynamic here).
 *
 * Hinge parametrization (a universal joint per hinge). Each rod carries a frame
 * (e1, e2, e3) with e3 along the rod, from its hinge toward the tip. The frame
 * of rod j is that of rod j-1 rotated by q[2j] about e1 of rod j-1, then by
 * q[2j+1] about the rotated e2. The first axis is perpendicular to rod j-1,
 * the second to rod j (rods have no inertia about their own axis), so there is
 * no torsion degree of freedom. Rod "-1" is the fixed tow frame e1 = -y (horizontal, normal to the
 * towing x-z plane), e2 = -x, e3 = -z: q[0] is the angle of rod 1 from the
 * vertical, positive toward +x (the vehicle leads the ship, so the operating
 * cable streams forward and down with q[0] between 0 and 90 deg), q[1] its
 * lateral deflection. The parametrization is singular only where a rod would
 * lie along its parent's e1: a rod leaving the ship horizontally sideways, or a
 * 90 deg lateral kink between neighbouring rods, neither of which a towed cable
 * reaches. A planar cable has q[2j+1] = 0 for all j. */
typedef struct {
    double *q_rad;         /* 2n */
    double *qd_radps;      /* 2n */
    double scope_m;        /* total deployed length, unstretched; L = scope_m / n */
    double scope_rate_mps; /* > 0 paying out (unstretched cable) */
    double scope_acc_mps2;
    /* Elastic model only (n each; ignored, may be NULL, when inextensible):
     * rod j's axial strain and its rate. Rod j spans L (1 + strain[j]): its
     * mass, mu L, is that of its unstretched length (the winch pays out
     * unstretched cable), carried on the outer L of the span (a prismatic
     * joint along the rod after its two hinge rotations). */
    double *strain;
    double *strain_rate_ps;
} cs_cable_state_t;

/* The stretched length sum L (1 + strain): the scope for an inextensible model. */
double cs_cable_stretched_length(const cs_cable_model_t *m, const cs_cable_state_t *s);
/* Rod j's axial force N = EA strain + c_a strain rate, clipped at 0 (0 for the
 * inextensible model, whose tension is a constraint force). */
double cs_cable_axial_force(const cs_cable_model_t *m, const cs_cable_state_t *s, int j);

/* Water velocity at a point (current profile), inertial. */
typedef void (*cs_current_fn)(void *ctx, const double pos_m[3], double t_s, double vel_mps[3]);

/* Everything outside the cable that a derivative evaluation needs. */
typedef struct {
    double t_s;
    double tow_pos_m[3]; /* ship tow point (hinge 1), inertial */
    double tow_vel_mps[3];
    double tow_acc_mps2[3];
    cs_current_fn current; /* NULL = still water */
    void *current_ctx;
} cs_cable_env_t;

typedef struct cs_cable_work cs_cable_work_t;

/* The documented thin tow cable (4 mm, 1300 kg/m^3, sea water, every force on)
 * with n rods; sim/PARAMETERS.md gives each number's reason. */
void cs_cable_model_default(cs_cable_model_t *m, int n);
/* 0 when the model is valid; -1 and a message naming the field otherwise. */
int cs_cable_model_check(const cs_cable_model_t *m, char *err, size_t err_len);
/* 0 when the state is usable (scope > 0, every value finite); -1 and a message. */
int cs_cable_state_check(const cs_cable_model_t *m, const cs_cable_state_t *s, char *err, size_t err_len);
/* NULL when the model is invalid or memory is short. */
cs_cable_work_t *cs_cable_work_new(const cs_cable_model_t *m);
void cs_cable_work_free(cs_cable_work_t *w);

/* Node positions/velocities, n + 1 points (hinge 1 .. tip), 3 doubles each. */
void cs_cable_kinematics(const cs_cable_model_t *m, const cs_cable_state_t *s, const cs_cable_env_t *env,
                         double *node_pos_m, double *node_vel_mps);

/* Sets q from rod unit directions (3n doubles, need not be normalized) and
 * zeroes qd. Inverse of the kinematics for a cable at rest. */
void cs_cable_set_shape(const cs_cable_model_t *m, cs_cable_state_t *s, const double *rod_dir);

/* Order-n pass: tip acceleration a_P = G + H lambda (H row-major 3x3). Leaves
 * what cs_cable_aba_qdd needs in w. Returns 0, or -1 when a hinge sits at the
 * parametrization's singularity (a 90 deg sideways kink; see above) or the
 * result is not finite; cs_cable_work_singular_rod() then names the rod. */
int cs_cable_aba(const cs_cable_model_t *m, const cs_cable_state_t *s, const cs_cable_env_t *env,
                 cs_cable_work_t *w, double G[3], double H[9]);
/* Hinge accelerations (2n) for a tip force lambda, after cs_cable_aba. */
void cs_cable_aba_qdd(const cs_cable_model_t *m, cs_cable_work_t *w, const double lambda_n[3], double *qdd);
/* Strain accelerations (n) for a tip force lambda, after cs_cable_aba, of an
 * elastic model (zeros for an inextensible one). */
void cs_cable_aba_strain_acc(const cs_cable_model_t *m, const cs_cable_work_t *w, const double lambda_n[3],
                             double *strain_acc_ps2);
/* Tip position and velocity of the state last passed to cs_cable_aba. */
void cs_cable_work_tip(const cs_cable_work_t *w, double pos_m[3], double vel_mps[3]);
/* Force of the ship on the cable at the tow point (hinge 1) for a tip force
 * lambda, after cs_cable_aba; its norm is the tension at the ship. */
void cs_cable_tow_force(const cs_cable_work_t *w, const double lambda_n[3], double force_n[3]);
/* Stiffness of the drag in the last cs_cable_aba, 1/s: the largest rate of
 * the drag's linearization per apparent mass over the rods. Quadratic drag on
 * a light cable is what limits an explicit step: RK4 is stable for
 * dt < ~2.8 / rate (2.785 is its real-axis stability bound). */
double cs_cable_work_drag_rate(const cs_cable_work_t *w);
/* The elastic cable's axial stiffness in the last cs_cable_aba, 1/s, on the
 * same scale (RK4 stable while rate * dt <= 2.785): the highest axial mode of
 * the rods' chain, its damper's real rate and its spring's frequency tested
 * against RK4's stability region (README.md, "The elastic cable's axial
 * modes"). 0 when inextensible or when every rod is slack. Computed when
 * asked (the work keeps it for one rod length), hence the non-const work. */
double cs_cable_work_axial_rate(cs_cable_work_t *w);
/* The explicit step's stiffness rate: the larger of the drag rate and the
 * axial rate; *axial (may be NULL) is 1 when the axial rate is the larger. */
double cs_cable_work_stiffness_rate(cs_cable_work_t *w, int *axial);
/* The axial rate of an elastic model's n rods of length rod_len_m, all taut
 * (cs_cable_work_axial_rate's formula; 0 when inextensible). */
double cs_cable_axial_rate(const cs_cable_model_t *m, double rod_len_m);
/* The linearly implicit (semi-implicit Euler) step of length h_s > 0, or 0
 * (the default) for plain accelerations. With h > 0, cs_cable_aba and
 * cs_cable_aba_qdd return the step's accelerations (qd' - qd)/h, a_P likewise,
 * solving (M + h D + h^2 K) qdd = f + ...: D the Jacobian of each rod's drag
 * (normal and axial, relative to the current), K the geometric stiffness of
 * each rod under the tension of cs_cable_work_keep_tension; both are per rod,
 * so the recursion stays O(n) (sim/src/system/README.md derives it). An
 * elastic model's taut rods also take their axial force at the step's end:
 * L (h^2 EA + h c_a) in each prismatic joint's pivot (exact, per joint). */
void cs_cable_work_set_step(cs_cable_work_t *w, double h_s);
/* The elastic model's clip N >= 0 in the semi-implicit step: the step takes
 * each rod's axial force at its end, on the branch (taut or slack) the step's
 * end predicted at eps'' = 0 is on. After cs_cable_aba and the lambda solve,
 * this sets each rod's branch to that of the step's actual end and returns
 * how many changed: the caller then evaluates again (an active-set iteration:
 * the clipped spring is piecewise linear, so it ends in a few rounds at the
 * implicit step's own solution; a wrong branch kept lets a slack rod fly into
 * stretch unopposed within the step and pumps energy into the chain). 0 when
 * inextensible or h = 0. cs_cable_work_set_step and
 * cs_cable_work_reset_branches return to the predicted branches. */
int cs_cable_work_axial_branches(const cs_cable_model_t *m, const cs_cable_state_t *s, cs_cable_work_t *w,
                                 const double lambda_n[3]);
void cs_cable_work_reset_branches(cs_cable_work_t *w);
/* How many rods the last cs_cable_aba took on the slack branch (0 when inextensible). */
int cs_cable_work_slack_rods(const cs_cable_work_t *w);
/* After cs_cable_aba, for the solved lambda: keeps each rod's tension (the
 * pull at its outboard end along it, >= 0) for the next implicit evaluation. */
void cs_cable_work_keep_tension(cs_cable_work_t *w, const double lambda_n[3]);
/* Sets the tensions (n, >= 0) the next implicit evaluation uses instead
 * (tests); NULL forgets them. */
void cs_cable_work_set_tension(cs_cable_work_t *w, const double *tension_n);
/* The kept tensions (n), or NULL before the first cs_cable_work_keep_tension. */
const double *cs_cable_work_tension(const cs_cable_work_t *w);
/* After cs_cable_aba: the force of rod j-1 on rod j through hinge j (hinge 0:
 * the ship's), 3n doubles, for a tip force lambda. */
void cs_cable_hinge_forces(const cs_cable_work_t *w, const double lambda_n[3], double *force_n);
/* 0-based rod whose hinge made the last cs_cable_aba fail, -1 if none. */
int cs_cable_work_singular_rod(const cs_cable_work_t *w);

/* Dense oracle: the same hinge accelerations by M(q) qdd = rhs (Cholesky). */
typedef struct cs_cable_dense cs_cable_dense_t;
cs_cable_dense_t *cs_cable_dense_new(const cs_cable_model_t *m);
void cs_cable_dense_free(cs_cable_dense_t *d);
/* The semi-implicit step of cs_cable_work_set_step, assembled densely from
 * the Jacobians, with the given rod tensions (n, NULL: none) in place of the
 * kept ones: the oracle for the implicit recursion. */
void cs_cable_dense_set_step(cs_cable_dense_t *d, double h_s, const double *tension_n);
/* 0 ok, -1 when the mass matrix is not positive definite. qdd: 2n hinge
 * accelerations; an elastic model's strain accelerations (n) follow with
 * cs_cable_dense_strain_acc. */
int cs_cable_dense_qdd(const cs_cable_model_t *m, const cs_cable_state_t *s, const cs_cable_env_t *env,
                       cs_cable_dense_t *d, const double lambda_n[3], double *qdd);
/* The strain accelerations (n) of the last cs_cable_dense_qdd (elastic model). */
void cs_cable_dense_strain_acc(const cs_cable_dense_t *d, double *strain_acc_ps2);
/* The tip's affine acceleration from the dense formulation: G = J_P M^-1 rhs0 +
 * a_P0 and H = J_P M^-1 J_P^T (the tip's inverse apparent mass), for checking
 * cs_cable_aba. 0 ok, -1 as above. */
int cs_cable_dense_tip(const cs_cable_model_t *m, const cs_cable_state_t *s, const cs_cable_env_t *env,
                       cs_cable_dense_t *d, double G[3], double H[9]);

/* Total mechanical energy (kinetic including the added mass + potential of the
 * wet/dry weight + hinge springs), for conservation tests. Conserved exactly by
 * the equations only without added mass or with the isotropic one: the normal
 * (Morison) added mass force is not derived from a fluid Lagrangian. */
double cs_cable_energy(const cs_cable_model_t *m, const cs_cable_state_t *s, const cs_cable_env_t *env);

#endif
