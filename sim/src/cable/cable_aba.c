/* The order-n recursion with the tip force lambda kept symbolic.
 *
 * Every vector is in inertial components. Body j (0-based) has hinge point
 * Q_j, unit axis u_j, spatial acceleration A_j = (a_Qj, alpha_j) and
 *   A_j = X_j A_{j-1} + S_j qdd_j + zeta_j,  X_j = [I, -L u~_{j-1}; 0, I],
 *   S_j = [0; a1 a2],  A_{-1} = (a_tow, 0), X_0 = I.
 * Its equation about Q_j: f_j - X_{j+1}^T f_{j+1} + e_j = M_j A_j + c_j with
 * f_j the force/moment through hinge j and S_j^T f_j = tau_j. The backward pass
 * writes f_j = Mh_j A_j + bh_j + K_j lambda (K_{n-1} = -[I; L u~]); the forward
 * pass gives qdd_j = f1_j + c1_j lambda and the tip a_P = G + H lambda.
 *
 * The elastic model adds a prismatic joint along each rod after its two hinge
 * rotations: rod j's mass then starts at O_j = Q_j + L eps_j u_j. Body j stays
 * referred to its hinge point Q_j (its inertia and bias about Q_j, the shifts
 * to the next hinge by L (1 + eps_j)), where the prismatic axis (L u; 0) is
 * what it is anywhere, so the backward pass reduces the prismatic joint (an
 * axial force fixed by the state, the step's axial stiffness in its pivot) at
 * Q_j and then the hinge as before, with no shift through the joint's link
 * (README.md derives it). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cable_internal.h"

struct cs_cable_work {
    int n;
    double *u;    /* 3n rod axes */
    double *ax;   /* 6n hinge axes a1, a2 */
    double *zeta; /* 6n kinematic bias of A_j: (nu_{j-1}, beta_j) */
    double *bias; /* 6n c_j - e_j */
    double *tau;  /* 2n */
    double *U;    /* 12n  Mh_j S_j, 6x2 row-major */
    double *Dinv; /* 4n */
    double *Stb;  /* 2n  S^T bh */
    double *StK;  /* 6n  S^T K, 2x3 */
    double *f1;   /* 2n */
    double *c1;   /* 6n  2x3 */
    /* the linearly implicit step (cs_cable_work_set_step) */
    double step_h;    /* 0: plain accelerations */
    double *damp;     /* 9n  -dF/dv of each rod's drag at its midpoint */
    double *tension;  /* n   rod tensions (>= 0) of the last cs_cable_work_keep_tension */
    int have_tension; /* tension[] holds values */
    /* per hinge, to recover the hinge forces for a given lambda */
    double *Mh3; /* 18n rows 0..2 of Mh_j */
    double *bh3; /* 3n */
    double *K3;  /* 9n */
    double *Ag;  /* 6n  A_j = Ag_j + Ah_j lambda */
    double *Ah;  /* 18n */
    double tip_pos[3], tip_vel[3], tip_nu[3];
    double len_m;
    double drag_rate_per_s;
    /* hinge 1: f_0 = Mh_0 A_0 + bh_0 + K_0 lambda, A_0 = g_0 + h_0 lambda */
    double tow_M[6][6], tow_b[6], tow_K[6][3], tow_g[6], tow_h[6][3];
    int singular_rod;
    /* the elastic model's prismatic joints (allocated only when elastic) */
    int elastic;
    double *dlen;  /* n   L eps_j: O_j = Q_j + dlen_j u_j */
    double *zp;    /* 3n  velocity-product acceleration of O_j relative to the hinge's link */
    double *taup;  /* n   generalized force on eps_j, -L N (the step's explicit part included) */
    double *kp;    /* n   the step's axial stiffness and damping on eps_j, L (EA h^2 + c_a h) */
    double *Up;    /* 6n  Mh_j s_j, s_j = (L u_j; 0) */
    double *Dpi;   /* n   1 / (s^T Mh s + kp) */
    double *rp;    /* n   taup - s^T (Mh zp + bh) */
    double *sK;    /* 3n  s^T K */
    double *f1e;   /* n   eps'' = f1e + c1e lambda */
    double *c1e;   /* 3n */
    double *axial; /* n   N_j of the last evaluation, clipped at 0 */
    double *taut;  /* n   the clip's branch the step took: 1 taut, 0 slack */
    double *fixed; /* n   1: the branch was fixed by cs_cable_work_axial_branches */
    void *block;
    /* the elastic model's axial rate (cs_cable_work_axial_rate): its inputs
     * of the last evaluation, computed only when asked and kept for one L
     * (last: the fields above keep their places) */
    double axial_mu_kgpm, axial_ea_n, axial_c_ns;
    double axial_key[4], axial_rate_per_s; /* L, mu_a, EA, c_a it was computed for */
};

cs_cable_work_t *cs_cable_work_new(const cs_cable_model_t *m)
{
    if (cs_cable_model_check(m, NULL, 0) != 0)
        return NULL;
    cs_cable_work_t *w = calloc(1, sizeof *w);
    if (!w)
        return NULL;
    const size_t n = (size_t)m->n, ne = cs_cable_is_elastic(m) ? n : 0;
    double **const slots[] = {&w->u,     &w->ax,   &w->zeta, &w->bias,    &w->tau,  &w->U,   &w->Dinv,
                              &w->Stb,   &w->StK,  &w->f1,   &w->c1,      &w->damp, &w->Mh3, &w->bh3,
                              &w->K3,    &w->Ag,   &w->Ah,   &w->tension, &w->dlen, &w->zp,  &w->taup,
                              &w->kp,    &w->Up,   &w->Dpi,  &w->rp,      &w->sK,   &w->f1e, &w->c1e,
                              &w->axial, &w->taut, &w->fixed};
    const size_t lens[] = {3 * n,  6 * n,  6 * n, 6 * n,  2 * n, 12 * n, 4 * n, 2 * n, 6 * n,  2 * n, 6 * n,
                           9 * n,  18 * n, 3 * n, 9 * n,  6 * n, 18 * n, n,     ne,    3 * ne, ne,    ne,
                           6 * ne, ne,     ne,    3 * ne, ne,    3 * ne, ne,    ne,    ne};
    w->block = cs__block_alloc(slots, lens, sizeof lens / sizeof lens[0]);
    if (!w->block) {
        free(w);
        return NULL;
    }
    w->n = m->n;
    w->singular_rod = -1;
    w->elastic = cs_cable_is_elastic(m);
    w->axial_key[0] = -1.0;
    return w;
}

void cs_cable_work_free(cs_cable_work_t *w)
{
    if (!w)
        return;
    free(w->block);
    free(w);
}

void cs_cable_work_tip(const cs_cable_work_t *w, double pos_m[3], double vel_mps[3])
{
    if (pos_m)
        v3_copy(w->tip_pos, pos_m);
    if (vel_mps)
        v3_copy(w->tip_vel, vel_mps);
}

static void skew(const double u[3], double s, double out[3][3])
{
    out[0][0] = 0.0, out[0][1] = -s * u[2], out[0][2] = s * u[1];
    out[1][0] = s * u[2], out[1][1] = 0.0, out[1][2] = -s * u[0];
    out[2][0] = -s * u[1], out[2][1] = s * u[0], out[2][2] = 0.0;
}

/* Spatial inertia of rod j about its reference point, with the apparent mass
 * Lambda = mu_axial u u^T + mu_normal (I - u u^T) per length:
 * [L Lambda, -m1 mu_n u~; m1 mu_n u~, m2 mu_n (I - u u^T)], m1 and m2 the
 * first and second moments of the rod's length about that point, L^2/2 and
 * L^3/3 about its inner end (the hinge point; an elastic rod's is given). */
static void rod_inertia(const cs__cable_derived_t *d, const double u[3], double m1, double m2, double M[6][6])
{
    const double L = d->len_m, mn = d->mu_normal_kgpm, ma = d->mu_axial_kgpm;
    double sk[3][3];
    skew(u, m1 * mn, sk);
    for (int r = 0; r < 3; r++) {
        for (int c = 0; c < 3; c++) {
            const double uu = u[r] * u[c], id = (r == c) ? 1.0 : 0.0;
            M[r][c] = L * (mn * (id - uu) + ma * uu);
            M[r][c + 3] = -sk[r][c];
            M[r + 3][c] = sk[r][c];
            M[r + 3][c + 3] = m2 * mn * (id - uu);
        }
    }
}

/* Rod j's inertia of the step: with step h > 0, the implicit terms are added.
 * Drag at the midpoint, F(v + h a_mid) ~ F - h Dj a_mid with a_mid = B A + bias,
 * B = [I, -(L/2) u~]: + h B^T Dj B. The tension T_j of the last step acting at
 * the rod's end: rotating the rod by dtheta turns its moment by -T L (I - u u^T)
 * dtheta (geometric stiffness), dtheta = h (omega + h alpha): + h^2 T L (I - u u^T)
 * on the angular block; and the hinge dampers' fold, + h 4 c (I - u u^T)
 * (CS__HINGE_DAMP_FOLD). Both annihilate rotation about u, as the rod's own
 * inertia does, so the recursion's spherical-joint identities still hold.
 * An elastic rod's reference point is its hinge point Q_j, a = L eps_j short of
 * its mass's inner end: the moments of its length become L^2/2 + a L and
 * L^3/3 + a L^2 + a^2 L, and the midpoint's arm in B is a + L/2; the angular
 * terms do not move (README.md, "The recursion"). */
static void body_inertia(const cs__cable_derived_t *d, const cs_cable_work_t *w, int j, double M[6][6])
{
    const double *u = w->u + 3 * j, L = d->len_m;
    const double a = w->elastic ? w->dlen[j] : 0.0;
    if (w->elastic)
        rod_inertia(d, u, L * (0.5 * L + a), L * (L * L / 3.0 + a * (L + a)), M);
    else
        rod_inertia(d, u, 0.5 * L * L, L * L * L / 3.0, M);
    const double h = w->step_h;
    if (!(h > 0.0))
        return;
    const double *D = w->damp + 9 * j;
    /* h c, h c^2 with c the midpoint's arm (the inextensible rod's written
     * as they always were: its results stay bit for bit) */
    const double hc = w->elastic ? h * (0.5 * L + a) : 0.5 * h * L;
    const double hcc = w->elastic ? hc * (0.5 * L + a) : 0.25 * h * L * L;
    /* D u~ row by row (D_r x u), u~ D column by column (u x D_c) and
     * (u~ D) u~: the products with u~ as cross products, the terms of u~'s
     * zeros left out */
    double DU[3][3], UD[3][3], uDu[3][3];
    for (int r = 0; r < 3; r++) {
        const double col[3] = {D[r], D[3 + r], D[6 + r]};
        double uc[3];
        v3_cross(D + 3 * r, u, DU[r]);
        v3_cross(u, col, uc);
        UD[0][r] = uc[0], UD[1][r] = uc[1], UD[2][r] = uc[2];
    }
    for (int r = 0; r < 3; r++)
        v3_cross(UD[r], u, uDu[r]);
    const double kt =
        (w->have_tension ? h * h * w->tension[j] * L : 0.0) + h * CS__HINGE_DAMP_FOLD * d->hinge_c;
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++) {
            M[r][c] += h * D[3 * r + c];
            M[r][c + 3] += -hc * DU[r][c];
            M[r + 3][c] += hc * UD[r][c];
            M[r + 3][c + 3] += -hcc * uDu[r][c] + kt * ((r == c ? 1.0 : 0.0) - u[r] * u[c]);
        }
}

/* X^T [A, 0; 0, 0] X for X = [I, E; 0, I], E = -L u~: moves the purely
 * translational articulated inertia A of hinge j to Q_{j-1}:
 * [A, A E; E^T A, E^T A E]. */
static void shift_inertia(const double A[3][3], const double u[3], double L, double out[6][6])
{
    /* E = e~ with e = -L u: the products with it as cross products, A_r x e
     * for the rows of A E and w x e for the columns w of E^T (A E) */
    const double e[3] = {-L * u[0], -L * u[1], -L * u[2]};
    double AE[3][3], EAE[3][3];
    for (int r = 0; r < 3; r++)
        v3_cross(A[r], e, AE[r]);
    for (int c = 0; c < 3; c++) {
        const double w[3] = {AE[0][c], AE[1][c], AE[2][c]};
        v3_cross(w, e, EAE[c]); /* EAE[c][r] = (E^T A E)[r][c] */
    }
    for (int r = 0; r < 3; r++) {
        for (int c = 0; c < 3; c++) {
            out[r][c] = A[r][c];
            out[r][c + 3] = AE[r][c];
            out[c + 3][r] = AE[r][c];
        }
    }
    for (int r = 0; r < 3; r++)
        for (int c = r; c < 3; c++)
            out[r + 3][c + 3] = out[c + 3][r + 3] = EAE[c][r];
}

/* X^T v for the 6-vector (F, T): (F, T + L u x F). */
static void shift_force(const double v[6], const double u[3], double L, double out[6])
{
    double ux[3];
    v3_cross(u, v, ux);
    out[0] = v[0], out[1] = v[1], out[2] = v[2];
    out[3] = v[3] + L * ux[0], out[4] = v[4] + L * ux[1], out[5] = v[5] + L * ux[2];
}

/* X a for the acceleration (a, alpha): (a + L alpha x u, alpha). */
static void shift_accel(const double a[6], const double u[3], double L, double out[6])
{
    double au[3];
    v3_cross(a + 3, u, au);
    out[0] = a[0] + L * au[0], out[1] = a[1] + L * au[1], out[2] = a[2] + L * au[2];
    out[3] = a[3], out[4] = a[4], out[5] = a[5];
}

/* The arm from rod j's reference point to the next hinge (or the tip): L,
 * and L (1 + eps_j) for an elastic rod, whose reference point is its hinge. */
static inline double rod_arm(const cs_cable_work_t *w, int j)
{
    return w->elastic ? w->len_m + w->dlen[j] : w->len_m;
}

/* The elastic rod j's prismatic joint: moves pos/vel from Q_j to O_j =
 * Q_j + d u (d = L eps, d' = L eps' + L' eps: the unstretched length L is
 * paid out), keeps the velocity-product acceleration of O_j relative to the
 * hinge's link, d omega x (omega x u) + 2 d' omega x u + (L'' eps + 2 L' eps') u,
 * and the axial force. N = EA eps + c_a eps' > 0 is taut; with a step h the
 * force is taken at the step's end, N + h EA eps' + (h^2 EA + h c_a) eps''
 * (linearly implicit, like the drag), which moves (h^2 EA + h c_a) L into the
 * joint's pivot. A slack rod (N + h EA eps' <= 0: at the step's end, predicted)
 * has no axial force and no stiffness. */
static void prismatic_kinematics(const cs__cable_derived_t *d, const cs_cable_state_t *s, cs_cable_work_t *w,
                                 int j, const double ou[3], const double oou[3], double pos[3], double vel[3])
{
    const double L = d->len_m, Ld = d->len_rate_mps, Ldd = d->len_acc_mps2, h = w->step_h;
    const double e = s->strain[j], ed = s->strain_rate_ps[j], *u = w->u + 3 * j;
    const double dl = L * e, dld = L * ed + Ld * e;
    double *zp = w->zp + 3 * j;
    w->dlen[j] = dl;
    for (int i = 0; i < 3; i++) {
        zp[i] = dl * oou[i] + 2.0 * dld * ou[i] + (Ldd * e + 2.0 * Ld * ed) * u[i];
        pos[i] += dl * u[i];
        vel[i] += dld * u[i] + dl * ou[i];
    }
    const double N = cs__axial_force_raw(d, e, ed), Npred = N + h * d->ea_n * ed;
    /* the branch of the clip is the step's end's (predicted at eps'' = 0):
     * deciding it at the start let a slack rod fly deep into stretch within
     * one step and a taut one overshoot into compression, and the chain
     * pumped energy through the clip */
    const int taut = w->fixed[j] > 0.0 ? w->taut[j] > 0.0 : Npred > 0.0;
    w->taut[j] = taut;
    w->axial[j] = N > 0.0 ? N : 0.0;
    w->taup[j] = taut ? -L * Npred : 0.0;
    w->kp[j] = taut ? L * (d->ea_n * h * h + d->axial_c_ns * h) : 0.0;
}

/* Forward kinematics, per-rod bias and external forces. */
static void kinematic_pass(const cs_cable_model_t *m, const cs_cable_state_t *s, const cs_cable_env_t *env,
                           const cs__cable_derived_t *d, cs_cable_work_t *w)
{
    const int n = m->n;
    const double L = d->len_m, Ld = d->len_rate_mps, Ldd = d->len_acc_mps2;
    const double *q = s->q_rad, *qd = s->qd_radps;
    w->drag_rate_per_s = 0.0;
    double frame[3][3], omega[3] = {0.0, 0.0, 0.0}, pos[3], vel[3], nu_prev[3] = {0.0, 0.0, 0.0};
    memcpy(frame, cs__tow_frame, sizeof frame);
    v3_copy(env->tow_pos_m, pos);
    v3_copy(env->tow_vel_mps, vel);
    for (int j = 0; j < n; j++) {
        double *a1 = w->ax + 6 * j, *a2 = a1 + 3, *u = w->u + 3 * j, *z = w->zeta + 6 * j;
        double child[3][3];
        cs__hinge_frame(frame, q[2 * j], q[2 * j + 1], a1, a2, child);
        memcpy(frame, child, sizeof frame);
        v3_copy(frame[2], u);
        /* beta_j: a1 turns with the parent, a2 with the intermediate frame */
        double om_mid[3], t1[3], t2[3];
        v3_axpy(omega, qd[2 * j], a1, om_mid);
        v3_cross(omega, a1, t1);
        v3_cross(om_mid, a2, t2);
        v3_copy(nu_prev, z);
        for (int i = 0; i < 3; i++) {
            z[3 + i] = t1[i] * qd[2 * j] + t2[i] * qd[2 * j + 1];
            omega[i] = om_mid[i] + a2[i] * qd[2 * j + 1];
        }
        double ou[3], oou[3];
        v3_cross(omega, u, ou);
        v3_cross(omega, ou, oou);
        if (w->elastic)
            prismatic_kinematics(d, s, w, j, ou, oou, pos, vel);
        /* point accelerations a(s) = a_Q - s u~ alpha + s wv, s = arc length */
        double wv[3];
        for (int i = 0; i < 3; i++)
            wv[i] = Ldd / L * u[i] + 2.0 * Ld / L * ou[i] + oou[i];
        double lw[3], uw[3];
        cs__lambda_apply(d, u, wv, lw);
        v3_cross(u, wv, uw);
        double mid_pos[3], mid_vel[3], F[3], uF[3];
        for (int i = 0; i < 3; i++) {
            mid_pos[i] = pos[i] + 0.5 * L * u[i];
            mid_vel[i] = vel[i] + 0.5 * (Ld * u[i] + L * ou[i]);
        }
        double rate, *Dj = w->step_h > 0.0 ? w->damp + 9 * j : NULL;
        cs__rod_force(m, d, env, j, u, mid_pos, mid_vel, F, &rate, Dj);
        if (rate > w->drag_rate_per_s)
            w->drag_rate_per_s = rate;
        v3_cross(u, F, uF);
        double *b = w->bias + 6 * j;
        for (int i = 0; i < 3; i++) {
            b[i] = 0.5 * L * L * lw[i] - F[i];
            b[3 + i] = L * L * L / 3.0 * d->mu_normal_kgpm * uw[i] - 0.5 * L * uF[i];
        }
        if (Dj) {
            /* the implicit step's bias (body_inertia): + h Dj (L/2) wv at the
             * midpoint, + h T L (I - u u^T) omega on the moment */
            const double h = w->step_h;
            double gd[3], ug[3];
            for (int i = 0; i < 3; i++)
                gd[i] = 0.5 * h * L * (Dj[3 * i] * wv[0] + Dj[3 * i + 1] * wv[1] + Dj[3 * i + 2] * wv[2]);
            v3_cross(u, gd, ug);
            const double kt = w->have_tension ? h * w->tension[j] * L : 0.0, uo = v3_dot(u, omega);
            for (int i = 0; i < 3; i++) {
                b[i] += gd[i];
                b[3 + i] += 0.5 * L * ug[i] + kt * (omega[i] - uo * u[i]);
            }
        }
        if (w->elastic) /* about the elastic rod's reference point Q_j = O_j - L eps_j u */
            shift_force(b, u, w->dlen[j], b);
        cs__hinge_torque(d, j, q, qd, w->tau + 2 * j);
        /* on to Q_{j+1} */
        for (int i = 0; i < 3; i++) {
            nu_prev[i] = Ldd * u[i] + 2.0 * Ld * ou[i] + L * oou[i];
            pos[i] += L * u[i];
            vel[i] += Ld * u[i] + L * ou[i];
        }
    }
    v3_copy(pos, w->tip_pos);
    v3_copy(vel, w->tip_vel);
    v3_copy(nu_prev, w->tip_nu);
}

static void inv2(const double D[2][2], double out[4])
{
    const double det = D[0][0] * D[1][1] - D[0][1] * D[1][0];
    out[0] = D[1][1] / det;
    out[1] = -D[0][1] / det;
    out[2] = -D[1][0] / det;
    out[3] = D[0][0] / det;
}

void cs_cable_tow_force(const cs_cable_work_t *w, const double lambda_n[3], double force_n[3])
{
    double A[6];
    for (int r = 0; r < 6; r++)
        A[r] = w->tow_g[r] + w->tow_h[r][0] * lambda_n[0] + w->tow_h[r][1] * lambda_n[1] +
               w->tow_h[r][2] * lambda_n[2];
    for (int r = 0; r < 3; r++) {
        double f = w->tow_b[r] + w->tow_K[r][0] * lambda_n[0] + w->tow_K[r][1] * lambda_n[1] +
                   w->tow_K[r][2] * lambda_n[2];
        for (int c = 0; c < 6; c++)
            f += w->tow_M[r][c] * A[c];
        force_n[r] = f;
    }
}

void cs_cable_work_set_step(cs_cable_work_t *w, double h_s)
{
    w->step_h = h_s > 0.0 ? h_s : 0.0;
    cs_cable_work_reset_branches(w);
}

int cs_cable_work_slack_rods(const cs_cable_work_t *w)
{
    int k = 0;
    for (int j = 0; w->elastic && j < w->n; j++)
        k += !(w->taut[j] > 0.0);
    return k;
}

void cs_cable_work_reset_branches(cs_cable_work_t *w)
{
    for (int j = 0; w->elastic && j < w->n; j++)
        w->fixed[j] = 0.0;
}

int cs_cable_work_axial_branches(const cs_cable_model_t *m, const cs_cable_state_t *s, cs_cable_work_t *w,
                                 const double lambda_n[3])
{
    if (!w->elastic || !(w->step_h > 0.0))
        return 0;
    const double h = w->step_h;
    int changed = 0;
    for (int j = 0; j < m->n; j++) {
        const double edd = w->f1e[j] + w->c1e[3 * j] * lambda_n[0] + w->c1e[3 * j + 1] * lambda_n[1] +
                           w->c1e[3 * j + 2] * lambda_n[2];
        const double ed1 = s->strain_rate_ps[j] + h * edd, e1 = s->strain[j] + h * ed1;
        const int want = m->ea_n * e1 + m->axial_damping_ns * ed1 > 0.0;
        if (want != (w->taut[j] > 0.0)) {
            w->taut[j] = want;
            w->fixed[j] = 1.0;
            changed++;
        }
    }
    return changed;
}

void cs_cable_hinge_forces(const cs_cable_work_t *w, const double lambda_n[3], double *force_n)
{
    for (int j = 0; j < w->n; j++) {
        const double *g = w->Ag + 6 * j, *h = w->Ah + 18 * j;
        const double *M3 = w->Mh3 + 18 * j, *b3 = w->bh3 + 3 * j, *K3 = w->K3 + 9 * j;
        double A[6];
        for (int r = 0; r < 6; r++)
            A[r] = g[r] + h[3 * r] * lambda_n[0] + h[3 * r + 1] * lambda_n[1] + h[3 * r + 2] * lambda_n[2];
        for (int r = 0; r < 3; r++) {
            double f =
                b3[r] + K3[3 * r] * lambda_n[0] + K3[3 * r + 1] * lambda_n[1] + K3[3 * r + 2] * lambda_n[2];
            for (int c = 0; c < 6; c++)
                f += M3[6 * r + c] * A[c];
            force_n[3 * j + r] = f;
        }
    }
}

void cs_cable_work_keep_tension(cs_cable_work_t *w, const double lambda_n[3])
{
    const int n = w->n;
    for (int j = 0; j < n; j++) {
        const double *u = w->u + 3 * j;
        double T;
        if (j == n - 1) {
            T = v3_dot(u, lambda_n);
        } else {
            /* -F_{j+1}: the pull of rod j+1 on rod j's end */
            const double *g = w->Ag + 6 * (j + 1), *h = w->Ah + 18 * (j + 1);
            const double *M3 = w->Mh3 + 18 * (j + 1), *b3 = w->bh3 + 3 * (j + 1), *K3 = w->K3 + 9 * (j + 1);
            double A[6], F[3];
            for (int r = 0; r < 6; r++)
                A[r] =
                    g[r] + h[3 * r] * lambda_n[0] + h[3 * r + 1] * lambda_n[1] + h[3 * r + 2] * lambda_n[2];
            for (int r = 0; r < 3; r++) {
                double f = b3[r] + K3[3 * r] * lambda_n[0] + K3[3 * r + 1] * lambda_n[1] +
                           K3[3 * r + 2] * lambda_n[2];
                for (int c = 0; c < 6; c++)
                    f += M3[6 * r + c] * A[c];
                F[r] = f;
            }
            T = -v3_dot(u, F);
        }
        /* a compressed rod would add negative stiffness: left explicit */
        w->tension[j] = isfinite(T) && T > 0.0 ? T : 0.0;
    }
    w->have_tension = 1;
}

void cs_cable_work_set_tension(cs_cable_work_t *w, const double *tension_n)
{
    w->have_tension = tension_n != NULL;
    for (int j = 0; j < w->n && tension_n; j++)
        w->tension[j] = tension_n[j] > 0.0 ? tension_n[j] : 0.0;
}

const double *cs_cable_work_tension(const cs_cable_work_t *w)
{
    return w->have_tension ? w->tension : NULL;
}

double cs_cable_work_drag_rate(const cs_cable_work_t *w)
{
    return w->drag_rate_per_s;
}

double cs_cable_work_axial_rate(cs_cable_work_t *w)
{
    /* only a taut rod has an axial force law to linearize: N = EA eps +
     * c_a eps' clipped at 0 has neither spring nor damper on the slack
     * branch (README.md, "The elastic cable's axial modes") */
    int taut = 0;
    for (int j = 0; w->elastic && j < w->n && !taut; j++)
        taut = w->axial[j] > 0.0;
    if (!taut)
        return 0.0;
    const double key[4] = {w->len_m, w->axial_mu_kgpm, w->axial_ea_n, w->axial_c_ns};
    if (memcmp(key, w->axial_key, sizeof key) != 0) {
        w->axial_rate_per_s = cs__axial_rate(w->n, key[0], key[1], key[2], key[3]);
        memcpy(w->axial_key, key, sizeof key);
    }
    return w->axial_rate_per_s;
}

double cs_cable_work_stiffness_rate(cs_cable_work_t *w, int *axial)
{
    const double drag = w->drag_rate_per_s, ax = cs_cable_work_axial_rate(w);
    if (axial)
        *axial = ax > drag;
    return ax > drag ? ax : drag;
}

int cs_cable_work_singular_rod(const cs_cable_work_t *w)
{
    return w->singular_rod;
}

/* The prismatic joint of the elastic rod j in the backward pass. Body j's
 * articulated (Mh, bh, K) is taken about its hinge point Q_j, where the
 * joint's axis is s = (L u; 0) as anywhere (a translation), so
 * eps'' = (taup - s^T (Mh (A_a + zp) + bh + K lambda)) / (s^T Mh s + kp)
 * leaves, in place, Ia = Mh - Up Up^T / Dp, ba = Mh zp + bh + Up rp / Dp and
 * Ka = K - Up (s^T K) / Dp at Q_j: what the hinge sees, with no shift through
 * the joint's link (README.md, "The recursion"). */
static void prismatic_reduce(cs_cable_work_t *w, int j, double Mh[6][6], double bh[6], double K[6][3])
{
    /* locals, stored once at the end: the work arrays could alias Mh for
     * all the compiler knows, and every store made it load Mh again */
    const double L = w->len_m, u0 = w->u[3 * j], u1 = w->u[3 * j + 1], u2 = w->u[3 * j + 2];
    const double *zp = w->zp + 3 * j, z0 = zp[0], z1 = zp[1], z2 = zp[2];
    double Up[6], sK[3], UpD[6];
    for (int r = 0; r < 6; r++) {
        Up[r] = L * (Mh[r][0] * u0 + Mh[r][1] * u1 + Mh[r][2] * u2);
        bh[r] += Mh[r][0] * z0 + Mh[r][1] * z1 + Mh[r][2] * z2;
    }
    const double Dpi = 1.0 / (L * (u0 * Up[0] + u1 * Up[1] + u2 * Up[2]) + w->kp[j]);
    const double rp = w->taup[j] - L * (u0 * bh[0] + u1 * bh[1] + u2 * bh[2]);
    for (int c = 0; c < 3; c++)
        sK[c] = L * (u0 * K[0][c] + u1 * K[1][c] + u2 * K[2][c]);
    for (int r = 0; r < 6; r++)
        UpD[r] = Up[r] * Dpi;
    for (int r = 0; r < 6; r++) {
        for (int c = r; c < 6; c++)
            Mh[r][c] = Mh[c][r] = Mh[r][c] - UpD[r] * Up[c];
        bh[r] += UpD[r] * rp;
        for (int c = 0; c < 3; c++)
            K[r][c] -= UpD[r] * sK[c];
    }
    memcpy(w->Up + 6 * j, Up, sizeof Up);
    memcpy(w->sK + 3 * j, sK, sizeof sK);
    w->Dpi[j] = Dpi;
    w->rp[j] = rp;
}

/* The hinge of rod j in the backward pass: D = S^T Mh S, U = Mh S, the
 * recovery data for the forward pass and the hinge forces; then, for j > 0,
 * the articulated (Mh, bh, K) of body j-1 with what hangs from it, at its
 * reference point. Returns 1 after the tow point's hinge (j = 0). */
static int hinge_reduce(const cs__cable_derived_t *d, cs_cable_work_t *w, int j, double Mh[6][6],
                        double bh[6], double K[6][3])
{
    const double *a = w->ax + 6 * j; /* a1 = a[0..2], a2 = a[3..5] */
    double *U = w->U + 12 * j, *Di = w->Dinv + 4 * j, *Stb = w->Stb + 2 * j, *StK = w->StK + 6 * j;
    for (int r = 0; r < 6; r++)
        for (int k = 0; k < 2; k++)
            U[2 * r + k] = Mh[r][3] * a[3 * k] + Mh[r][4] * a[3 * k + 1] + Mh[r][5] * a[3 * k + 2];
    double D[2][2];
    for (int i = 0; i < 2; i++) {
        for (int k = 0; k < 2; k++)
            D[i][k] = a[3 * i] * U[6 + k] + a[3 * i + 1] * U[8 + k] + a[3 * i + 2] * U[10 + k];
        Stb[i] = a[3 * i] * bh[3] + a[3 * i + 1] * bh[4] + a[3 * i + 2] * bh[5];
        for (int c = 0; c < 3; c++)
            StK[3 * i + c] = a[3 * i] * K[3][c] + a[3 * i + 1] * K[4][c] + a[3 * i + 2] * K[5][c];
    }
    /* D is singular exactly when the hinge axes, projected normal to the
     * rod, are parallel: the chart's singularity */
    const double trace = D[0][0] + D[1][1];
    if (!(D[0][0] * D[1][1] - D[0][1] * D[1][0] > 1e-12 * trace * trace) && w->singular_rod < 0)
        w->singular_rod = j;
    inv2(D, Di);
    {
        double *M3 = w->Mh3 + 18 * j, *b3 = w->bh3 + 3 * j, *K3 = w->K3 + 9 * j;
        for (int r = 0; r < 3; r++) {
            b3[r] = bh[r];
            for (int c = 0; c < 6; c++)
                M3[6 * r + c] = Mh[r][c];
            for (int c = 0; c < 3; c++)
                K3[3 * r + c] = K[r][c];
        }
    }
    if (j == 0) {
        memcpy(w->tow_M, Mh, sizeof w->tow_M);
        memcpy(w->tow_b, bh, sizeof w->tow_b);
        memcpy(w->tow_K, K, sizeof w->tow_K);
        return 1;
    }

    /* articulated quantities seen from Q_{j-1} */
    const double *z = w->zeta + 6 * j, *tau = w->tau + 2 * j, *up = w->u + 3 * (j - 1);
    double UD[6][2]; /* U Dinv */
    for (int r = 0; r < 6; r++) {
        UD[r][0] = U[2 * r] * Di[0] + U[2 * r + 1] * Di[2];
        UD[r][1] = U[2 * r] * Di[1] + U[2 * r + 1] * Di[3];
    }
    /* Through hinge j the outboard chain acts on body j-1 like through a
     * spherical joint: rod j has no inertia about its own axis, so the
     * articulated inertia is purely translational, the tip-force map K a
     * pure force, and the moment passed on is fixed by the hinge torques.
     * These are exact identities; imposing them keeps round-off out of the
     * null directions, where the recursion would otherwise amplify it
     * (about x6 per rod in practice). */
    double Ap[3][3];
    for (int r = 0; r < 3; r++)
        for (int c = r; c < 3; c++)
            Ap[r][c] = Ap[c][r] = Mh[r][c] - UD[r][0] * U[2 * c] - UD[r][1] * U[2 * c + 1];
    /* x = Mh zeta + bh;  y = x + U D^-1 (tau - S^T x) */
    double x[6], y[6], Stx[2];
    for (int r = 0; r < 6; r++) {
        double acc = bh[r];
        for (int c = 0; c < 6; c++)
            acc += Mh[r][c] * z[c];
        x[r] = acc;
    }
    for (int i = 0; i < 2; i++)
        Stx[i] = tau[i] - (a[3 * i] * x[3] + a[3 * i + 1] * x[4] + a[3 * i + 2] * x[5]);
    for (int r = 0; r < 3; r++)
        y[r] = x[r] + UD[r][0] * Stx[0] + UD[r][1] * Stx[1];
    {
        /* moment: a1.y = tau1, a2.y = tau2, u.y = u.bh (dual basis of a1, a2, u) */
        const double *uj = w->u + 3 * j;
        const double t3 = v3_dot(uj, bh + 3);
        double c23[3], c31[3], c12[3];
        v3_cross(a + 3, uj, c23);
        v3_cross(uj, a, c31);
        v3_cross(a, a + 3, c12);
        const double det = v3_dot(a, c23);
        for (int i = 0; i < 3; i++)
            y[3 + i] = (tau[0] * c23[i] + tau[1] * c31[i] + t3 * c12[i]) / det;
    }
    double Kp[6][3];
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++) {
            Kp[r][c] = K[r][c] - UD[r][0] * StK[c] - UD[r][1] * StK[3 + c];
            Kp[r + 3][c] = 0.0;
        }

    /* body j-1 plus what hangs from it */
    double Ms[6][6], by[6];
    const double arm = rod_arm(w, j - 1);
    shift_inertia(Ap, up, arm, Ms);
    body_inertia(d, w, j - 1, Mh);
    for (int r = 0; r < 6; r++)
        for (int c = 0; c < 6; c++)
            Mh[r][c] += Ms[r][c];
    shift_force(y, up, arm, by);
    const double *bj = w->bias + 6 * (j - 1);
    for (int r = 0; r < 6; r++)
        bh[r] = bj[r] + by[r];
    for (int c = 0; c < 3; c++) {
        double col[6], sc[6];
        for (int r = 0; r < 6; r++)
            col[r] = Kp[r][c];
        shift_force(col, up, arm, sc);
        for (int r = 0; r < 6; r++)
            K[r][c] = sc[r];
    }
    return 0;
}

/* Backward pass (tip to base): the articulated inertia, bias and tip-force
 * map of every body, starting from the tip rod, K_{n-1} = -[I; L u~]. */
static void backward_pass(const cs__cable_derived_t *d, cs_cable_work_t *w)
{
    const int n = w->n;
    double Mh[6][6], bh[6], K[6][3];
    body_inertia(d, w, n - 1, Mh);
    memcpy(bh, w->bias + 6 * (n - 1), sizeof bh);
    {
        double sk[3][3];
        skew(w->u + 3 * (n - 1), -rod_arm(w, n - 1), sk);
        for (int r = 0; r < 3; r++)
            for (int c = 0; c < 3; c++) {
                K[r][c] = (r == c) ? -1.0 : 0.0;
                K[r + 3][c] = sk[r][c];
            }
    }
    for (int j = n - 1; j >= 0; j--) {
        if (w->elastic)
            prismatic_reduce(w, j, Mh, bh, K);
        if (hinge_reduce(d, w, j, Mh, bh, K))
            break;
    }
}

/* Elastic rod j in the forward pass: from the hinge link's A_a = ge + he
 * lambda to the body's, both about Q_j: A = A_a + zp + s eps'' with
 * eps'' = f1e + c1e lambda. */
static void prismatic_forward(cs_cable_work_t *w, int j, double ge[6], double he[6][3])
{
    const double L = w->len_m, *u = w->u + 3 * j, *zp = w->zp + 3 * j, *Up = w->Up + 6 * j;
    const double Dpi = w->Dpi[j], *sK = w->sK + 3 * j;
    /* rp holds s^T Mh zp already */
    double f = w->rp[j];
    for (int r = 0; r < 6; r++)
        f -= Up[r] * ge[r];
    f *= Dpi;
    w->f1e[j] = f;
    double *c1e = w->c1e + 3 * j;
    for (int c = 0; c < 3; c++) {
        double acc = sK[c];
        for (int r = 0; r < 6; r++)
            acc += Up[r] * he[r][c];
        c1e[c] = -acc * Dpi;
    }
    for (int i = 0; i < 3; i++) {
        ge[i] += zp[i] + L * u[i] * f;
        for (int c = 0; c < 3; c++)
            he[i][c] += L * u[i] * c1e[c];
    }
}

/* Forward pass (base to tip) from the tow point's acceleration: every hinge's
 * qdd = f1 + c1 lambda and every body's A = g + h lambda; leaves the tip
 * body's in g, h. */
static void forward_pass(const cs_cable_env_t *env, cs_cable_work_t *w, double g[6], double h[6][3])
{
    const int n = w->n;
    for (int i = 0; i < 3; i++) {
        g[i] = env->tow_acc_mps2[i];
        g[i + 3] = 0.0;
    }
    memset(h, 0, 18 * sizeof(double));
    for (int j = 0; j < n; j++) {
        const double *a = w->ax + 6 * j, *z = w->zeta + 6 * j, *U = w->U + 12 * j, *Di = w->Dinv + 4 * j;
        const double *tau = w->tau + 2 * j, *Stb = w->Stb + 2 * j, *StK = w->StK + 6 * j;
        double ge[6], he[6][3];
        if (j == 0) {
            memcpy(ge, g, sizeof ge);
            memcpy(he, h, sizeof he);
        } else {
            const double *up = w->u + 3 * (j - 1), arm = rod_arm(w, j - 1);
            shift_accel(g, up, arm, ge);
            for (int c = 0; c < 3; c++) {
                double col[6], sc[6];
                for (int r = 0; r < 6; r++)
                    col[r] = h[r][c];
                shift_accel(col, up, arm, sc);
                for (int r = 0; r < 6; r++)
                    he[r][c] = sc[r];
            }
        }
        for (int r = 0; r < 6; r++)
            ge[r] += z[r];
        /* qdd = D^-1 (tau - U^T A_pre - S^T bh) - D^-1 (U^T h_pre + S^T K) lambda */
        double rb[2], rc[2][3];
        for (int i = 0; i < 2; i++) {
            double acc = tau[i] - Stb[i];
            for (int r = 0; r < 6; r++)
                acc -= U[2 * r + i] * ge[r];
            rb[i] = acc;
            for (int c = 0; c < 3; c++) {
                double s2 = StK[3 * i + c];
                for (int r = 0; r < 6; r++)
                    s2 += U[2 * r + i] * he[r][c];
                rc[i][c] = -s2;
            }
        }
        double *f1 = w->f1 + 2 * j, *c1 = w->c1 + 6 * j;
        f1[0] = Di[0] * rb[0] + Di[1] * rb[1];
        f1[1] = Di[2] * rb[0] + Di[3] * rb[1];
        for (int c = 0; c < 3; c++) {
            c1[c] = Di[0] * rc[0][c] + Di[1] * rc[1][c];
            c1[3 + c] = Di[2] * rc[0][c] + Di[3] * rc[1][c];
        }
        for (int i = 0; i < 3; i++) {
            ge[3 + i] += a[i] * f1[0] + a[3 + i] * f1[1];
            for (int c = 0; c < 3; c++)
                he[3 + i][c] += a[i] * c1[c] + a[3 + i] * c1[3 + c];
        }
        memcpy(w->Ag + 6 * j, ge, sizeof ge);
        memcpy(w->Ah + 18 * j, he, sizeof he);
        if (j == 0) {
            memcpy(w->tow_g, ge, sizeof ge);
            memcpy(w->tow_h, he, sizeof he);
        }
        if (w->elastic)
            prismatic_forward(w, j, ge, he);
        memcpy(g, ge, sizeof ge);
        memcpy(h, he, sizeof he);
    }
}

/* The tip P = end of rod n-1: a_P = a_O + L alpha x u + nu = G + H lambda.
 * Returns 0, or -1 when the result is not finite. */
static int tip_accel(const cs_cable_work_t *w, const double g[6], const double h[6][3], double G[3],
                     double H[9])
{
    const double L = rod_arm(w, w->n - 1), *un = w->u + 3 * (w->n - 1);
    double au[3];
    v3_cross(g + 3, un, au);
    for (int i = 0; i < 3; i++)
        G[i] = g[i] + L * au[i] + w->tip_nu[i];
    for (int c = 0; c < 3; c++) {
        double al[3] = {h[3][c], h[4][c], h[5][c]}, alu[3];
        v3_cross(al, un, alu);
        for (int i = 0; i < 3; i++)
            H[3 * i + c] = h[i][c] + L * alu[i];
    }
    int finite = 1;
    for (int i = 0; i < 9; i++)
        finite &= isfinite(H[i]) && (i >= 3 || isfinite(G[i]));
    return finite ? 0 : -1;
}

int cs_cable_aba(const cs_cable_model_t *m, const cs_cable_state_t *s, const cs_cable_env_t *env,
                 cs_cable_work_t *w, double G[3], double H[9])
{
    w->singular_rod = -1;
    cs__cable_derived_t d;
    cs__cable_derive(m, s, &d);
    w->len_m = d.len_m;
    w->axial_mu_kgpm = d.mu_axial_kgpm, w->axial_ea_n = d.ea_n, w->axial_c_ns = d.axial_c_ns;
    kinematic_pass(m, s, env, &d, w);
    backward_pass(&d, w);
    double g[6], h[6][3];
    forward_pass(env, w, g, h);
    if (tip_accel(w, g, h, G, H) != 0 && w->singular_rod < 0)
        w->singular_rod = m->n - 1;
    return w->singular_rod < 0 ? 0 : -1;
}

void cs_cable_aba_qdd(const cs_cable_model_t *m, cs_cable_work_t *w, const double lambda_n[3], double *qdd)
{
    for (int j = 0; j < m->n; j++) {
        const double *f1 = w->f1 + 2 * j, *c1 = w->c1 + 6 * j;
        qdd[2 * j] = f1[0] + c1[0] * lambda_n[0] + c1[1] * lambda_n[1] + c1[2] * lambda_n[2];
        qdd[2 * j + 1] = f1[1] + c1[3] * lambda_n[0] + c1[4] * lambda_n[1] + c1[5] * lambda_n[2];
    }
}

void cs_cable_aba_strain_acc(const cs_cable_model_t *m, const cs_cable_work_t *w, const double lambda_n[3],
                             double *strain_acc_ps2)
{
    for (int j = 0; j < m->n; j++)
        strain_acc_ps2[j] = w->elastic ? w->f1e[j] + w->c1e[3 * j] * lambda_n[0] +
                                             w->c1e[3 * j + 1] * lambda_n[1] + w->c1e[3 * j + 2] * lambda_n[2]
                                       : 0.0;
}
