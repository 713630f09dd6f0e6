/* The steady 3-D tow in a cross current: the time-domain system, run until it
 * is at rest in the ship's frame, against the steady solver cs_steady_solve. */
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

static char err[256];

#ifndef SETTLE_S
#define SETTLE_S 800.0
#endif

/* The case: 200 m of the default cable towed at 6 ft/s, the vehicle 40 m
 * down pulling 250 N, a uniform current across the track. */
static const double V = 1.8288, depth = 40.0, S = 200.0, T0 = 250.0;

static void solve(const cs_system_model_t *m, int n, double *rod_dir, cs_steady_result_t *r)
{
    cs_steady_req_t rq = {.ship_speed_mps = V,
                          .depth_m = depth,
                          .scope_m = S,
                          .tension_n = T0,
                          .n_rods = n,
                          .rod_dir = rod_dir};
    assert_int_equal(cs_steady_solve(m, &rq, r), 0);
    if (!r->exists)
        fail_msg("steady solve: %s", r->reason);
}

static void cross_current(cs_system_model_t *m, double cross_mps)
{
    m->current.n_points = 1;
    m->current.depth_m[0] = 0.0;
    m->current.vel_mps[0][0] = 0.0;
    m->current.vel_mps[0][1] = cross_mps;
    m->current.vel_mps[0][2] = 0.0;
}

/* Node positions (n + 1, relative to the tow point) of rods along dir. */
static void nodes_of(int n, const double *dir, int stride, double *node)
{
    double p[3] = {0.0, 0.0, 0.0};
    memcpy(node, p, sizeof p);
    for (int j = 0; j < n; j++) {
        for (int r = 0; r < stride; r++)
            for (int k = 0; k < 3; k++)
                p[k] += S / (n * stride) * dir[3 * (j * stride + r) + k];
        memcpy(node + 3 * (j + 1), p, sizeof p);
    }
}

typedef struct {
    double node_rel[3 * 65]; /* relative to the tow point */
    double lambda_n[3], tension_n, tow_tension_n;
    double node_speed_mps; /* largest node speed relative to the ship at the end */
    double e_m;            /* constraint error at the end */
} held_run_t;

/* The time-domain system with the tip held: starting from the planar steady
 * shape (still water) at rest, in the cross current, the held point moved
 * from the planar tip to `target` (tow-point relative) smoothly over 200 s,
 * then held for settle_s. */
static void run_held(int n, double cross_mps, const double target[3], double settle_s, held_run_t *out)
{
    assert_true(n <= 64);
    cs_system_model_t m;
    cs_system_model_default(&m, n);
    m.constraint.tip_mode = CS_TIP_HELD;
    double dirp[3 * 64];
    cs_steady_result_t rp;
    solve(&m, n, dirp, &rp);
    cross_current(&m, cross_mps);
    cs_system_t *s = cs_system_new(&m, err, sizeof err);
    assert_non_null(s);
    assert_int_equal(cs_system_init_shape(s, S, V, dirp), 0);
    const double ramp_s = 200.0, dt = m.dt_s;
    const int steps = (int)lround((ramp_s + settle_s) / dt);
    for (int i = 1; i <= steps; i++) {
        const double t = i * dt, f = t >= ramp_s ? 1.0 : 0.5 - 0.5 * cos(M_PI * t / ramp_s);
        double off[3];
        for (int k = 0; k < 3; k++)
            off[k] = (1.0 - f) * rp.vehicle_rel_m[k] + f * target[k];
        cs_system_set_tip_offset(s, off);
        if (cs_system_step(s, err, sizeof err) != 0)
            fail_msg("step at %.1f s: %s", t, err);
    }
    cs_system_obs_t o;
    cs_system_observe(s, &o);
    const cs_system_model_t *mm = cs_system_model(s);
    cs_system_tip_t tip;
    cs_system_tip_state(s, &tip);
    double vel[3 * 65];
    cs_cable_kinematics(&mm->cable, cs_system_cable_state(s), &tip.env, NULL, vel);
    out->node_speed_mps = 0.0;
    for (int j = 0; j <= n; j++) {
        double v2 = 0.0;
        for (int k = 0; k < 3; k++) {
            out->node_rel[3 * j + k] = o.node_pos_m[3 * j + k] - tip.env.tow_pos_m[k];
            const double vk = vel[3 * j + k] - tip.env.tow_vel_mps[k];
            v2 += vk * vk;
        }
        out->node_speed_mps = fmax(out->node_speed_mps, sqrt(v2));
    }
    memcpy(out->lambda_n, o.lambda_n, sizeof out->lambda_n);
    out->tension_n = o.tension_n;
    out->tow_tension_n = o.tow_tension_n;
    out->e_m = o.constraint_error_m;
    cs_system_free(s);
}

static double max_node_err(int n, const double *a, const double *b)
{
    double e = 0.0;
    for (int j = 0; j <= n; j++)
        e = fmax(e, sqrt(pow(a[3 * j] - b[3 * j], 2) + pow(a[3 * j + 1] - b[3 * j + 1], 2) +
                         pow(a[3 * j + 2] - b[3 * j + 2], 2)));
    return e;
}

static double dist3(const double a[3], const double b[3])
{
    return sqrt(pow(a[0] - b[0], 2) + pow(a[1] - b[1], 2) + pow(a[2] - b[2], 2));
}

/* Same rods: the solver's n-rod answer is the discrete model's own rest state
 * (each rod at rest under the load the dynamic model puts on it), so the
 * time-domain run held at the solver's vehicle position must come to rest on
 * it. A one-step integrator's fixed point is the ODE's equilibrium, so the
 * step size does not enter. What separates them: the hinge springs (0.002 N m
 * per rad, which the solver leaves out: 1.3e-6 m and 2e-6 N here, 5e-9 m and
 * 1.5e-7 N with them off), the settling left after SETTLE_S (node speeds
 * ~2e-8 m/s) and the solver's tolerance (1e-10 of the scope). Tolerance: 1e-4 m
 * on every node, 1e-4 N on lambda and on the tow tension. */
static void test_steady_cross_current_same_rods(void **st)
{
    (void)st;
    const int n = 20;
    cs_system_model_t m;
    cs_system_model_default(&m, n);
    cross_current(&m, 0.3);
    double dir[3 * 20], ref[3 * 21];
    cs_steady_result_t r;
    solve(&m, n, dir, &r);
    nodes_of(n, dir, 1, ref);
    static held_run_t h;
    run_held(n, 0.3, r.vehicle_rel_m, SETTLE_S, &h);
    const double ep = max_node_err(n, h.node_rel, ref), el = dist3(h.lambda_n, r.lambda_n);
    const double et = fabs(h.tow_tension_n - r.tow_tension_n);
    printf("  n=%d, 0.3 m/s across: vehicle %.2f m to port, %.2f m ahead; tension %.5f N (solver %.5f), tow "
           "%.5f N (solver %.5f)\n",
           n, r.lateral_m, r.standoff_m, h.tension_n, T0, h.tow_tension_n, r.tow_tension_n);
    printf(
        "    node error %.2e m, |lambda - solver| %.2e N, tow tension error %.2e N; node speed %.1e m/s, |e| "
        "%.1e m\n",
        ep, el, et, h.node_speed_mps, h.e_m);
    /* the case is 3-D: the default vehicle holds its track against the
     * current (on it, pulling the cable's tip against the current, toward
     * -y), the cable bowed across between ship and vehicle */
    assert_true(r.holds_track);
    assert_true(fabs(r.lateral_m) < 1e-6 * S);
    assert_true(r.lambda_n[1] < -0.05 * T0);
    double bow = 0.0;
    for (int j = 0; j <= n; j++)
        bow = fmax(bow, ref[3 * j + 1]);
    assert_true(bow > 5.0);
    assert_true(ep < 1e-4);
    assert_true(el < 1e-4 && et < 1e-4);
}

/* Against the continuum: the n-rod model loads each rod at its midpoint, a
 * midpoint rule, so its rest shape differs from the continuum's by O(1/n^2).
 * Held at the continuum's vehicle position (640 rods in the solver, within
 * 1/400 of the n = 32 error), the time-domain rest state's nodes, lambda and
 * tow tension must approach the continuum's 4x per doubling of n (asserted
 * 3..5.5x), and be within 1 % of the scope and 1 % of the tension at
 * n = 32. */
static void test_steady_cross_current_continuum(void **st)
{
    (void)st;
    const int NF = 640, ns[2] = {16, 32};
    cs_system_model_t m;
    cs_system_model_default(&m, 16);
    cross_current(&m, 0.3);
    double *dirf = malloc(3 * NF * sizeof(double));
    assert_non_null(dirf);
    cs_steady_result_t rf;
    solve(&m, NF, dirf, &rf);
    double ep[2], el[2], et[2];
    static held_run_t h;
    for (int i = 0; i < 2; i++) {
        const int n = ns[i];
        double ref[3 * 65];
        nodes_of(n, dirf, NF / n, ref);
        run_held(n, 0.3, rf.vehicle_rel_m, 0.5 * SETTLE_S,
                 &h); /* settled to ~1e-5 m, far below the O(1/n^2) */
        ep[i] = max_node_err(n, h.node_rel, ref);
        el[i] = dist3(h.lambda_n, rf.lambda_n);
        et[i] = fabs(h.tow_tension_n - rf.tow_tension_n);
        printf(
            "  n=%d vs continuum: node error %.4f m, |lambda - continuum| %.4f N, tow tension error %.4f N "
            "(node speed %.1e m/s)\n",
            n, ep[i], el[i], et[i], h.node_speed_mps);
    }
    printf("    ratios per doubling: nodes %.2f, lambda %.2f, tow tension %.2f (midpoint rule: 4)\n",
           ep[0] / ep[1], el[0] / el[1], et[0] / et[1]);
    for (int i = 0; i < 1; i++) {
        assert_true(ep[i] / ep[i + 1] > 3.0 && ep[i] / ep[i + 1] < 5.5);
        assert_true(el[i] / el[i + 1] > 3.0 && el[i] / el[i + 1] < 5.5);
    }
    assert_true(ep[1] < 0.01 * S && el[1] < 0.01 * T0 && et[1] < 0.01 * T0);
    free(dirf);
}

/* The track-holding vehicle itself (not a held tip): from the still-water
 * planar steady shape at rest, in the cross current, with constant commands
 * (scope fixed; the vehicle told the ship's speed V, which its speed loop
 * holds along its track, crabbed or not), the time-domain system
 * crabs, closes its track and comes to rest in the ship's frame. Its
 * stand-off is neutral under these commands (the speed loop holds any), so
 * the solver is asked at the tension the run settled on. Every node, lambda,
 * the tow tension and the vehicle's thrust and sway force must be the
 * solver's, on the same rods, within what is left of the settling after
 * 2 SETTLE_S (node speeds ~1e-8 m/s) and the hinge springs the solver leaves
 * out (measured: 7e-7 m, 4e-7 N on lambda, 1e-6 N on the tow tension):
 * 1e-5 m on every node, 1e-5 N on lambda, the tow tension and the vehicle's
 * thrust and sway force, the vehicle within 1e-5 m of its track. */
static void test_steady_cross_current_vehicle(void **st)
{
    (void)st;
    const int n = 20;
    cs_system_model_t m;
    cs_system_model_default(&m, n);
    double dirp[3 * 20];
    cs_steady_result_t rp, r0;
    solve(&m, n, dirp, &rp);
    cross_current(&m, 0.3);
    solve(&m, n, NULL, &r0);
    cs_system_t *s = cs_system_new(&m, err, sizeof err);
    assert_non_null(s);
    assert_int_equal(cs_system_init_shape(s, S, V, dirp), 0);
    cs_system_cmd_t cmd = {.ship_speed_cmd_mps = V,
                           .vehicle_speed_cmd_mps = V,
                           .vehicle_depth_cmd_m = depth,
                           .ship_turn_rate_max_rps = m.ship.max_turn_rate_rps};
    cs_system_set_cmd(s, &cmd);
    const int steps = (int)lround(2.0 * SETTLE_S / m.dt_s);
    for (int i = 1; i <= steps; i++)
        if (cs_system_step(s, err, sizeof err) != 0)
            fail_msg("step %d: %s", i, err);
    cs_system_obs_t o;
    cs_system_observe(s, &o);
    cs_system_tip_t tip;
    cs_system_tip_state(s, &tip);
    double node[3 * 21], vel[3 * 21], speed = 0.0;
    cs_cable_kinematics(&cs_system_model(s)->cable, cs_system_cable_state(s), &tip.env, NULL, vel);
    for (int j = 0; j <= n; j++) {
        double v2 = 0.0;
        for (int k = 0; k < 3; k++) {
            node[3 * j + k] = o.node_pos_m[3 * j + k] - tip.env.tow_pos_m[k];
            v2 += pow(vel[3 * j + k] - tip.env.tow_vel_mps[k], 2);
        }
        speed = fmax(speed, sqrt(v2));
    }
    cs_steady_req_t rq = {
        .ship_speed_mps = V, .depth_m = -o.uuv_pos_m[2], .scope_m = S, .tension_n = o.tension_n, .n_rods = n};
    double dir[3 * 20], ref[3 * 21];
    rq.rod_dir = dir;
    cs_steady_result_t r;
    assert_int_equal(cs_steady_solve(&m, &rq, &r), 0);
    if (!r.feasible)
        fail_msg("steady solve: %s", r.reason);
    nodes_of(n, dir, 1, ref);
    const double ep = max_node_err(n, node, ref), el = dist3(o.lambda_n, r.lambda_n);
    const double et = fabs(o.tow_tension_n - r.tow_tension_n);
    printf("  vehicle on its track, 0.3 m/s across: tension %.4f N, cross-track %.2e m, heading %.4f deg "
           "(solver "
           "%.4f), sway %.3f N (solver %.3f), thrust %.3f N (solver %.3f)\n",
           o.tension_n, o.cross_track_m, o.uuv_heading_rad * 180.0 / M_PI, r.heading_deg, o.uuv_sway_force_n,
           r.sway_force_n, o.uuv_thrust_n, r.thrust_n);
    printf("    node error %.2e m, |lambda - solver| %.2e N, tow tension error %.2e N; node speed %.1e m/s\n",
           ep, el, et, speed);
    cs_system_free(s);
    assert_true(r.holds_track && fabs(r.lambda_n[1]) > 0.05 * o.tension_n);
    assert_true(fabs(o.cross_track_m) < 1e-5);
    assert_true(ep < 1e-5);
    assert_true(el < 1e-5 && et < 1e-5);
    assert_true(fabs(o.uuv_sway_force_n - r.sway_force_n) < 1e-5);
    assert_true(fabs(o.uuv_thrust_n - r.thrust_n) < 1e-5);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_steady_cross_current_same_rods),
        cmocka_unit_test(test_steady_cross_current_continuum),
        cmocka_unit_test(test_steady_cross_current_vehicle),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
