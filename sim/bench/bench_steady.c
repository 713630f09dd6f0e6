/* Benchmark of the steady start (cs_system_init_steady: the continuum solve,
 * the same shooting on the model's rods, the relaxation through the model's
 * step) at the paper's operating point and at 150 m depth, n = 1..1000, and of
 * one continuum solve (cs_steady_solve). CPU time per call (other load on
 * the machine inflates it only through the caches), best of a few
 * repetitions; prints a Markdown table. Not a test: numbers, no verdicts. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bench_clock.h"
#include "cablesim/sys_parts.h"

#define FT_M 0.3048
#define LBF_N 4.448222

static void start_row(int n, double dt, double depth)
{
    cs_system_model_t m;
    char err[512] = "";
    cs_system_model_default(&m, n);
    m.dt_s = dt;
    cs_system_t *s = cs_system_new(&m, err, sizeof err);
    double best = INFINITY;
    int ok = s != NULL;
    for (int rep = 0; ok && rep < (n >= 200 ? 2 : 5); rep++) {
        double t0 = now_s();
        ok = cs_system_init_steady(s, 1600 * FT_M, 6 * FT_M, depth, 70 * LBF_N, err, sizeof err) == 0;
        double t = now_s() - t0;
        best = t < best ? t : best;
    }
    cs_system_obs_t o;
    if (ok) {
        cs_system_observe(s, &o);
        printf("| %d | %.3g | %.0f | %.2f | %.3f | %.2f |\n", n, dt, depth, 1e3 * best, o.tension_n,
               o.uuv_pos_m[0] - o.ship_pos_m[0] - m.ship.tow_point_m[0]);
    } else {
        printf("| %d | %.3g | %.0f | failed: %s | | |\n", n, dt, depth, err);
    }
    cs_system_free(s);
}

int main(void)
{
    cs_system_model_t m;
    cs_system_model_default(&m, 50);
    cs_steady_req_t rq = {
        .ship_speed_mps = 6 * FT_M, .depth_m = 50, .scope_m = 1600 * FT_M, .tension_n = 70 * LBF_N};
    cs_steady_result_t r;
    double t0 = now_s();
    const int reps = 50;
    for (int i = 0; i < reps; i++)
        cs_steady_solve(&m, &rq, &r);
    printf("cs_steady_solve (continuum, 1600 ft, 6 ft/s, 70 lb, 50 m): %.2f ms per solve\n\n",
           1e3 * (now_s() - t0) / reps);
    printf("| n | dt s | depth m | start ms | tension N | stand-off m |\n|---:|---:|---:|---:|---:|---:|\n");
    const int ns[] = {1, 2, 3, 5, 10, 50, 200, 1000};
    for (int i = 0; i < 8; i++)
        start_row(ns[i], 0.1, 50.0);
    start_row(50, 0.1, 150.0);
    start_row(1000, 0.1, 150.0);
    return 0;
}
