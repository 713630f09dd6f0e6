/* The cable's energy balance (cable_energy.h): dE/dt equals the sum of the
 * powers of the forces as the model applies them, at every state, and along a
 * run the work integrated with the run closes the balance to the integrator's
 * own error, which shrinks as its order predicts. */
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

static double energy_of(const fx_t *f)
{
    cs_cable_energy_t e;
    assert_int_equal(cs_cable_energy_parts(&f->m, &f->s, &f->env, &e), 0);
    return e.total_j;
}

/* E at the state moved by eps along (qd, qdd, the tow point's and the scope's
 * rates): a straight path tangent to the trajectory, so the central
 * difference of E along it is dE/dt to O(eps^2). */
static double energy_along(const fx_t *f, const double *qdd, double eps)
{
    static fx_t g;
    g = *f;
    g.s.q_rad = g.q;
    g.s.qd_radps = g.qd;
    for (int i = 0; i < 2 * f->m.n; i++) {
        g.q[i] = f->q[i] + eps * f->qd[i];
        g.qd[i] = f->qd[i] + eps * qdd[i];
    }
    for (int i = 0; i < 3; i++) {
        g.env.tow_pos_m[i] += eps * f->env.tow_vel_mps[i];
        g.env.tow_vel_mps[i] += eps * f->env.tow_acc_mps2[i];
    }
    g.s.scope_m += eps * f->s.scope_rate_mps;
    g.s.scope_rate_mps += eps * f->s.scope_acc_mps2;
    g.env.t_s += eps;
    return energy_of(&g);
}

static double energy_rate_fd(const fx_t *f, const double *qdd)
{
    /* Richardson on the central differences: O(eps^4) */
    const double h = 1e-3;
    const double d1 = (energy_along(f, qdd, h) - energy_along(f, qdd, -h)) / (2.0 * h);
    const double d2 = (energy_along(f, qdd, 0.5 * h) - energy_along(f, qdd, -0.5 * h)) / h;
    return (4.0 * d2 - d1) / 3.0;
}

/* The sum of the magnitudes of the terms: what a relative error is taken of. */
static double power_scale(const cs_cable_power_t *p)
{
    return fabs(p->tow_w) + fabs(p->tip_w) + fabs(p->drag_w) + fabs(p->damper_w) + fabs(p->flux_force_w) +
           fabs(p->payout_mass_w) + fabs(p->payout_stretch_w) + fabs(p->added_mass_w);
}

/* At random 3-D states (every force on, sheared current with a lateral part,
 * payout and its acceleration, moving and accelerating tow point, random tip
 * force), the powers add up to dE/dt (finite differences of E along the
 * motion the recursion gives), and the tow force recovered from the rods'
 * equations is the recursion's. Each force model alone, too. */
static void test_power_identity(void **state)
{
    (void)state;
    uint64_t rng = 0x5eed5eedull;
    fx_current_t cur = {0};
    static const unsigned variants[] = {0u,
                                        CS_CABLE_ISOTROPIC_ADDED_MASS,
                                        CS_CABLE_NO_ADDED_MASS,
                                        CS_CABLE_NO_BUOYANCY,
                                        CS_CABLE_NO_DRAG | CS_CABLE_NO_WEIGHT,
                                        CS_CABLE_NO_MASS_FLUX};
    double worst = 0.0, worst_tow = 0.0, worst_payout = 0.0, worst_am = 0.0;
    static double qdd[2000];
    for (size_t v = 0; v < sizeof variants / sizeof variants[0]; v++) {
        for (int n = 1; n <= 20; n += (v == 0 ? 1 : 6)) {
            fx_t *f = fx_new(n, 100.0);
            f->m.flags = variants[v];
            f->env.current = fx_current;
            f->env.current_ctx = &cur;
            cs_cable_work_t *w = cs_cable_work_new(&f->m);
            assert_non_null(w);
            for (int trial = 0; trial < 3; trial++) {
                fx_randomize(f, &rng);
                double lambda[3], G[3], H[9], tow[3];
                for (int i = 0; i < 3; i++)
                    lambda[i] = fx_uniform(&rng, -300.0, 300.0);
                assert_int_equal(cs_cable_aba(&f->m, &f->s, &f->env, w, G, H), 0);
                cs_cable_aba_qdd(&f->m, w, lambda, qdd);
                cs_cable_tow_force(w, lambda, tow);
                cs_cable_power_t p;
                assert_int_equal(cs_cable_power(&f->m, &f->s, &f->env, qdd, lambda, &p), 0);
                const double scale = power_scale(&p), dedt = energy_rate_fd(f, qdd);
                const double e = fabs(dedt - p.total_w) / scale;
                if (e > 1e-7)
                    fail_msg("flags %#x n=%d trial %d: dE/dt %.9g, powers %.9g (scale %.3g)", variants[v], n,
                             trial, dedt, p.total_w, scale);
                worst = fmax(worst, e);
                worst_tow = fmax(worst_tow, fx_rel_err(p.tow_force_n, tow, 3));
                worst_payout = fmax(worst_payout, fabs(p.payout_mass_w + p.payout_stretch_w) / scale);
                worst_am = fmax(worst_am, fabs(p.added_mass_w) / scale);
                assert_true(p.drag_dissipation_w >= 0.0);
                if (variants[v] & (CS_CABLE_ISOTROPIC_ADDED_MASS | CS_CABLE_NO_ADDED_MASS))
                    assert_true(p.added_mass_w == 0.0);
            }
            cs_cable_work_free(w);
            free(f);
        }
    }
    printf("  power identity: worst |dE/dt - sum P| / sum |P| = %.2e; tow force vs recursion %.2e\n", worst,
           worst_tow);
    printf("  (largest share of the payout terms %.2f, of the normal added mass's %.2f)\n", worst_payout,
           worst_am);
    assert_true(worst_tow < 1e-9);
    /* the terms the balance needs beyond rigid-body power are not small */
    assert_true(worst_payout > 0.05);
    assert_true(worst_am > 0.01);
}

/* A run with a prescribed tow point (forward speed plus surge/sway/heave
 * oscillation), a prescribed scope (payout and reel-in, or fixed), a tip held
 * by a spring-damper to a point moving with the ship, in the sheared lateral
 * current. RK4 integrates q, qd and, with the same stages, the work of every
 * term (the augmented system), so E(t) - E(0) - W(t) is RK4's own error:
 * O(dt^4). */
typedef struct {
    int payout; /* 0: fixed scope */
    double scope0_m;
} drive_t;

static const double tow_speed_mps = 1.0, wave_w = 2.0 * 3.14159265358979323846 / 6.0;

static void drive_at(const drive_t *dr, double t, cs_cable_state_t *s, cs_cable_env_t *env)
{
    const double sw = sin(wave_w * t), cw = cos(wave_w * t), s2 = sin(0.7 * wave_w * t),
                 c2 = cos(0.7 * wave_w * t);
    const double ax = 0.6, ay = 0.8, az = 1.0, w2 = 0.7 * wave_w;
    env->t_s = t;
    env->tow_pos_m[0] = tow_speed_mps * t + ax * sw;
    env->tow_pos_m[1] = ay * s2;
    env->tow_pos_m[2] = az * cw;
    env->tow_vel_mps[0] = tow_speed_mps + ax * wave_w * cw;
    env->tow_vel_mps[1] = ay * w2 * c2;
    env->tow_vel_mps[2] = -az * wave_w * sw;
    env->tow_acc_mps2[0] = -ax * wave_w * wave_w * sw;
    env->tow_acc_mps2[1] = -ay * w2 * w2 * s2;
    env->tow_acc_mps2[2] = -az * wave_w * wave_w * cw;
    /* 0.6 m/s on average, between reeling in at 0.4 m/s and paying out at 1.6 m/s */
    const double pw = 0.5;
    s->scope_m = dr->scope0_m + (dr->payout ? 0.6 * t + 2.0 * sin(pw * t) : 0.0);
    s->scope_rate_mps = dr->payout ? 0.6 + 2.0 * pw * cos(pw * t) : 0.0;
    s->scope_acc_mps2 = dr->payout ? -2.0 * pw * pw * sin(pw * t) : 0.0;
}

/* the tip's tether: a spring-damper to a point moving at the tow speed */
static void tether(double t, const double tip_pos[3], const double tip_vel[3], double lambda[3])
{
    const double anchor[3] = {tow_speed_mps * t + 40.0, 6.0, -38.0}, anchor_vel[3] = {tow_speed_mps, 0, 0};
    const double k = 2.0, c = 1.5;
    for (int i = 0; i < 3; i++)
        lambda[i] = -k * (tip_pos[i] - anchor[i]) - c * (tip_vel[i] - anchor_vel[i]);
}

enum { W_TOW, W_TIP, W_DRAG, W_DAMP, W_FLUX, W_PAY_MASS, W_PAY_STRETCH, W_AM, W_COUNT };

typedef struct {
    fx_t *f;
    cs_cable_work_t *w;
    drive_t dr;
    double qdd[2000];
} run_t;

/* Derivatives of (q, qd, W) at time t. */
static void run_deriv(run_t *r, double t, const double *q, const double *qd, double *dq, double *dqd,
                      double *dW)
{
    fx_t *f = r->f;
    cs_cable_state_t s = f->s;
    cs_cable_env_t env = f->env;
    drive_at(&r->dr, t, &s, &env);
    s.q_rad = (double *)q;
    s.qd_radps = (double *)qd;
    double G[3], H[9], tip_pos[3], tip_vel[3], lambda[3];
    assert_int_equal(cs_cable_aba(&f->m, &s, &env, r->w, G, H), 0);
    cs_cable_work_tip(r->w, tip_pos, tip_vel);
    tether(t, tip_pos, tip_vel, lambda);
    cs_cable_aba_qdd(&f->m, r->w, lambda, dqd);
    memcpy(dq, qd, sizeof(double) * (size_t)(2 * f->m.n));
    cs_cable_power_t p;
    assert_int_equal(cs_cable_power(&f->m, &s, &env, dqd, lambda, &p), 0);
    dW[W_TOW] = p.tow_w;
    dW[W_TIP] = p.tip_w;
    dW[W_DRAG] = p.drag_w;
    dW[W_DAMP] = p.damper_w;
    dW[W_FLUX] = p.flux_force_w;
    dW[W_PAY_MASS] = p.payout_mass_w;
    dW[W_PAY_STRETCH] = p.payout_stretch_w;
    dW[W_AM] = p.added_mass_w;
}

typedef struct {
    double residual_j;           /* max over the run of |E - E0 - sum W| */
    double residual_no_payout_j; /* the same without the two payout terms */
    double W[W_COUNT];           /* at the end */
    double dE_j;                 /* E(end) - E(0) */
    double dissipated_j;
} balance_t;

static balance_t balance_run(int payout, int n, double duration_s, double dt)
{
    run_t *r = calloc(1, sizeof *r);
    assert_non_null(r);
    r->f = fx_new(n, 60.0);
    fx_t *f = r->f;
    static fx_current_t cur = {0};
    f->env.current = fx_current;
    f->env.current_ctx = &cur;
    r->dr = (drive_t){.payout = payout, .scope0_m = 60.0};
    r->w = cs_cable_work_new(&f->m);
    assert_non_null(r->w);
    f->q[0] = 0.8;
    f->q[1] = 0.1;
    for (int j = 1; j < n; j++)
        f->q[2 * j] = 0.05;
    drive_at(&r->dr, 0.0, &f->s, &f->env);
    const int N = 2 * n;
    const double e0 = energy_of(f);
    double W[W_COUNT] = {0}, kW[4][W_COUNT];
    static double kq[4][2000], kqd[4][2000], tq[2000], tqd[2000];
    const double c[4] = {0.0, 0.5, 0.5, 1.0};
    balance_t out = {0};
    const int steps = (int)(duration_s / dt + 0.5);
    for (int i = 0; i < steps; i++) {
        const double t0 = i * dt;
        for (int st = 0; st < 4; st++) {
            for (int k = 0; k < N; k++) {
                tq[k] = f->q[k] + (st ? c[st] * dt * kq[st - 1][k] : 0.0);
                tqd[k] = f->qd[k] + (st ? c[st] * dt * kqd[st - 1][k] : 0.0);
            }
            run_deriv(r, t0 + c[st] * dt, tq, tqd, kq[st], kqd[st], kW[st]);
        }
        for (int k = 0; k < N; k++) {
            f->q[k] += dt / 6.0 * (kq[0][k] + 2.0 * kq[1][k] + 2.0 * kq[2][k] + kq[3][k]);
            f->qd[k] += dt / 6.0 * (kqd[0][k] + 2.0 * kqd[1][k] + 2.0 * kqd[2][k] + kqd[3][k]);
        }
        double sumW = 0.0;
        for (int k = 0; k < W_COUNT; k++) {
            W[k] += dt / 6.0 * (kW[0][k] + 2.0 * kW[1][k] + 2.0 * kW[2][k] + kW[3][k]);
            sumW += W[k];
        }
        drive_at(&r->dr, (i + 1) * dt, &f->s, &f->env);
        const double e = energy_of(f);
        out.residual_j = fmax(out.residual_j, fabs(e - e0 - sumW));
        out.residual_no_payout_j =
            fmax(out.residual_no_payout_j, fabs(e - e0 - sumW + W[W_PAY_MASS] + W[W_PAY_STRETCH]));
        out.dE_j = e - e0;
    }
    memcpy(out.W, W, sizeof W);
    /* the drag's loss to the water (the current's work taken out), hinge dampers */
    out.dissipated_j = -(W[W_DRAG] + W[W_DAMP]);
    cs_cable_work_free(r->w);
    free(r->f);
    free(r);
    return out;
}

/* Tolerance, from the integrator: RK4 on the augmented system has a global
 * error C dt^4, so the residual must fall 16x per halving of dt (asserted
 * between 10x and 26x: order 3.3..4.7), and at the finest step it must be
 * below 1e-7 of the work the tow point did. A missing or wrong power term
 * would leave a residual that does not shrink with dt. */
static void check_balance(int payout)
{
    const int n = 8;
    const double T = 20.0, dts[3] = {0.01, 0.005, 0.0025};
    balance_t b[3];
    for (int i = 0; i < 3; i++)
        b[i] = balance_run(payout, n, T, dts[i]);
    const balance_t *x = &b[2];
    printf("  %s, n=%d, %.0f s: tow work %.3f J, tip %.3f J, dissipated %.3f J (drag %.3f, dampers %.3f), "
           "dE %.3f J\n",
           payout ? "payout" : "fixed scope", n, T, x->W[W_TOW], x->W[W_TIP], x->dissipated_j, -x->W[W_DRAG],
           -x->W[W_DAMP], x->dE_j);
    printf("    flux force %.4f J, payout mass %.3f J, stretch %.3f J, normal added mass %.4f J\n",
           x->W[W_FLUX], x->W[W_PAY_MASS], x->W[W_PAY_STRETCH], x->W[W_AM]);
    for (int i = 0; i < 3; i++)
        printf("    dt %.4f s: max |E - E0 - W| = %.3e J (%.2e of the tow work)\n", dts[i], b[i].residual_j,
               b[i].residual_j / fabs(x->W[W_TOW]));
    printf("    ratios per halving %.1f, %.1f (RK4: 16)\n", b[0].residual_j / b[1].residual_j,
           b[1].residual_j / b[2].residual_j);
    for (int i = 0; i < 2; i++) {
        const double ratio = b[i].residual_j / b[i + 1].residual_j;
        assert_true(ratio > 10.0 && ratio < 26.0);
    }
    assert_true(x->residual_j < 1e-7 * fabs(x->W[W_TOW]));
    /* the run exercised what it claims to */
    assert_true(fabs(x->W[W_TOW]) > 1.0 && fabs(x->W[W_TIP]) > 1.0 && x->dissipated_j > 1.0);
    if (payout) {
        assert_true(fabs(x->W[W_PAY_MASS]) > 1.0 && fabs(x->W[W_PAY_STRETCH]) > 1.0);
        /* without the payout's terms the balance is off by joules at any step */
        printf("    without the payout terms: %.3f J at dt %.4f s\n", x->residual_no_payout_j, dts[2]);
        assert_true(x->residual_no_payout_j > 1e4 * x->residual_j);
    } else
        assert_true(x->W[W_PAY_MASS] == 0.0 && x->W[W_PAY_STRETCH] == 0.0 && x->W[W_FLUX] == 0.0);
}

static void test_energy_balance_fixed_scope(void **state)
{
    (void)state;
    check_balance(0);
}

static void test_energy_balance_payout(void **state)
{
    (void)state;
    check_balance(1);
}

/* Bad input: -1 and the output untouched, for each kind. */
static void test_power_rejects_bad_input(void **state)
{
    (void)state;
    fx_t *f = fx_new(3, 30.0);
    double qdd[6] = {0}, lambda[3] = {0};
    cs_cable_power_t p, before;
    cs_cable_energy_t e, ebefore;
    memset(&p, 0x5a, sizeof p);
    memset(&e, 0x5a, sizeof e);
    before = p;
    ebefore = e;
    assert_int_equal(cs_cable_power(&f->m, &f->s, &f->env, qdd, lambda, &p), 0);
    p = before;
    cs_cable_model_t bad = f->m;
    bad.n = 0;
    assert_int_equal(cs_cable_power(&bad, &f->s, &f->env, qdd, lambda, &p), -1);
    bad = f->m;
    bad.diameter_m = -1.0;
    assert_int_equal(cs_cable_power(&bad, &f->s, &f->env, qdd, lambda, &p), -1);
    assert_int_equal(cs_cable_energy_parts(&bad, &f->s, &f->env, &e), -1);
    /* an elastic model: the balance is the inextensible rods' (refused, not wrong) */
    bad = f->m;
    bad.ea_n = 1.0e6;
    assert_int_equal(cs_cable_power(&bad, &f->s, &f->env, qdd, lambda, &p), -1);
    assert_int_equal(cs_cable_energy_parts(&bad, &f->s, &f->env, &e), -1);
    assert_int_equal(cs_cable_power(&f->m, NULL, &f->env, qdd, lambda, &p), -1);
    assert_int_equal(cs_cable_power(&f->m, &f->s, NULL, qdd, lambda, &p), -1);
    assert_int_equal(cs_cable_power(&f->m, &f->s, &f->env, NULL, lambda, &p), -1);
    assert_int_equal(cs_cable_power(&f->m, &f->s, &f->env, qdd, NULL, &p), -1);
    assert_int_equal(cs_cable_power(&f->m, &f->s, &f->env, qdd, lambda, NULL), -1);
    f->s.scope_m = -1.0;
    assert_int_equal(cs_cable_power(&f->m, &f->s, &f->env, qdd, lambda, &p), -1);
    assert_int_equal(cs_cable_energy_parts(&f->m, &f->s, &f->env, &e), -1);
    f->s.scope_m = 30.0;
    f->q[2] = NAN;
    assert_int_equal(cs_cable_power(&f->m, &f->s, &f->env, qdd, lambda, &p), -1);
    f->q[2] = 0.0;
    qdd[1] = INFINITY;
    assert_int_equal(cs_cable_power(&f->m, &f->s, &f->env, qdd, lambda, &p), -1);
    qdd[1] = 0.0;
    lambda[2] = NAN;
    assert_int_equal(cs_cable_power(&f->m, &f->s, &f->env, qdd, lambda, &p), -1);
    lambda[2] = 0.0;
    f->env.tow_vel_mps[1] = NAN;
    assert_int_equal(cs_cable_power(&f->m, &f->s, &f->env, qdd, lambda, &p), -1);
    assert_int_equal(cs_cable_energy_parts(&f->m, &f->s, &f->env, &e), -1);
    assert_memory_equal(&p, &before, sizeof p);
    assert_memory_equal(&e, &ebefore, sizeof e);
    free(f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_power_identity),
        cmocka_unit_test(test_energy_balance_fixed_scope),
        cmocka_unit_test(test_energy_balance_payout),
        cmocka_unit_test(test_power_rejects_bad_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
