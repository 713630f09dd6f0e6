/* The whole system against physics: a hanging cable (analytic catenary), a
 * cable streaming in a current (critical angle), the paper's operating point
 * as a steady state, the lambda solve on a real taut cable, the planar case
 * and the order of the time integration. Small n and short runs: seconds. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "cablesim/sys_parts.h"
#include "cablesim/system.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif
#define FT_M 0.3048
#define LBF_N 4.448222

static char err[256];

static cs_system_t *make(const cs_system_model_t *m)
{
    cs_system_t *s = cs_system_new(m, err, sizeof err);
    if (!s)
        fprintf(stderr, "cs_system_new: %s\n", err);
    assert_non_null(s);
    return s;
}

static double wet_weight(const cs_cable_model_t *c)
{
    return (c->cable_density_kgpm3 - c->water_density_kgpm3) * c->gravity_mps2 * M_PI * c->diameter_m *
           c->diameter_m / 4.0;
}

/* The integrators at their steps: RK4 at the 20 ms its stability needs, the
 * semi-implicit step and its extrapolation (the default) at one control tick. */
#define N_INTEGRATORS 3
static const struct {
    int integrator;
    double dt_s;
} INTEGRATORS[N_INTEGRATORS] = {
    {CS_INTEGRATOR_RK4, 0.02}, {CS_INTEGRATOR_SEMI_IMPLICIT, 0.1}, {CS_INTEGRATOR_EXTRAPOLATED, 0.1}};

static void use_integrator(cs_system_model_t *m, int k)
{
    m->integrator = INTEGRATORS[k].integrator;
    m->dt_s = INTEGRATORS[k].dt_s;
    printf("-- %s, dt %g s\n", cs_integrator_name(m->integrator), m->dt_s);
}

/* A steel test wire: heavy enough that still water settles it quickly. */
static void steel(cs_system_model_t *m)
{
    m->cable.cable_density_kgpm3 = 7800.0;
    m->cable.hinge_stiffness_nm_per_rad = 0.0;
    m->ship.tow_point_m[0] = m->ship.tow_point_m[1] = m->ship.tow_point_m[2] = 0.0;
}

/* Rod directions along a planar arc: angle below the horizontal from th0 at
 * the ship to th1 at the tip, heading +x (sx = 1) or -x (sx = -1). */
static double *arc(int n, double th0, double th1, double sx)
{
    double *d = malloc(3 * (size_t)n * sizeof(double));
    assert_non_null(d);
    for (int j = 0; j < n; j++) {
        double th = th0 + (th1 - th0) * (j + 0.5) / n;
        d[3 * j] = sx * cos(th);
        d[3 * j + 1] = 0.0;
        d[3 * j + 2] = -sin(th);
    }
    return d;
}

static void run_catenary(int k)
{
    const int n = 20;
    const double S = 100.0, X = 80.0;
    cs_system_model_t m;
    cs_system_model_default(&m, n);
    use_integrator(&m, k);
    steel(&m);
    m.constraint.tip_mode = CS_TIP_HELD;
    cs_system_t *s = make(&m);
    /* Start from a V with the tip at (X, 0, 0): both ends level. */
    double *dir = malloc(3 * n * sizeof(double)), c = X / S, sn = sqrt(1 - c * c);
    for (int j = 0; j < n; j++) {
        dir[3 * j] = c;
        dir[3 * j + 1] = 0.0;
        dir[3 * j + 2] = j < n / 2 ? -sn : sn;
    }
    assert_int_equal(cs_system_init_shape(s, S, 0.0, dir), 0);
    free(dir);
    int steps = cs_system_relax(s, 600.0, 1e-6, err, sizeof err);
    if (steps < 0)
        fprintf(stderr, "relax: %s\n", err);
    assert_true(steps > 0);
    cs_system_obs_t o;
    cs_system_observe(s, &o);

    /* Analytic catenary through (0,0) and (X,0) with length S:
     * S = 2 a sinh(X / 2a). */
    double lo = 1.0, hi = 1e4;
    for (int i = 0; i < 200; i++) {
        double a = 0.5 * (lo + hi);
        if (2 * a * sinh(X / (2 * a)) > S)
            lo = a;
        else
            hi = a;
    }
    double a = 0.5 * (lo + hi), w = wet_weight(&m.cable), maxerr = 0.0;
    for (int k = 0; k <= n; k++) {
        double sk = k * S / n - S / 2;
        double x = X / 2 + a * asinh(sk / a), z = sqrt(a * a + sk * sk) - sqrt(a * a + S * S / 4);
        double dx = o.node_pos_m[3 * k] - x, dz = o.node_pos_m[3 * k + 2] - z;
        maxerr = fmax(maxerr, hypot(dx, dz));
    }
    double T = w * sqrt(a * a + S * S / 4);
    /* The ship's end by the cable's static balance: F_ship + lambda + W = 0. */
    double Fs[3] = {-o.lambda_n[0], -o.lambda_n[1], -o.lambda_n[2] + w * S};
    double Ts = sqrt(Fs[0] * Fs[0] + Fs[1] * Fs[1] + Fs[2] * Fs[2]);
    printf("catenary n=%d: shape error %.4f m (%.3f %% of span), tip tension %.4f N, ship %.4f N, analytic "
           "%.4f N, %d steps\n",
           n, maxerr, 100 * maxerr / X, o.tension_n, Ts, T, steps);
    assert_true(maxerr < 0.005 * X);
    assert_true(fabs(o.tension_n - T) < 0.01 * T);
    assert_true(fabs(Ts - T) < 0.01 * T);
    /* and the cable's own force at the tow point */
    assert_true(fabs(o.tow_tension_n - T) < 0.01 * T);
    assert_true(o.constraint_error_m < 1e-6);
    cs_system_free(s);
}

static void test_catenary(void **st)
{
    (void)st;
    for (int k = 0; k < N_INTEGRATORS; k++)
        run_catenary(k);
}

/* Angle phi from the flow of a cable with a free end: w cos phi = 1/2 rho C_n D U^2 sin^2 phi. */
static double critical_angle(const cs_cable_model_t *c, double U)
{
    double w = wet_weight(c), q = 0.5 * c->water_density_kgpm3 * c->normal_drag_coeff * c->diameter_m * U * U;
    double r = q / w; /* cos = r sin^2 = r (1 - cos^2) */
    double cs = (-1 + sqrt(1 + 4 * r * r)) / (2 * r);
    return acos(cs);
}

static void run_critical(int k, double ship_speed, double current)
{
    const int n = 10;
    const double S = 50.0;
    cs_system_model_t m;
    cs_system_model_default(&m, n);
    use_integrator(&m, k);
    steel(&m);
    m.constraint.tip_mode = CS_TIP_FREE;
    if (current != 0.0) {
        m.current.n_points = 1;
        m.current.vel_mps[0][0] = current;
    }
    cs_system_t *s = make(&m);
    double d[3] = {-cos(M_PI / 4), 0, -sin(M_PI / 4)};
    assert_int_equal(cs_system_init_straight(s, S, ship_speed, d), 0);
    int steps = cs_system_relax(s, 600.0, 1e-6, err, sizeof err);
    if (steps < 0)
        fprintf(stderr, "relax: %s\n", err);
    assert_true(steps > 0);
    cs_system_obs_t o;
    cs_system_observe(s, &o);
    double U = fabs(current - ship_speed), phi = critical_angle(&m.cable, U), maxdev = 0.0;
    for (int j = 0; j < n; j++) {
        const double *p0 = o.node_pos_m + 3 * j, *p1 = p0 + 3;
        double ang = atan2(-(p1[2] - p0[2]), -(p1[0] - p0[0]));
        maxdev = fmax(maxdev, fabs(ang - phi));
    }
    printf(
        "critical angle (ship %.2f m/s, current %.2f m/s): analytic %.3f deg, max rod deviation %.4f deg\n",
        ship_speed, current, phi * 180 / M_PI, maxdev * 180 / M_PI);
    assert_true(maxdev < M_PI / 180.0);
    cs_system_free(s);
}

static void test_critical_angle(void **st)
{
    (void)st;
    for (int k = 0; k < N_INTEGRATORS; k++) {
        run_critical(k, 0.0, -1.0); /* moored in a current */
        run_critical(k, 1.0, 0.0);  /* towed through still water */
    }
}

/* The operating point as a steady state of each integrator at its step. */
static void run_operating_point(int integrator, double dt_s)
{
    const int n = 20;
    const double S = 1600 * FT_M, U = 6 * FT_M, T = 70 * LBF_N, depth = 50.0;
    cs_system_model_t m;
    cs_system_model_default(&m, n);
    m.integrator = integrator;
    m.dt_s = dt_s;
    printf("-- %s, dt %g s\n", cs_integrator_name(integrator), dt_s);
    cs_system_t *s = make(&m);
    int rc = cs_system_init_steady(s, S, U, depth, T, err, sizeof err);
    if (rc != 0)
        fprintf(stderr, "init_steady: %s\n", err);
    assert_int_equal(rc, 0);
    cs_system_obs_t o;
    cs_system_observe(s, &o);
    double tow_x = o.ship_pos_m[0] + m.ship.tow_point_m[0];
    double standoff = o.uuv_pos_m[0] - tow_x;
    double nodes[3 * (n + 1)], standoff_c, tow_c;
    assert_int_equal(cs_steady_tow_shape(&m.cable, S, -U, T, depth, n, nodes, &standoff_c, &tow_c), 0);
    printf("operating point: tension %.2f N, stand-off %.2f m (continuum %.2f m), tow-point tension %.2f N "
           "(continuum %.2f N), depth %.2f m, thrust %.1f N, vertical %.1f N\n",
           o.tension_n, standoff, standoff_c, o.tow_tension_n, tow_c, -o.uuv_pos_m[2], o.uuv_thrust_n,
           o.uuv_vertical_force_n);
    assert_true(fabs(o.tension_n - T) < 0.005 * T);
    assert_true(fabs(standoff - standoff_c) < 0.01 * S);
    /* The tension lost to axial friction along the way, two independent ways. */
    assert_true(fabs(o.tow_tension_n - tow_c) < 0.01 * tow_c);
    assert_true(fabs(-o.uuv_pos_m[2] - depth) < 0.1);

    /* Free run of the whole model at fixed commands: a steady state stays put. */
    double t0 = o.tension_n, max_dt = 0.0, max_e = 0.0;
    const int steps = (int)lround(60.0 / dt_s);
    for (int i = 0; i < steps; i++) {
        rc = cs_system_step(s, err, sizeof err);
        if (rc != 0)
            fprintf(stderr, "step: %s\n", err);
        assert_int_equal(rc, 0);
        cs_system_observe(s, &o);
        max_dt = fmax(max_dt, fabs(o.tension_n - t0));
        max_e = fmax(max_e, o.constraint_error_m);
    }
    double standoff2 = o.uuv_pos_m[0] - (o.ship_pos_m[0] + m.ship.tow_point_m[0]);
    printf("after 60 s: tension %.2f N (max change %.3f N), stand-off %.3f m, max |e| %.2e m, "
           "iterations/step %d\n",
           o.tension_n, max_dt, standoff2, max_e, o.lambda_iterations);
    assert_true(max_dt < 0.01 * T);
    assert_true(fabs(standoff2 - standoff) < 0.5);
    assert_true(max_e < 1e-3);
    assert_int_equal(o.lambda_failures, 0);
    /* RK4: inside its stability bound for the drag (dt = 20 ms); the
     * semi-implicit step has none (and counts no stiff steps) */
    printf("drag rate * dt %.3f (RK4 stable below 2.785)\n", o.drag_rate_dt);
    if (integrator == CS_INTEGRATOR_RK4)
        assert_true(o.drag_rate_dt < 2.785);
    assert_int_equal(o.stiff_steps, 0);
    cs_system_free(s);
}

static void test_operating_point(void **st)
{
    (void)st;
    for (int k = 0; k < N_INTEGRATORS; k++)
        run_operating_point(INTEGRATORS[k].integrator, INTEGRATORS[k].dt_s);
}

/* Residual |J^-1 F| of the stabilized constraint at the system's lambda,
 * recomputed here from the public cable and vehicle functions and the state. */
static double check_residual(cs_system_t *s, const cs_system_model_t *m, const cs_system_cmd_t *cmd)
{
    cs_system_obs_t o;
    cs_system_observe(s, &o);
    cs_system_tip_t tip;
    cs_system_tip_state(s, &tip);
    cs_cable_work_t *w = cs_cable_work_new(&m->cable);
    double G[3], H[9];
    cs_cable_aba(&m->cable, cs_system_cable_state(s), &tip.env, w, G, H);
    cs_cable_work_free(w);
    cs_uuv_state_t u = {.speed_int_m = tip.uuv_speed_int_m,
                        .depth_int_ms = tip.uuv_depth_int_ms,
                        .heading_rad = tip.uuv_heading_rad,
                        .sway_int_ms = tip.uuv_sway_int_ms};
    memcpy(u.pos_m, tip.uuv_pos_m, sizeof u.pos_m);
    memcpy(u.vel_mps, tip.uuv_vel_mps, sizeof u.vel_mps);
    cs_uuv_ref_t r = {.speed_cmd_mps = cmd->vehicle_speed_cmd_mps,
                      .depth_cmd_m = cmd->vehicle_depth_cmd_m,
                      .track_heading_rad = tip.track_heading_rad,
                      .cross_track_m = tip.cross_track_m};
    memcpy(r.current_mps, tip.current_at_uuv_mps, sizeof r.current_mps);
    cs_uuv_out_t uo;
    cs_uuv_eval(&m->uuv, &u, &r, o.lambda_n, &uo);
    double F[3], J[9], x[3];
    for (int i = 0; i < 3; i++) {
        F[i] = G[i] - uo.acc_mps2[i] + m->constraint.k1 * tip.edot[i] + m->constraint.k2 * tip.e[i] +
               m->constraint.k3 * tip.eint[i];
        for (int j = 0; j < 3; j++) {
            F[i] += H[3 * i + j] * o.lambda_n[j];
            J[3 * i + j] = H[3 * i + j] - uo.dacc_dlambda[3 * i + j];
        }
    }
    assert_int_equal(cs_solve3(J, F, x), 0);
    return sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
}

static void test_lambda_taut_real_cable(void **st)
{
    (void)st;
    /* The paper's operating point: 1600 ft under 70 lb, nearly straight
     * (0.5 m more stand-off is 60 N more tension), held by a light,
     * man-portable vehicle (40 kg with its added mass): the cable's tip is
     * then far heavier along the cable than the vehicle. */
    const int n = 20;
    const double S = 1600 * FT_M, U = 6 * FT_M;
    cs_system_model_t m;
    cs_system_model_default(&m, n);
    m.uuv.mass_kg = 20.0;
    m.uuv.added_mass_kg = 20.0;
    cs_system_t *s = make(&m);
    /* The continuum steady shape is close enough: the point is the solve. */
    int rc = cs_system_init_continuum(s, S, U, 50.0, 70 * LBF_N, err, sizeof err);
    if (rc != 0)
        fprintf(stderr, "init_continuum: %s\n", err);
    assert_int_equal(rc, 0);
    /* Push the vehicle off its steady state: thrust saturated, moving
     * faster than the tip, so the solve has work to do. */
    cs_system_cmd_t cmd = {.ship_speed_cmd_mps = U,
                           .payout_rate_cmd_mps = 0.0,
                           .vehicle_speed_cmd_mps = 7.5 * FT_M,
                           .vehicle_depth_cmd_m = 60.0};
    cs_system_set_cmd(s, &cmd);
    for (int i = 0; i < 50; i++)
        assert_int_equal(cs_system_step(s, err, sizeof err), 0);
    cs_system_obs_t o;
    cs_system_observe(s, &o);
    printf("taut cable: Newton %d iterations in the last step, tension %.3f N, thrust %.1f N\n",
           o.lambda_iterations, o.tension_n, o.uuv_thrust_n);
    assert_true(o.uuv_thrust_n >= m.uuv.max_thrust_n - 1e-9); /* saturated */
    assert_int_equal(cs_system_eval(s, err, sizeof err), 0);
    double r = check_residual(s, &m, &cmd);
    printf("taut cable: residual of the stabilized constraint %.2e N\n", r);
    assert_true(r < 1e-6);
    assert_int_equal(o.lambda_failures, 0);
    /* Eq. 33 as written on the same state: it inverts H alone, whose
     * along-cable eigenvalue is tiny; it does not converge, and says so. */
    cs_system_set_solver(s, CS_LAMBDA_EQ33);
    assert_int_equal(cs_system_eval(s, err, sizeof err), -1);
    printf("Eq. 33 on the same state: %s\n", err);
    assert_non_null(strstr(err, "Eq. 33"));
    cs_system_observe(s, &o);
    assert_true(o.lambda_failures >= 1);
    /* And the step refuses to go on with it. */
    assert_int_equal(cs_system_step(s, err, sizeof err), -1);
    cs_system_free(s);
}

static void test_lambda_slack_cable_both_agree(void **st)
{
    (void)st;
    /* A cable hanging below a slow ship: the tip is light in every direction
     * (0.03 kg/m of cable against the vehicle's 360 kg), where Eq. 33
     * converges too; both give the same lambda. */
    const int n = 10;
    cs_system_model_t m;
    cs_system_model_default(&m, n);
    double *d = arc(n, 1.0, 1.4, 1.0);
    double lam[2][3];
    for (int k = 0; k < 2; k++) {
        m.constraint.solver = k;
        cs_system_t *s = make(&m);
        int rc = cs_system_init_shape(s, 100.0, 0.3, d);
        if (rc != 0 && cs_system_eval(s, err, sizeof err) != 0)
            fprintf(stderr, "solver %d: %s\n", k, err);
        assert_int_equal(rc, 0);
        cs_system_obs_t o;
        cs_system_observe(s, &o);
        memcpy(lam[k], o.lambda_n, sizeof lam[k]);
        cs_system_cmd_t cmd = {
            .ship_speed_cmd_mps = 0.3, .vehicle_speed_cmd_mps = 0.3, .vehicle_depth_cmd_m = -o.uuv_pos_m[2]};
        assert_true(check_residual(s, &m, &cmd) < 1e-6);
        cs_system_free(s);
    }
    free(d);
    printf("slack cable: Newton (%.6f, %.6f, %.6f) N, Eq. 33 (%.6f, %.6f, %.6f) N\n", lam[0][0], lam[0][1],
           lam[0][2], lam[1][0], lam[1][1], lam[1][2]);
    for (int i = 0; i < 3; i++)
        assert_true(fabs(lam[0][i] - lam[1][i]) < 1e-6);
}

/* Planar inputs (in still water, and in a sheared current with along-track
 * and vertical components, so that the current-drag path is exercised too)
 * keep every out-of-plane coordinate at zero. */
static void test_planar_stays_planar(void **st)
{
    (void)st;
    const int n = 10;
    double lambda_x_end[2];
    for (int run = 0; run < 2 * N_INTEGRATORS; run++) {
        const int with_current = run % 2;
        cs_system_model_t m;
        cs_system_model_default(&m, n);
        use_integrator(&m, run / 2);
        if (with_current) {
            static const double depth_m[3] = {0.0, 40.0, 200.0};
            static const double vel_mps[3][3] = {{0.4, 0, 0.03}, {-0.3, 0, -0.05}, {0.15, 0, 0.01}};
            m.current.n_points = 3;
            memcpy(m.current.depth_m, depth_m, sizeof depth_m);
            memcpy(m.current.vel_mps, vel_mps, sizeof vel_mps);
        }
        cs_system_t *s = make(&m);
        double d[3] = {0.9, 0, -0.3};
        assert_int_equal(cs_system_init_straight(s, 200.0, 1.5, d), 0);
        cs_system_cmd_t cmd = {.ship_speed_cmd_mps = 1.8,
                               .payout_rate_cmd_mps = 0.5,
                               .vehicle_speed_cmd_mps = 2.2,
                               .vehicle_depth_cmd_m = 30.0};
        cs_system_set_cmd(s, &cmd);
        double ymax = 0.0, xdev = 0.0;
        cs_system_obs_t o;
        memset(&o, 0, sizeof o);
        const int steps = (int)lround(10.0 / m.dt_s);
        for (int i = 0; i < steps; i++) {
            assert_int_equal(cs_system_step(s, err, sizeof err), 0);
            cs_system_observe(s, &o);
            for (int k = 0; k < o.n_nodes; k++)
                ymax = fmax(ymax, fabs(o.node_pos_m[3 * k + 1]));
            ymax = fmax(ymax, fabs(o.uuv_pos_m[1]) + fabs(o.lambda_n[1]));
            xdev += fabs(o.lambda_n[0]);
        }
        printf("planar, %s: max |y| + |lambda_y| %.3g\n", with_current ? "sheared current" : "still water",
               ymax);
        assert_true(xdev > 0.0); /* the cable did pull in the plane */
        assert_true(ymax < 1e-12);
        lambda_x_end[with_current] = o.lambda_n[0];
        cs_system_free(s);
        if (with_current) /* the current did act on the cable */
            assert_true(fabs(lambda_x_end[1] - lambda_x_end[0]) > 1e-3 * fabs(lambda_x_end[0]));
    }
}

/* The cable's physics through the product's integrator (cs_system_step: RK4
 * over the whole state, ship, winch, vehicle, lambda solve): a single rod in
 * vacuum, free tip, ship stopped, swings with the uniform rod's small-angle
 * period 2 pi sqrt(2L / 3g) in each hinge plane; a free 3-D chain conserves its
 * energy. The cable tests check the same with their own integrator. */
static void vacuum(cs_system_model_t *m)
{
    m->cable.flags = CS_CABLE_NO_DRAG | CS_CABLE_NO_ADDED_MASS | CS_CABLE_NO_BUOYANCY | CS_CABLE_NO_MASS_FLUX;
    m->cable.hinge_stiffness_nm_per_rad = 0.0;
    m->cable.hinge_damping_nms_per_rad = 0.0;
    m->constraint.tip_mode = CS_TIP_FREE;
    m->min_scope_m = 0.0; /* short test cables */
}

static void test_pendulum_through_system_step(void **st)
{
    (void)st;
    const double L = 2.0, amp = 0.01;
    cs_system_model_t m;
    cs_system_model_default(&m, 1);
    vacuum(&m);
    const double T0 = 2.0 * M_PI * sqrt(2.0 * L / (3.0 * m.cable.gravity_mps2));
    /* at T0 / 1000: the semi-implicit step (symplectic Euler here: free tip,
     * no drag, no tension at the tip) errs on the period by (w dt)^2 / 24 =
     * 1.6e-6, below the finite-amplitude 6.25e-6 */
    m.dt_s = T0 / 1000.0;
    const int steps = 10 * 1000 + 10;
    for (int run = 0; run < 2 * N_INTEGRATORS; run++) {
        const int axis = run % 2;
        m.integrator = INTEGRATORS[run / 2].integrator;
        cs_system_t *s = make(&m);
        const double d[3] = {axis == 0 ? sin(amp) : 0.0, axis == 1 ? sin(amp) : 0.0, -cos(amp)};
        assert_int_equal(cs_system_init_straight(s, L, 0.0, d), 0);
        double first = -1, last = -1, prev = 0;
        int crossings = 0;
        for (int i = 0; i <= steps; i++) {
            cs_system_obs_t o;
            cs_system_observe(s, &o);
            const double x = o.node_pos_m[3 + axis] - o.node_pos_m[axis]; /* tip off the tow point */
            if (i > 0 && prev < 0.0 && x >= 0.0) {
                const double t = o.t_s - m.dt_s * x / (x - prev);
                if (crossings == 0)
                    first = t;
                last = t;
                crossings++;
            }
            prev = x;
            if (cs_system_step(s, err, sizeof err) != 0)
                fail_msg("step: %s", err);
        }
        assert_true(crossings >= 9);
        const double T = (last - first) / (crossings - 1);
        printf("pendulum through cs_system_step (%s), axis %d: T = %.6f s, analytic %.6f s, rel err %.2e\n",
               cs_integrator_name(m.integrator), axis, T, T0, fabs(T / T0 - 1.0));
        assert_true(fabs(T / T0 - 1.0) < 1e-3);
        cs_system_free(s);
    }
}

static void test_energy_through_system_step(void **st)
{
    (void)st;
    const int n = 5;
    cs_system_model_t m;
    cs_system_model_default(&m, n);
    vacuum(&m);
    m.integrator = CS_INTEGRATOR_RK4;
    m.dt_s = 2e-3;
    cs_system_t *s = make(&m);
    /* released at rest from a bent 3-D shape, swung forward and sideways */
    double d[3 * 5];
    for (int j = 0; j < n; j++) {
        const double th = 0.6 - 0.1 * j, ph = 0.3 + 0.05 * j;
        d[3 * j] = sin(th) * cos(ph);
        d[3 * j + 1] = sin(th) * sin(ph);
        d[3 * j + 2] = -cos(th);
    }
    assert_int_equal(cs_system_init_shape(s, 10.0, 0.0, d), 0);
    cs_system_tip_t tip;
    cs_system_tip_state(s, &tip);
    const cs_cable_model_t *c = &cs_system_model(s)->cable;
    const double e0 = cs_cable_energy(c, cs_system_cable_state(s), &tip.env);
    /* the energy the chain can exchange: above that of hanging at rest */
    double zq[10] = {0}, zqd[10] = {0};
    cs_cable_state_t hang = *cs_system_cable_state(s);
    hang.q_rad = zq;
    hang.qd_radps = zqd;
    const double scale = e0 - cs_cable_energy(c, &hang, &tip.env);
    assert_true(scale > 0.0);
    double drift = 0.0, kin_max = 0.0;
    const int steps = (int)lround(20.0 / m.dt_s);
    for (int i = 1; i <= steps; i++) {
        if (cs_system_step(s, err, sizeof err) != 0)
            fail_msg("step: %s", err);
        if (i % 50 == 0) {
            cs_system_tip_state(s, &tip);
            const cs_cable_state_t *cs = cs_system_cable_state(s);
            drift = fmax(drift, fabs(cs_cable_energy(c, cs, &tip.env) - e0) / scale);
            double k = 0;
            for (int q = 0; q < 2 * n; q++)
                k = fmax(k, fabs(cs->qd_radps[q]));
            kin_max = fmax(kin_max, k);
        }
    }
    printf(
        "free chain n=5 through cs_system_step, 20 s: max |dE|/E_swing = %.2e (max hinge rate %.2f rad/s)\n",
        drift, kin_max);
    assert_true(kin_max > 0.1); /* it did swing */
    assert_true(drift < 1e-6);
    cs_system_free(s);
}

/* The free 3-D chain of test_energy_through_system_step through the
 * semi-implicit step over t_s: the energy lost, as a fraction of the swing
 * energy, at the end (*loss) and the largest |E - E0| on the way (*dev). */
static void chain_energy(int integrator, double dt_s, double t_s, double *loss, double *dev, double *rate_max)
{
    const int n = 5;
    cs_system_model_t m;
    cs_system_model_default(&m, n);
    vacuum(&m);
    m.integrator = integrator;
    m.dt_s = dt_s;
    cs_system_t *s = make(&m);
    double d[3 * 5];
    for (int j = 0; j < n; j++) {
        const double th = 0.6 - 0.1 * j, ph = 0.3 + 0.05 * j;
        d[3 * j] = sin(th) * cos(ph);
        d[3 * j + 1] = sin(th) * sin(ph);
        d[3 * j + 2] = -cos(th);
    }
    assert_int_equal(cs_system_init_shape(s, 10.0, 0.0, d), 0);
    cs_system_tip_t tip;
    cs_system_tip_state(s, &tip);
    const cs_cable_model_t *c = &cs_system_model(s)->cable;
    const double e0 = cs_cable_energy(c, cs_system_cable_state(s), &tip.env);
    double zq[10] = {0}, zqd[10] = {0};
    cs_cable_state_t hang = *cs_system_cable_state(s);
    hang.q_rad = zq;
    hang.qd_radps = zqd;
    const double scale = e0 - cs_cable_energy(c, &hang, &tip.env);
    *dev = 0.0;
    *rate_max = 0.0;
    double e = e0;
    const int steps = (int)lround(t_s / dt_s);
    for (int i = 1; i <= steps; i++) {
        if (cs_system_step(s, err, sizeof err) != 0)
            fail_msg("step: %s", err);
        cs_system_tip_state(s, &tip);
        const cs_cable_state_t *cs = cs_system_cable_state(s);
        e = cs_cable_energy(c, cs, &tip.env);
        *dev = fmax(*dev, fabs(e - e0) / scale);
        for (int q = 0; q < 2 * n; q++)
            *rate_max = fmax(*rate_max, fabs(cs->qd_radps[q]));
    }
    *loss = (e0 - e) / scale;
    cs_system_free(s);
}

/* The semi-implicit step is not conservative, and this says how.
 * - A single rod (constant inertia, free tip: no tension to fold in) is
 *   symplectic Euler, whose exact invariant for x'' = -w^2 x is
 *   v^2 + w^2 x^2 - h w^2 x v. Released at rest (x v = 0) it equals 2 E0, and
 *   w |x v| <= E, so |E - E0| <= (h w / 2) E: the energy oscillates within
 *   (h w / 2) / (1 - h w / 2) of E0 and does not drift. Asserted: the
 *   deviation is within that bound and more than a quarter of it.
 * - A free 3-D chain: the rods' geometric stiffness taken at the step's end
 *   (M + h^2 K) damps each mode by 1 / (1 + (w h)^2) in energy per step, a
 *   loss rate h w^2 for the chain's swing (w ~ 1.3 rad/s here); the
 *   velocity-product terms taken at the step's start pump a little back.
 *   Measured: 12.7 %, 7.4 %, 4.4 % of the swing energy lost over 20 s at h =
 *   4, 2, 1 ms (per h t: 1.6, 1.9, 2.2 /s^2, close to w^2 but not constant:
 *   slightly below first order at these steps). Asserted: it loses energy
 *   (never gains), the loss falls by 1.5-2.5x per halving of h and is under
 *   5 % at 1 ms. In water the drag, taken at the step's end too, dissipates
 *   far more than this. */
static void test_energy_semi_implicit(void **st)
{
    (void)st;
    {
        const double L = 2.0, amp = 0.01;
        cs_system_model_t m;
        cs_system_model_default(&m, 1);
        vacuum(&m);
        m.integrator = CS_INTEGRATOR_SEMI_IMPLICIT;
        const double w = sqrt(3.0 * m.cable.gravity_mps2 / (2.0 * L));
        m.dt_s = 2.0 * M_PI / w / 200.0;
        cs_system_t *s = make(&m);
        const double d[3] = {sin(amp), 0.0, -cos(amp)};
        assert_int_equal(cs_system_init_straight(s, L, 0.0, d), 0);
        cs_system_tip_t tip;
        cs_system_tip_state(s, &tip);
        const cs_cable_model_t *c = &cs_system_model(s)->cable;
        const double e0 = cs_cable_energy(c, cs_system_cable_state(s), &tip.env);
        double zq[2] = {0}, zqd[2] = {0};
        cs_cable_state_t hang = *cs_system_cable_state(s);
        hang.q_rad = zq;
        hang.qd_radps = zqd;
        const double scale = e0 - cs_cable_energy(c, &hang, &tip.env);
        double dev = 0.0, drift_end = 0.0;
        for (int i = 0; i < 20 * 200; i++) {
            assert_int_equal(cs_system_step(s, err, sizeof err), 0);
            cs_system_tip_state(s, &tip);
            drift_end = (cs_cable_energy(c, cs_system_cable_state(s), &tip.env) - e0) / scale;
            dev = fmax(dev, fabs(drift_end));
        }
        const double bound = 0.5 * w * m.dt_s / (1.0 - 0.5 * w * m.dt_s);
        printf(
            "single rod, semi-implicit, h w = %.4f, 20 periods: max |dE|/E %.4e (bound (h w / 2) / (1 - h w "
            "/ 2) = %.4e), after 20 periods %.2e\n",
            w * m.dt_s, dev, bound, drift_end);
        assert_true(dev <= bound * 1.001); /* 0.1 %: the finite amplitude of 0.01 rad */
        assert_true(dev > 0.25 * bound);
        assert_true(fabs(drift_end) < 0.1 * bound * 20); /* no secular drift */
        cs_system_free(s);
    }
    const double t_s = 20.0;
    const double dts[3] = {4e-3, 2e-3, 1e-3};
    double loss[3], dev[3], rate[3];
    for (int k = 0; k < 3; k++) {
        chain_energy(CS_INTEGRATOR_SEMI_IMPLICIT, dts[k], t_s, &loss[k], &dev[k], &rate[k]);
        printf("free chain n=5, semi-implicit dt %g s, %g s: energy change %+.3e of the swing energy (max "
               "|dE| %.3e), per h t %.3f /s^2, max hinge rate %.2f rad/s\n",
               dts[k], t_s, -loss[k], dev[k], loss[k] / (dts[k] * t_s), rate[k]);
        assert_true(rate[k] > 0.1);            /* it did swing */
        assert_true(dev[k] <= loss[k] * 1.01); /* it only loses: the end is the largest change */
    }
    printf("loss ratios %.2f %.2f\n", loss[0] / loss[1], loss[1] / loss[2]);
    assert_true(loss[0] / loss[1] > 1.5 && loss[0] / loss[1] < 2.5);
    assert_true(loss[1] / loss[2] > 1.5 && loss[1] / loss[2] < 2.5);
    assert_true(loss[2] < 0.05);
}

/* The extrapolated step (the default): the same free chain. The
 * extrapolation cancels the semi-implicit step's first-order loss: measured
 * max |dE| 6.8e-4, 8.1e-5, 2.7e-5 of the swing energy over 20 s at h = 8, 4,
 * 2 ms (ratios 8.4, 3.0: at least second order where the error is above the
 * residue of the lagged tensions). Asserted: the error falls by more than 2.5x
 * per halving of h and is under 1e-4 at 2 ms. */
static void test_energy_extrapolated(void **st)
{
    (void)st;
    const double t_s = 20.0;
    const double dts[3] = {8e-3, 4e-3, 2e-3};
    double loss[3], dev[3], rate[3];
    for (int k = 0; k < 3; k++) {
        chain_energy(CS_INTEGRATOR_EXTRAPOLATED, dts[k], t_s, &loss[k], &dev[k], &rate[k]);
        printf(
            "free chain n=5, extrapolated dt %g s, %g s: energy change %+.3e of the swing energy (max |dE| "
            "%.3e), max hinge rate %.2f rad/s\n",
            dts[k], t_s, -loss[k], dev[k], rate[k]);
        assert_true(rate[k] > 0.1);
    }
    printf("max |dE| ratios %.2f %.2f\n", dev[0] / dev[1], dev[1] / dev[2]);
    assert_true(dev[0] / dev[1] > 2.5);
    assert_true(dev[1] / dev[2] > 2.5);
    assert_true(dev[2] < 1e-4);
}

/* Runs t_end seconds at dt from the same start; returns tip position and
 * tension in out[4]. */
static void run_dt(int tip_mode, double dt, double t_end, double out[4])
{
    const int n = 10;
    cs_system_model_t m;
    cs_system_model_default(&m, n);
    m.integrator = CS_INTEGRATOR_RK4;
    m.dt_s = dt;
    m.constraint.tip_mode = tip_mode;
    /* The solve's tolerance well below the step's error, so that what is
     * measured is the integrator's order. */
    m.constraint.tol_n = 1e-12;
    cs_system_t *s = make(&m);
    double *d = arc(n, 0.5, 0.9, 1.0);
    assert_int_equal(cs_system_init_shape(s, 150.0, 0.5, d), 0);
    free(d);
    /* Smooth inputs: ship accelerating, winch paying out below its limits,
     * vehicle below its thrust limit. Slow enough for dt = 20 ms to be inside
     * RK4's stability limit for the drag relaxation (see PARAMETERS.md). */
    cs_system_obs_t o;
    cs_system_observe(s, &o);
    cs_system_cmd_t cmd = {.ship_speed_cmd_mps = 0.7,
                           .payout_rate_cmd_mps = 0.1,
                           .vehicle_speed_cmd_mps = 0.75,
                           .vehicle_depth_cmd_m = -o.uuv_pos_m[2] + 0.5};
    cs_system_set_cmd(s, &cmd);
    int steps = (int)lround(t_end / dt);
    for (int i = 0; i < steps; i++) {
        int rc = cs_system_step(s, err, sizeof err);
        if (rc != 0)
            fprintf(stderr, "dt %g: %s\n", dt, err);
        assert_int_equal(rc, 0);
        cs_system_observe(s, &o);
        /* Smooth: no limiter may switch (that costs RK4 its order). */
        assert_true(o.uuv_thrust_n < m.uuv.max_thrust_n && o.uuv_thrust_n > -m.uuv.max_reverse_thrust_n);
        assert_true(fabs(o.uuv_vertical_force_n) < m.uuv.max_vertical_force_n);
    }
    memcpy(out, o.node_pos_m + 3 * n, 3 * sizeof(double));
    out[3] = o.tension_n;
    cs_system_free(s);
}

static void test_time_step_convergence(void **st)
{
    (void)st;
    const double dts[4] = {0.02, 0.01, 0.005, 0.0025}, ref_dt = 0.00125, t_end = 10.0;
    for (int mode = 0; mode < 2; mode++) {
        int tip = mode == 0 ? CS_TIP_FREE : CS_TIP_VEHICLE;
        double ref[4], r[4], e[4];
        run_dt(tip, ref_dt, t_end, ref);
        for (int k = 0; k < 4; k++) {
            run_dt(tip, dts[k], t_end, r);
            e[k] = sqrt(pow(r[0] - ref[0], 2) + pow(r[1] - ref[1], 2) + pow(r[2] - ref[2], 2));
            printf("%s dt %.4f s: tip error %.3e m, tension %.6f N (ref %.6f)\n",
                   tip == CS_TIP_FREE ? "free tip" : "vehicle", dts[k], e[k], r[3], ref[3]);
        }
        /* Fourth order: halving dt divides the error by ~16 (>= 10 allows for
         * the reference's own error). */
        printf("ratios %.1f %.1f %.1f\n", e[0] / e[1], e[1] / e[2], e[2] / e[3]);
        assert_true(e[0] / e[1] > 10.0);
        assert_true(e[1] / e[2] > 10.0);
        /* At the default 20 ms the tip is within 1 mm of the converged run. */
        assert_true(e[0] < 1e-3);
    }
}

static void test_dense_oracle_same_run(void **st)
{
    (void)st;
    /* The whole system on the dense O(n^3) formulation follows the same
     * trajectory as on the order-n recursion (lambda solve included). */
    const int n = 8;
    double pos[2][3 * (n + 1)], lam[2][3];
    for (int k = 0; k < 2; k++) {
        cs_system_model_t m;
        cs_system_model_default(&m, n);
        m.integrator = CS_INTEGRATOR_RK4;
        m.dt_s = 0.02;
        m.dense_oracle = k;
        cs_system_t *s = make(&m);
        double *d = arc(n, 0.3, 0.6, 1.0);
        assert_int_equal(cs_system_init_shape(s, 120.0, 1.0, d), 0);
        free(d);
        cs_system_cmd_t cmd = {.ship_speed_cmd_mps = 1.5,
                               .payout_rate_cmd_mps = 0.3,
                               .vehicle_speed_cmd_mps = 1.6,
                               .vehicle_depth_cmd_m = 40.0};
        cs_system_set_cmd(s, &cmd);
        for (int i = 0; i < 100; i++)
            assert_int_equal(cs_system_step(s, err, sizeof err), 0);
        cs_system_obs_t o;
        cs_system_observe(s, &o);
        memcpy(pos[k], o.node_pos_m, sizeof pos[k]);
        memcpy(lam[k], o.lambda_n, sizeof lam[k]);
        cs_system_free(s);
    }
    double dmax = 0.0;
    for (int i = 0; i < 3 * (n + 1); i++)
        dmax = fmax(dmax, fabs(pos[0][i] - pos[1][i]));
    printf("dense vs order-n after 2 s: max node difference %.2e m, lambda (%.6f, %.6f) vs (%.6f, %.6f) N\n",
           dmax, lam[0][0], lam[0][2], lam[1][0], lam[1][2]);
    assert_true(dmax < 1e-8);
    for (int i = 0; i < 3; i++)
        assert_true(fabs(lam[0][i] - lam[1][i]) < 1e-6 * (1.0 + fabs(lam[0][i])));
}

static void test_init_steady_errors(void **st)
{
    (void)st;
    cs_system_model_t m;
    cs_system_model_default(&m, 10);
    cs_system_t *s = make(&m);
    assert_int_equal(cs_system_init_steady(s, 487.68, 1.83, 50.0, -5.0, err, sizeof err), -1);
    assert_non_null(strstr(err, "tension > 0"));
    /* Deeper than the scope reaches. */
    assert_int_equal(cs_system_init_steady(s, 100.0, 1.83, 150.0, 311.0, err, sizeof err), -1);
    assert_non_null(strstr(err, "cannot reach"));
    /* A pull the vehicle cannot hold at this speed: 489 N of thrust, 114 N of it for hull drag. */
    assert_int_equal(cs_system_init_steady(s, 487.68, 1.83, 50.0, 450.0, err, sizeof err), -1);
    printf("infeasible steady state: %s\n", err);
    assert_non_null(strstr(err, "thrust"));
    cs_system_free(s);
    m.constraint.tip_mode = CS_TIP_FREE;
    s = make(&m);
    assert_int_equal(cs_system_init_steady(s, 487.68, 1.83, 50.0, 311.0, err, sizeof err), -1);
    assert_non_null(strstr(err, "free tip"));
    cs_system_free(s);
}

static void test_bad_model_rejected(void **st)
{
    (void)st;
    cs_system_model_t m;
    cs_system_model_default(&m, 10);
    m.constraint.k3 = 1e6; /* unstable error dynamics */
    assert_null(cs_system_new(&m, err, sizeof err));
    assert_non_null(strstr(err, "unstable"));
    cs_system_model_default(&m, 10);
    m.uuv.tension_feedforward = 1.0;
    assert_null(cs_system_new(&m, err, sizeof err));
    assert_non_null(strstr(err, "tension_feedforward"));
    cs_system_model_default(&m, 10);
    m.dt_s = NAN;
    assert_null(cs_system_new(&m, err, sizeof err));
    assert_non_null(strstr(err, "dt_s"));
}

/* The step's rule (cs_system_dt_check, used by the scenario reader and
 * cablesim --dt): the bounds named, a step that does not divide the control
 * period refused with the two nearest that do, and every step the program
 * prints accepted as printed. */
static void test_dt_rule(void **st)
{
    (void)st;
    double snapped = 0.0;
    char msg[200];
    assert_int_equal(cs_system_dt_check(1e-9, &snapped, msg, sizeof msg), -1);
    printf("dt 1e-9: %s\n", msg);
    assert_non_null(strstr(msg, "lower bound 0.0001 s"));
    assert_int_equal(cs_system_dt_check(0.2, &snapped, msg, sizeof msg), -1);
    printf("dt 0.2: %s\n", msg);
    assert_non_null(strstr(msg, "upper bound 0.1 s (the control period)"));
    assert_int_equal(cs_system_dt_check(NAN, &snapped, msg, sizeof msg), -1);
    assert_int_equal(cs_system_dt_check(-0.01, &snapped, msg, sizeof msg), -1);
    /* the advice the issue found refused (2.785 / rate printed to 4 digits) */
    assert_int_equal(cs_system_dt_check(0.01429, &snapped, msg, sizeof msg), -1);
    printf("dt 0.01429: %s\n", msg);
    assert_non_null(strstr(msg, "0.0142857 s and 0.0166667 s"));
    /* the nearest steps it names are accepted as printed, and snapped exactly */
    assert_int_equal(cs_system_dt_check(0.0142857, &snapped, msg, sizeof msg), 0);
    assert_true(snapped == 0.1 / 7);
    assert_int_equal(cs_system_dt_check(0.0125, &snapped, msg, sizeof msg), 0);
    assert_true(snapped == 0.1 / 8);
    assert_int_equal(cs_system_dt_check(1e-4, &snapped, msg, sizeof msg), 0);
    assert_int_equal(cs_system_dt_check(0.1, &snapped, msg, sizeof msg), 0);
    /* the summary's advice: the largest exactly printing divisor below the limit */
    assert_true(cs_system_dt_advice(2.785 / 200.0) == 0.0125);
    assert_true(cs_system_dt_advice(0.1) == 0.1);
    assert_true(cs_system_dt_advice(0.03) == 0.025);
    assert_true(cs_system_dt_advice(5e-5) == 0.0);
    for (double lim = 1e-4; lim <= 0.1; lim *= 1.07) {
        char text[32];
        snprintf(text, sizeof text, "%g", cs_system_dt_advice(lim));
        assert_int_equal(cs_system_dt_check(atof(text), NULL, NULL, 0), 0);
    }
    /* and the model refuses what the rule refuses, naming the bound */
    cs_system_model_t m;
    cs_system_model_default(&m, 10);
    m.dt_s = 1e-9;
    assert_null(cs_system_new(&m, err, sizeof err));
    assert_non_null(strstr(err, "at least 0.0001 s"));
    m.dt_s = 0.5;
    assert_null(cs_system_new(&m, err, sizeof err));
    assert_non_null(strstr(err, "at most 0.1 s"));
    cs_system_model_default(&m, 10);
    m.integrator = 7;
    assert_null(cs_system_new(&m, err, sizeof err));
    assert_non_null(strstr(err, "integrator"));
    cs_system_model_default(&m, 10);
    m.dense_oracle = 1;
    assert_null(cs_system_new(&m, err, sizeof err));
    assert_non_null(strstr(err, "rk4"));
    assert_int_equal(cs_integrator_from_name("extrapolated"), CS_INTEGRATOR_EXTRAPOLATED);
    assert_int_equal(cs_integrator_from_name("rk4"), CS_INTEGRATOR_RK4);
    assert_int_equal(cs_integrator_from_name("semi-implicit"), CS_INTEGRATOR_SEMI_IMPLICIT);
    assert_int_equal(cs_integrator_from_name("euler"), -1);
}

/* Short rods at small steps (the hinge dampers' fold, cable_internal.h):
 * 15 m on 60 rods (0.25 m) towed at 4 ft/s, 10 m deep, 50 lb, from its
 * steady start. Before the fold the stiff-stable steps diverged here within
 * 0.1 s at 5 ms, in the start's relaxation (a rod mode alternating hinge to
 * hinge, the extrapolated step's eigenvalue 1.325 at 5 ms; README.md); now
 * each integrator holds the steady state at 5 ms, 20 ms and 0.1 s. */
static int short_rod_run(int integrator, double dt_s, double t_s, double *e_max_m)
{
    cs_system_model_t m;
    cs_system_model_default(&m, 60);
    m.integrator = integrator;
    m.dt_s = dt_s;
    cs_system_t *s = cs_system_new(&m, err, sizeof err);
    assert_non_null(s);
    int rc = cs_system_init_steady(s, 15.0, 1.2192, 10.0, 222.41, err, sizeof err);
    const cs_system_cmd_t cmd = {.ship_speed_cmd_mps = 1.2192,
                                 .payout_rate_cmd_mps = 0.0,
                                 .vehicle_speed_cmd_mps = 1.2192,
                                 .vehicle_depth_cmd_m = 10.0};
    cs_system_set_cmd(s, &cmd);
    *e_max_m = 0.0;
    for (long k = 0; rc == 0 && k < lround(t_s / dt_s); k++) {
        rc = cs_system_step(s, err, sizeof err);
        cs_system_obs_t o;
        cs_system_observe(s, &o);
        if (rc == 0 && !(isfinite(o.constraint_error_m) && isfinite(o.tension_n) && o.tension_n < 1e4))
            rc = -1;
        *e_max_m = fmax(*e_max_m, fabs(o.constraint_error_m));
    }
    cs_system_free(s);
    return rc;
}

static void test_short_rods_small_steps(void **st)
{
    (void)st;
    static const double steps[3] = {0.005, 0.02, 0.1};
    static const int integ[2] = {CS_INTEGRATOR_EXTRAPOLATED, CS_INTEGRATOR_SEMI_IMPLICIT};
    for (int i = 0; i < 2; i++)
        for (int k = 0; k < 3; k++) {
            double e_max = 0.0;
            const int rc = short_rod_run(integ[i], steps[k], 1.0, &e_max);
            printf("0.25 m rods, %s at %g s: 1 s, %s, |e| max %.2e m\n", cs_integrator_name(integ[i]),
                   steps[k], rc == 0 ? "ran" : err, e_max);
            assert_int_equal(rc, 0);
            assert_true(e_max < 1e-3);
        }
}

/* RK4 on a short elastic tow (n = 5, 100 m, the tether's EA 1 MN and c_a
 * 1e4 N s, 6 ft/s, 20 m deep, 311 N) for 0.5 s at dt: whether the axial
 * modes diverged (a step-to-step jump of the ship end's tension above 1 N, or
 * the step failing: the steady tow itself moves it by < 1e-3 N a step), the
 * stiff steps and whether the axial rate set them. */
static int axial_rk4_run(double dt_s, long *stiff_steps, int *axial, double *rate_dt)
{
    const int n = 5;
    cs_system_model_t m;
    cs_system_model_default(&m, n);
    m.cable.ea_n = 1.0e6;
    m.cable.axial_damping_ns = 1.0e4;
    m.integrator = CS_INTEGRATOR_RK4;
    m.dt_s = dt_s;
    cs_system_t *s = make(&m);
    const double speed = 6 * FT_M, depth = 20.0;
    assert_int_equal(cs_system_init_steady(s, 100.0, speed, depth, 70 * LBF_N, err, sizeof err), 0);
    const cs_system_cmd_t cmd = {
        .ship_speed_cmd_mps = speed, .vehicle_speed_cmd_mps = speed, .vehicle_depth_cmd_m = depth};
    cs_system_set_cmd(s, &cmd);
    cs_system_obs_t o;
    cs_system_observe(s, &o);
    double prev = o.tow_tension_n, jump = 0.0;
    int diverged = 0;
    *rate_dt = 0.0;
    *axial = 0;
    while (o.t_s < 0.5 && !diverged) {
        if (cs_system_step(s, err, sizeof err) != 0) {
            diverged = 1;
            break;
        }
        cs_system_observe(s, &o);
        jump = fmax(jump, fabs(o.tow_tension_n - prev));
        diverged = !(jump < 1.0);
        prev = o.tow_tension_n;
        if (o.drag_rate_dt > *rate_dt)
            *rate_dt = o.drag_rate_dt, *axial = o.stiff_axial;
    }
    *stiff_steps = o.stiff_steps;
    printf(
        "  RK4 at %.5f ms: %s at t = %.3f s (largest tension jump %.3g N), stiff steps %ld, rate x dt %.4f "
        "(%s)\n",
        1e3 * dt_s, diverged ? "diverged" : "held", o.t_s, jump, *stiff_steps, *rate_dt,
        *axial ? "axial" : "drag");
    cs_system_free(s);
    return diverged;
}

/* The stiffness report of explicit RK4 on an elastic cable: its limit
 * 2.785 / cs_cable_axial_rate (the highest axial mode of 20 m rods: the
 * damper's rate, about 5600 /s, far above the drag's) is where RK4 does
 * diverge: at 1.03 of it the run diverges and every step is counted stiff,
 * the axial rate named; at 0.97 it holds with no stiff step. The tolerance,
 * 3 %, is the test's; the measured divergence step of seastate4.ini agrees
 * to 0.06 % (sim/PARAMETERS.md, "The elastic cable"). */
static void test_rk4_axial_limit(void **st)
{
    (void)st;
    cs_cable_model_t c;
    cs_cable_model_default(&c, 5);
    c.ea_n = 1.0e6;
    c.axial_damping_ns = 1.0e4;
    const double dt_lim = 2.785 / cs_cable_axial_rate(&c, 100.0 / 5);
    printf("predicted RK4 limit %.5f ms\n", 1e3 * dt_lim);
    long stiff;
    int axial;
    double rate_dt;
    assert_true(axial_rk4_run(1.03 * dt_lim, &stiff, &axial, &rate_dt));
    assert_true(stiff > 0 && axial);
    assert_true(fabs(rate_dt / 1.03 / 2.785 - 1.0) < 1e-3);
    assert_false(axial_rk4_run(0.97 * dt_lim, &stiff, &axial, &rate_dt));
    assert_int_equal(stiff, 0);
    assert_true(axial && rate_dt < 2.785);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bad_model_rejected),
        cmocka_unit_test(test_dt_rule),
        cmocka_unit_test(test_short_rods_small_steps),
        cmocka_unit_test(test_rk4_axial_limit),
        cmocka_unit_test(test_init_steady_errors),
        cmocka_unit_test(test_catenary),
        cmocka_unit_test(test_critical_angle),
        cmocka_unit_test(test_pendulum_through_system_step),
        cmocka_unit_test(test_energy_through_system_step),
        cmocka_unit_test(test_energy_semi_implicit),
        cmocka_unit_test(test_energy_extrapolated),
        cmocka_unit_test(test_lambda_taut_real_cable),
        cmocka_unit_test(test_lambda_slack_cable_both_agree),
        cmocka_unit_test(test_planar_stays_planar),
        cmocka_unit_test(test_dense_oracle_same_run),
        cmocka_unit_test(test_time_step_convergence),
        cmocka_unit_test(test_operating_point),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
