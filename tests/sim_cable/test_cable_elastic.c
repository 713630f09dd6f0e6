/* The elastic cable (a strain per rod, cs_cable_model_t.ea_n finite) against
 * the dense oracle and against physics: static stretch, axial natural
 * frequency, axial wave speed, energy with the axial spring and damper,
 * momentum through a slack-and-snap, and EA -> infinity. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cable_fixture.h"
#include "cablesim/cable_energy.h"

/* The recursion with its prismatic joints and the dense Kane's equations with
 * the strain coordinates agree for stretched, slack and mixed states, on plain
 * accelerations and on the semi-implicit step (with the axial stiffness and
 * damping in the step's matrix). */
static void test_elastic_aba_matches_dense(void **state)
{
    (void)state;
    uint64_t rng = 0x5851f42d4c957f2dull;
    fx_current_t cur = {0};
    double worst[2] = {0.0, 0.0}, worst_tip[2] = {0.0, 0.0};
    static const double steps[3] = {0.0, 0.1, 0.02};
    for (int n = 1; n <= 30; n++) {
        fx_t *f = fx_new(n, 100.0);
        fx_elastic(f, 1.0e6, 2.0e3);
        f->env.current = fx_current;
        f->env.current_ctx = &cur;
        cs_cable_work_t *w = cs_cable_work_new(&f->m);
        cs_cable_dense_t *d = cs_cable_dense_new(&f->m);
        assert_non_null(w);
        assert_non_null(d);
        for (int trial = 0; trial < 9; trial++) {
            const int kind = trial % 3;
            const double h = steps[trial / 3];
            fx_randomize(f, &rng);
            fx_randomize_strain(f, &rng, kind);
            static double T[50];
            for (int j = 0; j < n; j++)
                T[j] = fx_uniform(&rng, 0.0, 500.0);
            double lambda[3];
            for (int i = 0; i < 3; i++)
                lambda[i] = fx_uniform(&rng, -400.0, 400.0);
            cs_cable_work_set_step(w, h);
            cs_cable_work_set_tension(w, h > 0.0 ? T : NULL);
            cs_cable_dense_set_step(d, h, h > 0.0 ? T : NULL);
            double G[3], H[9], Gd[3], Hd[9];
            static double qa[100], qdn[100], ea[50], edn[50], ya[150], ydn[150];
            assert_int_equal(cs_cable_aba(&f->m, &f->s, &f->env, w, G, H), 0);
            cs_cable_aba_qdd(&f->m, w, lambda, qa);
            cs_cable_aba_strain_acc(&f->m, w, lambda, ea);
            assert_int_equal(cs_cable_dense_qdd(&f->m, &f->s, &f->env, d, lambda, qdn), 0);
            cs_cable_dense_strain_acc(d, edn);
            /* one vector, the strains scaled by L to lengths (their own units) */
            for (int j = 0; j < n; j++) {
                ya[3 * j] = qa[2 * j], ya[3 * j + 1] = qa[2 * j + 1], ya[3 * j + 2] = ea[j] * 100.0 / n;
                ydn[3 * j] = qdn[2 * j], ydn[3 * j + 1] = qdn[2 * j + 1], ydn[3 * j + 2] = edn[j] * 100.0 / n;
            }
            const int implicit = h > 0.0;
            const double e = fx_rel_err(ya, ydn, 3 * n);
            worst[implicit] = fmax(worst[implicit], e);
            /* 1e-9 plain as the inextensible oracle test; 1e-7 for the step,
             * whose axial stiffness h^2 EA L (up to 1e4 x a rod's mass here)
             * raises the dense matrix's condition number */
            if (e > (implicit ? 1e-7 : 1e-9))
                fail_msg("n=%d kind %d h=%g: qdd/strain acc relative error %.3g", n, kind, h, e);
            assert_int_equal(cs_cable_dense_tip(&f->m, &f->s, &f->env, d, Gd, Hd), 0);
            const double eg = fx_rel_err(G, Gd, 3), eh = fx_rel_err(H, Hd, 9);
            worst_tip[implicit] = fmax(worst_tip[implicit], fmax(eg, eh));
            if (eg > (implicit ? 1e-7 : 1e-9) || eh > (implicit ? 1e-7 : 1e-9))
                fail_msg("n=%d kind %d h=%g: tip G error %.3g, H error %.3g", n, kind, h, eg, eh);
        }
        cs_cable_dense_free(d);
        cs_cable_work_free(w);
        free(f);
    }
    printf("  elastic aba vs dense, n = 1..30, stretched/slack/mixed: plain worst %.2e (tip %.2e), "
           "implicit worst %.2e (tip %.2e)\n",
           worst[0], worst_tip[0], worst[1], worst_tip[1]);
}

/* ---- a small RK4 for the physics cases: y = (q, strain), v = (qd, strain
 * rate), the tip either under a constant force or held fixed (lambda solved
 * each stage for a_P = 0), the tow point moving at constant velocity; it also
 * integrates the dampers' power and the tow force's impulse with the same
 * stages. ---- */
typedef struct {
    fx_t *f;
    cs_cable_work_t *w;
    int fixed_tip;
    double lambda[3]; /* the constant tip force, or the last solved one */
    double t_s, tow0[3];
    double y[3000], v[3000];
    double damper_j, impulse_ns[3]; /* integrals */
    double k[4][2][3000], kw[4], kp[4][3], ty[3000], tv[3000];
} sim_t;

static void solve3(const double A[9], const double b[3], double x[3])
{
    const double det = A[0] * (A[4] * A[8] - A[5] * A[7]) - A[1] * (A[3] * A[8] - A[5] * A[6]) +
                       A[2] * (A[3] * A[7] - A[4] * A[6]);
    for (int c = 0; c < 3; c++) {
        double M[9];
        memcpy(M, A, sizeof M);
        for (int r = 0; r < 3; r++)
            M[3 * r + c] = b[r];
        x[c] = (M[0] * (M[4] * M[8] - M[5] * M[7]) - M[1] * (M[3] * M[8] - M[5] * M[6]) +
                M[2] * (M[3] * M[7] - M[4] * M[6])) /
               det;
    }
}

/* binds f's state and surroundings to (y, v) at time t */
static void sim_bind(sim_t *m, double t, double *y, double *v)
{
    fx_t *f = m->f;
    const int n = f->m.n;
    f->s.q_rad = y;
    f->s.strain = y + 2 * n;
    f->s.qd_radps = v;
    f->s.strain_rate_ps = v + 2 * n;
    f->env.t_s = t;
    for (int i = 0; i < 3; i++)
        f->env.tow_pos_m[i] = m->tow0[i] + t * f->env.tow_vel_mps[i];
}

static void sim_eval(sim_t *m, double t, double *y, double *v, double *dv, double *dw, double dp[3])
{
    fx_t *f = m->f;
    const int n = f->m.n;
    sim_bind(m, t, y, v);
    double G[3], H[9];
    assert_int_equal(cs_cable_aba(&f->m, &f->s, &f->env, m->w, G, H), 0);
    if (m->fixed_tip) {
        const double mg[3] = {-G[0], -G[1], -G[2]};
        solve3(H, mg, m->lambda);
    }
    cs_cable_aba_qdd(&f->m, m->w, m->lambda, dv);
    cs_cable_aba_strain_acc(&f->m, m->w, m->lambda, dv + 2 * n);
    const double L = f->s.scope_m / n;
    double pw = 0.0;
    for (int j = 0; j < n; j++) {
        if (j > 0)
            pw -= f->m.hinge_damping_nms_per_rad * (v[2 * j] * v[2 * j] + v[2 * j + 1] * v[2 * j + 1]);
        if (cs_cable_axial_force(&f->m, &f->s, j) > 0.0)
            pw -= f->m.axial_damping_ns * L * v[2 * n + j] * v[2 * n + j];
    }
    *dw = pw;
    cs_cable_tow_force(m->w, m->lambda, dp);
}

static void sim_step(sim_t *m, double dt)
{
    const int N = 3 * m->f->m.n;
    const double c[4] = {0.0, 0.5, 0.5, 1.0};
    for (int st = 0; st < 4; st++) {
        for (int i = 0; i < N; i++) {
            m->ty[i] = m->y[i] + (st ? c[st] * dt * m->k[st - 1][0][i] : 0.0);
            m->tv[i] = m->v[i] + (st ? c[st] * dt * m->k[st - 1][1][i] : 0.0);
        }
        memcpy(m->k[st][0], m->tv, sizeof(double) * (size_t)N);
        sim_eval(m, m->t_s + c[st] * dt, m->ty, m->tv, m->k[st][1], &m->kw[st], m->kp[st]);
    }
    for (int i = 0; i < N; i++) {
        m->y[i] += dt / 6.0 * (m->k[0][0][i] + 2.0 * m->k[1][0][i] + 2.0 * m->k[2][0][i] + m->k[3][0][i]);
        m->v[i] += dt / 6.0 * (m->k[0][1][i] + 2.0 * m->k[1][1][i] + 2.0 * m->k[2][1][i] + m->k[3][1][i]);
    }
    m->damper_j += dt / 6.0 * (m->kw[0] + 2.0 * m->kw[1] + 2.0 * m->kw[2] + m->kw[3]);
    for (int i = 0; i < 3; i++)
        m->impulse_ns[i] += dt / 6.0 * (m->kp[0][i] + 2.0 * m->kp[1][i] + 2.0 * m->kp[2][i] + m->kp[3][i]);
    m->t_s += dt;
    sim_bind(m, m->t_s, m->y, m->v);
}

/* A straight cable hanging down (q = 0) from a fixed tow point at the origin,
 * n rods on scope_m, vacuum (only the flags asked), elastic, at rest with the
 * strains given (NULL: 0). */
static sim_t *sim_new(int n, double scope_m, double ea_n, double c_ns, unsigned flags, const double *strain)
{
    sim_t *m = calloc(1, sizeof *m);
    assert_non_null(m);
    m->f = fx_new(n, scope_m);
    fx_elastic(m->f, ea_n, c_ns);
    m->f->m.flags = flags;
    m->w = cs_cable_work_new(&m->f->m);
    assert_non_null(m->w);
    for (int j = 0; j < n; j++)
        m->y[2 * n + j] = strain ? strain[j] : 0.0;
    sim_bind(m, 0.0, m->y, m->v);
    return m;
}

static void sim_free(sim_t *m)
{
    cs_cable_work_free(m->w);
    free(m->f);
    free(m);
}

static double apparent_axial_mass_kgpm(const cs_cable_model_t *m)
{
    return m->cable_density_kgpm3 * 3.14159265358979323846 * m->diameter_m * m->diameter_m / 4.0;
}

/* A cable hanging in air under its weight and a tip weight W, released from
 * its unstretched length, settles to the stretch int T/EA ds: the rods' sum
 * L/EA sum_j (W + w L (n - j)) (each rod's spring carries what hangs below
 * its inner end) to 1e-6, and the continuum's (W S + w S^2/2)/EA within the
 * lumping's w S^2 / (2 n EA) (0.43 % at n = 50) + 1e-6. It settles through the
 * library's semi-implicit step at 10 ms (the axial stiffness in the step's
 * matrix, the clip's branches iterated), whose fixed point is the static
 * equilibrium: released unstretched, the rods snap taut one by one. */
static void test_static_stretch_hanging(void **state)
{
    (void)state;
    const int n = 50;
    const double S = 100.0, EA = 1.0e6, W = 200.0, h = 0.01;
    sim_t *m =
        sim_new(n, S, EA, 2.0e3, CS_CABLE_NO_DRAG | CS_CABLE_NO_BUOYANCY | CS_CABLE_NO_MASS_FLUX, NULL);
    const double mu = apparent_axial_mass_kgpm(&m->f->m), L = S / n, wgt = mu * m->f->m.gravity_mps2;
    m->lambda[2] = -W;
    cs_cable_work_set_step(m->w, h);
    static double acc[150];
    for (int i = 0; i < 3000; i++) {
        double G[3], H[9];
        for (int round = 0; round < 8; round++) {
            assert_int_equal(cs_cable_aba(&m->f->m, &m->f->s, &m->f->env, m->w, G, H), 0);
            if (!cs_cable_work_axial_branches(&m->f->m, &m->f->s, m->w, m->lambda))
                break;
        }
        cs_cable_work_reset_branches(m->w);
        cs_cable_aba_qdd(&m->f->m, m->w, m->lambda, acc);
        cs_cable_aba_strain_acc(&m->f->m, m->w, m->lambda, acc + 2 * n);
        for (int k = 0; k < 3 * n; k++) {
            m->v[k] += h * acc[k];
            m->y[k] += h * m->v[k];
        }
    }
    const double stretch = cs_cable_stretched_length(&m->f->m, &m->f->s) - S;
    const double rods = L / EA * (n * W + wgt * L * n * (n + 1) / 2.0);
    const double cont = (W * S + 0.5 * wgt * S * S) / EA, lump = wgt * S * S / (2.0 * n * EA);
    printf(
        "  hanging: stretch %.9f m, rods' sum %.9f m (rel %.2e), continuum %.9f m (rel %.2e, lumping %.2e)\n",
        stretch, rods, fabs(stretch - rods) / rods, cont, (stretch - cont) / cont, lump / cont);
    assert_true(fabs(stretch - rods) < 1e-6 * rods);
    assert_true(fabs(stretch - cont) < lump + 1e-6 * cont);
    /* and the rod tensions are the weights below them */
    for (int j = 0; j < n; j++) {
        const double T = cs_cable_axial_force(&m->f->m, &m->f->s, j), want = W + wgt * L * (n - j);
        if (fabs(T - want) > 1e-6 * want)
            fail_msg("rod %d: axial force %.9g N, want %.9g N", j, T, want);
    }
    sim_free(m);
}

/* A taut cable between fixed ends (tow point and tip held), no weight, no
 * water, pretensioned to 1000 N and started in its first axial mode: the
 * period of the strain at the ship end within 1 % of the continuum's,
 * 2 S sqrt(mu / EA), and within 1e-4 of the rods' lumped chain's,
 * omega = 2 sqrt(k/m) sin(pi / 2n), k = EA/L, m = mu L (its 1/n^2 offset is
 * pi^2 / 24 n^2 = 1.0e-3 at n = 20). */
static void test_axial_frequency_fixed_ends(void **state)
{
    (void)state;
    const int n = 20;
    const double S = 100.0, EA = 1.0e6, eps0 = 1.0e-3, amp_m = 1.0e-3;
    static double strain[20];
    const double L = S / n;
    for (int j = 0; j < n; j++) {
        const double Xj = sin(3.14159265358979323846 * (j + 1) / n),
                     Xp = j ? sin(3.14159265358979323846 * j / n) : 0.0;
        strain[j] = eps0 + amp_m * (Xj - Xp) / L;
    }
    sim_t *m = sim_new(n, S, EA, 0.0, CS_CABLE_NO_DRAG | CS_CABLE_NO_WEIGHT | CS_CABLE_NO_MASS_FLUX, strain);
    m->fixed_tip = 1;
    const double mu = apparent_axial_mass_kgpm(&m->f->m);
    const double T_cont = 2.0 * S * sqrt(mu / EA);
    const double w_rods = 2.0 * sqrt(EA / L / (mu * L)) * sin(3.14159265358979323846 / (2.0 * n));
    const double T_rods = 2.0 * 3.14159265358979323846 / w_rods, dt = T_rods / 2000.0;
    double prev = m->y[2 * n] - eps0, t_first = -1.0, t_last = -1.0;
    int crossings = 0;
    while (m->t_s < 3.3 * T_rods) {
        sim_step(m, dt);
        const double x = m->y[2 * n] - eps0;
        if ((prev > 0.0) != (x > 0.0)) {
            const double tc = m->t_s - dt * x / (x - prev);
            if (crossings == 0)
                t_first = tc;
            t_last = tc;
            crossings++;
        }
        prev = x;
    }
    assert_true(crossings >= 6);
    const double period = 2.0 * (t_last - t_first) / (crossings - 1);
    printf(
        "  axial mode, fixed ends, n = %d: period %.6f ms, continuum %.6f ms (%.2e), rods %.6f ms (%.2e)\n",
        n, 1e3 * period, 1e3 * T_cont, period / T_cont - 1.0, 1e3 * T_rods, period / T_rods - 1.0);
    assert_true(fabs(period / T_cont - 1.0) < 0.01);
    assert_true(fabs(period / T_rods - 1.0) < 1e-4);
    sim_free(m);
}

/* A step in the tow point's velocity along a taut cable (fixed tip): the tip
 * force changes when the strain wave arrives, S sqrt(mu / EA) later: its
 * half-height (the reflection doubles the step, 2 EA v / c) within 2 % of
 * that time (the rods' chain spreads the front by ~ n^(-2/3) of it). */
static void test_axial_wave_travel_time(void **state)
{
    (void)state;
    const int n = 100;
    const double S = 100.0, EA = 1.0e6, eps0 = 1.0e-3, v0 = 0.01;
    static double strain[100];
    for (int j = 0; j < n; j++)
        strain[j] = eps0;
    sim_t *m = sim_new(n, S, EA, 0.0, CS_CABLE_NO_DRAG | CS_CABLE_NO_WEIGHT | CS_CABLE_NO_MASS_FLUX, strain);
    m->fixed_tip = 1;
    m->f->env.tow_vel_mps[2] = v0; /* up, away from the cable: a stretching step */
    const double mu = apparent_axial_mass_kgpm(&m->f->m), c = sqrt(EA / mu), L = S / n;
    m->v[2 * n] = v0 / L; /* rates are relative to the tow point: the rods stay at rest */
    const double t_travel = S / c, dN = 2.0 * EA * v0 / c, dt = 0.25 / (2.0 * c / L);
    double lam0 = 0.0, t_half = -1.0, prev = 0.0;
    for (int i = 0; m->t_s < 1.6 * t_travel; i++) {
        sim_step(m, dt);
        if (i == 0)
            lam0 = m->lambda[2];
        /* the tip force on the cable points down the cable (-z): the vehicle's
         * pull; its magnitude grows as the wave arrives */
        const double x = -(m->lambda[2] - lam0) - 0.5 * dN;

        if (t_half < 0.0 && x >= 0.0 && i > 0)
            t_half = m->t_s - dt * x / (x - prev);
        prev = x;
    }
    printf("  axial wave, n = %d: half-height at %.4f ms, S sqrt(mu/EA) = %.4f ms (%.2e)\n", n, 1e3 * t_half,
           1e3 * t_travel, t_half / t_travel - 1.0);
    assert_true(t_half > 0.0);
    assert_true(fabs(t_half / t_travel - 1.0) < 0.02);
    sim_free(m);
}

/* The momentum of rod j's mass from the node positions and velocities:
 * its midpoint is Q_j + r (Q_{j+1} - Q_j), r = (eps + 1/2) / (1 + eps). */
static void cable_momentum(sim_t *m, double P[3])
{
    fx_t *f = m->f;
    const int n = f->m.n;
    static double pos[3003], vel[3003];
    cs_cable_kinematics(&f->m, &f->s, &f->env, pos, vel);
    const double mass = apparent_axial_mass_kgpm(&f->m) * f->s.scope_m / n;
    P[0] = P[1] = P[2] = 0.0;
    for (int j = 0; j < n; j++) {
        const double e = f->s.strain[j], ed = f->s.strain_rate_ps[j];
        const double r = (e + 0.5) / (1.0 + e), rd = 0.5 * ed / ((1.0 + e) * (1.0 + e));
        for (int i = 0; i < 3; i++) {
            const double *q0 = pos + 3 * j, *v0 = vel + 3 * j;
            P[i] += mass * (v0[i] + r * (v0[i + 3] - v0[i]) + rd * (q0[i + 3] - q0[i]));
        }
    }
}

/* A slack-and-snap in vacuum without weight: a straight cable whose first rod
 * is slack by 0.2 %, all of it moving away from the fixed tow point at 1 m/s,
 * tip free. The first rod snaps taut, stops the cable and throws it back, and
 * the rods go slack and taut in turn; through it the cable's momentum changes
 * by the tow point's impulse, integral F_tow dt (cs_cable_tow_force at each
 * RK4 stage), to 1e-6 of m v (RK4 at 0.1 ms: the clip's kinks cost it its
 * order, not its consistency). */
static void test_snap_momentum(void **state)
{
    (void)state;
    const int n = 10;
    const double S = 50.0, EA = 1.0e5, v0 = 1.0;
    static double strain[10];
    strain[0] = -0.002;
    sim_t *m = sim_new(n, S, EA, 0.0,
                       CS_CABLE_NO_DRAG | CS_CABLE_NO_WEIGHT | CS_CABLE_NO_MASS_FLUX | CS_CABLE_NO_ADDED_MASS,
                       strain);
    const double L = S / n, mv = apparent_axial_mass_kgpm(&m->f->m) * S * v0;
    m->v[2 * n] = v0 / L;
    m->f->m.hinge_damping_nms_per_rad = 0.0;
    double P0[3], P1[3];
    cable_momentum(m, P0);
    double peak = 0.0;
    int slack_after_snap = 0, snapped = 0;
    while (m->t_s < 0.3) {
        sim_step(m, 1e-4);
        const double N0 = cs_cable_axial_force(&m->f->m, &m->f->s, 0);
        peak = fmax(peak, N0);
        snapped |= N0 > 0.0;
        if (snapped && N0 == 0.0)
            slack_after_snap = 1;
    }
    cable_momentum(m, P1);
    double err = 0.0;
    for (int i = 0; i < 3; i++)
        err = fmax(err, fabs(P1[i] - P0[i] - m->impulse_ns[i]));
    printf("  snap: peak %.1f N at the ship end, impulse %.6f N s, momentum %.6f -> %.6f N s, balance error "
           "%.2e of m v\n",
           peak, m->impulse_ns[2], P0[2], P1[2], err / mv);
    assert_true(snapped && slack_after_snap);
    assert_true(fabs(m->impulse_ns[2]) > mv); /* the snap reversed the cable */
    assert_true(err < 1e-6 * mv);
    sim_free(m);
}

/* Energy with the axial spring and damper: a 3-D swinging chain in air under
 * its weight and a dead tip load (taut throughout), hinge springs and dampers
 * and the axial damper on. E + (-lambda . P) - dissipated (the dampers' work,
 * integrated with RK4's stages) stays at its start to RK4's own error, which
 * falls 10-26x per halving of dt (order 4: 16x). */
static double energy_drift(double dt, double *dissipated, double *min_tension)
{
    const int n = 5;
    const double S = 20.0, EA = 2.0e4, W = 50.0; /* soft: the axial modes resolved at 2 ms */
    static double strain[5];
    for (int j = 0; j < n; j++)
        strain[j] = W / EA;
    sim_t *m = sim_new(
        n, S, EA, 50.0,
        CS_CABLE_NO_DRAG | CS_CABLE_NO_BUOYANCY | CS_CABLE_NO_MASS_FLUX | CS_CABLE_NO_ADDED_MASS, strain);
    m->lambda[2] = -W;
    m->y[0] = 0.3, m->y[1] = -0.1, m->y[4] = -0.2, m->y[5] = 0.15;
    m->v[2 * n + 2] = 0.01; /* and an axial motion */
    double G[3], H[9], tip[3];
    assert_int_equal(cs_cable_aba(&m->f->m, &m->f->s, &m->f->env, m->w, G, H), 0);
    cs_cable_work_tip(m->w, tip, NULL);
    const double E0 = cs_cable_energy(&m->f->m, &m->f->s, &m->f->env) + W * tip[2];
    *min_tension = INFINITY;
    while (m->t_s < 5.0 - 0.5 * dt) {
        sim_step(m, dt);
        for (int j = 0; j < n; j++)
            *min_tension = fmin(*min_tension, cs_cable_axial_force(&m->f->m, &m->f->s, j));
    }
    assert_int_equal(cs_cable_aba(&m->f->m, &m->f->s, &m->f->env, m->w, G, H), 0);
    cs_cable_work_tip(m->w, tip, NULL);
    const double E1 = cs_cable_energy(&m->f->m, &m->f->s, &m->f->env) + W * tip[2];
    *dissipated = -m->damper_j;
    const double drift = E1 - E0 - m->damper_j;
    sim_free(m);
    return drift;
}

static void test_energy_balance_elastic(void **state)
{
    (void)state;
    double diss, tmin, e[3];
    /* from 1 ms: at 2-4 ms the error changes sign (the axial modes' part
     * against the swing's), which makes the ratio meaningless there */
    const double dts[3] = {1e-3, 5e-4, 2.5e-4};
    for (int k = 0; k < 3; k++) {
        e[k] = fabs(energy_drift(dts[k], &diss, &tmin));
        printf("  elastic energy balance, dt %.2f ms: E - E0 - W = %.3e J (dissipated %.4f J, min tension "
               "%.1f N)\n",
               1e3 * dts[k], e[k], diss, tmin);
        assert_true(tmin > 0.0);
    }
    assert_true(diss > 1e-3); /* the dampers did work */
    for (int k = 0; k < 2; k++) {
        const double ratio = e[k] / e[k + 1];
        printf("  ratio %.1f (order 4: 16)\n", ratio);
        assert_true(ratio > 10.0 && ratio < 26.0);
    }
    assert_true(e[2] < 1e-7 * diss);
}

/* EA -> infinity recovers the inextensible cable: with each rod's strain
 * T_j / EA, T_j the inextensible model's own rod tension in the same state,
 * the hinge accelerations and the tip's acceleration approach the inextensible ones
 * as 1/EA (random 3-D states, every force on, n = 12) and the strain
 * accelerations vanish relative to the motion. */
static void test_stiff_limit(void **state)
{
    (void)state;
    uint64_t rng = 0x8c5d1e2fa3b4c697ull;
    fx_current_t cur = {0};
    const int n = 12;
    fx_t *fi = fx_new(n, 100.0);
    fi->env.current = fx_current;
    fi->env.current_ctx = &cur;
    fx_randomize(fi, &rng);
    for (int i = 0; i < 2 * n; i++)
        fi->qd[i] *= 0.02; /* slow enough that the 2 kN pull keeps every rod taut */
    cs_cable_work_t *wi = cs_cable_work_new(&fi->m);
    double Gi[3], Hi[9], G[3], H[9];
    static double qi[24], qe[24], ee[12], F[36], pos[39];
    /* a vehicle pulling 2 kN away from the ship keeps every rod taut */
    cs_cable_kinematics(&fi->m, &fi->s, &fi->env, pos, NULL);
    double lambda[3], chord = 0.0;
    for (int i = 0; i < 3; i++) {
        lambda[i] = pos[3 * n + i] - pos[i];
        chord += lambda[i] * lambda[i];
    }
    for (int i = 0; i < 3; i++)
        lambda[i] *= 2000.0 / sqrt(chord);
    assert_int_equal(cs_cable_aba(&fi->m, &fi->s, &fi->env, wi, Gi, Hi), 0);
    cs_cable_aba_qdd(&fi->m, wi, lambda, qi);
    cs_cable_hinge_forces(wi, lambda, F);
    double prev = 0.0;
    for (int k = 0; k < 3; k++) {
        const double EA = 1e8 * pow(100.0, k);
        fx_t *fe = fx_new(n, 100.0);
        memcpy(fe->q, fi->q, sizeof fe->q);
        memcpy(fe->qd, fi->qd, sizeof fe->qd);
        fe->s.scope_m = fi->s.scope_m, fe->s.scope_rate_mps = fi->s.scope_rate_mps;
        fe->s.scope_acc_mps2 = fi->s.scope_acc_mps2;
        fe->env = fi->env;
        fx_elastic(fe, EA, 0.0);
        for (int j = 0; j < n; j++) {
            double u[3], len = 0.0;
            for (int i = 0; i < 3; i++) {
                u[i] = pos[3 * (j + 1) + i] - pos[3 * j + i];
                len += u[i] * u[i];
            }
            len = sqrt(len);
            const double T = -(u[0] * F[3 * j] + u[1] * F[3 * j + 1] + u[2] * F[3 * j + 2]) / len;
            assert_true(T > 0.0);
            fe->eps[j] = T / EA;
        }
        cs_cable_work_t *we = cs_cable_work_new(&fe->m);
        assert_int_equal(cs_cable_aba(&fe->m, &fe->s, &fe->env, we, G, H), 0);
        cs_cable_aba_qdd(&fe->m, we, lambda, qe);
        cs_cable_aba_strain_acc(&fe->m, we, lambda, ee);
        /* G and H are not the same functions (the elastic tip is light along
         * the cable: its axial force is the state's), the tip's acceleration
         * at the same lambda is */
        double ae[3], ai[3];
        for (int i = 0; i < 3; i++) {
            ae[i] = G[i] + H[3 * i] * lambda[0] + H[3 * i + 1] * lambda[1] + H[3 * i + 2] * lambda[2];
            ai[i] = Gi[i] + Hi[3 * i] * lambda[0] + Hi[3 * i + 1] * lambda[1] + Hi[3 * i + 2] * lambda[2];
        }
        const double eq = fx_rel_err(qe, qi, 2 * n), eg = fx_rel_err(ae, ai, 3);
        double es = 0.0, qscale = 0.0;
        for (int j = 0; j < n; j++)
            es = fmax(es, fabs(ee[j]) * fe->s.scope_m / n);
        for (int i = 0; i < 3; i++)
            qscale = fmax(qscale, fabs(Gi[i]));
        printf("  EA %.0e: qdd rel diff %.2e, tip acceleration %.2e, strain acc x L %.2e m/s^2 (tip acc "
               "scale %.2f)\n",
               EA, eq, eg, es, qscale);
        if (k > 0)
            assert_true(eq < prev / 30.0); /* ~1/EA: 100x per step */
        prev = eq;
        if (k == 2)
            assert_true(eq < 1e-6 && eg < 1e-6 && es < 1e-6 * qscale);
        cs_cable_work_free(we);
        free(fe);
    }
    cs_cable_work_free(wi);
    free(fi);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_elastic_aba_matches_dense),
        cmocka_unit_test(test_static_stretch_hanging),
        cmocka_unit_test(test_axial_frequency_fixed_ends),
        cmocka_unit_test(test_axial_wave_travel_time),
        cmocka_unit_test(test_snap_momentum),
        cmocka_unit_test(test_energy_balance_elastic),
        cmocka_unit_test(test_stiff_limit),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
