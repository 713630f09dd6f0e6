/* The cable's energy and the power of each force on it (cable_energy.h; the
 * balance is derived in README.md, "Energy balance"). Kinematics are done here
 * again, base to tip, from (q, qd, qdd) and the prescribed tow point and
 * scope, so the balance checks the recursion rather than repeating it. */
#include <math.h>
#include <string.h>

#include "cable_internal.h"
#include "cablesim/cable_energy.h"

/* Two-point Gauss rule on [0, 1]: exact for the quadratic integrands along a rod. */
static const double gauss_x[2] = {0.21132486540518711775, 0.78867513459481288225};

/* Rod j's frame, angular velocity and acceleration from its parent's. */
typedef struct {
    double frame[3][3];
    double omega[3], alpha[3];
    double pos[3], vel[3], acc[3]; /* hinge point Q_j */
} rod_cursor_t;

static void cursor_start(const cs_cable_env_t *env, rod_cursor_t *k)
{
    memset(k, 0, sizeof *k);
    memcpy(k->frame, cs__tow_frame, sizeof k->frame);
    v3_copy(env->tow_pos_m, k->pos);
    v3_copy(env->tow_vel_mps, k->vel);
    v3_copy(env->tow_acc_mps2, k->acc);
}

/* Turns the cursor to rod j (pos/vel/acc stay at Q_j); qdd may be NULL. */
static void cursor_rod(rod_cursor_t *k, const double *q, const double *qd, const double *qdd, int j)
{
    double a1[3], a2[3], child[3][3];
    cs__hinge_frame(k->frame, q[2 * j], q[2 * j + 1], a1, a2, child);
    memcpy(k->frame, child, sizeof child);
    /* a1 turns with the parent, a2 with the intermediate frame */
    double om_mid[3], t1[3], t2[3];
    v3_axpy(k->omega, qd[2 * j], a1, om_mid);
    v3_cross(k->omega, a1, t1);
    v3_cross(om_mid, a2, t2);
    for (int i = 0; i < 3; i++) {
        k->omega[i] = om_mid[i] + a2[i] * qd[2 * j + 1];
        if (qdd)
            k->alpha[i] +=
                a1[i] * qdd[2 * j] + a2[i] * qdd[2 * j + 1] + t1[i] * qd[2 * j] + t2[i] * qd[2 * j + 1];
    }
}

/* On to Q_{j+1}. */
static void cursor_next(rod_cursor_t *k, const cs__cable_derived_t *d)
{
    const double L = d->len_m, Ld = d->len_rate_mps, Ldd = d->len_acc_mps2, *u = k->frame[2];
    double ud[3], oud[3], au[3];
    v3_cross(k->omega, u, ud);
    v3_cross(k->omega, ud, oud);
    v3_cross(k->alpha, u, au);
    for (int i = 0; i < 3; i++) {
        k->pos[i] += L * u[i];
        k->vel[i] += Ld * u[i] + L * ud[i];
        k->acc[i] += L * au[i] + Ldd * u[i] + 2.0 * Ld * ud[i] + L * oud[i];
    }
}

/* 0 when model, state and surroundings can be evaluated. */
static int inputs_ok(const cs_cable_model_t *m, const cs_cable_state_t *s, const cs_cable_env_t *env)
{
    if (!m || !s || !env || cs_cable_model_check(m, NULL, 0) != 0 || cs_cable_state_check(m, s, NULL, 0) != 0)
        return -1;
    /* the balance is derived for the inextensible rods (README.md): an
     * elastic model is refused rather than given a wrong balance */
    if (cs_cable_is_elastic(m))
        return -1;
    for (int i = 0; i < 3; i++)
        if (!isfinite(env->tow_pos_m[i]) || !isfinite(env->tow_vel_mps[i]) || !isfinite(env->tow_acc_mps2[i]))
            return -1;
    return 0;
}

int cs_cable_energy_parts(const cs_cable_model_t *m, const cs_cable_state_t *s, const cs_cable_env_t *env,
                          cs_cable_energy_t *out)
{
    if (!out || inputs_ok(m, s, env) != 0)
        return -1;
    cs__cable_derived_t d;
    cs__cable_derive(m, s, &d);
    const double L = d.len_m;
    rod_cursor_t k;
    cursor_start(env, &k);
    double kin = 0.0, pot_w = 0.0, pot_s = 0.0;
    for (int j = 0; j < m->n; j++) {
        cursor_rod(&k, s->q_rad, s->qd_radps, NULL, j);
        const double *u = k.frame[2];
        double ud[3];
        v3_cross(k.omega, u, ud);
        for (int p = 0; p < 2; p++) {
            double v[3], lv[3];
            for (int i = 0; i < 3; i++)
                v[i] = k.vel[i] + gauss_x[p] * (d.len_rate_mps * u[i] + L * ud[i]);
            cs__lambda_apply(&d, u, v, lv);
            kin += 0.25 * L * v3_dot(v, lv);
        }
        pot_w += d.wet_weight_npm * L * (k.pos[2] + 0.5 * L * u[2]);
        if (j > 0)
            pot_s += 0.5 * d.hinge_k *
                     (s->q_rad[2 * j] * s->q_rad[2 * j] + s->q_rad[2 * j + 1] * s->q_rad[2 * j + 1]);
        cursor_next(&k, &d);
    }
    out->kinetic_j = kin;
    out->weight_potential_j = pot_w;
    out->spring_potential_j = pot_s;
    out->total_j = kin + pot_w + pot_s;
    return 0;
}

/* The balance (README.md): with a(s) the acceleration of the point at fixed
 * fraction s/L of its rod, the model's equations are
 *   sum_j int J(s)^T Lambda a ds = sum_j J_mid^T F_j + tau + J_P^T lambda,
 * J the point's velocity map from qd. Multiplying by qd leaves, on the left,
 * int (v - v_pay) . Lambda a with v_pay = v_tow + (L'/L)(p - p_tow) the velocity
 * the prescribed tow point and payout give each point; the rods' force
 * equations turn int v_tow . Lambda a into the tow force's power, and the
 * (L'/L)(p - p_tow) part into the internal tension's work on the stretching
 * rods. What remains is the derivative of the kinetic energy at fixed
 * fractions: its mass grows with L, and its Lambda turns with the rod. */
int cs_cable_power(const cs_cable_model_t *m, const cs_cable_state_t *s, const cs_cable_env_t *env,
                   const double *qdd, const double lambda_n[3], cs_cable_power_t *out)
{
    if (!out || !qdd || !lambda_n || inputs_ok(m, s, env) != 0)
        return -1;
    for (int i = 0; i < 2 * m->n; i++)
        if (!isfinite(qdd[i]))
            return -1;
    for (int i = 0; i < 3; i++)
        if (!isfinite(lambda_n[i]))
            return -1;
    cs__cable_derived_t d, d_drag;
    cs__cable_derive(m, s, &d);
    /* the same rod force without weight and flux: the drag alone */
    d_drag = d;
    d_drag.wet_weight_npm = 0.0;
    d_drag.scope_rate_mps = 0.0;
    const double L = d.len_m, Ld = d.len_rate_mps, Ldd = d.len_acc_mps2;
    const double mu_a = d.mu_axial_kgpm, dmu = d.mu_axial_kgpm - d.mu_normal_kgpm;
    const int n = m->n;
    rod_cursor_t k;
    cursor_start(env, &k);
    cs_cable_power_t p;
    memset(&p, 0, sizeof p);
    double kin = 0.0, zsum = 0.0;
    /* net force sum_k<=j (R_k - F_k) (R the rod's inertia force) and the
     * tension bookkeeping sum_j u_j . C_j, sum_j u_j */
    double C[3] = {0.0, 0.0, 0.0}, uC = 0.0, usum[3] = {0.0, 0.0, 0.0}, axial = 0.0;
    for (int j = 0; j < n; j++) {
        cursor_rod(&k, s->q_rad, s->qd_radps, qdd, j);
        const double *u = k.frame[2];
        double ud[3], oud[3], au[3], vs[3], b[3];
        v3_cross(k.omega, u, ud);
        v3_cross(k.omega, ud, oud);
        v3_cross(k.alpha, u, au);
        for (int i = 0; i < 3; i++) {
            vs[i] = Ld / L * u[i] + ud[i];                                 /* dv/ds */
            b[i] = au[i] + Ldd / L * u[i] + 2.0 * Ld / L * ud[i] + oud[i]; /* da/ds */
        }
        /* kinetic energy and the turning apparent mass (Gauss, exact) */
        for (int g = 0; g < 2; g++) {
            double v[3], lv[3];
            for (int i = 0; i < 3; i++)
                v[i] = k.vel[i] + gauss_x[g] * L * vs[i];
            cs__lambda_apply(&d, u, v, lv);
            kin += 0.25 * L * v3_dot(v, lv);
            p.added_mass_w += 0.5 * L * dmu * v3_dot(u, v) * v3_dot(ud, v);
        }
        /* rod's inertia force R = int Lambda a ds, a(s) = a_Q + s b */
        double am[3], R[3];
        for (int i = 0; i < 3; i++)
            am[i] = L * k.acc[i] + 0.5 * L * L * b[i];
        cs__lambda_apply(&d, u, am, R);
        /* int s u . Lambda a ds (Lambda u = mu_a u) */
        const double I_ax = mu_a * (0.5 * L * L * v3_dot(u, k.acc) + L * L * L / 3.0 * v3_dot(u, b));
        /* external forces at the midpoint */
        double mid_pos[3], mid_vel[3], F[3], Fd[3], water[3] = {0.0, 0.0, 0.0};
        for (int i = 0; i < 3; i++) {
            mid_pos[i] = k.pos[i] + 0.5 * L * u[i];
            mid_vel[i] = k.vel[i] + 0.5 * L * vs[i];
        }
        cs__rod_force(m, &d, env, j, u, mid_pos, mid_vel, F, NULL, NULL);
        cs__rod_force(m, &d_drag, env, j, u, mid_pos, mid_vel, Fd, NULL, NULL);
        if (!(m->flags & CS_CABLE_NO_DRAG) && env->current)
            env->current(env->current_ctx, mid_pos, env->t_s, water);
        p.drag_w += v3_dot(Fd, mid_vel);
        p.current_w += v3_dot(Fd, water);
        if (j == 0) {
            /* Eq. 26 alone: no drag, no weight (exactly 0 at a fixed scope) */
            cs_cable_model_t m_flux = *m;
            m_flux.flags |= CS_CABLE_NO_DRAG;
            cs__cable_derived_t d_flux = d;
            d_flux.wet_weight_npm = 0.0;
            double Ff[3];
            cs__rod_force(&m_flux, &d_flux, env, j, u, mid_pos, mid_vel, Ff, NULL, NULL);
            p.flux_force_w = v3_dot(Ff, mid_vel);
        }
        zsum += mid_pos[2];
        if (j > 0)
            p.damper_w -= d.hinge_c * (s->qd_radps[2 * j] * s->qd_radps[2 * j] +
                                       s->qd_radps[2 * j + 1] * s->qd_radps[2 * j + 1]);
        axial += I_ax - 0.5 * L * v3_dot(u, F);
        for (int i = 0; i < 3; i++) {
            C[i] += R[i] - F[i];
            usum[i] += u[i];
        }
        uC += v3_dot(u, C);
        cursor_next(&k, &d);
    }
    /* f_0 = -lambda + sum (R - F); the force of rod j+1 on rod j is
     * -f_{j+1} = lambda - (sum_all - C_j), so the tensions T_j = -u_j . f_{j+1} */
    double f0[3];
    for (int i = 0; i < 3; i++)
        f0[i] = C[i] - lambda_n[i];
    const double tension_sum = -(v3_dot(usum, f0) - uC);
    p.tow_w = v3_dot(f0, env->tow_vel_mps);
    p.tip_w = v3_dot(lambda_n, k.vel);
    p.drag_dissipation_w = p.current_w - p.drag_w;
    p.payout_mass_w = Ld / L * kin + d.wet_weight_npm * Ld * zsum;
    p.payout_stretch_w = Ld / L * (-L * tension_sum + axial);
    p.total_w = p.tow_w + p.tip_w + p.drag_w + p.damper_w + p.flux_force_w + p.payout_mass_w +
                p.payout_stretch_w + p.added_mass_w;
    v3_copy(f0, p.tow_force_n);
    *out = p;
    return 0;
}
