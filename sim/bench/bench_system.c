/* Micro-benchmark of the system step (ship + winch + cable + UUV with the
 * lambda solve) at the paper's operating point. Two tables:
 * 1. the default integrator (extrapolated semi-implicit, 0.1 s) and its
 *    first-order step, n = 10..1000: time per step, real-time factor, fitted
 *    exponent of the whole step's cost in n; then n = 1000 over 60 s against
 *    a fine-step RK4 reference from the same start (tension difference);
 * 2. RK4, order-n vs the dense oracle, n = 10..400, as before.
 * Not a test: numbers, no verdicts. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bench_clock.h"
#include "cablesim/system.h"

#define FT_M 0.3048
#define LBF_N 4.448222

typedef struct {
    double us_step, iters_per_step;
    int ok;
} result_t;

static double fit_exponent(const int *n, const result_t *r, int k);

static result_t run_with(int n, int dense, int integrator, double dt_s, double min_time_s)
{
    result_t r = {0};
    cs_system_model_t m;
    char err[256];
    cs_system_model_default(&m, n);
    m.dense_oracle = dense;
    m.integrator = integrator;
    m.dt_s = dt_s;
    cs_system_t *s = cs_system_new(&m, err, sizeof err);
    if (!s || cs_system_init_continuum(s, 1600 * FT_M, 6 * FT_M, 50.0, 70 * LBF_N, err, sizeof err) != 0) {
        fprintf(stderr, "n=%d: %s\n", n, err);
        cs_system_free(s);
        return r;
    }
    for (int i = 0; i < (dense ? 2 : 20); i++)
        if (cs_system_step(s, err, sizeof err) != 0) {
            fprintf(stderr, "n=%d warm-up: %s\n", n, err);
            cs_system_free(s);
            return r;
        }
    long steps = 0, iters = 0;
    double t0 = now_s(), t;
    do {
        for (int i = 0; i < (dense ? 1 : 10); i++) {
            if (cs_system_step(s, err, sizeof err) != 0) {
                fprintf(stderr, "n=%d: %s\n", n, err);
                cs_system_free(s);
                return r;
            }
            cs_system_obs_t o;
            cs_system_observe(s, &o);
            iters += o.lambda_iterations;
        }
        steps += dense ? 1 : 10;
        t = now_s() - t0;
    } while (t < min_time_s);
    r.us_step = 1e6 * t / steps;
    r.iters_per_step = (double)iters / steps;
    r.ok = 1;
    cs_system_free(s);
    return r;
}

static result_t run(int n, int dense, double min_time_s)
{
    /* The step's cost does not depend on dt; a small one keeps fine
     * discretizations inside the explicit step's stability limit. */
    return run_with(n, dense, CS_INTEGRATOR_RK4, 0.005, min_time_s);
}

/* n = 1000 at 1600 ft from the continuum shape, 60 s of a deployment's start
 * (the winch paying out at 0.3 m/s, the vehicle 0.3 m/s faster than the
 * ship): the default integrator against RK4 at a fine step from the same
 * start. Prints CPU time, real-time factor and the tension difference. */
static void long_cable(double rk4_dt_s)
{
    const int n = 1000;
    const double t_end = 60.0;
    char err[256];
    cs_system_model_t m;
    cs_system_model_default(&m, n);
    cs_system_t *start = cs_system_new(&m, err, sizeof err);
    if (!start ||
        cs_system_init_continuum(start, 1600 * FT_M, 6 * FT_M, 50.0, 70 * LBF_N, err, sizeof err) != 0) {
        fprintf(stderr, "n=1000: %s\n", err);
        cs_system_free(start);
        return;
    }
    const int ticks = (int)lround(t_end / 0.1);
    double *tension[2] = {calloc((size_t)ticks + 1, sizeof(double)),
                          calloc((size_t)ticks + 1, sizeof(double))};
    double cpu[2] = {0, 0};
    const int integ[2] = {CS_INTEGRATOR_RK4, m.integrator};
    const double dts[2] = {rk4_dt_s, m.dt_s};
    for (int k = 0; k < 2 && tension[0] && tension[1]; k++) {
        cs_system_model_t mk = m;
        mk.integrator = integ[k];
        mk.dt_s = dts[k];
        cs_system_t *s = cs_system_new(&mk, err, sizeof err);
        if (!s || cs_system_copy_state(s, start) != 0) {
            fprintf(stderr, "n=1000: %s\n", err);
            cs_system_free(s);
            goto done;
        }
        const cs_system_cmd_t cmd = {.ship_speed_cmd_mps = 6 * FT_M,
                                     .payout_rate_cmd_mps = 0.3,
                                     .vehicle_speed_cmd_mps = 6 * FT_M + 0.3,
                                     .vehicle_depth_cmd_m = 50.0};
        cs_system_set_cmd(s, &cmd);
        const long per_tick = lround(0.1 / dts[k]);
        const double t0 = now_s();
        for (int i = 0; i <= ticks; i++) {
            cs_system_obs_t o;
            cs_system_observe(s, &o);
            tension[k][i] = o.tension_n;
            for (long j = 0; i < ticks && j < per_tick; j++)
                if (cs_system_step(s, err, sizeof err) != 0) {
                    fprintf(stderr, "n=1000 %s: %s\n", cs_integrator_name(integ[k]), err);
                    cs_system_free(s);
                    goto done;
                }
        }
        cpu[k] = now_s() - t0;
        cs_system_free(s);
    }
    double rms = 0, mx = 0, moved = 0;
    for (int i = 0; i <= ticks; i++) {
        const double d = tension[1][i] - tension[0][i];
        rms += d * d;
        mx = fmax(mx, fabs(d) / tension[0][i]);
        moved = fmax(moved, fabs(tension[0][i] - tension[0][0]));
    }
    rms = sqrt(rms / (ticks + 1));
    printf("\nn = 1000 at 1600 ft, 60 s from the continuum shape, paying out at 0.3 m/s with the vehicle "
           "0.3 m/s faster than the ship (the tension moves up to %.1f N):\n",
           moved);
    printf("| integrator | dt | CPU s | RTF | tension RMS difference | max relative difference |\n");
    printf("|---|---:|---:|---:|---:|---:|\n");
    printf("| rk4 (reference) | %g s | %.1f | %.1f | | |\n", dts[0], cpu[0], t_end / cpu[0]);
    printf("| %s | %g s | %.2f | %.1f | %.3f N (%.3f %%) | %.3f %% |\n", cs_integrator_name(integ[1]), dts[1],
           cpu[1], t_end / cpu[1], rms, 100 * rms / tension[0][0], 100 * mx);
done:
    free(tension[0]);
    free(tension[1]);
    cs_system_free(start);
}

/* Time per step of the stiff-stable integrators at their step (0.1 s) for
 * n = 10..1000, real-time factor and the cost exponent of the whole step. */
static void implicit_table(double min_time)
{
    static const int ns[] = {10, 20, 50, 100, 200, 400, 1000};
    const int k = sizeof ns / sizeof ns[0];
    result_t x[sizeof ns / sizeof ns[0]], si[sizeof ns / sizeof ns[0]];
    printf(
        "Stiff-stable steps at dt = 0.1 s (one per control tick) at the operating point (1600 ft, 6 ft/s,\n"
        "70 lb): extrapolated (the default, 3 cable evaluations per step) and semi-implicit (1). CPU time\n"
        "of this process; real-time factor = 0.1 s / CPU time per step.\n\n");
    printf("| n | extrapolated us/step | RTF | lambda iterations/step | semi-implicit us/step | RTF |\n");
    printf("|---:|---:|---:|---:|---:|---:|\n");
    for (int i = 0; i < k; i++) {
        x[i] = run_with(ns[i], 0, CS_INTEGRATOR_EXTRAPOLATED, 0.1, min_time);
        si[i] = run_with(ns[i], 0, CS_INTEGRATOR_SEMI_IMPLICIT, 0.1, min_time);
        if (!x[i].ok || !si[i].ok) {
            printf("| %d | failed | | | | |\n", ns[i]);
            continue;
        }
        printf("| %d | %.1f | %.0f | %.2f | %.1f | %.0f |\n", ns[i], x[i].us_step, 0.1e6 / x[i].us_step,
               x[i].iters_per_step, si[i].us_step, 0.1e6 / si[i].us_step);
        fflush(stdout);
    }
    printf("\nFitted exponent of the whole step's time vs n over n = 50..1000: extrapolated %.3f, "
           "semi-implicit %.3f (n = 10..1000: %.3f, %.3f)\n",
           fit_exponent(ns + 2, x + 2, k - 2), fit_exponent(ns + 2, si + 2, k - 2), fit_exponent(ns, x, k),
           fit_exponent(ns, si, k));
}

/* The same two steps from the same start, order-n and dense: max relative
 * difference of the vehicle's force lambda and of the node positions (per
 * scope). Shows how the two solutions part as n (and the conditioning of the
 * dense mass matrix) grows. < 0 on failure. */
static double compare(int n)
{
    cs_system_obs_t o[2];
    double *nodes[2] = {NULL, NULL};
    char err[256];
    double out = -1;
    for (int dense = 0; dense < 2; dense++) {
        cs_system_model_t m;
        cs_system_model_default(&m, n);
        m.dense_oracle = dense;
        m.integrator = CS_INTEGRATOR_RK4;
        m.dt_s = 0.005;
        cs_system_t *s = cs_system_new(&m, err, sizeof err);
        if (!s ||
            cs_system_init_continuum(s, 1600 * FT_M, 6 * FT_M, 50.0, 70 * LBF_N, err, sizeof err) != 0 ||
            cs_system_step(s, err, sizeof err) != 0 || cs_system_step(s, err, sizeof err) != 0) {
            fprintf(stderr, "compare n=%d: %s\n", n, err);
            cs_system_free(s);
            goto done;
        }
        cs_system_observe(s, &o[dense]);
        nodes[dense] = malloc(3 * sizeof(double) * (size_t)o[dense].n_nodes);
        if (!nodes[dense]) {
            cs_system_free(s);
            goto done;
        }
        memcpy(nodes[dense], o[dense].node_pos_m, 3 * sizeof(double) * (size_t)o[dense].n_nodes);
        cs_system_free(s);
    }
    double dl = 0, l = 0, dp = 0;
    for (int i = 0; i < 3; i++) {
        dl += pow(o[0].lambda_n[i] - o[1].lambda_n[i], 2);
        l += pow(o[1].lambda_n[i], 2);
    }
    for (int i = 0; i < 3 * o[0].n_nodes; i++)
        dp = fmax(dp, fabs(nodes[0][i] - nodes[1][i]));
    out = fmax(sqrt(dl / l), dp / o[0].scope_m);
done:
    free(nodes[0]);
    free(nodes[1]);
    return out;
}

static double fit_exponent(const int *n, const result_t *r, int k)
{
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    int c = 0;
    for (int i = 0; i < k; i++) {
        if (!r[i].ok)
            continue;
        double x = log(n[i]), y = log(r[i].us_step);
        sx += x;
        sy += y;
        sxx += x * x;
        sxy += x * y;
        c++;
    }
    return c > 1 ? (c * sxy - sx * sy) / (c * sxx - sx * sx) : NAN;
}

int main(int argc, char **argv)
{
    if (argc > 1 && !strcmp(argv[1], "long")) {
        long_cable(argc > 2 ? atof(argv[2]) : 0.002);
        return 0;
    }
    double min_time = argc > 1 ? atof(argv[1]) : 0.5;
    static const int ns[] = {10, 20, 50, 100, 200, 400};
    const int k = sizeof ns / sizeof ns[0];
    result_t r[sizeof ns / sizeof ns[0]], d[sizeof ns / sizeof ns[0]];
    implicit_table(min_time);
    long_cable(argc > 2 ? atof(argv[2]) : 0.002);
    printf("\n");
    printf("System step at the operating point (1600 ft, 6 ft/s, 70 lb), RK4 = 4 evaluations per step,\n"
           "Newton lambda solve. order-n: the cable's recursion; dense: the same step with G, H and the\n"
           "hinge accelerations from the assembled mass matrix (Cholesky). Times are CPU time of this\n"
           "process (robust to other load on the machine); real-time factor = simulated time / CPU time\n"
           "on one core.\n\n");
    printf("| n | order-n us/step | us/evaluation | RTF at dt = 20 ms | RTF at dt = 10 ms | lambda "
           "iterations/step "
           "| dense us/step | dense / order-n | max rel. difference |\n");
    printf("|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    for (int i = 0; i < k; i++) {
        r[i] = run(ns[i], 0, min_time);
        d[i] = run(ns[i], 1, min_time);
        if (!r[i].ok) {
            printf("| %d | failed | | | | | | | |\n", ns[i]);
            continue;
        }
        printf("| %d | %.1f | %.2f | %.0f | %.0f | %.2f |", ns[i], r[i].us_step, r[i].us_step / 4.0,
               0.02e6 / r[i].us_step, 0.01e6 / r[i].us_step, r[i].iters_per_step);
        if (d[i].ok)
            printf(" %.0f | %.1f | %.1e |\n", d[i].us_step, d[i].us_step / r[i].us_step, compare(ns[i]));
        else
            printf(" failed | | |\n");
        fflush(stdout);
    }
    printf("\nFitted exponent of time per step vs n (n = 10..400): order-n %.3f, dense %.3f\n",
           fit_exponent(ns, r, k), fit_exponent(ns, d, k));
    /* the small sizes carry the O(1) cost of ship, winch, vehicle and solve */
    printf("Fitted exponent over n = 50..400: order-n %.3f, dense %.3f\n", fit_exponent(ns + 2, r + 2, k - 2),
           fit_exponent(ns + 2, d + 2, k - 2));
    printf("max rel. difference: order-n vs dense after the same two 5 ms steps from the same start, the\n"
           "larger of |d lambda| / |lambda| and max |d node| / scope.\n");
    return 0;
}
