/* The 3-D operations against physics: the ship's yaw response and turn-rate
 * limit against the first-order solution, the tow point's kinematics on the
 * turning hull against finite differences, the vehicle's sway channel
 * (continuity of the implicit step across its limiter, anti-windup), its
 * speed channel holding the speed along the path when crabbed, a left
 * turn mirroring a right turn, Galilean invariance in a uniform current, and
 * the sequencing of the two references through a turn, the chord held
 * through a tight turn at the speed its geometry asks. Small n, short runs. */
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
#define DEG (M_PI / 180.0)

static char err[512];

static cs_system_t *make(const cs_system_model_t *m)
{
    cs_system_t *s = cs_system_new(m, err, sizeof err);
    if (!s)
        fail_msg("cs_system_new: %s", err);
    return s;
}

static void step(cs_system_t *s)
{
    if (cs_system_step(s, err, sizeof err) != 0)
        fail_msg("step: %s", err);
}

/* The paper's operating point on a few rods: 1600 ft at 6 ft/s, 50 m deep,
 * 70 lb, started steady. */
static cs_system_t *tow(const cs_system_model_t *m)
{
    cs_system_t *s = make(m);
    if (cs_system_init_steady(s, 487.68, 6 * FT_M, 50.0, 70 * LBF_N, err, sizeof err) != 0)
        fail_msg("init_steady: %s", err);
    return s;
}

/* ---- ship ------------------------------------------------------------------ */

/* Rate-limited: from a steady heading the yaw rate is r_lim (1 - e^{-t/T})
 * and the heading r_lim (t - T (1 - e^{-t/T})), as long as the autopilot's
 * demand k e stays above the limit; small steps: the critically damped
 * response (k = 1/(4T)) e(t) = e0 (1 + t/(2T)) e^{-t/(2T)}. Through the whole
 * system (the free tip: the cable does not act on the ship), its step and
 * integrator at 0.1 s; second order: measured 2.2e-6 rad, asserted 1e-5. */
static void test_ship_yaw_first_order(void **st)
{
    (void)st;
    cs_system_model_t m;
    cs_system_model_default(&m, 4);
    m.constraint.tip_mode = CS_TIP_FREE;
    m.ship.yaw_time_constant_s = 10.0;
    m.ship.heading_gain_per_s = 1.0 / 40.0;
    m.ship.max_turn_rate_rps = 0.5 * DEG;
    const double T = m.ship.yaw_time_constant_s, rl = m.ship.max_turn_rate_rps;
    cs_system_t *s = make(&m);
    const double down[3] = {0, 0, -1};
    assert_int_equal(cs_system_init_straight(s, 50.0, 1.0, down), 0);
    cs_system_cmd_t cmd = {
        .ship_speed_cmd_mps = 1.0, .vehicle_speed_cmd_mps = 1.0, .vehicle_depth_cmd_m = 50.0};
    cmd.ship_heading_cmd_rad = 90.0 * DEG;
    cs_system_set_cmd(s, &cmd);
    cs_system_obs_t o;
    double worst = 0.0, worst_r = 0.0;
    /* saturated while k (pi/2 - psi) > r_lim, psi < pi/2 - 40 r_lim = 70 deg */
    for (int k = 1; k <= 1200; k++) {
        step(s);
        cs_system_observe(s, &o);
        const double t = o.t_s, ex = exp(-t / T);
        worst = fmax(worst, fabs(o.ship_heading_rad - rl * (t - T * (1.0 - ex))));
        worst_r = fmax(worst_r, fabs(o.ship_yaw_rate_rps - rl * (1.0 - ex)));
    }
    printf("rate-limited 120 s: heading within %.2e rad, yaw rate within %.2e rad/s of the first-order "
           "solution\n",
           worst, worst_r);
    assert_true(o.ship_heading_rad < 70.0 * DEG);
    assert_true(worst < 1e-5 && worst_r < 1e-6);
    /* the ship moves along its heading */
    assert_true(o.ship_pos_m[1] > 0.0);

    /* a small step, below the limit: critically damped */
    cs_system_free(s);
    s = make(&m);
    assert_int_equal(cs_system_init_straight(s, 50.0, 1.0, down), 0);
    const double e0 = 2.0 * DEG; /* k e0 = 0.05 deg/s < r_lim */
    cmd.ship_heading_cmd_rad = e0;
    cs_system_set_cmd(s, &cmd);
    worst = 0.0;
    for (int k = 1; k <= 2000; k++) {
        step(s);
        cs_system_observe(s, &o);
        const double t = o.t_s;
        worst = fmax(worst, fabs(o.ship_heading_rad - e0 * (1.0 - (1.0 + t / (2 * T)) * exp(-t / (2 * T)))));
    }
    printf("2 deg step: heading within %.2e rad of the critically damped solution\n", worst);
    assert_true(worst < 1e-6);
    cs_system_free(s);
}

/* The tow point on the turning, accelerating hull: its velocity and
 * acceleration (lever arm's tangential and centripetal terms) are the time
 * derivatives of its position along a prescribed motion (finite differences,
 * h = 1e-3 s: to 1e-6 relative). */
static void test_tow_point_kinematics(void **st)
{
    (void)st;
    cs_ship_model_t m;
    cs_system_model_t sm;
    cs_system_model_default(&sm, 1);
    m = sm.ship;
    m.tow_point_m[0] = -30.0;
    m.tow_point_m[1] = 4.0;
    m.tow_point_m[2] = -2.0;
    /* psi = 0.3 + 0.02 t + 0.004 t^2, V = 2 + 0.1 t, x, y their integrals
     * (numerically, fine steps) */
    const double t0 = 3.0, h = 1e-3;
    double p[3][3], v[3][3], a[3][3];
    for (int k = -1; k <= 1; k++) {
        const double t = t0 + k * h;
        cs_ship_state_t s = {.heading_rad = 0.3 + 0.02 * t + 0.004 * t * t,
                             .yaw_rate_rps = 0.02 + 0.008 * t,
                             .speed_mps = 2.0 + 0.1 * t};
        /* the reference point: integrate V e(psi) from 0 (Simpson, 2000 panels) */
        double x = 0.0, y = 0.0;
        const int np = 2000;
        for (int i = 0; i <= np; i++) {
            const double u = t * i / np, w = (i == 0 || i == np) ? 1.0 : (i % 2 ? 4.0 : 2.0);
            const double ps = 0.3 + 0.02 * u + 0.004 * u * u, V = 2.0 + 0.1 * u;
            x += w * V * cos(ps);
            y += w * V * sin(ps);
        }
        s.pos_m[0] = x * t / (3.0 * np);
        s.pos_m[1] = y * t / (3.0 * np);
        cs_ship_tow_kinematics(&m, &s, 0.1, 0.008, p[k + 1], v[k + 1], a[k + 1]);
    }
    for (int i = 0; i < 3; i++) {
        const double fd_v = (p[2][i] - p[0][i]) / (2 * h), fd_a = (v[2][i] - v[0][i]) / (2 * h);
        printf("axis %d: v %.9f (fd %.9f), a %.9f (fd %.9f)\n", i, v[1][i], fd_v, a[1][i], fd_a);
        assert_true(fabs(v[1][i] - fd_v) < 1e-6 * (1.0 + fabs(fd_v)));
        assert_true(fabs(a[1][i] - fd_a) < 1e-6 * (1.0 + fabs(fd_a)));
    }
    /* heading 0, no turn: the tow point of the straight track, exactly */
    cs_ship_state_t s0 = {.pos_m = {12.5, 0.0}, .speed_mps = 1.8288};
    m.tow_point_m[1] = 0.0;
    cs_ship_tow_kinematics(&m, &s0, 0.01, 0.0, p[0], v[0], a[0]);
    assert_true(p[0][0] == 12.5 + m.tow_point_m[0] && p[0][1] == 0.0 && p[0][2] == m.tow_point_m[2]);
    assert_true(v[0][0] == 1.8288 && v[0][1] == 0.0 && a[0][0] == 0.01 && a[0][1] == 0.0);
}

/* ---- vehicle: the sway channel ------------------------------------------- */

/* The implicit step's vehicle, heading and track turned, across the sway
 * limiter: a(lambda) has no jump (a step of 0.01 N moves it by at most the
 * steeper branch's slope) and, away from the kinks, the finite-difference
 * Jacobian is dacc_dlambda (all nine entries: the heading's axes couple x and
 * y, the sway damping couples the surge into the sway). */
static void test_sway_implicit_continuous(void **st)
{
    (void)st;
    cs_system_model_t m;
    cs_system_model_default(&m, 1);
    const cs_uuv_model_t *u = &m.uuv;
    const double h = 0.1, mass = u->mass_kg + u->added_mass_kg;
    cs_uuv_state_t s = {.pos_m = {0, 0, -49},
                        .vel_mps = {1.7, 0.4, 0.1},
                        .speed_int_m = 2.0,
                        .heading_rad = 0.35,
                        .sway_int_ms = 30.0};
    cs_uuv_ref_t r = {.speed_cmd_mps = 1.9,
                      .depth_cmd_m = 50.0,
                      .track_heading_rad = 0.2,
                      .cross_track_m = 3.0,
                      .current_mps = {0.0, 0.3, 0.0}};
    const double n_hat[2] = {-sin(s.heading_rad), cos(s.heading_rad)};
    const double slope_max = 2.0 / mass; /* the surge's part through the damping, and the sway's own */
    int seen[2] = {0, 0};
    double a_prev[3] = {NAN, NAN, NAN};
    for (double ln = -1500.0; ln <= 1500.0; ln += 0.01) {
        /* lambda across the heading (the sway axis), plus a pull along it */
        const double l[3] = {300.0 * cos(s.heading_rad) + ln * n_hat[0],
                             300.0 * sin(s.heading_rad) + ln * n_hat[1], -20.0};
        cs_uuv_out_t o;
        cs_uuv_eval_implicit(u, &s, &r, l, h, &o);
        seen[o.sway_saturated] = 1;
        if (isfinite(a_prev[0]))
            for (int i = 0; i < 2; i++)
                assert_true(fabs(o.acc_mps2[i] - a_prev[i]) <= slope_max * 0.01 + 1e-12);
        memcpy(a_prev, o.acc_mps2, sizeof a_prev);
    }
    assert_true(seen[0] && seen[1]);
    /* the Jacobian, unsaturated and saturated */
    const double ls[2][3] = {{300.0, 20.0, -20.0}, {300.0, 2500.0, -20.0}};
    for (int c = 0; c < 2; c++) {
        cs_uuv_out_t o0, o1;
        cs_uuv_eval_implicit(u, &s, &r, ls[c], h, &o0);
        assert_int_equal(o0.sway_saturated, c);
        for (int j = 0; j < 3; j++) {
            double l1[3] = {ls[c][0], ls[c][1], ls[c][2]};
            l1[j] += 1e-3;
            cs_uuv_eval_implicit(u, &s, &r, l1, h, &o1);
            for (int i = 0; i < 3; i++) {
                const double fd = (o1.acc_mps2[i] - o0.acc_mps2[i]) / 1e-3;
                assert_true(fabs(fd - o0.dacc_dlambda[3 * i + j]) < 1e-9);
            }
        }
    }
}

/* The speed channel acts along the path: the vehicle alone (no cable), on a
 * track at 35 deg through the origin, in a current of 0.3 m/s across the
 * track and 0.1 m/s against it, stepped as the system steps it
 * (cs_uuv_eval_implicit, h = 0.1 s: the velocity at the step's end, then
 * the position, the integrators and the heading). From rest it settles
 * crabbed, on its track, making good the commanded speed along the track
 * over ground (the speed along the heading is V cos(crab), 1.2 % less here:
 * a loop on the heading's speed would settle 1.2 % fast), its heading the
 * track's plus atan2(-w_n, V - w_t), the thrust along the heading against
 * the hull's drag on the speed through the water, Cd ((V - w_t)^2 + w_n^2),
 * and no sway force. Tolerances: 1e-6 of the speed, 1e-6 rad, 1e-6 m (the
 * settling left after 1500 s; measured below 1e-9). */
static void test_speed_along_path(void **st)
{
    (void)st;
    cs_system_model_t m;
    cs_system_model_default(&m, 1);
    const cs_uuv_model_t *u = &m.uuv;
    const double psi_t = 35.0 * DEG, ct = cos(psi_t), sn = sin(psi_t), V = 6 * FT_M, h = 0.1;
    const double wt = -0.1, wn = 0.3;
    cs_uuv_state_t s = {.pos_m = {0, 0, -50}, .heading_rad = psi_t};
    cs_uuv_ref_t r = {.speed_cmd_mps = V,
                      .depth_cmd_m = 50.0,
                      .track_heading_rad = psi_t,
                      .current_mps = {wt * ct - wn * sn, wt * sn + wn * ct, 0.0}};
    s.depth_int_ms = 0.0;
    const double l[3] = {0.0, 0.0, 0.0};
    cs_uuv_out_t o;
    for (int k = 0; k < 15000; k++) {
        r.cross_track_m = -sn * s.pos_m[0] + ct * s.pos_m[1];
        cs_uuv_eval_implicit(u, &s, &r, l, h, &o);
        for (int i = 0; i < 3; i++) {
            s.vel_mps[i] += h * o.acc_mps2[i];
            s.pos_m[i] += h * s.vel_mps[i];
        }
        s.speed_int_m += h * o.speed_int_rate;
        s.sway_int_ms += h * o.sway_int_rate;
        s.depth_int_ms += h * o.depth_int_rate;
        s.heading_rad += h * o.heading_rate_rps;
    }
    const double along = s.vel_mps[0] * ct + s.vel_mps[1] * sn,
                 across = -s.vel_mps[0] * sn + s.vel_mps[1] * ct;
    const double crab = atan2(-wn, V - wt);
    const double on_heading = s.vel_mps[0] * cos(s.heading_rad) + s.vel_mps[1] * sin(s.heading_rad);
    const double thrust = u->drag_coeff_n_per_mps2 * ((V - wt) * (V - wt) + wn * wn);
    r.cross_track_m = -sn * s.pos_m[0] + ct * s.pos_m[1];
    printf("  along the track %.9f m/s (command %.9f), along the heading %.6f m/s, crab %.4f deg "
           "(atan2 %.4f), cross-track %.2e m, thrust %.4f N (drag %.4f N), sway %.2e N\n",
           along, V, on_heading, (s.heading_rad - psi_t) / DEG, crab / DEG, r.cross_track_m, o.thrust_n,
           thrust, o.sway_force_n);
    assert_true(fabs(along - V) < 1e-6 * V);
    assert_true(fabs(across) < 1e-6 * V);
    assert_true(fabs(s.heading_rad - psi_t - crab) < 1e-6);
    assert_true(fabs(r.cross_track_m) < 1e-6);
    assert_true(fabs(o.thrust_n - thrust) < 1e-6 * thrust);
    assert_true(fabs(o.sway_force_n) < 1e-6 * thrust);
    assert_false(o.thrust_saturated);
}

/* The vehicle alone, 200 m off its track (the track along +x), heading held
 * along it: RK4 on position, velocity and the sway integral. */
static double sway_run(const cs_uuv_model_t *u, double y0, double t_end, double *y_end)
{
    cs_uuv_state_t s = {.pos_m = {0, y0, -50}, .vel_mps = {0, 0, 0}};
    const cs_uuv_ref_t r0 = {.speed_cmd_mps = 0.0, .depth_cmd_m = 50.0};
    const double l[3] = {0, 0, 0}, h = 0.02;
    double y_min = y0;
    for (int k = 0; k < (int)lround(t_end / h); k++) {
        double ky[4][3], yv[3] = {s.pos_m[1], s.vel_mps[1], s.sway_int_ms};
        for (int st = 0; st < 4; st++) {
            const double c = st == 0 ? 0.0 : (st == 3 ? 1.0 : 0.5);
            cs_uuv_state_t x = s;
            x.pos_m[1] = yv[0] + (st ? c * h * ky[st - 1][0] : 0.0);
            x.vel_mps[1] = yv[1] + (st ? c * h * ky[st - 1][1] : 0.0);
            x.sway_int_ms = yv[2] + (st ? c * h * ky[st - 1][2] : 0.0);
            cs_uuv_ref_t r = r0;
            r.cross_track_m = x.pos_m[1];
            cs_uuv_out_t o;
            cs_uuv_eval(u, &x, &r, l, &o);
            ky[st][0] = x.vel_mps[1];
            ky[st][1] = o.acc_mps2[1];
            ky[st][2] = o.sway_int_rate;
        }
        s.pos_m[1] += h / 6 * (ky[0][0] + 2 * ky[1][0] + 2 * ky[2][0] + ky[3][0]);
        s.vel_mps[1] += h / 6 * (ky[0][1] + 2 * ky[1][1] + 2 * ky[2][1] + ky[3][1]);
        s.sway_int_ms += h / 6 * (ky[0][2] + 2 * ky[1][2] + 2 * ky[2][2] + ky[3][2]);
        y_min = fmin(y_min, s.pos_m[1]);
    }
    *y_end = s.pos_m[1];
    return y_min;
}

/* Anti-windup of the sway channel: from 200 m off, the force saturates for
 * minutes; with back-calculation the vehicle comes onto its track with
 * a small overshoot (measured 2.19 m) and settles; without it (a tracking
 * time of 10^6 s) the wound-up integrator carries it 163 m past. */
static void test_sway_antiwindup(void **st)
{
    (void)st;
    cs_system_model_t m;
    cs_system_model_default(&m, 1);
    double end_aw, end_slow;
    const double over_aw = -sway_run(&m.uuv, 200.0, 900.0, &end_aw);
    cs_uuv_model_t slow = m.uuv;
    slow.antiwindup_time_s = 1e6;
    const double over_slow = -sway_run(&slow, 200.0, 900.0, &end_slow);
    printf("sway from 200 m off: overshoot %.2f m with anti-windup (end %.3f m), %.2f m without\n", over_aw,
           end_aw, over_slow);
    assert_true(over_aw < 3.0);
    assert_true(fabs(end_aw) < 0.05);
    assert_true(over_slow > 10.0 * fmax(over_aw, 1.0));
}

/* ---- the whole system -------------------------------------------------- */

/* A left turn mirrors a right turn: with y -> -y and headings negated the
 * runs are the same. Every operation of the model is odd or even in y, so
 * exactly (bit for bit) where the arithmetic is symmetric; measured: exactly
 * equal. 600 s of a 90 deg turn at 0.5 deg/s (the vehicle's turn, then the
 * ship's), 10 rods. */
static void test_left_right_mirror(void **st)
{
    (void)st;
    cs_system_model_t m;
    cs_system_model_default(&m, 10);
    m.ship.max_turn_rate_rps = 0.5 * DEG;
    cs_system_t *a = tow(&m), *b = tow(&m);
    cs_system_cmd_t ca = {.ship_speed_cmd_mps = 6 * FT_M,
                          .vehicle_speed_cmd_mps = 6 * FT_M,
                          .vehicle_depth_cmd_m = 50.0,
                          .ship_heading_cmd_rad = 90 * DEG};
    cs_system_cmd_t cb = ca;
    cb.ship_heading_cmd_rad = -90 * DEG;
    cs_system_set_cmd(a, &ca);
    cs_system_set_cmd(b, &cb);
    double worst = 0.0, lat_max = 0.0;
    for (int k = 0; k < 6000; k++) {
        step(a);
        step(b);
        cs_system_obs_t oa, ob;
        cs_system_observe(a, &oa);
        cs_system_observe(b, &ob);
        const double d[] = {oa.tension_n - ob.tension_n,
                            oa.ship_pos_m[0] - ob.ship_pos_m[0],
                            oa.ship_pos_m[1] + ob.ship_pos_m[1],
                            oa.ship_heading_rad + ob.ship_heading_rad,
                            oa.uuv_heading_rad + ob.uuv_heading_rad,
                            oa.uuv_pos_m[0] - ob.uuv_pos_m[0],
                            oa.uuv_pos_m[1] + ob.uuv_pos_m[1],
                            oa.uuv_pos_m[2] - ob.uuv_pos_m[2],
                            oa.cross_track_m + ob.cross_track_m,
                            oa.lambda_n[1] + ob.lambda_n[1]};
        for (size_t i = 0; i < sizeof d / sizeof d[0]; i++)
            worst = fmax(worst, fabs(d[i]));
        for (int j = 0; j < oa.n_nodes; j++) {
            worst = fmax(worst, fabs(oa.node_pos_m[3 * j] - ob.node_pos_m[3 * j]));
            worst = fmax(worst, fabs(oa.node_pos_m[3 * j + 1] + ob.node_pos_m[3 * j + 1]));
        }
        lat_max = fmax(lat_max, fabs(oa.uuv_pos_m[1]));
    }
    cs_system_obs_t oa;
    cs_system_observe(a, &oa);
    printf("mirror: largest difference %.3g over 600 s (the vehicle %.1f m to port, ship heading %.2f deg)\n",
           worst, lat_max, oa.ship_heading_rad / DEG);
    assert_true(lat_max > 100.0 && oa.ship_heading_rad > 45 * DEG); /* it did turn */
    assert_true(worst == 0.0);
    cs_system_free(a);
    cs_system_free(b);
}

/* Galilean invariance: ship and vehicle at 30 deg, in a uniform current of
 * 0.3 m/s against them, the ship making 6 ft/s over ground, are the still
 * water's tow at 6 ft/s + 0.3 m/s through the water on heading 0, turned by
 * 30 deg: tension within 0.1 % over 60 s of the whole model (a steady start
 * of each, found separately), the cable's shape relative to the tow point
 * turned within 0.1 % of the scope. */
static void test_galilean_invariance(void **st)
{
    (void)st;
    const double V = 6 * FT_M, c0 = 0.3, psi = 30 * DEG;
    cs_system_model_t ma, mb;
    cs_system_model_default(&ma, 10);
    mb = ma;
    mb.ship.heading0_rad = psi;
    mb.current.n_points = 1;
    mb.current.vel_mps[0][0] = -c0 * cos(psi);
    mb.current.vel_mps[0][1] = -c0 * sin(psi);
    cs_system_t *a = make(&ma), *b = make(&mb);
    if (cs_system_init_steady(a, 487.68, V + c0, 50.0, 70 * LBF_N, err, sizeof err) != 0)
        fail_msg("still water: %s", err);
    if (cs_system_init_steady(b, 487.68, V, 50.0, 70 * LBF_N, err, sizeof err) != 0)
        fail_msg("current: %s", err);
    double worst_t = 0.0, worst_x = 0.0;
    cs_system_obs_t oa, ob;
    for (int k = 0; k <= 600; k++) {
        if (k)
            step(a), step(b);
        cs_system_observe(a, &oa);
        cs_system_observe(b, &ob);
        worst_t = fmax(worst_t, fabs(ob.tension_n - oa.tension_n) / oa.tension_n);
        for (int j = 0; j < oa.n_nodes; j++) {
            const double *pa = oa.node_pos_m + 3 * j, *pb = ob.node_pos_m + 3 * j;
            const double ax = pa[0] - oa.node_pos_m[0], ay = pa[1] - oa.node_pos_m[1];
            const double rx = cos(psi) * ax - sin(psi) * ay, ry = sin(psi) * ax + cos(psi) * ay;
            const double bx = pb[0] - ob.node_pos_m[0], by = pb[1] - ob.node_pos_m[1];
            worst_x = fmax(worst_x, hypot(bx - rx, by - ry) +
                                        fabs((pb[2] - ob.node_pos_m[2]) - (pa[2] - oa.node_pos_m[2])));
        }
    }
    printf("Galilean: tension %.3f N vs %.3f N at the end, worst %.2e relative; shape within %.3f m\n",
           ob.tension_n, oa.tension_n, worst_t, worst_x);
    assert_true(worst_t < 1e-3);
    assert_true(worst_x < 1e-3 * 487.68);
    /* the ship moved along 30 deg at 6 ft/s over ground */
    assert_true(fabs(atan2(ob.ship_pos_m[1], ob.ship_pos_m[0]) - psi) < 1e-9);
    assert_true(fabs(hypot(ob.ship_pos_m[0], ob.ship_pos_m[1]) - 60.0 * V) < 1e-6);
    cs_system_free(a);
    cs_system_free(b);
}

/* Sequencing through a turn: the vehicle turns at once, the ship holds its
 * heading until it reaches the point where the vehicle turned, and then
 * follows the vehicle's path: its heading starts to change within one tick's
 * travel of that point, it ends on the vehicle's new line, and the two stay
 * apart by about the stand-off throughout (the cable between them; the
 * chord of the turn's arc is shorter than the path between them). A 180 deg
 * turn at the default 0.2 deg/s (radius 524 m), 10 rods. */
static void test_turn_sequencing(void **st)
{
    (void)st;
    cs_system_model_t m;
    cs_system_model_default(&m, 10);
    cs_system_t *s = tow(&m);
    cs_system_obs_t o;
    cs_system_observe(s, &o);
    const double standoff0 = o.uuv_pos_m[0] - o.ship_pos_m[0], turn_x = o.uuv_pos_m[0];
    cs_system_cmd_t cmd = {.ship_speed_cmd_mps = 6 * FT_M,
                           .vehicle_speed_cmd_mps = 6 * FT_M,
                           .vehicle_depth_cmd_m = 50.0,
                           .ship_heading_cmd_rad = 180 * DEG};
    cs_system_set_cmd(s, &cmd);
    double ship_turn_x = NAN, vehicle_turn_t = NAN, dmin = INFINITY, dmax = 0.0;
    for (int k = 0; k < 13000; k++) {
        step(s);
        cs_system_observe(s, &o);
        if (isnan(vehicle_turn_t) && fabs(o.uuv_heading_rad) > 1 * DEG)
            vehicle_turn_t = o.t_s;
        if (isnan(ship_turn_x) && o.ship_yaw_rate_rps != 0.0)
            ship_turn_x = o.ship_pos_m[0];
        const double d = hypot(o.uuv_pos_m[0] - o.ship_pos_m[0], o.uuv_pos_m[1] - o.ship_pos_m[1]);
        dmin = fmin(dmin, d);
        dmax = fmax(dmax, d);
    }
    printf("sequencing: vehicle turned at t = %.1f s; ship turned at x = %.2f m (turn point %.2f m); "
           "ship-vehicle distance %.1f..%.1f m (stand-off %.1f m); end: ship heading %.3f deg, its lateral "
           "offset from the vehicle's line %.3f m, the vehicle's cross-track %.3f m\n",
           vehicle_turn_t, ship_turn_x, turn_x, dmin, dmax, standoff0, o.ship_heading_rad / DEG,
           o.lateral_offset_m - (o.uuv_pos_m[1] - o.ship_pos_m[1]), o.cross_track_m);
    assert_true(vehicle_turn_t < 20.0);
    assert_true(fabs(ship_turn_x - turn_x) < 0.1 * 6 * FT_M + 1e-9 + 0.2);
    assert_true(fabs(o.ship_heading_rad - M_PI) < 1e-3);
    /* both on one line, headed back */
    assert_true(fabs(o.cross_track_m) < 1.0);
    assert_true(fabs(o.uuv_pos_m[1] - o.ship_pos_m[1]) < 1.0);
    assert_true(dmin > 0.9 * standoff0 && dmax < 1.1 * standoff0);
    cs_system_free(s);
}

/* Holding the chord (README "Holding the chord"): the track's heading is
 * the direction of v = V e_psi + c th' n_th with th' chosen so that |v| =
 * k V, so a vehicle that makes good k V along it keeps its distance c from
 * the ship while the chord turns. A 90 deg turn at 1 deg/s (radius 105 m,
 * inside the 454 m from the ship's reference point), 10 rods, the vehicle's
 * speed command held at k V: between 40 s after the command (the rate's
 * 30 s ramp and the vehicle's own heading and speed response done) and
 * 150 s, the chord turns by more than 15 deg (measured 18.8) and its length
 * changes by less than 1 % (measured -0.70 %: the vehicle's heading lags the
 * track's, which turns at about 0.35 deg/s against the heading gain 0.5 /s,
 * by about 0.7 deg); commanded k V / 1.1 instead, the chord shortens by more
 * than 3 % over the same window (measured 4.27 %): the speed the geometry
 * asks is what holds it. */
static double chord_window(double speed_ratio_cmd, double *turned_rad)
{
    cs_system_model_t m;
    cs_system_model_default(&m, 10);
    m.ship.max_turn_rate_rps = 1.0 * DEG;
    m.uuv.chord_radius_ratio = 0.5;
    const double V = 6 * FT_M, k = m.uuv.chord_speed_ratio;
    cs_system_t *s = tow(&m);
    cs_system_cmd_t cmd = {.ship_speed_cmd_mps = V,
                           .vehicle_speed_cmd_mps = V,
                           .vehicle_depth_cmd_m = 50.0,
                           .ship_heading_cmd_rad = 90 * DEG};
    cs_system_set_cmd(s, &cmd);
    cmd.vehicle_speed_cmd_mps = speed_ratio_cmd * k * V;
    cs_system_set_cmd(s, &cmd);
    cs_system_obs_t o;
    double c0 = 0.0, th0 = 0.0, c = 0.0, th = 0.0;
    for (int i = 1; i <= 1500; i++) {
        step(s);
        cs_system_observe(s, &o);
        const double dx = o.uuv_pos_m[0] - o.ship_pos_m[0], dy = o.uuv_pos_m[1] - o.ship_pos_m[1];
        c = hypot(dx, dy);
        th = atan2(dy, dx);
        if (i == 400)
            c0 = c, th0 = th;
    }
    cs_system_free(s);
    *turned_rad = th - th0;
    printf("holding the chord, the vehicle at %.3f x k V: from 40 s to 150 s the chord %.2f -> %.2f m (%+.3f "
           "%%), turned %.1f deg\n",
           speed_ratio_cmd, c0, c, 100.0 * (c - c0) / c0, (th - th0) / DEG);
    return (c - c0) / c0;
}

static void test_chord_held_at_its_speed(void **st)
{
    (void)st;
    double turned, turned_slow;
    const double held = chord_window(1.0, &turned), slow = chord_window(1.0 / 1.1, &turned_slow);
    assert_true(turned > 15 * DEG && turned_slow > 10 * DEG);
    assert_true(fabs(held) < 0.01);
    assert_true(slow < -0.03);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_ship_yaw_first_order),     cmocka_unit_test(test_tow_point_kinematics),
        cmocka_unit_test(test_sway_implicit_continuous), cmocka_unit_test(test_sway_antiwindup),
        cmocka_unit_test(test_left_right_mirror),        cmocka_unit_test(test_galilean_invariance),
        cmocka_unit_test(test_turn_sequencing),          cmocka_unit_test(test_speed_along_path),
        cmocka_unit_test(test_chord_held_at_its_speed),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
