/* Ship, winch and UUV models and the lambda solve on synthetic G, H (no cable):
 * each against what the model is meant to do, not against earlier output. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "cablesim/sys_parts.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#define FT_M 0.3048
#define LBF_N 4.448222
/* The references of a vehicle on a straight track along +x, on it, in still
 * water (the speed and depth channels alone). */
#define REF(speed, depth) (&(cs_uuv_ref_t){.speed_cmd_mps = (speed), .depth_cmd_m = (depth)})

static cs_system_model_t model(void)
{
    cs_system_model_t m;
    cs_system_model_default(&m, 10);
    return m;
}

static void test_ship_first_order(void **st)
{
    (void)st;
    cs_system_model_t m = model();
    /* RK4 on the ship's lag: after one time constant 1 - 1/e of the step. */
    double v = 0.0, h = 0.01, tau = m.ship.speed_time_constant_s;
    int steps = (int)lround(tau / h);
    for (int i = 0; i < steps; i++) {
        double k1 = cs_ship_accel(&m.ship, v, 2.0), k2 = cs_ship_accel(&m.ship, v + 0.5 * h * k1, 2.0);
        double k3 = cs_ship_accel(&m.ship, v + 0.5 * h * k2, 2.0),
               k4 = cs_ship_accel(&m.ship, v + h * k3, 2.0);
        v += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    assert_true(fabs(v - 2.0 * (1.0 - exp(-1.0))) < 1e-6);
}

static void test_winch_limits(void **st)
{
    (void)st;
    cs_system_model_t m = model();
    const cs_winch_model_t *w = &m.winch;
    /* A huge command: full acceleration, then the rate limit, never beyond. */
    assert_true(fabs(cs_winch_accel(w, 0.0, 100.0) - w->max_accel_mps2) < 1e-12);
    assert_true(fabs(cs_winch_accel(w, 0.0, -100.0) + w->max_accel_mps2) < 1e-12);
    double r = 0.0, h = 0.001, rmax = 0.0;
    for (int i = 0; i < 100000; i++) {
        double a = cs_winch_accel(w, r, 100.0);
        assert_true(fabs(a) <= w->max_accel_mps2 + 1e-12);
        r += h * a;
        rmax = fmax(rmax, r);
    }
    assert_true(rmax <= 2.5 * FT_M + 1e-9);
    assert_true(fabs(r - 2.5 * FT_M) < 1e-6);
    /* Small command: first-order lag (acceleration below its limit). */
    double a = cs_winch_accel(w, 0.1, 0.15);
    assert_true(fabs(a - 0.05 / w->time_constant_s) < 1e-12);
}

/* Integrates the vehicle alone under a constant cable force. */
static void run_uuv(const cs_uuv_model_t *u, cs_uuv_state_t *s, double speed_cmd, double depth_cmd,
                    const double lambda[3], double t_end, double *max_speed)
{
    const double h = 0.01;
    for (int i = 0; i < (int)lround(t_end / h); i++) {
        cs_uuv_state_t y[4];
        cs_uuv_out_t o[4];
        y[0] = *s;
        double c[4] = {0, 0.5, 0.5, 1.0};
        for (int k = 0; k < 4; k++) {
            if (k > 0) {
                y[k] = *s;
                for (int j = 0; j < 3; j++) {
                    y[k].pos_m[j] = s->pos_m[j] + c[k] * h * (k == 1 ? s->vel_mps[j] : y[k - 1].vel_mps[j]);
                    y[k].vel_mps[j] = s->vel_mps[j] + c[k] * h * o[k - 1].acc_mps2[j];
                }
                y[k].speed_int_m = s->speed_int_m + c[k] * h * o[k - 1].speed_int_rate;
                y[k].depth_int_ms = s->depth_int_ms + c[k] * h * o[k - 1].depth_int_rate;
            }
            cs_uuv_eval(u, &y[k], REF(speed_cmd, depth_cmd), lambda, &o[k]);
        }
        for (int j = 0; j < 3; j++) {
            s->pos_m[j] +=
                h / 6 * (y[0].vel_mps[j] + 2 * y[1].vel_mps[j] + 2 * y[2].vel_mps[j] + y[3].vel_mps[j]);
            s->vel_mps[j] +=
                h / 6 * (o[0].acc_mps2[j] + 2 * o[1].acc_mps2[j] + 2 * o[2].acc_mps2[j] + o[3].acc_mps2[j]);
        }
        s->speed_int_m +=
            h / 6 *
            (o[0].speed_int_rate + 2 * o[1].speed_int_rate + 2 * o[2].speed_int_rate + o[3].speed_int_rate);
        s->depth_int_ms +=
            h / 6 *
            (o[0].depth_int_rate + 2 * o[1].depth_int_rate + 2 * o[2].depth_int_rate + o[3].depth_int_rate);
        if (max_speed)
            *max_speed = fmax(*max_speed, s->vel_mps[0]);
    }
}

static void test_uuv_top_speed_calibration(void **st)
{
    (void)st;
    cs_system_model_t m = model();
    /* 70 lb pulling back along the track (lambda is the vehicle's force on the
     * cable, so it points forward), speed command out of reach. */
    double lambda[3] = {70.0 * LBF_N, 0.0, 0.0};
    cs_uuv_state_t s = {.pos_m = {0, 0, -50}, .vel_mps = {1.8, 0, 0}};
    run_uuv(&m.uuv, &s, 4.0, 50.0, lambda, 120.0, NULL);
    assert_true(fabs(s.vel_mps[0] - 7.5 * FT_M) < 2e-3);
    cs_uuv_out_t o;
    cs_uuv_eval(&m.uuv, &s, REF(4.0, 50.0), lambda, &o);
    assert_true(o.thrust_saturated);
    assert_true(fabs(cs_uuv_top_speed(&m.uuv, 70.0 * LBF_N) - 7.5 * FT_M) < 1e-9);

    /* Anti-reset windup: after two minutes saturated, a command back to 6 ft/s
     * is followed without a large undershoot, and settles. */
    double vmax = 0.0;
    cs_uuv_state_t s2 = s;
    run_uuv(&m.uuv, &s2, 6.0 * FT_M, 50.0, lambda, 60.0, &vmax);
    assert_true(fabs(s2.vel_mps[0] - 6.0 * FT_M) < 1e-3);
    assert_true(vmax <= s.vel_mps[0] + 1e-9);
    /* Without back-calculation (a very slow tracking time) the integrator has
     * wound up and the vehicle stays at full thrust far longer. */
    cs_uuv_model_t slow = m.uuv;
    slow.antiwindup_time_s = 1e6;
    cs_uuv_state_t s3 = {.pos_m = {0, 0, -50}, .vel_mps = {1.8, 0, 0}};
    run_uuv(&slow, &s3, 4.0, 50.0, lambda, 120.0, NULL);
    cs_uuv_state_t s4 = s;
    run_uuv(&m.uuv, &s4, 6.0 * FT_M, 50.0, lambda, 5.0, NULL);
    run_uuv(&slow, &s3, 6.0 * FT_M, 50.0, lambda, 5.0, NULL);
    assert_true(s3.vel_mps[0] > s4.vel_mps[0] + 0.05);
}

static void test_uuv_depth_hold(void **st)
{
    (void)st;
    cs_system_model_t m = model();
    /* The cable pulls up and back; the depth loop holds 50 m. */
    double lambda[3] = {300.0, 0.0, -20.0};
    cs_uuv_state_t s = {.pos_m = {0, 0, -45}, .vel_mps = {6 * FT_M, 0, 0}};
    s.speed_int_m = 400.0 / m.uuv.speed_ki;
    run_uuv(&m.uuv, &s, 6 * FT_M, 50.0, lambda, 400.0, NULL);
    assert_true(fabs(s.pos_m[2] + 50.0) < 1e-3);
    assert_true(fabs(s.vel_mps[0] - 6 * FT_M) < 1e-4);
}

static void test_uuv_jacobian(void **st)
{
    (void)st;
    cs_system_model_t m = model();
    cs_uuv_state_t s = {.pos_m = {0, 0, -50}, .vel_mps = {1.8, 0.1, 0.05}, .speed_int_m = 2.0};
    const double ls[2][3] = {{100.0, 5.0, -10.0}, {2000.0, -5.0, 900.0}}; /* unsaturated, saturated */
    for (int c = 0; c < 2; c++) {
        cs_uuv_out_t o0, o1;
        cs_uuv_eval(&m.uuv, &s, REF(1.9, 50.0), ls[c], &o0);
        for (int j = 0; j < 3; j++) {
            double l1[3] = {ls[c][0], ls[c][1], ls[c][2]};
            l1[j] += 1e-3;
            cs_uuv_eval(&m.uuv, &s, REF(1.9, 50.0), l1, &o1);
            double fd = (o1.acc_mps2[j] - o0.acc_mps2[j]) / 1e-3;
            assert_true(fabs(fd - o0.dacc_dlambda[4 * j]) < 1e-9);
        }
        assert_int_equal(o0.thrust_saturated, c);
    }
}

/* The implicit step's vehicle (h = 0.1 s) across both limiters: at every
 * lambda it solves m a = clamp(u0 - g h a) - drag(v) - d h a - lambda (u0 the
 * loop's demand at the start, g its velocity gain, d the drag's slope), its
 * acceleration has no jump across the limit (a step of 0.01 N in lambda moves
 * it by at most the steeper branch's slope: deciding the branch from u0, as
 * the step did, jumped by ~7e-3 m/s^2 there), and dacc_dlambda is the slope of
 * the branch it is on. */
static void test_uuv_implicit_continuous(void **st)
{
    (void)st;
    cs_system_model_t m = model();
    const cs_uuv_model_t *u = &m.uuv;
    const double h = 0.1, mass = u->mass_kg + u->added_mass_kg, ff = u->tension_feedforward;
    cs_uuv_state_t s = {.pos_m = {0, 0, -49}, .vel_mps = {1.8, 0.1, 0.3}, .speed_int_m = 2.0};
    const double cmd_v = 1.9, cmd_d = 50.0;
    for (int j = 0; j < 3; j += 2) {
        const double g = j == 0 ? u->speed_kp : u->depth_kd;
        const double cd = j == 0 ? u->drag_coeff_n_per_mps2 : u->vertical_drag_coeff_n_per_mps2;
        const double hi = j == 0 ? u->max_thrust_n : u->max_vertical_force_n;
        const double lo = j == 0 ? -u->max_reverse_thrust_n : -u->max_vertical_force_n;
        const double *v = s.vel_mps;
        const double d = 2.0 * cd * fabs(v[j]), slope_max = 1.0 / (mass + d * h);
        int seen[2] = {0, 0};
        double a_prev = NAN, l_prev = NAN;
        for (double lj = -4000.0; lj <= 4000.0; lj += 0.01) {
            double l[3] = {300.0, 0.0, -20.0};
            l[j] = lj;
            cs_uuv_out_t o;
            cs_uuv_eval_implicit(u, &s, REF(cmd_v, cmd_d), l, h, &o);
            const double a = o.acc_mps2[j], f = j == 0 ? o.thrust_n : o.vertical_force_n;
            const int sat = j == 0 ? o.thrust_saturated : o.vertical_saturated;
            const double u0 = j == 0 ? u->speed_kp * (cmd_v - v[0]) + u->speed_ki * s.speed_int_m + ff * l[0]
                                     : u->depth_kp * (-cmd_d - s.pos_m[2]) - u->depth_kd * v[2] +
                                           u->depth_ki * s.depth_int_ms + ff * l[2];
            const double u1 = u0 - g * h * a, want = u1 > hi ? hi : (u1 < lo ? lo : u1);
            assert_true(fabs(f - want) <= 1e-9 * (1.0 + fabs(want)));
            assert_true(fabs(mass * a - (f - cd * v[j] * fabs(v[j]) - d * h * a - l[j])) <=
                        1e-9 * (1.0 + fabs(f)));
            seen[sat] = 1;
            if (isfinite(a_prev))
                assert_true(fabs(a - a_prev) <= slope_max * (lj - l_prev) * (1.0 + 1e-6) + 1e-12);
            const double slope = -(1.0 - (sat ? 0.0 : ff)) / (mass + ((sat ? 0.0 : g) + d) * h);
            assert_true(fabs(o.dacc_dlambda[4 * j] - slope) <= 1e-15);
            a_prev = a;
            l_prev = lj;
        }
        assert_true(seen[0] && seen[1]); /* both branches crossed */
    }
    /* h = 0: the explicit vehicle, unchanged */
    cs_uuv_out_t o0, o1;
    memset(&o0, 0, sizeof o0); /* the padding too */
    memset(&o1, 0, sizeof o1);
    const double l[3] = {300.0, 5.0, -20.0};
    cs_uuv_eval(u, &s, REF(cmd_v, cmd_d), l, &o0);
    cs_uuv_eval_implicit(u, &s, REF(cmd_v, cmd_d), l, 0.0, &o1);
    assert_memory_equal(&o0, &o1, sizeof o0);
}

/* ---- lambda solve on synthetic G, H --------------------------------------- */

typedef struct {
    const cs_uuv_model_t *u;
    cs_uuv_state_t s;
    double speed_cmd, depth_cmd;
} veh_t;

static void veh_acc(void *ctx, const double l[3], double a[3], double da[9])
{
    veh_t *v = ctx;
    cs_uuv_out_t o;
    cs_uuv_eval(v->u, &v->s, REF(v->speed_cmd, v->depth_cmd), l, &o);
    memcpy(a, o.acc_mps2, 3 * sizeof(double));
    memcpy(da, o.dacc_dlambda, 9 * sizeof(double));
}

/* H = R diag(h) R^T with R a rotation about y by angle th (in the x-z plane
 * the cable's axis is at th below the horizontal) and a small tilt about z. */
static void make_h(double H[9], const double h[3], double th)
{
    double c = cos(th), s = sin(th), c2 = cos(0.3), s2 = sin(0.3);
    double Ry[9] = {c, 0, s, 0, 1, 0, -s, 0, c}, Rz[9] = {c2, -s2, 0, s2, c2, 0, 0, 0, 1}, R[9];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            R[3 * i + j] = 0;
            for (int k = 0; k < 3; k++)
                R[3 * i + j] += Rz[3 * i + k] * Ry[3 * k + j];
        }
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            H[3 * i + j] = 0;
            for (int k = 0; k < 3; k++)
                H[3 * i + j] += R[3 * i + k] * h[k] * R[3 * j + k];
        }
}

/* Force-equivalent residual |J^-1 F| at lambda, computed here with Cramer's
 * rule (independent of the solver's elimination). */
static double force_residual(const double G[3], const double H[9], const double kt[3], veh_t *v,
                             const double l[3])
{
    double a[3], da[9], F[3], J[9];
    veh_acc(v, l, a, da);
    for (int i = 0; i < 3; i++)
        F[i] = G[i] + H[3 * i] * l[0] + H[3 * i + 1] * l[1] + H[3 * i + 2] * l[2] - a[i] + kt[i];
    for (int i = 0; i < 9; i++)
        J[i] = H[i] - da[i];
    double det = J[0] * (J[4] * J[8] - J[5] * J[7]) - J[1] * (J[3] * J[8] - J[5] * J[6]) +
                 J[2] * (J[3] * J[7] - J[4] * J[6]);
    double x[3];
    for (int c = 0; c < 3; c++) {
        double M[9];
        memcpy(M, J, sizeof M);
        for (int r = 0; r < 3; r++)
            M[3 * r + c] = F[r];
        x[c] = (M[0] * (M[4] * M[8] - M[5] * M[7]) - M[1] * (M[3] * M[8] - M[5] * M[6]) +
                M[2] * (M[3] * M[7] - M[4] * M[6])) /
               det;
    }
    return sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
}

static void solve_case(const double hdiag[3], double th, double speed_int, int expect_eq33_ok, int expect_sat)
{
    cs_system_model_t m = model();
    veh_t v = {.u = &m.uuv,
               .s = {.pos_m = {480, 0, -50}, .vel_mps = {1.83, 0, 0.01}, .speed_int_m = speed_int},
               .speed_cmd = 2.0,
               .depth_cmd = 50.0};
    double H[9], G[3] = {-0.02, 0.001, 0.01}, kt[3] = {0.003, -0.001, 0.002};
    make_h(H, hdiag, th);
    /* Choose G so that the tension is about 300 N along the cable axis:
     * G = a(l*) - H l* - kt for a chosen l*. */
    double ls[3] = {300 * cos(th), 0.0, -300 * sin(th)}, a[3], da[9];
    veh_acc(&v, ls, a, da);
    for (int i = 0; i < 3; i++)
        G[i] = a[i] - (H[3 * i] * ls[0] + H[3 * i + 1] * ls[1] + H[3 * i + 2] * ls[2]) - kt[i];
    cs_uuv_out_t o;
    cs_uuv_eval(&m.uuv, &v.s, REF(v.speed_cmd, v.depth_cmd), ls, &o);
    assert_int_equal(o.thrust_saturated, expect_sat);

    cs_lambda_result_t r;
    double l[3] = {0, 0, 0};
    assert_int_equal(cs_lambda_solve(&m.constraint, G, H, kt, veh_acc, &v, l, &r), 0);
    assert_true(r.converged);
    assert_true(r.iterations >= 1 && r.iterations < 20);
    assert_true(force_residual(G, H, kt, &v, l) < 1e-6);
    for (int i = 0; i < 3; i++)
        assert_true(fabs(l[i] - ls[i]) < 1e-5);

    cs_constraint_model_t c33 = m.constraint;
    c33.solver = CS_LAMBDA_EQ33;
    c33.max_iter = 200;
    double l33[3] = {0, 0, 0};
    int rc = cs_lambda_solve(&c33, G, H, kt, veh_acc, &v, l33, &r);
    if (expect_eq33_ok) {
        assert_int_equal(rc, 0);
        for (int i = 0; i < 3; i++)
            assert_true(fabs(l33[i] - ls[i]) < 1e-5);
    } else {
        assert_int_equal(rc, -1);
        assert_false(r.converged);
        assert_non_null(r.why);
    }
}

static void test_lambda_compliant_cable(void **st)
{
    (void)st;
    /* A slack cable: the tip is lighter than the vehicle in every direction
     * (effective masses 10..20 kg vs 360 kg): both methods converge. */
    const double h[3] = {0.05, 0.1, 0.08};
    solve_case(h, 0.3, 0.5, 1, 0);
    solve_case(h, 0.3, 30.0, 1, 1);
}

static void test_lambda_taut_cable(void **st)
{
    (void)st;
    /* A taut, nearly straight cable: along its axis the tip's effective mass
     * is 1e6 kg. Eq. 33 inverts H alone and diverges; Newton does not, with
     * the vehicle's thrust free or saturated. */
    const double h[3] = {1e-6, 0.5, 0.4};
    solve_case(h, 0.05, 0.5, 0, 0);
    solve_case(h, 0.05, 30.0, 0, 1);
    solve_case(h, 0.0, 0.5, 0, 0);
}

static void test_lambda_across_the_limiter(void **st)
{
    (void)st;
    /* Warm start far on the other side of the thrust limiter: the Jacobian
     * changes on the way; Newton still lands within tolerance. */
    cs_system_model_t m = model();
    veh_t v = {.u = &m.uuv, .s = {.vel_mps = {1.83, 0, 0}, .speed_int_m = 3.5}, .speed_cmd = 1.83};
    double H[9], h[3] = {1e-4, 0.3, 0.3}, kt[3] = {0, 0, 0};
    make_h(H, h, 0.1);
    for (int k = 0; k < 20; k++) {
        double target = 50.0 + 60.0 * k; /* tension 50..1190 N: both sides of saturation */
        double ls[3] = {target * cos(0.1), 0, -target * sin(0.1)}, a[3], da[9], G[3];
        veh_acc(&v, ls, a, da);
        for (int i = 0; i < 3; i++)
            G[i] = a[i] - (H[3 * i] * ls[0] + H[3 * i + 1] * ls[1] + H[3 * i + 2] * ls[2]);
        double l[3] = {1500.0 - target, 0, 0};
        cs_lambda_result_t r;
        assert_int_equal(cs_lambda_solve(&m.constraint, G, H, kt, veh_acc, &v, l, &r), 0);
        assert_true(force_residual(G, H, kt, &v, l) < 1e-6);
    }
}

static void rigid(void *ctx, const double l[3], double a[3], double da[3])
{
    (void)ctx;
    (void)l;
    a[0] = a[1] = a[2] = 0.0;
    da[0] = da[1] = da[2] = 0.0;
}

static void test_lambda_reports_failure(void **st)
{
    (void)st;
    cs_system_model_t m = model();
    cs_lambda_result_t r;
    /* A rigid holder on a straight cable: J = H singular. */
    double H[9] = {0, 0, 0, 0, 1, 0, 0, 0, 1}, G[3] = {1, 0, 0}, kt[3] = {0, 0, 0}, l[3] = {0, 0, 0};
    assert_int_equal(cs_lambda_solve(&m.constraint, G, H, kt, rigid, NULL, l, &r), -1);
    assert_false(r.converged);
    assert_string_equal(r.why, "singular");
    /* Too few iterations allowed for a solve that needs several. */
    veh_t v = {.u = &m.uuv, .s = {.vel_mps = {1.83, 0, 0}, .speed_int_m = 3.5}, .speed_cmd = 1.83};
    double H2[9], h[3] = {1e-4, 0.3, 0.3};
    make_h(H2, h, 0.1);
    v.s.speed_int_m = 0.5;
    /* A solve that crosses the thrust limiter needs k >= 2 iterations; with
     * k - 1 allowed it must say so. */
    double ls[3] = {1000.0 * cos(0.1), 0, -1000.0 * sin(0.1)}, a[3], da[9], G2[3];
    veh_acc(&v, ls, a, da);
    for (int i = 0; i < 3; i++)
        G2[i] = a[i] - (H2[3 * i] * ls[0] + H2[3 * i + 1] * ls[1] + H2[3 * i + 2] * ls[2]);
    double l2[3] = {100.0, 0, 0};
    assert_int_equal(cs_lambda_solve(&m.constraint, G2, H2, kt, veh_acc, &v, l2, &r), 0);
    int k = r.iterations;
    assert_true(k >= 2);
    cs_constraint_model_t c = m.constraint;
    c.max_iter = k - 1;
    l2[0] = 100.0;
    l2[1] = l2[2] = 0.0;
    int rc = cs_lambda_solve(&c, G2, H2, kt, veh_acc, &v, l2, &r);
    assert_int_equal(rc, -1);
    assert_string_equal(r.why, "max_iter");
    assert_true(r.residual_n > c.tol_n);
    /* Non-finite input. */
    double G3[3] = {NAN, 0, 0}, l3[3] = {0, 0, 0};
    assert_int_equal(cs_lambda_solve(&m.constraint, G3, H2, kt, veh_acc, &v, l3, &r), -1);
}

/* ---- continuum steady shape ------------------------------------------------ */

static void test_steady_shape_catenary(void **st)
{
    (void)st;
    /* With no drag the steady shape is a catenary: from the vehicle end with
     * horizontal tension Hh = T0 cos psi and vertical V0 = T0 sin psi,
     * z(s) = Hh/w (sqrt(1 + ((V0 + w s)/Hh)^2) - sqrt(1 + (V0/Hh)^2)),
     * x(s) = -Hh/w (asinh((V0 + w s)/Hh) - asinh(V0/Hh)). */
    cs_system_model_t m = model();
    m.cable.axial_friction_coeff = 0.0;
    m.cable.normal_drag_coeff = 0.0;
    m.cable.cable_density_kgpm3 = 2500.0;
    const double S = 300.0, T0 = 400.0, below = 60.0;
    const double w = (2500.0 - 1025.0) * 9.81 * M_PI * 0.004 * 0.004 / 4.0;
    double nodes[3 * 31], standoff;
    assert_int_equal(cs_steady_tow_shape(&m.cable, S, -1.8, T0, below, 30, nodes, &standoff, NULL), 0);
    /* Analytic tip angle by bisection on z(S) = below. */
    double lo = -1.5, hi = 1.5;
    for (int i = 0; i < 200; i++) {
        double psi = 0.5 * (lo + hi), Hh = T0 * cos(psi), V0 = T0 * sin(psi);
        double z = Hh / w * (sqrt(1 + pow((V0 + w * S) / Hh, 2)) - sqrt(1 + pow(V0 / Hh, 2)));
        if (z < below)
            lo = psi;
        else
            hi = psi;
    }
    double psi = 0.5 * (lo + hi), Hh = T0 * cos(psi), V0 = T0 * sin(psi);
    double xS = -Hh / w * (asinh((V0 + w * S) / Hh) - asinh(V0 / Hh));
    assert_true(fabs(standoff + xS) < 1e-6 * S);
    /* Every node, relative to the tow point (node 0). */
    for (int k = 0; k <= 30; k++) {
        double s = S - k * S / 30.0;
        double x = -Hh / w * (asinh((V0 + w * s) / Hh) - asinh(V0 / Hh));
        double z = Hh / w * (sqrt(1 + pow((V0 + w * s) / Hh, 2)) - sqrt(1 + pow(V0 / Hh, 2)));
        assert_true(fabs(nodes[3 * k] - (x - xS)) < 1e-6 * S);
        assert_true(fabs(nodes[3 * k + 2] - (z - below)) < 1e-6 * S);
    }
}

static void test_steady_shape_operating_point(void **st)
{
    (void)st;
    /* The paper's operating point with the default cable: a solution exists,
     * the vehicle leads the ship, and the tension drops toward the ship only
     * by the axial friction (bounded by 1/2 rho pi D C_f U^2 S). */
    cs_system_model_t m = model();
    double nodes[3 * 51], standoff;
    const double S = 1600 * FT_M, U = 6 * FT_M;
    assert_int_equal(cs_steady_tow_shape(&m.cable, S, -U, 70 * LBF_N, 50.0, 50, nodes, &standoff, NULL), 0);
    assert_true(standoff > 0.9 * S && standoff < S);
    assert_true(fabs(nodes[3 * 50 + 2] + 50.0) < 1e-6);
    assert_true(fabs(nodes[3 * 50] - standoff) < 1e-9);
    /* Unreachable: a vehicle below the whole scope. */
    assert_int_equal(cs_steady_tow_shape(&m.cable, S, -U, 70 * LBF_N, S + 10.0, 50, nodes, &standoff, NULL),
                     -1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_ship_first_order),
        cmocka_unit_test(test_winch_limits),
        cmocka_unit_test(test_uuv_top_speed_calibration),
        cmocka_unit_test(test_uuv_depth_hold),
        cmocka_unit_test(test_uuv_jacobian),
        cmocka_unit_test(test_uuv_implicit_continuous),
        cmocka_unit_test(test_lambda_compliant_cable),
        cmocka_unit_test(test_lambda_taut_cable),
        cmocka_unit_test(test_lambda_across_the_limiter),
        cmocka_unit_test(test_lambda_reports_failure),
        cmocka_unit_test(test_steady_shape_catenary),
        cmocka_unit_test(test_steady_shape_operating_point),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
