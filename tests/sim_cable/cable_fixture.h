/* Shared set-up for the cable tests: a thin tow cable, random states, a
 * current profile and a fixed-step RK4 integrator of the free (or given-lambda)
 * cable. */
#ifndef TESTS_SIM_CABLE_FIXTURE_H
#define TESTS_SIM_CABLE_FIXTURE_H

#include <stdint.h>

#include "cablesim/cable.h"

typedef struct {
    cs_cable_model_t m;
    cs_cable_state_t s;
    cs_cable_env_t env;
    double q[2000], qd[2000];
    double eps[1000], epsd[1000]; /* strains and rates: read only by an elastic model */
    double rk_k[4][2][3000], rk_q[3000], rk_qd[3000], rk_y[3000], rk_yd[3000]; /* RK4 scratch */
} fx_t;

/* The product's default cable (cs_cable_model_default) made heavier, 8 mm and
 * 2200 kg/m^3 (why: cable_fixture.c), every force on. */
void fx_model_default(cs_cable_model_t *m, int n);
/* Binds s to fx's arrays, straight cable at q0 (rad) from the vertical, at rest. */
void fx_init(fx_t *f, int n, double scope_m);
/* fx_init on the heap (fx_t holds ~150 kB of arrays: too big for a test's
 * stack); exits the test program with a message when out of memory. Free
 * with free(). */
fx_t *fx_new(int n, double scope_m);

uint64_t fx_rand_u64(uint64_t *st);
double fx_uniform(uint64_t *st, double lo, double hi);
/* A random 3-D state: bends, rates, scope rate and acceleration, tow motion. */
void fx_randomize(fx_t *f, uint64_t *st);

/* Sheared current with a lateral component (planar = 0 drops it). */
typedef struct {
    int planar;
} fx_current_t;
void fx_current(void *ctx, const double pos_m[3], double t_s, double vel_mps[3]);

/* One RK4 step of q, qd (and an elastic model's strains), tip force lambda (constant over the step). Each
 * stage sees its own time, tow point and scope: env.t_s advances, the tow point and the scope move with their
 * (constant) accelerations env.tow_acc_mps2 and s.scope_acc_mps2, so a prescribed motion is integrated
 * consistently. */
void fx_rk4_step(fx_t *f, cs_cable_work_t *w, const double lambda_n[3], double dt_s);

double fx_rel_err(const double *a, const double *b, int len);

/* Makes f's model elastic (EA, c_a) and gives every rod a random strain:
 * kind 0 stretched (all taut), 1 slack (all compressed or going slack),
 * 2 mixed. */
void fx_elastic(fx_t *f, double ea_n, double damping_ns);
void fx_randomize_strain(fx_t *f, uint64_t *st, int kind);

#endif
