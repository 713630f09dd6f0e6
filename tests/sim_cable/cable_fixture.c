#include "cable_fixture.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void fx_model_default(cs_cable_model_t *m, int n)
{
    cs_cable_model_default(m, n);
    /* A heavier cable than the product's: its drag relaxation (rate ~ 1/(rho_c D))
     * is 3.5x slower, so the fixture's RK4 steps stay inside the drag-stiffness
     * limit in the hard random states, and its weight dominates the tow force in
     * the momentum balance at n = 1000. */
    m->diameter_m = 0.008;
    m->cable_density_kgpm3 = 2200.0;
}

fx_t *fx_new(int n, double scope_m)
{
    fx_t *f = calloc(1, sizeof *f);
    if (!f) {
        fprintf(stderr, "cable fixture: out of memory for a %zu-byte fixture\n", sizeof *f);
        exit(1);
    }
    fx_init(f, n, scope_m);
    return f;
}

void fx_init(fx_t *f, int n, double scope_m)
{
    memset(f, 0, sizeof *f);
    fx_model_default(&f->m, n);
    f->s.q_rad = f->q;
    f->s.qd_radps = f->qd;
    f->s.strain = f->eps;
    f->s.strain_rate_ps = f->epsd;
    f->s.scope_m = scope_m;
}

void fx_elastic(fx_t *f, double ea_n, double damping_ns)
{
    f->m.ea_n = ea_n;
    f->m.axial_damping_ns = damping_ns;
}

void fx_randomize_strain(fx_t *f, uint64_t *st, int kind)
{
    for (int j = 0; j < f->m.n; j++) {
        const int taut = kind == 0 || (kind == 2 && (fx_rand_u64(st) & 1u));
        f->eps[j] = taut ? fx_uniform(st, 2e-4, 3e-3) : fx_uniform(st, -3e-3, 1e-5);
        /* a taut rod's rate stays small enough that N > 0; a slack one's may be anything */
        f->epsd[j] = taut ? fx_uniform(st, -0.05, 0.05) * f->eps[j] : fx_uniform(st, -0.05, 0.05);
        if (!taut && f->eps[j] > 0.0)
            f->epsd[j] = -fabs(f->epsd[j]) - 1.0; /* a little stretched but going slack fast: N < 0 */
    }
}

uint64_t fx_rand_u64(uint64_t *st)
{
    uint64_t x = *st;
    x ^= x << 13;
    x ^= x >> 7;
    x ^= x << 17;
    *st = x;
    return x;
}

double fx_uniform(uint64_t *st, double lo, double hi)
{
    return lo + (hi - lo) * (double)(fx_rand_u64(st) >> 11) * (1.0 / 9007199254740992.0);
}

void fx_randomize(fx_t *f, uint64_t *st)
{
    const int n = f->m.n;
    for (int j = 0; j < n; j++) {
        f->q[2 * j] = (j == 0 ? 0.8 : 0.0) + fx_uniform(st, -0.5, 0.5);
        f->q[2 * j + 1] = fx_uniform(st, -0.4, 0.4);
        f->qd[2 * j] = fx_uniform(st, -0.5, 0.5);
        f->qd[2 * j + 1] = fx_uniform(st, -0.5, 0.5);
    }
    f->s.scope_m = fx_uniform(st, 20.0, 600.0);
    f->s.scope_rate_mps = fx_uniform(st, -0.76, 0.76);
    f->s.scope_acc_mps2 = fx_uniform(st, -0.3, 0.3);
    for (int i = 0; i < 3; i++) {
        f->env.tow_pos_m[i] = fx_uniform(st, -10.0, 10.0);
        f->env.tow_vel_mps[i] = fx_uniform(st, -0.3, 0.3) + (i == 0 ? 1.8 : 0.0);
        f->env.tow_acc_mps2[i] = fx_uniform(st, -0.2, 0.2);
    }
    f->env.t_s = fx_uniform(st, 0.0, 100.0);
}

void fx_current(void *ctx, const double pos_m[3], double t_s, double vel_mps[3])
{
    const fx_current_t *c = ctx;
    const double depth = -pos_m[2];
    vel_mps[0] = 0.3 + 0.002 * depth + 0.05 * sin(0.01 * t_s);
    vel_mps[1] = c->planar ? 0.0 : 0.2 - 0.001 * depth;
    vel_mps[2] = 0.02 * cos(0.003 * pos_m[0]);
}

/* The cable's surroundings at time t0 + tau of a step: the tow point and the
 * scope move with constant acceleration over the step (what the fixture's
 * tests prescribe), the current is read at the stage's time. */
static void at_stage(const fx_t *f, double tau, cs_cable_state_t *s, cs_cable_env_t *env)
{
    *s = f->s;
    *env = f->env;
    env->t_s = f->env.t_s + tau;
    for (int i = 0; i < 3; i++) {
        env->tow_pos_m[i] += tau * f->env.tow_vel_mps[i] + 0.5 * tau * tau * f->env.tow_acc_mps2[i];
        env->tow_vel_mps[i] += tau * f->env.tow_acc_mps2[i];
    }
    s->scope_m += tau * f->s.scope_rate_mps + 0.5 * tau * tau * f->s.scope_acc_mps2;
    s->scope_rate_mps += tau * f->s.scope_acc_mps2;
}

/* y = (q, strain), yd = (qd, strain rate), packed: 2n, then n when elastic */
static void deriv(fx_t *f, cs_cable_work_t *w, const double lambda_n[3], double tau, const double *y,
                  const double *yd, int len, double *dy, double *dyd)
{
    const int n = f->m.n;
    cs_cable_state_t s;
    cs_cable_env_t env;
    at_stage(f, tau, &s, &env);
    s.q_rad = (double *)y;
    s.qd_radps = (double *)yd;
    s.strain = (double *)y + 2 * n;
    s.strain_rate_ps = (double *)yd + 2 * n;
    double G[3], H[9];
    cs_cable_aba(&f->m, &s, &env, w, G, H);
    cs_cable_aba_qdd(&f->m, w, lambda_n, dyd);
    if (len > 2 * n)
        cs_cable_aba_strain_acc(&f->m, w, lambda_n, dyd + 2 * n);
    memcpy(dy, yd, sizeof(double) * (size_t)len);
}

void fx_rk4_step(fx_t *f, cs_cable_work_t *w, const double lambda_n[3], double dt_s)
{
    const int n = f->m.n, N = (cs_cable_is_elastic(&f->m) ? 3 : 2) * n;
    double(*k)[2][3000] = f->rk_k, *tq = f->rk_q, *tqd = f->rk_qd, *y = f->rk_y, *yd = f->rk_yd;
    memcpy(y, f->q, sizeof(double) * (size_t)(2 * n));
    memcpy(yd, f->qd, sizeof(double) * (size_t)(2 * n));
    if (N > 2 * n) {
        memcpy(y + 2 * n, f->eps, sizeof(double) * (size_t)n);
        memcpy(yd + 2 * n, f->epsd, sizeof(double) * (size_t)n);
    }
    const double c[4] = {0.0, 0.5, 0.5, 1.0};
    for (int stage = 0; stage < 4; stage++) {
        for (int i = 0; i < N; i++) {
            tq[i] = y[i] + (stage ? c[stage] * dt_s * k[stage - 1][0][i] : 0.0);
            tqd[i] = yd[i] + (stage ? c[stage] * dt_s * k[stage - 1][1][i] : 0.0);
        }
        deriv(f, w, lambda_n, c[stage] * dt_s, tq, tqd, N, k[stage][0], k[stage][1]);
    }
    for (int i = 0; i < N; i++) {
        y[i] += dt_s / 6.0 * (k[0][0][i] + 2.0 * k[1][0][i] + 2.0 * k[2][0][i] + k[3][0][i]);
        yd[i] += dt_s / 6.0 * (k[0][1][i] + 2.0 * k[1][1][i] + 2.0 * k[2][1][i] + k[3][1][i]);
    }
    memcpy(f->q, y, sizeof(double) * (size_t)(2 * n));
    memcpy(f->qd, yd, sizeof(double) * (size_t)(2 * n));
    if (N > 2 * n) {
        memcpy(f->eps, y + 2 * n, sizeof(double) * (size_t)n);
        memcpy(f->epsd, yd + 2 * n, sizeof(double) * (size_t)n);
    }
    cs_cable_state_t s;
    at_stage(f, dt_s, &s, &f->env);
    f->s.scope_m = s.scope_m;
    f->s.scope_rate_mps = s.scope_rate_mps;
}

double fx_rel_err(const double *a, const double *b, int len)
{
    double num = 0.0, den = 0.0;
    for (int i = 0; i < len; i++) {
        num = fmax(num, fabs(a[i] - b[i]));
        den = fmax(den, fabs(b[i]));
    }
    return den > 0.0 ? num / den : num;
}
