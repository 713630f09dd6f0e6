/* The cable dynamics checked against the dense oracle and against physics. */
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

static double v3norm2(const double v[3])
{
    return v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
}

/* The recursion and the dense Kane's equations give the same hinge
 * accelerations, tip bias G and tip mobility H, every force on. */
static void test_aba_matches_dense(void **state)
{
    (void)state;
    uint64_t rng = 0x9e3779b97f4a7c15ull;
    fx_current_t cur = {0};
    double worst = 0.0, worst_tip = 0.0;
    for (int n = 1; n <= 50; n++) {
        fx_t *f = fx_new(n, 100.0);
        f->env.current = fx_current;
        f->env.current_ctx = &cur;
        cs_cable_work_t *w = cs_cable_work_new(&f->m);
        cs_cable_dense_t *d = cs_cable_dense_new(&f->m);
        assert_non_null(w);
        assert_non_null(d);
        for (int trial = 0; trial < 3; trial++) {
            fx_randomize(f, &rng);
            double lambda[3];
            for (int i = 0; i < 3; i++)
                lambda[i] = fx_uniform(&rng, -400.0, 400.0);
            double G[3], H[9], Gd[3], Hd[9];
            static double qa[2000], qdn[2000];
            assert_int_equal(cs_cable_aba(&f->m, &f->s, &f->env, w, G, H), 0);
            cs_cable_aba_qdd(&f->m, w, lambda, qa);
            assert_int_equal(cs_cable_dense_qdd(&f->m, &f->s, &f->env, d, lambda, qdn), 0);
            const double e = fx_rel_err(qa, qdn, 2 * n);
            if (e > worst)
                worst = e;
            if (e > 1e-9)
                fail_msg("n=%d trial %d: qdd relative error %.3g", n, trial, e);
            assert_int_equal(cs_cable_dense_tip(&f->m, &f->s, &f->env, d, Gd, Hd), 0);
            const double eg = fx_rel_err(G, Gd, 3), eh = fx_rel_err(H, Hd, 9);
            worst_tip = fmax(worst_tip, fmax(eg, eh));
            if (eg > 1e-9 || eh > 1e-9)
                fail_msg("n=%d trial %d: tip G error %.3g, H error %.3g", n, trial, eg, eh);
        }
        cs_cable_dense_free(d);
        cs_cable_work_free(w);
        free(f);
    }
    printf("  aba vs dense, n = 1..50: worst qdd rel err %.2e, tip G/H %.2e\n", worst, worst_tip);
    /* and each force model switched on its own */
    static const unsigned variants[] = {CS_CABLE_ISOTROPIC_ADDED_MASS, CS_CABLE_NO_ADDED_MASS,
                                        CS_CABLE_NO_BUOYANCY, CS_CABLE_NO_DRAG | CS_CABLE_NO_WEIGHT,
                                        CS_CABLE_NO_MASS_FLUX};
    for (size_t v = 0; v < sizeof variants / sizeof variants[0]; v++) {
        for (int n = 7; n <= 23; n += 16) {
            fx_t *f = fx_new(n, 100.0);
            f->m.flags = variants[v];
            f->env.current = fx_current;
            f->env.current_ctx = &cur;
            cs_cable_work_t *w = cs_cable_work_new(&f->m);
            cs_cable_dense_t *d = cs_cable_dense_new(&f->m);
            fx_randomize(f, &rng);
            const double lambda[3] = {30.0, -60.0, 90.0};
            double G[3], H[9];
            static double qa[100], qdn[100];
            assert_int_equal(cs_cable_aba(&f->m, &f->s, &f->env, w, G, H), 0);
            cs_cable_aba_qdd(&f->m, w, lambda, qa);
            assert_int_equal(cs_cable_dense_qdd(&f->m, &f->s, &f->env, d, lambda, qdn), 0);
            const double e = fx_rel_err(qa, qdn, 2 * n);
            if (e > 1e-9)
                fail_msg("flags 0x%x n=%d: qdd relative error %.3g", variants[v], n, e);
            cs_cable_dense_free(d);
            cs_cable_work_free(w);
            free(f);
        }
    }
}

/* The semi-implicit step (cs_cable_work_set_step): the recursion and the
 * dense Kane's equations assembled with the drag's Jacobian and the rods'
 * geometric stiffness from their own point Jacobians agree, for steps of
 * 0.1 s and 20 ms and random rod tensions. */
static void test_implicit_aba_matches_dense(void **state)
{
    (void)state;
    uint64_t rng = 0x2545f4914f6cdd1dull;
    fx_current_t cur = {0};
    double worst = 0.0, worst_tip = 0.0, moved = 0.0;
    static const double steps[2] = {0.1, 0.02};
    for (int n = 1; n <= 50; n++) {
        fx_t *f = fx_new(n, 100.0);
        f->env.current = fx_current;
        f->env.current_ctx = &cur;
        cs_cable_work_t *w = cs_cable_work_new(&f->m);
        cs_cable_dense_t *d = cs_cable_dense_new(&f->m);
        assert_non_null(w);
        assert_non_null(d);
        for (int trial = 0; trial < 2; trial++) {
            fx_randomize(f, &rng);
            const double h = steps[trial];
            static double T[50];
            for (int j = 0; j < n; j++)
                T[j] = fx_uniform(&rng, 0.0, 500.0);
            double lambda[3];
            for (int i = 0; i < 3; i++)
                lambda[i] = fx_uniform(&rng, -400.0, 400.0);
            double G[3], H[9], Gd[3], Hd[9], G0[3], H0[9];
            static double qa[100], qdn[100], q0[100];
            /* the plain accelerations first: the step must change them */
            cs_cable_work_set_step(w, 0.0);
            assert_int_equal(cs_cable_aba(&f->m, &f->s, &f->env, w, G0, H0), 0);
            cs_cable_aba_qdd(&f->m, w, lambda, q0);
            cs_cable_work_set_step(w, h);
            cs_cable_work_set_tension(w, T);
            cs_cable_dense_set_step(d, h, T);
            assert_int_equal(cs_cable_aba(&f->m, &f->s, &f->env, w, G, H), 0);
            cs_cable_aba_qdd(&f->m, w, lambda, qa);
            assert_int_equal(cs_cable_dense_qdd(&f->m, &f->s, &f->env, d, lambda, qdn), 0);
            const double e = fx_rel_err(qa, qdn, 2 * n);
            worst = fmax(worst, e);
            moved = fmax(moved, fx_rel_err(qa, q0, 2 * n));
            /* 1e-7: the dense solve loses digits with n (cable README), and
             * the geometric stiffness h^2 T L, up to 10x the rods' own inertia
             * here, raises its condition number further (worst 4.3e-8 over
             * these states, with the hinge dampers' fold); a wrong term moves
             * qdd by >= 1e-2 (moved, below) */
            if (e > 1e-7)
                fail_msg("n=%d h=%g: implicit qdd relative error %.3g", n, h, e);
            assert_int_equal(cs_cable_dense_tip(&f->m, &f->s, &f->env, d, Gd, Hd), 0);
            const double eg = fx_rel_err(G, Gd, 3), eh = fx_rel_err(H, Hd, 9);
            worst_tip = fmax(worst_tip, fmax(eg, eh));
            if (eg > 1e-7 || eh > 1e-7)
                fail_msg("n=%d h=%g: implicit tip G error %.3g, H error %.3g", n, h, eg, eh);
        }
        cs_cable_dense_free(d);
        cs_cable_work_free(w);
        free(f);
    }
    printf(
        "  implicit aba vs dense, n = 1..50: worst qdd rel err %.2e, tip G/H %.2e (the step moved qdd by up "
        "to %.2g relative)\n",
        worst, worst_tip, moved);
    assert_true(moved > 1e-2); /* the implicit terms are not negligible in these states */
}

/* The drag's Jacobian as the step uses it, against finite differences of the
 * plain accelerations: at rest in a current (qd = 0, no payout, no hinge
 * damper and no tension, so that drag is the only velocity dependence to
 * first order), d qdd_h / dh at h = 0 is d qdd / d qd applied to qdd. */
static void test_implicit_step_drag_jacobian(void **state)
{
    (void)state;
    uint64_t rng = 0x5851f42d4c957f2dull;
    fx_current_t cur = {0};
    double worst = 0.0;
    for (int n = 1; n <= 30; n += 7) {
        fx_t *f = fx_new(n, 100.0);
        f->m.hinge_damping_nms_per_rad = 0.0;
        f->env.current = fx_current;
        f->env.current_ctx = &cur;
        cs_cable_work_t *w = cs_cable_work_new(&f->m);
        assert_non_null(w);
        fx_randomize(f, &rng);
        memset(f->s.qd_radps, 0, 2 * (size_t)n * sizeof(double));
        f->s.scope_rate_mps = 0.0;
        f->s.scope_acc_mps2 = 0.0;
        const double lambda[3] = {20.0, -10.0, 35.0};
        static double q0[100], qh[100], qe[100], dfd[100], dh[100], qd0[100];
        double G[3], H[9];
        assert_int_equal(cs_cable_aba(&f->m, &f->s, &f->env, w, G, H), 0);
        cs_cable_aba_qdd(&f->m, w, lambda, q0);
        /* central differences along the accelerations: qd along q0 and the
         * tow point's velocity along its acceleration (the step takes the
         * drag at the midpoint's velocity at its end, tow motion included) */
        const double eps = 1e-5;
        double tv0[3];
        memcpy(tv0, f->env.tow_vel_mps, sizeof tv0);
        memcpy(qd0, f->s.qd_radps, 2 * (size_t)n * sizeof(double));
        for (int sgn = -1; sgn <= 1; sgn += 2) {
            for (int i = 0; i < 2 * n; i++)
                f->s.qd_radps[i] = sgn * eps * q0[i];
            for (int i = 0; i < 3; i++)
                f->env.tow_vel_mps[i] = tv0[i] + sgn * eps * f->env.tow_acc_mps2[i];
            assert_int_equal(cs_cable_aba(&f->m, &f->s, &f->env, w, G, H), 0);
            cs_cable_aba_qdd(&f->m, w, lambda, qe);
            for (int i = 0; i < 2 * n; i++)
                dfd[i] = sgn < 0 ? -qe[i] : (dfd[i] + qe[i]) / (2.0 * eps);
        }
        memcpy(f->s.qd_radps, qd0, 2 * (size_t)n * sizeof(double));
        memcpy(f->env.tow_vel_mps, tv0, sizeof tv0);
        /* central differences in h around 0 are one-sided: h and 2h (Richardson) */
        const double h = 1e-6;
        cs_cable_work_set_step(w, h);
        assert_int_equal(cs_cable_aba(&f->m, &f->s, &f->env, w, G, H), 0);
        cs_cable_aba_qdd(&f->m, w, lambda, qh);
        cs_cable_work_set_step(w, 2 * h);
        assert_int_equal(cs_cable_aba(&f->m, &f->s, &f->env, w, G, H), 0);
        cs_cable_aba_qdd(&f->m, w, lambda, qe);
        for (int i = 0; i < 2 * n; i++)
            dh[i] = (4.0 * qh[i] - qe[i] - 3.0 * q0[i]) / (2.0 * h);
        const double e = fx_rel_err(dh, dfd, 2 * n);
        worst = fmax(worst, e);
        if (e > 1e-4)
            fail_msg("n=%d: d qdd_h/dh vs d qdd/d qd . qdd: relative error %.3g", n, e);
        cs_cable_work_free(w);
        free(f);
    }
    printf("  implicit step: d qdd_h/dh vs finite differences of the drag: worst rel err %.2e\n", worst);
}

static void set_vacuum(cs_cable_model_t *m)
{
    m->flags = CS_CABLE_NO_DRAG | CS_CABLE_NO_ADDED_MASS | CS_CABLE_NO_BUOYANCY | CS_CABLE_NO_MASS_FLUX;
    m->hinge_stiffness_nm_per_rad = 0.0;
    m->hinge_damping_nms_per_rad = 0.0;
}

/* Period of upward zero crossings of x(t) sampled every dt, by linear
 * interpolation, averaged over the crossings found. */
static double crossing_period(const double *x, int count, double dt)
{
    double first = -1.0, last = -1.0;
    int k = 0;
    for (int i = 1; i < count; i++) {
        if (x[i - 1] < 0.0 && x[i] >= 0.0) {
            const double t = dt * ((i - 1) + x[i - 1] / (x[i - 1] - x[i]));
            if (k == 0)
                first = t;
            last = t;
            k++;
        }
    }
    return k >= 2 ? (last - first) / (k - 1) : -1.0;
}

/* One rod swinging about the fixed tow point in vacuum, in each hinge plane:
 * small-angle period 2 pi sqrt(2L / 3g) of a uniform rod. */
static void test_single_rod_pendulum(void **state)
{
    (void)state;
    const double L = 2.0, amp = 0.01;
    fx_t *f = fx_new(1, L);
    set_vacuum(&f->m);
    cs_cable_work_t *w = cs_cable_work_new(&f->m);
    assert_non_null(w);
    const double T0 = 2.0 * 3.14159265358979323846 * sqrt(2.0 * L / (3.0 * f->m.gravity_mps2));
    const double dt = T0 / 2000.0;
    const int steps = 10 * 2000 + 10;
    double *x = calloc((size_t)steps, sizeof *x);
    assert_non_null(x);
    const double zero[3] = {0.0, 0.0, 0.0};
    for (int axis = 0; axis < 2; axis++) {
        memset(f->q, 0, sizeof f->q);
        memset(f->qd, 0, sizeof f->qd);
        f->q[axis] = amp;
        for (int i = 0; i < steps; i++) {
            x[i] = f->q[axis];
            fx_rk4_step(f, w, zero, dt);
        }
        const double T = crossing_period(x, steps, dt);
        printf("  pendulum axis %d: T = %.6f s, analytic %.6f s, rel err %.2e\n", axis, T, T0,
               fabs(T / T0 - 1.0));
        assert_true(fabs(T / T0 - 1.0) < 1e-3);
    }
    free(x);
    cs_cable_work_free(w);
    free(f);
}

/* A free chain (fixed tow point and length, free tip, no drag, damping or
 * springs) conserves its energy; with the isotropic added mass and springs,
 * too. Drift is measured against the energy the chain can exchange: the
 * initial energy above that of the cable hanging at rest. */
static double hanging_energy(fx_t *f)
{
    fx_t *h = fx_new(f->m.n, f->s.scope_m);
    h->m = f->m;
    h->env = f->env;
    h->env.tow_vel_mps[0] = h->env.tow_vel_mps[1] = h->env.tow_vel_mps[2] = 0.0;
    const double e = cs_cable_energy(&h->m, &h->s, &h->env);
    free(h);
    return e;
}

/* bend: amplitude of the random hinge angles and rates (a longer chain folds
 * sooner, so it starts straighter) */
static double energy_run(int n, unsigned extra_flags, double k, double duration_s, double dt, double bend)
{
    fx_t *f = fx_new(n, 10.0);
    set_vacuum(&f->m);
    f->m.flags = (f->m.flags & ~CS_CABLE_NO_ADDED_MASS & ~CS_CABLE_NO_BUOYANCY) | extra_flags;
    f->m.hinge_stiffness_nm_per_rad = k;
    cs_cable_work_t *w = cs_cable_work_new(&f->m);
    assert_non_null(w);
    /* 3-D start: swung out forward and sideways, bent, moving (a free chain
     * with larger swings folds up to the 90 deg lateral kink where the hinge
     * parametrization is singular) */
    uint64_t rng = 12345;
    for (int j = 0; j < n; j++) {
        f->q[2 * j] = (j == 0 ? 0.6 : 0.0) + fx_uniform(&rng, -bend, bend);
        f->q[2 * j + 1] = (j == 0 ? 0.3 : 0.0) + fx_uniform(&rng, -bend, bend);
        f->qd[2 * j] = fx_uniform(&rng, -2 * bend, 2 * bend);
        f->qd[2 * j + 1] = fx_uniform(&rng, -2 * bend, 2 * bend);
    }
    const double e0 = cs_cable_energy(&f->m, &f->s, &f->env);
    const double scale = e0 - hanging_energy(f);
    assert_true(scale > 0.0);
    const double zero[3] = {0.0, 0.0, 0.0};
    double drift = 0.0, maxlat = 0.0;
    const int steps = (int)(duration_s / dt + 0.5);
    for (int i = 0; i < steps; i++) {
        fx_rk4_step(f, w, zero, dt);
        for (int j = 1; j < n; j++)
            maxlat = fmax(maxlat, fabs(sin(f->q[2 * j + 1])));
        if (i % 50 == 0 || i == steps - 1)
            drift = fmax(drift, fabs(cs_cable_energy(&f->m, &f->s, &f->env) - e0) / scale);
    }
    assert_true(maxlat < 0.9); /* stayed clear of the parametrization's singularity */
    cs_cable_work_free(w);
    free(f);
    return drift;
}

static void test_free_chain_energy(void **state)
{
    (void)state;
    const double d1 = energy_run(5, CS_CABLE_NO_ADDED_MASS, 0.0, 100.0, 2e-3, 0.1);
    printf("  free chain n=5, 100 s: max |dE|/E_swing = %.2e\n", d1);
    assert_true(d1 < 1e-6);
    const double d2 = energy_run(5, CS_CABLE_ISOTROPIC_ADDED_MASS, 0.5, 20.0, 2e-3, 0.1);
    printf("  with isotropic added mass, buoyancy and springs, 20 s: %.2e\n", d2);
    assert_true(d2 < 1e-6);
    /* a finer chain (0.33 m rods, faster modes), shorter run */
    const double d3 = energy_run(30, CS_CABLE_NO_ADDED_MASS, 0.0, 10.0, 2e-3, 0.02);
    printf("  free chain n=30, 10 s: max |dE|/E_swing = %.2e\n", d3);
    assert_true(d3 < 1e-6);
}

/* Planar inputs (x-z plane, no lateral current, lambda in the plane) keep the
 * out-of-plane hinge coordinates and node y at zero, every force on. */
static void test_planar_stays_planar(void **state)
{
    (void)state;
    const int n = 12;
    fx_t *f = fx_new(n, 150.0);
    fx_current_t cur = {.planar = 1};
    f->env.current = fx_current;
    f->env.current_ctx = &cur;
    f->env.tow_vel_mps[0] = 1.83;
    f->env.tow_acc_mps2[0] = 0.05;
    f->env.tow_acc_mps2[2] = 0.02;
    f->s.scope_rate_mps = 0.5;
    f->s.scope_acc_mps2 = 0.1;
    uint64_t rng = 777;
    for (int j = 0; j < n; j++) {
        f->q[2 * j] = (j == 0 ? 1.0 : 0.0) + fx_uniform(&rng, -0.2, 0.2);
        f->qd[2 * j] = fx_uniform(&rng, -0.2, 0.2);
    }
    cs_cable_work_t *w = cs_cable_work_new(&f->m);
    assert_non_null(w);
    const double lambda[3] = {120.0, 0.0, -40.0};
    double worst = 0.0;
    double nodes[3 * 13];
    for (int i = 0; i < 2000; i++) {
        fx_rk4_step(f, w, lambda, 1e-3);
        for (int j = 0; j < n; j++) {
            assert_true(isfinite(f->q[2 * j]) && isfinite(f->qd[2 * j]));
            worst = fmax(worst, fmax(fabs(f->q[2 * j + 1]), fabs(f->qd[2 * j + 1])));
        }
        cs_cable_kinematics(&f->m, &f->s, &f->env, nodes, NULL);
        for (int j = 0; j <= n; j++)
            worst = fmax(worst, fabs(nodes[3 * j + 1]));
    }
    printf("  planar, 2 s: max out-of-plane coordinate %.2e\n", worst);
    assert_true(worst <= 1e-12);
    double G[3], H[9];
    cs_cable_aba(&f->m, &f->s, &f->env, w, G, H);
    assert_true(fabs(G[1]) <= 1e-12 * fmax(1.0, fabs(G[0]) + fabs(G[2])));
    cs_cable_work_free(w);
    free(f);
}

/* H is the tip's inverse apparent mass: symmetric, positive semidefinite, the
 * dense J M^-1 J^T; for a straight cable the tip cannot be accelerated along
 * the cable (inextensible, hinge 1 held by the ship): H u = 0. */
static void test_tip_mobility(void **state)
{
    (void)state;
    uint64_t rng = 4242;
    fx_current_t cur = {0};
    for (int n = 1; n <= 30; n += 7) {
        fx_t *f = fx_new(n, 80.0);
        f->env.current = fx_current;
        f->env.current_ctx = &cur;
        cs_cable_work_t *w = cs_cable_work_new(&f->m);
        cs_cable_dense_t *d = cs_cable_dense_new(&f->m);
        for (int trial = 0; trial < 4; trial++) {
            fx_randomize(f, &rng);
            double G[3], H[9], Gd[3], Hd[9];
            cs_cable_aba(&f->m, &f->s, &f->env, w, G, H);
            assert_int_equal(cs_cable_dense_tip(&f->m, &f->s, &f->env, d, Gd, Hd), 0);
            double hmax = 0.0;
            for (int i = 0; i < 9; i++)
                hmax = fmax(hmax, fabs(H[i]));
            for (int r = 0; r < 3; r++)
                for (int c = 0; c < 3; c++)
                    assert_true(fabs(H[3 * r + c] - H[3 * c + r]) <= 1e-12 * hmax);
            assert_true(fx_rel_err(H, Hd, 9) < 1e-9);
            /* PSD: every random direction has x^T H x >= 0 */
            for (int k = 0; k < 20; k++) {
                double x[3] = {fx_uniform(&rng, -1, 1), fx_uniform(&rng, -1, 1), fx_uniform(&rng, -1, 1)};
                double xHx = 0.0;
                for (int r = 0; r < 3; r++)
                    for (int c = 0; c < 3; c++)
                        xHx += x[r] * H[3 * r + c] * x[c];
                assert_true(xHx >= -1e-12 * hmax);
            }
        }
        /* straight cable at 40 deg from the vertical, 10 deg sideways */
        double dir[3 * 30];
        for (int j = 0; j < n; j++) {
            dir[3 * j] = sin(0.7) * cos(0.17);
            dir[3 * j + 1] = -sin(0.17);
            dir[3 * j + 2] = -cos(0.7) * cos(0.17);
        }
        cs_cable_set_shape(&f->m, &f->s, dir);
        double G[3], H[9];
        cs_cable_aba(&f->m, &f->s, &f->env, w, G, H);
        double hmax = 0.0, Hu[3];
        for (int i = 0; i < 9; i++)
            hmax = fmax(hmax, fabs(H[i]));
        for (int r = 0; r < 3; r++)
            Hu[r] = H[3 * r] * dir[0] + H[3 * r + 1] * dir[1] + H[3 * r + 2] * dir[2];
        assert_true(fabs(Hu[0]) + fabs(Hu[1]) + fabs(Hu[2]) <= 1e-9 * hmax);
        cs_cable_dense_free(d);
        cs_cable_work_free(w);
        free(f);
    }
}

/* Shifts the whole state along its motion by h (second order in h). */
static void advance(const fx_t *src, fx_t *dst, const double *qdd, double h)
{
    const int N = 2 * src->m.n;
    *dst = *src;
    dst->s.q_rad = dst->q;
    dst->s.qd_radps = dst->qd;
    for (int i = 0; i < N; i++) {
        dst->q[i] = src->q[i] + h * src->qd[i] + 0.5 * h * h * qdd[i];
        dst->qd[i] = src->qd[i] + h * qdd[i];
    }
    dst->s.scope_m += h * src->s.scope_rate_mps + 0.5 * h * h * src->s.scope_acc_mps2;
    dst->s.scope_rate_mps += h * src->s.scope_acc_mps2;
    for (int i = 0; i < 3; i++) {
        dst->env.tow_pos_m[i] += h * src->env.tow_vel_mps[i] + 0.5 * h * h * src->env.tow_acc_mps2[i];
        dst->env.tow_vel_mps[i] += h * src->env.tow_acc_mps2[i];
    }
}

/* Node velocities are the time derivative of node positions, and the tip
 * acceleration G + H lambda that of the tip velocity, along the motion the
 * recursion itself predicts (central differences, error O(h^2)). */
static void test_kinematics_consistency(void **state)
{
    (void)state;
    uint64_t rng = 99;
    fx_current_t cur = {0};
    static fx_t a, b;
    for (int n = 1; n <= 25; n += 6) {
        fx_t *f = fx_new(n, 100.0);
        f->env.current = fx_current;
        f->env.current_ctx = &cur;
        cs_cable_work_t *w = cs_cable_work_new(&f->m);
        fx_randomize(f, &rng);
        double lambda[3] = {fx_uniform(&rng, -200, 200), fx_uniform(&rng, -200, 200),
                            fx_uniform(&rng, -200, 200)};
        double G[3], H[9], qdd[100];
        cs_cable_aba(&f->m, &f->s, &f->env, w, G, H);
        cs_cable_aba_qdd(&f->m, w, lambda, qdd);
        double aP[3];
        for (int i = 0; i < 3; i++)
            aP[i] = G[i] + H[3 * i] * lambda[0] + H[3 * i + 1] * lambda[1] + H[3 * i + 2] * lambda[2];
        double pos[3 * 26], vel[3 * 26], fd[3 * 26] = {0.0}, fda[3] = {0.0};
        cs_cable_kinematics(&f->m, &f->s, &f->env, pos, vel);
        /* Richardson-extrapolated central differences, error O(h^4) */
        for (int pass = 0; pass < 2; pass++) {
            const double h = pass ? 5e-5 : 1e-4, wgt = pass ? 4.0 / 3.0 : -1.0 / 3.0;
            double pp[3 * 26], pm[3 * 26], vp[3 * 26], vm[3 * 26];
            advance(f, &a, qdd, h);
            advance(f, &b, qdd, -h);
            cs_cable_kinematics(&a.m, &a.s, &a.env, pp, vp);
            cs_cable_kinematics(&b.m, &b.s, &b.env, pm, vm);
            for (int i = 0; i < 3 * (n + 1); i++)
                fd[i] += wgt * (pp[i] - pm[i]) / (2.0 * h);
            for (int i = 0; i < 3; i++)
                fda[i] += wgt * (vp[3 * n + i] - vm[3 * n + i]) / (2.0 * h);
        }
        const double ev = fx_rel_err(vel, fd, 3 * (n + 1));
        const double ea = fx_rel_err(aP, fda, 3);
        printf("  kinematics n=%d: node velocity rel err %.1e, tip acceleration %.1e\n", n, ev, ea);
        double tp[3], tv[3];
        cs_cable_work_tip(w, tp, tv);
        assert_true(fx_rel_err(tp, pos + 3 * n, 3) < 1e-14);
        assert_true(fx_rel_err(tv, vel + 3 * n, 3) < 1e-14);
        if (ev > 1e-7 || ea > 1e-6)
            fail_msg("n=%d: node velocity error %.2e, tip acceleration error %.2e", n, ev, ea);
        cs_cable_work_free(w);
        free(f);
    }
}

/* set_shape inverts the kinematics of a cable at rest. */
static void test_set_shape_roundtrip(void **state)
{
    (void)state;
    uint64_t rng = 5;
    const int n = 20;
    fx_t *f = fx_new(n, 60.0);
    double dir[3 * n], pos[3 * (n + 1)], vel[3 * (n + 1)];
    for (int j = 0; j < n; j++) {
        double v[3] = {fx_uniform(&rng, 0.2, 1.0), fx_uniform(&rng, -0.5, 0.5), fx_uniform(&rng, -1.0, -0.2)};
        const double s = 2.5; /* not normalized on purpose */
        for (int i = 0; i < 3; i++)
            dir[3 * j + i] = s * v[i];
    }
    f->qd[3] = 1.0;
    cs_cable_set_shape(&f->m, &f->s, dir);
    cs_cable_kinematics(&f->m, &f->s, &f->env, pos, vel);
    const double L = f->s.scope_m / n;
    for (int j = 0; j < n; j++) {
        const double *d = dir + 3 * j;
        const double nd = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        for (int i = 0; i < 3; i++) {
            assert_true(fabs((pos[3 * (j + 1) + i] - pos[3 * j + i]) / L - d[i] / nd) < 1e-12);
            assert_true(vel[3 * j + i] == 0.0);
        }
    }
    free(f);
}

static void test_model_validation(void **state)
{
    (void)state;
    cs_cable_model_t m;
    char err[160];
    fx_model_default(&m, 10);
    assert_int_equal(cs_cable_model_check(&m, err, sizeof err), 0);
    m.n = 0;
    assert_int_equal(cs_cable_model_check(&m, err, sizeof err), -1);
    assert_non_null(strstr(err, "n "));
    m.n = 1001;
    assert_int_equal(cs_cable_model_check(&m, err, sizeof err), -1);
    assert_null(cs_cable_work_new(&m));
    assert_null(cs_cable_dense_new(&m));
    fx_model_default(&m, 10);
    m.diameter_m = -0.01;
    assert_int_equal(cs_cable_model_check(&m, err, sizeof err), -1);
    assert_non_null(strstr(err, "diameter_m"));
    fx_model_default(&m, 10);
    m.normal_drag_coeff = NAN;
    assert_int_equal(cs_cable_model_check(&m, err, sizeof err), -1);
    assert_non_null(strstr(err, "normal_drag_coeff"));
    fx_model_default(&m, 10);
    m.flags = 1u << 20;
    assert_int_equal(cs_cable_model_check(&m, err, sizeof err), -1);
    fx_model_default(&m, 10);
    fx_t *f = fx_new(10, 100.0);
    assert_int_equal(cs_cable_state_check(&f->m, &f->s, err, sizeof err), 0);
    f->s.scope_m = 0.0;
    assert_int_equal(cs_cable_state_check(&f->m, &f->s, err, sizeof err), -1);
    assert_non_null(strstr(err, "scope_m"));
    f->s.scope_m = 10.0;
    f->q[7] = INFINITY;
    assert_int_equal(cs_cable_state_check(&f->m, &f->s, err, sizeof err), -1);
    free(f);
}

static void uniform_current(void *ctx, const double pos_m[3], double t_s, double vel_mps[3])
{
    (void)pos_m;
    (void)t_s;
    const double *u = ctx;
    vel_mps[0] = u[0];
    vel_mps[1] = u[1];
    vel_mps[2] = u[2];
}

/* A cable hanging from a fixed point in a uniform current, no end load and no
 * axial friction, settles straight at the critical angle phi from the flow:
 * w cos(phi) = 1/2 rho C_n D U^2 sin^2(phi) (w the wet weight per length). */
static void test_critical_angle_in_current(void **state)
{
    (void)state;
    const int n = 8;
    fx_t *f = fx_new(n, 8.0); /* short: the shape relaxes at a rate ~ U / scope */
    f->m.axial_friction_coeff = 0.0;
    f->m.hinge_stiffness_nm_per_rad = 0.0;
    f->m.hinge_damping_nms_per_rad = 2.0;
    f->m.flags = CS_CABLE_NO_MASS_FLUX;
    const double U = 0.5, flow[3] = {U, 0.0, 0.0};
    f->env.current = uniform_current;
    f->env.current_ctx = (void *)flow;
    const double area = 3.14159265358979323846 * f->m.diameter_m * f->m.diameter_m / 4.0;
    const double wpl = (f->m.cable_density_kgpm3 - f->m.water_density_kgpm3) * area * f->m.gravity_mps2;
    const double kd = 0.5 * f->m.water_density_kgpm3 * f->m.normal_drag_coeff * f->m.diameter_m * U * U;
    const double r = wpl / kd, cphi = 0.5 * (-r + sqrt(r * r + 4.0));
    const double phi = acos(cphi);
    /* start 10 deg off, bent and out of the plane, let the flow carry it */
    f->q[0] = 0.5 * 3.14159265358979323846 - phi + 0.17;
    for (int j = 1; j < n; j++)
        f->q[2 * j] = 0.02 * (j % 3 - 1);
    f->q[1] = 0.05;
    cs_cable_work_t *w = cs_cable_work_new(&f->m);
    const double zero[3] = {0.0, 0.0, 0.0};
    for (int i = 0; i < 20000; i++)
        fx_rk4_step(f, w, zero, 5e-3);
    double nodes[3 * 9], worst = 0.0, lateral = 0.0;
    cs_cable_kinematics(&f->m, &f->s, &f->env, nodes, NULL);
    for (int j = 0; j < n; j++) {
        const double *a = nodes + 3 * j, *b = a + 3;
        const double ang = atan2(-(b[2] - a[2]), hypot(b[0] - a[0], b[1] - a[1]));
        worst = fmax(worst, fabs(ang - phi));
        lateral = fmax(lateral, fabs(b[1] - a[1]) / (f->s.scope_m / n));
    }
    printf("  critical angle %.3f deg: worst rod off by %.4f deg, lateral %.1e\n",
           phi * 180.0 / 3.14159265358979323846, worst * 180.0 / 3.14159265358979323846, lateral);
    assert_true(worst < 1.0 * 3.14159265358979323846 / 180.0);
    cs_cable_work_free(w);
    free(f);
}

static void shifted_current(void *ctx, const double pos_m[3], double t_s, double vel_mps[3])
{
    const double *shift = ctx;
    fx_current_t cur = {0};
    fx_current(&cur, pos_m, t_s, vel_mps);
    for (int i = 0; i < 3; i++)
        vel_mps[i] += shift[i];
}

/* Galilean invariance: adding one constant velocity to the ship and to the
 * water changes nothing (drag sees relative velocity, the mass flux velocity
 * relative to the ship), also while paying out. */
static void test_galilean_invariance(void **state)
{
    (void)state;
    uint64_t rng = 31337;
    const int n = 15;
    fx_t *f = fx_new(n, 100.0);
    cs_cable_work_t *w = cs_cable_work_new(&f->m);
    for (int trial = 0; trial < 5; trial++) {
        fx_randomize(f, &rng);
        const double lambda[3] = {50.0, -20.0, 30.0};
        double G0[3], H0[9], G1[3], H1[9], q0[30], q1[30];
        const double none[3] = {0.0, 0.0, 0.0};
        const double shift[3] = {fx_uniform(&rng, -3, 3), fx_uniform(&rng, -3, 3), fx_uniform(&rng, -1, 1)};
        f->env.current = shifted_current;
        f->env.current_ctx = (void *)none;
        cs_cable_aba(&f->m, &f->s, &f->env, w, G0, H0);
        cs_cable_aba_qdd(&f->m, w, lambda, q0);
        f->env.current_ctx = (void *)shift;
        for (int i = 0; i < 3; i++)
            f->env.tow_vel_mps[i] += shift[i];
        cs_cable_aba(&f->m, &f->s, &f->env, w, G1, H1);
        cs_cable_aba_qdd(&f->m, w, lambda, q1);
        assert_true(fx_rel_err(q1, q0, 2 * n) < 1e-12);
        assert_true(fx_rel_err(G1, G0, 3) < 1e-12);
    }
    cs_cable_work_free(w);
    free(f);
}

/* The force of the ship on the cable closes the momentum balance: with no
 * added mass and a fixed length, dP/dt = F_tow + lambda + total wet weight
 * (hinge springs and dampers are internal), P = sum of mu L (v_j + v_j+1)/2. */
static double momentum(const fx_t *f, double P[3])
{
    static double vel[3 * 1001];
    cs_cable_kinematics(&f->m, &f->s, &f->env, NULL, vel);
    const double mu =
        f->m.cable_density_kgpm3 * 3.14159265358979323846 * f->m.diameter_m * f->m.diameter_m / 4.0;
    const double L = f->s.scope_m / f->m.n;
    P[0] = P[1] = P[2] = 0.0;
    for (int j = 0; j < f->m.n; j++)
        for (int i = 0; i < 3; i++)
            P[i] += mu * L * 0.5 * (vel[3 * j + i] + vel[3 * (j + 1) + i]);
    return mu;
}

static void test_tow_force(void **state)
{
    (void)state;
    /* hanging at rest, pulled down by T: the ship holds weight + T */
    fx_t *f = fx_new(10, 50.0);
    f->m.flags = CS_CABLE_NO_DRAG;
    cs_cable_work_t *w = cs_cable_work_new(&f->m);
    const double area = 3.14159265358979323846 * f->m.diameter_m * f->m.diameter_m / 4.0;
    const double weight =
        (f->m.cable_density_kgpm3 - f->m.water_density_kgpm3) * area * f->m.gravity_mps2 * 50.0;
    double G[3], H[9], F[3];
    static double qdd[2000];
    const double pull[3] = {0.0, 0.0, -30.0};
    assert_int_equal(cs_cable_aba(&f->m, &f->s, &f->env, w, G, H), 0);
    cs_cable_aba_qdd(&f->m, w, pull, qdd);
    cs_cable_tow_force(w, pull, F);
    assert_true(fabs(F[0]) < 1e-12 && fabs(F[1]) < 1e-12);
    assert_true(fabs(F[2] - (weight + 30.0)) < 1e-12 * (weight + 30.0));
    for (int i = 0; i < 20; i++)
        assert_true(fabs(qdd[i]) < 1e-12);
    cs_cable_work_free(w);
    free(f);

    /* moving, 3-D, accelerating ship, springs and dampers on */
    uint64_t rng = 2024;
    static fx_t a, b;
    static const int sizes[] = {1, 9, 17, 25, 200, 1000}; /* the large ones: no round-off growth */
    for (size_t k = 0; k < sizeof sizes / sizeof sizes[0]; k++) {
        const int n = sizes[k];
        f = fx_new(n, 100.0);
        f->m.flags = CS_CABLE_NO_DRAG | CS_CABLE_NO_ADDED_MASS;
        w = cs_cable_work_new(&f->m);
        fx_randomize(f, &rng);
        f->s.scope_rate_mps = f->s.scope_acc_mps2 = 0.0;
        if (n > 100) /* a gently curved long cable: random 0.5 rad bends would coil it */
            for (int j = 1; j < n; j++) {
                f->q[2 * j] *= 0.02;
                f->q[2 * j + 1] *= 0.02;
                f->qd[2 * j] *= 0.02;
                f->qd[2 * j + 1] *= 0.02;
            }
        const double lambda[3] = {fx_uniform(&rng, -50, 50), fx_uniform(&rng, -50, 50),
                                  fx_uniform(&rng, -50, 50)};
        assert_int_equal(cs_cable_aba(&f->m, &f->s, &f->env, w, G, H), 0);
        cs_cable_aba_qdd(&f->m, w, lambda, qdd);
        cs_cable_tow_force(w, lambda, F);
        double dP[3] = {0.0, 0.0, 0.0}, Pp[3], Pm[3];
        for (int pass = 0; pass < 2; pass++) {
            const double hs = n > 500 ? 0.25 : 1.0, h = hs * (pass ? 5e-5 : 1e-4), /* 0.1 m rods move fast */
                wgt = pass ? 4.0 / 3.0 : -1.0 / 3.0;
            advance(f, &a, qdd, h);
            advance(f, &b, qdd, -h);
            momentum(&a, Pp);
            momentum(&b, Pm);
            for (int i = 0; i < 3; i++)
                dP[i] += wgt * (Pp[i] - Pm[i]) / (2.0 * h);
        }
        const double wt =
            (f->m.cable_density_kgpm3 - f->m.water_density_kgpm3) * area * f->m.gravity_mps2 * f->s.scope_m;
        const double sum[3] = {F[0] + lambda[0], F[1] + lambda[1], F[2] + lambda[2] - wt};
        const double err = fx_rel_err(sum, dP, 3);
        printf("  momentum balance n=%d: rel err %.1e (|F_tow| = %.1f N)\n", n, err, sqrt(v3norm2(F)));
        assert_true(err < 1e-6);
        cs_cable_work_free(w);
        free(f);
    }
}

/* Eq. 26 against the momentum balance of a variable-mass body. The deployed
 * cable gains mass mu sdot per second, and that material crosses the tow point
 * with v_in = v_tow + sdot u_1 (it leaves the sheave at the ship's velocity
 * plus the payout rate along the cable), so Newton's law for the cable is
 *   dP/dt = F_tow + lambda + W + mu sdot v_in
 * (no drag, no added mass). For n = 1 the model's material points are the
 * real ones (they move along the rod at sigma sdot) and this must hold exactly.
 * For n > 1 the stretching rods move their points at (j + sigma) sdot / n, not
 * at sdot (the limitation in sim/src/cable/README.md); Newton's law for those
 * points adds mu (sdot/n) sum_j vbar_j - mu sdot vbar_1 (vbar_j: rod j's mean
 * velocity), computed here from the kinematics. Without Eq. 26 the balance
 * must fail: the test sees the flux force. */
static void flux_balance(int n, unsigned flags, uint64_t *rng, double *err_out, double *flux_out)
{
    fx_t *f = fx_new(n, 60.0);
    static fx_t a, b;
    static double qdd[2000], vel[3 * 1001];
    f->m.flags = CS_CABLE_NO_DRAG | CS_CABLE_NO_ADDED_MASS | flags;
    cs_cable_work_t *w = cs_cable_work_new(&f->m);
    assert_non_null(w);
    fx_randomize(f, rng);
    for (int i = 0; i < 2 * n; i++)
        f->qd[i] *= 0.2; /* rods of up to 60 m: keep the speeds towing-like */
    f->s.scope_m = 60.0;
    f->s.scope_rate_mps = fx_uniform(rng, 0.0, 1.0) < 0.5 ? -0.7 : 0.7; /* reel-in or payout */
    const double lambda[3] = {fx_uniform(rng, -5, 5), fx_uniform(rng, -5, 5), fx_uniform(rng, -5, 5)};
    double G[3], H[9], F[3];
    assert_int_equal(cs_cable_aba(&f->m, &f->s, &f->env, w, G, H), 0);
    cs_cable_aba_qdd(&f->m, w, lambda, qdd);
    cs_cable_tow_force(w, lambda, F);
    double dP[3] = {0.0, 0.0, 0.0}, Pp[3], Pm[3];
    for (int pass = 0; pass < 2; pass++) {
        const double h = pass ? 5e-5 : 1e-4, wgt = pass ? 4.0 / 3.0 : -1.0 / 3.0;
        advance(f, &a, qdd, h);
        advance(f, &b, qdd, -h);
        momentum(&a, Pp);
        momentum(&b, Pm);
        for (int i = 0; i < 3; i++)
            dP[i] += wgt * (Pp[i] - Pm[i]) / (2.0 * h);
    }
    const double pi = 3.14159265358979323846, area = pi * f->m.diameter_m * f->m.diameter_m / 4.0;
    const double mu = f->m.cable_density_kgpm3 * area, sd = f->s.scope_rate_mps;
    const double wt =
        (f->m.cable_density_kgpm3 - f->m.water_density_kgpm3) * area * f->m.gravity_mps2 * f->s.scope_m;
    cs_cable_kinematics(&f->m, &f->s, &f->env, NULL, vel);
    /* u_1 from the first two nodes */
    double node[3 * 1001];
    cs_cable_kinematics(&f->m, &f->s, &f->env, node, NULL);
    double u1[3], vmean[3] = {0.0, 0.0, 0.0};
    const double L = f->s.scope_m / n;
    for (int i = 0; i < 3; i++)
        u1[i] = (node[3 + i] - node[i]) / L;
    for (int j = 0; j < n; j++)
        for (int i = 0; i < 3; i++)
            vmean[i] += 0.5 * (vel[3 * j + i] + vel[3 * (j + 1) + i]) / n;
    double rhs[3], flux[3];
    for (int i = 0; i < 3; i++) {
        const double v_in = f->env.tow_vel_mps[i] + sd * u1[i];
        const double vbar1 = 0.5 * (vel[i] + vel[3 + i]);
        flux[i] = mu * sd * (v_in - vbar1); /* Eq. 26 by hand */
        rhs[i] = F[i] + lambda[i] + (i == 2 ? -wt : 0.0) + mu * sd * v_in + mu * sd * (vmean[i] - vbar1);
    }
    double num = 0.0;
    for (int i = 0; i < 3; i++)
        num = fmax(num, fabs(rhs[i] - dP[i]));
    *err_out = num;
    *flux_out = sqrt(v3norm2(flux));
    cs_cable_work_free(w);
    free(f);
}

static void test_mass_flux_momentum(void **state)
{
    (void)state;
    /* A straight cable hanging from a fixed sheave, paid out at a constant
     * sdot: every model point moves at constant velocity, so the ship holds the
     * wet weight plus the momentum flux, by hand mu sdot (sdot - sdot / 2n)
     * (new material at sdot slowed to rod 1's mean speed sdot / 2n). */
    for (int n = 1; n <= 4; n += 3) {
        fx_t *f = fx_new(n, 40.0);
        f->m.flags = CS_CABLE_NO_DRAG | CS_CABLE_NO_ADDED_MASS;
        f->s.scope_rate_mps = 0.7;
        cs_cable_work_t *w = cs_cable_work_new(&f->m);
        double G[3], H[9], F[3];
        const double zero[3] = {0.0, 0.0, 0.0};
        assert_int_equal(cs_cable_aba(&f->m, &f->s, &f->env, w, G, H), 0);
        cs_cable_tow_force(w, zero, F);
        const double area = 3.14159265358979323846 * f->m.diameter_m * f->m.diameter_m / 4.0;
        const double mu = f->m.cable_density_kgpm3 * area;
        const double wt =
            (f->m.cable_density_kgpm3 - f->m.water_density_kgpm3) * area * f->m.gravity_mps2 * 40.0;
        const double sd = f->s.scope_rate_mps, expect = wt + mu * sd * (sd - sd / (2.0 * n));
        printf("  hanging payout n=%d: F_tow z %.9f N, by hand %.9f N (flux part %.4f N)\n", n, F[2], expect,
               expect - wt);
        assert_true(fabs(F[0]) < 1e-12 && fabs(F[1]) < 1e-12);
        assert_true(fabs(F[2] - expect) < 1e-12 * expect);
        cs_cable_work_free(w);
        free(f);
    }
    uint64_t rng = 777;
    for (int n = 1; n <= 9; n += 8)
        for (int rep = 0; rep < 3; rep++) {
            double err, flux, err_off, flux_off;
            uint64_t keep = rng;
            flux_balance(n, 0, &rng, &err, &flux);
            flux_balance(n, CS_CABLE_NO_MASS_FLUX, &keep, &err_off, &flux_off);
            printf("  mass-flux balance n=%d: residual %.1e N, Eq. 26 force %.3f N; without it %.1e N\n", n,
                   err, flux, err_off);
            assert_true(flux > 0.01);
            assert_true(err < 1e-4 * flux);
            assert_true(err_off > 0.5 * flux); /* the balance sees the flux force */
        }
}

/* A 90 deg sideways kink is the chart's singularity: reported, rod named. */
static void test_singular_hinge_reported(void **state)
{
    (void)state;
    fx_t *f = fx_new(6, 30.0);
    cs_cable_work_t *w = cs_cable_work_new(&f->m);
    double G[3], H[9];
    assert_int_equal(cs_cable_aba(&f->m, &f->s, &f->env, w, G, H), 0);
    assert_int_equal(cs_cable_work_singular_rod(w), -1);
    f->q[2 * 3 + 1] = 0.5 * 3.14159265358979323846;
    assert_int_equal(cs_cable_aba(&f->m, &f->s, &f->env, w, G, H), -1);
    assert_int_equal(cs_cable_work_singular_rod(w), 3);
    cs_cable_work_free(w);
    free(f);
}

/* Hinge dampers dissipate exactly c sum qd^2 (hinges 2..n): E(t) + dissipated
 * work stays at E(0). */
static double damper_power(const fx_t *f)
{
    double p = 0.0;
    for (int i = 2; i < 2 * f->m.n; i++)
        p += f->m.hinge_damping_nms_per_rad * f->qd[i] * f->qd[i];
    return p;
}

static void test_damper_dissipation(void **state)
{
    (void)state;
    const int n = 4;
    fx_t *f = fx_new(n, 8.0);
    set_vacuum(&f->m);
    f->m.flags = CS_CABLE_NO_DRAG | CS_CABLE_NO_MASS_FLUX | CS_CABLE_ISOTROPIC_ADDED_MASS;
    f->m.hinge_stiffness_nm_per_rad = 0.5;
    f->m.hinge_damping_nms_per_rad = 0.02;
    cs_cable_work_t *w = cs_cable_work_new(&f->m);
    f->q[0] = 0.5;
    f->q[1] = 0.2;
    f->q[2] = -0.3;
    f->q[5] = 0.2;
    const double e0 = cs_cable_energy(&f->m, &f->s, &f->env), scale = e0 - hanging_energy(f);
    const double zero[3] = {0.0, 0.0, 0.0}, dt = 1e-3;
    double dissipated = 0.0, worst = 0.0, p_prev = damper_power(f);
    for (int i = 0; i < 5000; i++) {
        fx_rk4_step(f, w, zero, dt);
        const double p = damper_power(f);
        dissipated += 0.5 * dt * (p_prev + p); /* trapezoid: O(dt^2), enough here */
        p_prev = p;
        worst = fmax(worst, fabs(cs_cable_energy(&f->m, &f->s, &f->env) + dissipated - e0) / scale);
    }
    printf("  damper: dissipated %.3e of %.3e J, balance error %.1e\n", dissipated, scale, worst);
    assert_true(dissipated > 1e-3 * scale);
    assert_true(worst < 1e-6);
    cs_cable_work_free(w);
    free(f);
}

/* The drag stiffness estimate: a vertical rod at rest under a ship moving at
 * V through still water has rate rho Cdn D V / (mu + mu_a). */
static void test_drag_rate(void **state)
{
    (void)state;
    fx_t *f = fx_new(1, 10.0);
    f->m.flags = CS_CABLE_NO_MASS_FLUX;
    f->env.tow_vel_mps[0] = 2.0;
    cs_cable_work_t *w = cs_cable_work_new(&f->m);
    double G[3], H[9];
    assert_int_equal(cs_cable_aba(&f->m, &f->s, &f->env, w, G, H), 0);
    const double area = 3.14159265358979323846 * f->m.diameter_m * f->m.diameter_m / 4.0;
    const double mu_n = (f->m.cable_density_kgpm3 + f->m.added_mass_coeff * f->m.water_density_kgpm3) * area;
    const double expect = f->m.water_density_kgpm3 * f->m.normal_drag_coeff * f->m.diameter_m * 2.0 / mu_n;
    assert_true(fabs(cs_cable_work_drag_rate(w) / expect - 1.0) < 1e-12);
    f->m.flags |= CS_CABLE_NO_DRAG;
    assert_int_equal(cs_cable_aba(&f->m, &f->s, &f->env, w, G, H), 0);
    assert_true(cs_cable_work_drag_rate(w) == 0.0);
    cs_cable_work_free(w);
    free(f);
}

int main(void)
{
    /* clang-format off */
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_aba_matches_dense),
        cmocka_unit_test(test_implicit_aba_matches_dense),
        cmocka_unit_test(test_implicit_step_drag_jacobian),
        cmocka_unit_test(test_single_rod_pendulum),
        cmocka_unit_test(test_free_chain_energy),
        cmocka_unit_test(test_damper_dissipation),
        cmocka_unit_test(test_planar_stays_planar),
        cmocka_unit_test(test_critical_angle_in_current),
        cmocka_unit_test(test_galilean_invariance),
        cmocka_unit_test(test_tip_mobility),
        cmocka_unit_test(test_kinematics_consistency),
        cmocka_unit_test(test_tow_force),
        cmocka_unit_test(test_mass_flux_momentum),
        cmocka_unit_test(test_singular_hinge_reported),
        cmocka_unit_test(test_drag_rate),
        cmocka_unit_test(test_set_shape_roundtrip),
        cmocka_unit_test(test_model_validation),
    };
    /* clang-format on */
    return cmocka_run_group_tests(tests, NULL, NULL);
}
