/* Time per derivative evaluation of the cable, order-n recursion (aba +
 * aba_qdd) against the dense oracle, n = 10 .. 400, with the fitted exponent
 * of each (over all n and over n >= 50), the max relative difference of the
 * two solutions at each n, and the dense/ABA ratio at n = 200. Prints a Markdown table; exits
 * 1 when a goal is missed (ABA exponent <= 1.15, ratio >= 10 at n = 200). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cablesim/cable.h"

/* CPU time of this thread: other processes on a shared machine do not count. */
static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void current(void *ctx, const double pos_m[3], double t_s, double vel_mps[3])
{
    (void)ctx;
    (void)t_s;
    vel_mps[0] = 0.3 - 0.002 * pos_m[2];
    vel_mps[1] = 0.1;
    vel_mps[2] = 0.0;
}

typedef struct {
    const cs_cable_model_t *m;
    const cs_cable_state_t *s;
    const cs_cable_env_t *env;
    cs_cable_work_t *w;
    cs_cable_dense_t *d;
    const double *lambda;
    double *qdd;
} bench_ctx_t;

static double sink;

static void eval_aba(bench_ctx_t *c)
{
    double G[3], H[9];
    cs_cable_aba(c->m, c->s, c->env, c->w, G, H);
    cs_cable_aba_qdd(c->m, c->w, c->lambda, c->qdd);
    sink += c->qdd[0] + H[0];
}

static void eval_dense(bench_ctx_t *c)
{
    if (cs_cable_dense_qdd(c->m, c->s, c->env, c->d, c->lambda, c->qdd) != 0) {
        fprintf(stderr, "bench-cable: dense mass matrix not positive definite\n");
        exit(2);
    }
    sink += c->qdd[0];
}

/* Seconds per call: repeats until a batch takes at least 50 ms, then keeps
 * the best of five such batches (the minimum is the least disturbed
 * estimate; caches are shared with whatever else runs). */
static double time_per_call(void (*fn)(bench_ctx_t *), bench_ctx_t *c)
{
    fn(c); /* warm up */
    long reps = 1;
    double best = INFINITY;
    for (int batch = 0; batch < 5;) {
        const double t0 = now_s();
        for (long i = 0; i < reps; i++)
            fn(c);
        const double dt = now_s() - t0;
        if (dt < 0.05) {
            reps *= 2;
            continue;
        }
        best = fmin(best, dt / (double)reps);
        batch++;
    }
    return best;
}

static double fit_exponent(const double *n, const double *t, int k)
{
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (int i = 0; i < k; i++) {
        const double x = log(n[i]), y = log(t[i]);
        sx += x, sy += y, sxx += x * x, sxy += x * y;
    }
    return (k * sxy - sx * sy) / (k * sxx - sx * sx);
}

int main(void)
{
    static const int ns[] = {10, 20, 50, 100, 200, 400};
    enum { K = sizeof ns / sizeof ns[0] };
    double nd[K], ta[K], td[K], diff[K];
    printf("| n | ABA (aba + aba_qdd) us | dense us | dense/ABA | max rel. difference |\n");
    printf("|---:|---:|---:|---:|---:|\n");
    for (int k = 0; k < K; k++) {
        const int n = ns[k];
        cs_cable_model_t m;
        cs_cable_model_default(&m, n);
        double *q = calloc((size_t)(2 * n), sizeof *q), *qd = calloc((size_t)(2 * n), sizeof *qd);
        double *qa = calloc((size_t)(2 * n), sizeof *qa), *qn = calloc((size_t)(2 * n), sizeof *qn);
        if (!q || !qd || !qa || !qn)
            return 2;
        /* an operating-like shape: streaming forward and down, gently curved */
        for (int j = 0; j < n; j++) {
            q[2 * j] = (j == 0 ? 0.9 : 0.0) + 0.3 * sin(0.37 * j) / n;
            q[2 * j + 1] = 0.05 * cos(0.23 * j) / n;
            qd[2 * j] = 0.01 * sin(1.1 * j);
            qd[2 * j + 1] = 0.01 * cos(0.7 * j);
        }
        cs_cable_state_t s = {
            .q_rad = q, .qd_radps = qd, .scope_m = 490.0, .scope_rate_mps = 0.5, .scope_acc_mps2 = 0.05};
        cs_cable_env_t env = {.t_s = 0.0,
                              .tow_vel_mps = {1.83, 0.0, 0.0},
                              .tow_acc_mps2 = {0.01, 0.0, 0.0},
                              .current = current,
                              .current_ctx = NULL};
        const double lambda[3] = {250.0, 10.0, -120.0};
        bench_ctx_t c = {&m, &s, &env, cs_cable_work_new(&m), cs_cable_dense_new(&m), lambda, qa};
        if (!c.w || !c.d)
            return 2;
        ta[k] = time_per_call(eval_aba, &c);
        c.qdd = qn;
        td[k] = time_per_call(eval_dense, &c);
        double num = 0.0, den = 0.0;
        for (int i = 0; i < 2 * n; i++) {
            num = fmax(num, fabs(qa[i] - qn[i]));
            den = fmax(den, fabs(qn[i]));
        }
        diff[k] = num / den;
        nd[k] = n;
        printf("| %d | %.2f | %.1f | %.1f | %.1e |\n", n, 1e6 * ta[k], 1e6 * td[k], td[k] / ta[k], diff[k]);
        fflush(stdout);
        cs_cable_work_free(c.w);
        cs_cable_dense_free(c.d);
        free(q), free(qd), free(qa), free(qn);
    }
    /* the smallest sizes are dominated by per-call overhead and timer noise:
     * the asymptotic exponent is fitted over n >= 50 (both fits printed) */
    int k50 = 0;
    while (k50 < K && ns[k50] < 50)
        k50++;
    const double ea_all = fit_exponent(nd, ta, K), ed_all = fit_exponent(nd, td, K);
    const double ea = fit_exponent(nd + k50, ta + k50, K - k50),
                 ed = fit_exponent(nd + k50, td + k50, K - k50);
    double ratio200 = 0.0;
    for (int k = 0; k < K; k++)
        if (ns[k] == 200)
            ratio200 = td[k] / ta[k];
    const int ok_exp = ea <= 1.15, ok_ratio = ratio200 >= 10.0;
    printf("\nFitted exponent (log-log least squares) over n = 10..400: ABA %.3f, dense %.3f\n", ea_all,
           ed_all);
    printf("Fitted exponent over n = 50..400: ABA %.3f, dense %.3f\n", ea, ed);
    printf("Goals: ABA exponent (n >= 50) <= 1.15: %s; dense/ABA at n = 200 = %.1f >= 10: %s\n",
           ok_exp ? "met" : "MISSED", ratio200, ok_ratio ? "met" : "MISSED");
    if (sink == 12345.678)
        printf(" \n");
    return ok_exp && ok_ratio ? 0 : 1;
}
