/* The dense O(n^3) oracle: Kane's equations assembled from point Jacobians.
 *
 * Derived independently of the recursion: rod frames by rotation-matrix
 * products, the velocity of a point p of rod j as v_tow + sum over hinges
 * k <= j of (a_k x (p - Q_k)) qd_k + the length-rate terms, the inertia by
 * integrating Lambda over each rod with a two-point Gauss rule (exact: the
 * integrand is quadratic along the rod), so
 *   M = sum_j int J_p^T Lambda J_p ds,
 *   rhs = tau + sum_j [J_mid^T F_j - int J_p^T Lambda a_p0 ds] + J_P^T lambda,
 * and M qdd = rhs by Cholesky. Only the external force model (cs__rod_force)
 * and the hinge torques are shared with the recursion.
 *
 * With a semi-implicit step h (cs_cable_dense_set_step) the same step as the
 * recursion's, assembled here from the Jacobians: the drag at the midpoint
 * taken at the step's end, F - h D (J_mid qdd + a_mid0), and each rod's
 * geometric stiffness under its tension T_j, the moment -T_j L (I - u u^T)
 * (h omega_j + h^2 (J_om qdd + alpha0_j)) with J_om the rod's angular-velocity
 * Jacobian (the hinge axes a1_k, a2_k, k <= j):
 *   M += h J_mid^T D J_mid + h^2 J_om^T K J_om,
 *   rhs -= h J_mid^T D a_mid0 + J_om^T K (h omega + h^2 alpha0).
 *
 * The elastic model has a third coordinate per rod, its strain eps_j (a
 * prismatic joint along the rod after the hinge): rod j's mass lies on
 * [O_j, O_j + L u_j], O_j = Q_j + L eps_j u_j, so every point outboard of joint k
 * has d p / d eps'_k = L u_k; the generalized force on eps_j is -L N_j, and the
 * step takes N at its end: M_jj += L (h^2 EA + h c_a), rhs -= L h EA eps'_j. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cable_internal.h"

struct cs_cable_dense {
    int n, N, dof;                              /* dof per rod: 2, or 3 with the strain */
    double *M;                                  /* N x N, row-major; Cholesky factor in the lower triangle */
    double *rhs0;                               /* N: everything but the tip force */
    double *J;                                  /* 3 x N point Jacobian scratch */
    double *JP;                                 /* 3 x N tip Jacobian */
    double *B;                                  /* 3 x N scratch (Lambda J) */
    double *Y;                                  /* N x 3 scratch */
    double *a1, *a2, *u, *om, *al0, *ud, *udd0; /* 3n each */
    double *Q, *vQ, *aQ0;                       /* 3(n+1) each */
    double *O, *vO, *aO0; /* 3n each: inner end of rod j's mass (= Q when inextensible) */
    double *qdd;          /* N: the last solve */
    double *tension;      /* n: the step's rod tensions */
    double step_h;        /* 0: plain accelerations */
    void *block;
};

cs_cable_dense_t *cs_cable_dense_new(const cs_cable_model_t *m)
{
    if (cs_cable_model_check(m, NULL, 0) != 0)
        return NULL;
    cs_cable_dense_t *d = calloc(1, sizeof *d);
    if (!d)
        return NULL;
    const int elastic = cs_cable_is_elastic(m);
    const size_t n = (size_t)m->n, dof = elastic ? 3 : 2, N = dof * n, ne = elastic ? n : 0;
    double **const slots[] = {&d->M,  &d->rhs0, &d->J,       &d->JP,  &d->B,  &d->Y,    &d->a1,
                              &d->a2, &d->u,    &d->om,      &d->al0, &d->ud, &d->udd0, &d->Q,
                              &d->vQ, &d->aQ0,  &d->tension, &d->O,   &d->vO, &d->aO0,  &d->qdd};
    const size_t lens[] = {N * N,       N,           3 * N, 3 * N,  3 * N,  3 * N,  3 * n,
                           3 * n,       3 * n,       3 * n, 3 * n,  3 * n,  3 * n,  3 * (n + 1),
                           3 * (n + 1), 3 * (n + 1), n,     3 * ne, 3 * ne, 3 * ne, N};
    d->block = cs__block_alloc(slots, lens, sizeof lens / sizeof lens[0]);
    if (!d->block) {
        free(d);
        return NULL;
    }
    d->n = m->n;
    d->N = (int)N;
    d->dof = (int)dof;
    if (!elastic) {
        d->O = d->Q;
        d->vO = d->vQ;
        d->aO0 = d->aQ0;
    }
    return d;
}

void cs_cable_dense_free(cs_cable_dense_t *d)
{
    if (!d)
        return;
    free(d->block);
    free(d);
}

void cs_cable_dense_set_step(cs_cable_dense_t *d, double h_s, const double *tension_n)
{
    d->step_h = h_s > 0.0 ? h_s : 0.0;
    for (int j = 0; j < d->n; j++)
        d->tension[j] = tension_n && tension_n[j] > 0.0 ? tension_n[j] : 0.0;
}

static void matmul3(const double A[3][3], const double B[3][3], double C[3][3])
{
    double T[3][3];
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++)
            T[r][c] = A[r][0] * B[0][c] + A[r][1] * B[1][c] + A[r][2] * B[2][c];
    memcpy(C, T, sizeof T);
}

static void column(const double R[3][3], int c, double out[3])
{
    out[0] = R[0][c];
    out[1] = R[1][c];
    out[2] = R[2][c];
}

/* Positions, velocities and velocity-product accelerations (qdd = 0). */
static void dense_kinematics(const cs_cable_model_t *m, const cs_cable_state_t *s, const cs_cable_env_t *env,
                             const cs__cable_derived_t *dv, cs_cable_dense_t *d)
{
    const int n = m->n;
    const double L = dv->len_m, Ld = dv->len_rate_mps, Ldd = dv->len_acc_mps2;
    /* tow frame: columns e1 = -y, e2 = -x, e3 = -z */
    double R[3][3] = {{0.0, -1.0, 0.0}, {-1.0, 0.0, 0.0}, {0.0, 0.0, -1.0}};
    double om_parent[3] = {0.0, 0.0, 0.0};
    double al_parent[3] = {0.0, 0.0, 0.0};
    for (int j = 0; j < n; j++) {
        const double q1 = s->q_rad[2 * j], q2 = s->q_rad[2 * j + 1];
        const double qd1 = s->qd_radps[2 * j], qd2 = s->qd_radps[2 * j + 1];
        const double Rx[3][3] = {{1.0, 0.0, 0.0}, {0.0, cos(q1), -sin(q1)}, {0.0, sin(q1), cos(q1)}};
        const double Ry[3][3] = {{cos(q2), 0.0, sin(q2)}, {0.0, 1.0, 0.0}, {-sin(q2), 0.0, cos(q2)}};
        double *a1 = d->a1 + 3 * j, *a2 = d->a2 + 3 * j, *u = d->u + 3 * j, *om = d->om + 3 * j;
        double *al0 = d->al0 + 3 * j;
        column(R, 0, a1);
        double Rm[3][3];
        matmul3(R, Rx, Rm);
        column(Rm, 1, a2);
        matmul3(Rm, Ry, R);
        column(R, 2, u);
        /* a1 is fixed in the parent (angular velocity om_parent), a2 in the
         * intermediate frame (om_parent + a1 qd1) */
        double om_mid[3], da1[3], da2[3];
        for (int i = 0; i < 3; i++)
            om_mid[i] = om_parent[i] + a1[i] * qd1;
        v3_cross(om_parent, a1, da1);
        v3_cross(om_mid, a2, da2);
        for (int i = 0; i < 3; i++) {
            om[i] = om_mid[i] + a2[i] * qd2;
            al0[i] = al_parent[i] + da1[i] * qd1 + da2[i] * qd2;
        }
        v3_copy(om, om_parent);
        v3_copy(al0, al_parent);
        double *ud = d->ud + 3 * j, *udd = d->udd0 + 3 * j, t[3];
        v3_cross(om, u, ud);
        v3_cross(al0, u, udd);
        v3_cross(om, ud, t);
        for (int i = 0; i < 3; i++)
            udd[i] += t[i];
    }
    /* hinge points: Q_{j+1} = Q_j + L u_j differentiated twice (elastic:
     * O_j = Q_j + L eps_j u_j, Q_{j+1} = O_j + L u_j, the strain's own
     * acceleration left out: it is a coordinate's) */
    v3_copy(env->tow_pos_m, d->Q);
    v3_copy(env->tow_vel_mps, d->vQ);
    v3_copy(env->tow_acc_mps2, d->aQ0);
    for (int j = 0; j < n; j++) {
        const double *u = d->u + 3 * j, *ud = d->ud + 3 * j, *udd = d->udd0 + 3 * j;
        if (dv->elastic) {
            const double e = s->strain[j], ed = s->strain_rate_ps[j];
            const double dl = L * e, dld = L * ed + Ld * e, ddl0 = Ldd * e + 2.0 * Ld * ed;
            for (int i = 0; i < 3; i++) {
                d->O[3 * j + i] = d->Q[3 * j + i] + dl * u[i];
                d->vO[3 * j + i] = d->vQ[3 * j + i] + dld * u[i] + dl * ud[i];
                d->aO0[3 * j + i] = d->aQ0[3 * j + i] + ddl0 * u[i] + 2.0 * dld * ud[i] + dl * udd[i];
            }
        }
        for (int i = 0; i < 3; i++) {
            d->Q[3 * (j + 1) + i] = d->O[3 * j + i] + L * u[i];
            d->vQ[3 * (j + 1) + i] = d->vO[3 * j + i] + Ld * u[i] + L * ud[i];
            d->aQ0[3 * (j + 1) + i] = d->aO0[3 * j + i] + Ldd * u[i] + 2.0 * Ld * ud[i] + L * udd[i];
        }
    }
}

/* Jacobian (3 x dof (j+1), row stride N) of the point p on rod j; L the rod's
 * unstretched length (the strain columns, L u_k). */
static void point_jacobian(const cs_cable_dense_t *d, int j, const double p[3], double L, double *J)
{
    const int N = d->N, f = d->dof;
    for (int k = 0; k <= j; k++) {
        double r[3], c1[3], c2[3];
        for (int i = 0; i < 3; i++)
            r[i] = p[i] - d->Q[3 * k + i];
        v3_cross(d->a1 + 3 * k, r, c1);
        v3_cross(d->a2 + 3 * k, r, c2);
        for (int i = 0; i < 3; i++) {
            J[i * N + f * k] = c1[i];
            J[i * N + f * k + 1] = c2[i];
            if (f == 3)
                J[i * N + f * k + 2] = L * d->u[3 * k + i];
        }
    }
}

static void assemble(const cs_cable_model_t *m, const cs_cable_state_t *s, const cs_cable_env_t *env,
                     cs_cable_dense_t *d)
{
    const int n = m->n, N = d->N, f = d->dof;
    cs__cable_derived_t dv;
    cs__cable_derive(m, s, &dv);
    const double L = dv.len_m, Ld = dv.len_rate_mps, Ldd = dv.len_acc_mps2;
    dense_kinematics(m, s, env, &dv, d);
    memset(d->M, 0, sizeof(double) * (size_t)N * (size_t)N);
    for (int j = 0; j < n; j++) {
        double tau[2];
        cs__hinge_torque(&dv, j, s->q_rad, s->qd_radps, tau);
        d->rhs0[f * j] = tau[0];
        d->rhs0[f * j + 1] = tau[1];
        if (f == 3) {
            /* the axial force -L N on the strain, at the step's end when taut */
            const double e = s->strain[j], ed = s->strain_rate_ps[j], h = d->step_h;
            const double Nend = cs__axial_force_raw(&dv, e, ed) + h * dv.ea_n * ed; /* predicted */
            if (Nend > 0.0) {
                d->rhs0[f * j + 2] = -L * Nend;
                d->M[(size_t)(f * j + 2) * N + f * j + 2] = L * (dv.ea_n * h * h + dv.axial_c_ns * h);
            } else {
                d->rhs0[f * j + 2] = 0.0;
            }
        }
    }
    const double gauss[2] = {0.5 - 0.5 / sqrt(3.0), 0.5 + 0.5 / sqrt(3.0)};
    for (int j = 0; j < n; j++) {
        const double *u = d->u + 3 * j, *ud = d->ud + 3 * j, *udd = d->udd0 + 3 * j;
        const double *Qj = d->O + 3 * j;
        const int cols = f * (j + 1);
        for (int g = 0; g < 2; g++) {
            const double sg = gauss[g], wgt = 0.5 * L;
            double p[3], a0[3], la0[3];
            for (int i = 0; i < 3; i++) {
                p[i] = Qj[i] + sg * L * u[i];
                a0[i] = d->aO0[3 * j + i] + sg * (Ldd * u[i] + 2.0 * Ld * ud[i] + L * udd[i]);
            }
            point_jacobian(d, j, p, L, d->J);
            for (int c = 0; c < cols; c++) {
                const double col[3] = {d->J[c], d->J[N + c], d->J[2 * N + c]};
                double lc[3];
                cs__lambda_apply(&dv, u, col, lc);
                d->B[c] = lc[0], d->B[N + c] = lc[1], d->B[2 * N + c] = lc[2];
            }
            cs__lambda_apply(&dv, u, a0, la0);
            for (int r = 0; r < cols; r++) {
                const double j0 = d->J[r], j1 = d->J[N + r], j2 = d->J[2 * N + r];
                double *Mr = d->M + (size_t)r * N;
                for (int c = r; c < cols; c++)
                    Mr[c] += wgt * (j0 * d->B[c] + j1 * d->B[N + c] + j2 * d->B[2 * N + c]);
                d->rhs0[r] -= wgt * (j0 * la0[0] + j1 * la0[1] + j2 * la0[2]);
            }
        }
        /* external force at the midpoint */
        double pm[3], vm[3], F[3];
        for (int i = 0; i < 3; i++) {
            pm[i] = Qj[i] + 0.5 * L * u[i];
            vm[i] = d->vO[3 * j + i] + 0.5 * (Ld * u[i] + L * ud[i]);
        }
        const double h = d->step_h;
        double Dm[9];
        cs__rod_force(m, &dv, env, j, u, pm, vm, F, NULL, h > 0.0 ? Dm : NULL);
        point_jacobian(d, j, pm, L, d->J);
        for (int r = 0; r < cols; r++)
            d->rhs0[r] += d->J[r] * F[0] + d->J[N + r] * F[1] + d->J[2 * N + r] * F[2];
        if (h > 0.0) {
            double am0[3], dam[3];
            for (int i = 0; i < 3; i++)
                am0[i] = d->aO0[3 * j + i] + 0.5 * (Ldd * u[i] + 2.0 * Ld * ud[i] + L * udd[i]);
            for (int i = 0; i < 3; i++)
                dam[i] = Dm[3 * i] * am0[0] + Dm[3 * i + 1] * am0[1] + Dm[3 * i + 2] * am0[2];
            for (int c = 0; c < cols; c++) {
                const double col[3] = {d->J[c], d->J[N + c], d->J[2 * N + c]};
                for (int i = 0; i < 3; i++)
                    d->B[i * N + c] = Dm[3 * i] * col[0] + Dm[3 * i + 1] * col[1] + Dm[3 * i + 2] * col[2];
            }
            for (int r = 0; r < cols; r++) {
                const double j0 = d->J[r], j1 = d->J[N + r], j2 = d->J[2 * N + r];
                double *Mr = d->M + (size_t)r * N;
                for (int c = r; c < cols; c++)
                    Mr[c] += h * (j0 * d->B[c] + j1 * d->B[N + c] + j2 * d->B[2 * N + c]);
                d->rhs0[r] -= h * (j0 * dam[0] + j1 * dam[1] + j2 * dam[2]);
            }
            /* geometric stiffness: the angular-velocity Jacobian's columns are
             * the hinge axes of rods 0..j */
            const double kt = d->tension[j] * L, *om = d->om + 3 * j, *al0 = d->al0 + 3 * j;
            /* and the hinge dampers' fold (CS__HINGE_DAMP_FOLD): h cw alpha */
            const double cw = CS__HINGE_DAMP_FOLD * dv.hinge_c, kq = h * h * kt + h * cw;
            if (kq > 0.0) {
                double th[3], Kth[3];
                for (int i = 0; i < 3; i++)
                    th[i] = h * om[i] + h * h * al0[i];
                const double uth = v3_dot(u, th), ual = v3_dot(u, al0);
                for (int i = 0; i < 3; i++)
                    Kth[i] = kt * (th[i] - uth * u[i]) + h * cw * (al0[i] - ual * u[i]);
                for (int r = 0; r < cols; r++) {
                    if (r % f == 2)
                        continue; /* a strain turns no rod */
                    const double *ar = (r % f == 0 ? d->a1 : d->a2) + 3 * (r / f);
                    const double ua = v3_dot(u, ar);
                    double *Mr = d->M + (size_t)r * N;
                    for (int c = r; c < cols; c++) {
                        if (c % f == 2)
                            continue;
                        const double *ac = (c % f == 0 ? d->a1 : d->a2) + 3 * (c / f);
                        Mr[c] += kq * (v3_dot(ar, ac) - ua * v3_dot(u, ac));
                    }
                    d->rhs0[r] -= v3_dot(ar, Kth);
                }
            }
        }
    }
    for (int r = 0; r < N; r++)
        for (int c = 0; c < r; c++)
            d->M[(size_t)r * N + c] = d->M[(size_t)c * N + r];
    point_jacobian(d, n - 1, d->Q + 3 * n, L, d->JP);
}

/* In-place Cholesky M = L L^T (lower triangle). */
static int cholesky(double *M, int N)
{
    for (int j = 0; j < N; j++) {
        double *Mj = M + (size_t)j * N;
        double s = Mj[j];
        for (int k = 0; k < j; k++)
            s -= Mj[k] * Mj[k];
        if (!(s > 0.0))
            return -1;
        const double l = sqrt(s);
        Mj[j] = l;
        for (int i = j + 1; i < N; i++) {
            double *Mi = M + (size_t)i * N;
            double t = Mi[j];
            for (int k = 0; k < j; k++)
                t -= Mi[k] * Mj[k];
            Mi[j] = t / l;
        }
    }
    return 0;
}

static void chol_solve(const double *Lf, int N, double *x)
{
    for (int i = 0; i < N; i++) {
        const double *Li = Lf + (size_t)i * N;
        double t = x[i];
        for (int k = 0; k < i; k++)
            t -= Li[k] * x[k];
        x[i] = t / Li[i];
    }
    for (int i = N - 1; i >= 0; i--) {
        double t = x[i];
        for (int k = i + 1; k < N; k++)
            t -= Lf[(size_t)k * N + i] * x[k];
        x[i] = t / Lf[(size_t)i * N + i];
    }
}

int cs_cable_dense_qdd(const cs_cable_model_t *m, const cs_cable_state_t *s, const cs_cable_env_t *env,
                       cs_cable_dense_t *d, const double lambda_n[3], double *qdd)
{
    assemble(m, s, env, d);
    const int N = d->N, f = d->dof;
    double *x = f == 2 ? qdd : d->qdd;
    for (int r = 0; r < N; r++)
        x[r] =
            d->rhs0[r] + d->JP[r] * lambda_n[0] + d->JP[N + r] * lambda_n[1] + d->JP[2 * N + r] * lambda_n[2];
    if (cholesky(d->M, N) != 0)
        return -1;
    chol_solve(d->M, N, x);
    if (f == 3)
        for (int j = 0; j < d->n; j++) {
            qdd[2 * j] = x[3 * j];
            qdd[2 * j + 1] = x[3 * j + 1];
        }
    return 0;
}

void cs_cable_dense_strain_acc(const cs_cable_dense_t *d, double *strain_acc_ps2)
{
    for (int j = 0; j < d->n; j++)
        strain_acc_ps2[j] = d->dof == 3 ? d->qdd[3 * j + 2] : 0.0;
}

int cs_cable_dense_tip(const cs_cable_model_t *m, const cs_cable_state_t *s, const cs_cable_env_t *env,
                       cs_cable_dense_t *d, double G[3], double H[9])
{
    assemble(m, s, env, d);
    const int N = d->N;
    if (cholesky(d->M, N) != 0)
        return -1;
    double *y = d->Y, *z = d->B; /* z: M^-1 rhs0 */
    memcpy(z, d->rhs0, sizeof(double) * (size_t)N);
    chol_solve(d->M, N, z);
    for (int i = 0; i < 3; i++) {
        G[i] = d->aQ0[3 * d->n + i];
        for (int r = 0; r < N; r++)
            G[i] += d->JP[i * N + r] * z[r];
    }
    for (int c = 0; c < 3; c++) {
        memcpy(y, d->JP + (size_t)c * N, sizeof(double) * (size_t)N);
        chol_solve(d->M, N, y);
        for (int i = 0; i < 3; i++) {
            double acc = 0.0;
            for (int r = 0; r < N; r++)
                acc += d->JP[i * N + r] * y[r];
            H[3 * i + c] = acc;
        }
    }
    return 0;
}
