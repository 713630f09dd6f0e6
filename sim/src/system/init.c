/* Initial conditions: a given shape at rest in the ship's frame, and the
 * steady state found by the simulator itself (continuum shape, then dynamic
 * relaxation of the discrete model with kinetic damping, then a secant on the
 * stand-off until the tension at the vehicle is the one asked for). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "system_internal.h"
#include "sys_math.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* The tow point in calm water at the current state. */
static void tow_pos(const cs_system_t *s, double p[3])
{
    cs_part_io_t io;
    cs__system_load(s, &io);
    memcpy(p, io.tow_pos_m, sizeof io.tow_pos_m);
}

/* A new initial state starts the statistics and the integrator afresh. */
static void restart_counters(cs_system_t *s)
{
    s->have_k1 = 0;
    s->failures = 0;
    s->solves = 0;
    s->roundoff_solves = 0;
    s->stiff_steps = 0;
}

/* The initial conditions are found on heading 0, the current turned by
 * -heading0 with them; then the whole state turns onto heading0 about the
 * ship (which starts at the origin). Heading 0 leaves them as they were. */
static void turn_current(cs_current_model_t *c, double angle_rad)
{
    const double ca = cos(angle_rad), sa = sin(angle_rad);
    for (int i = 0; i < c->n_points; i++) {
        const double vx = c->vel_mps[i][0], vy = c->vel_mps[i][1];
        c->vel_mps[i][0] = ca * vx - sa * vy;
        c->vel_mps[i][1] = sa * vx + ca * vy;
    }
}

static void turn_xy(double v[2], double ca, double sa)
{
    const double x = v[0], y = v[1];
    v[0] = ca * x - sa * y;
    v[1] = sa * x + ca * y;
}

/* The vehicle part's trim on a fresh guidance: it heads for its reference
 * (the crab in a current) from the start; with lambda every channel in
 * equilibrium carrying it. */
static int trim_vehicle(cs_system_t *s, double ship_speed_mps, const double *lambda, char *err,
                        size_t err_len)
{
    cs_uuv_state_t u;
    cs_uuv_ref_t r;
    cs__system_guidance_reset(s);
    cs__system_uuv_at(s, s->t, &u, &r);
    const cs_part_trim_t t = {.ship_speed_mps = ship_speed_mps, .lambda_n = lambda, .uuv_ref = &r};
    return cs__system_trim(s, CS_PART_VEHICLE, &t, err, err_len);
}

static int turn_onto_heading0(cs_system_t *s)
{
    const int n = s->n;
    const double psi = s->m.ship.heading0_rad;
    if (psi != 0.0) {
        const double ca = cos(psi), sa = sin(psi);
        double *rod = s->rod_dir, *np = s->node_pos;
        for (int j = 0; j < n; j++) {
            for (int i = 0; i < 3; i++)
                rod[3 * j + i] = np[3 * (j + 1) + i] - np[3 * j + i];
            turn_xy(rod + 3 * j, ca, sa);
        }
        /* the hinge angles are inertial (cable.h): the turned shape, at rest
         * relative to the ship as the start is */
        cs_cable_set_shape(&s->m.cable, cs_system_cable_state(s), rod);
        cs_part_io_t io;
        cs__system_load(s, &io);
        turn_xy(io.ship.pos_m, ca, sa);
        io.ship.heading_rad += psi;
        io.uuv.heading_rad += psi;
        turn_xy(io.uuv.pos_m, ca, sa);
        turn_xy(io.uuv.vel_mps, ca, sa);
        cs__system_store(s, CS_PART_SHIP, &io);
        cs__system_store(s, CS_PART_VEHICLE, &io);
        turn_xy(cs__system_eint(s), ca, sa);
        turn_xy(s->tip_offset, ca, sa);
        turn_xy(s->lambda_warm, ca, sa);
        turn_xy(s->lambda_static, ca, sa);
    }
    cs__system_guidance_reset(s);
    s->cmd.ship_heading_cmd_rad = psi;
    s->have_k1 = 0;
    return cs__system_eval_here(s);
}

static int init_shape_core(cs_system_t *s, double scope_m, double ship_speed_mps, const double *rod_dir)
{
    const int n = s->n;
    if (!(scope_m > 0.0) || !isfinite(scope_m) || !isfinite(ship_speed_mps))
        return -1;
    cs__system_clear_state(s);
    s->t = 0.0;
    const cs_part_trim_t start = {.ship_speed_mps = ship_speed_mps, .scope_m = scope_m};
    if (cs__system_trim(s, CS_PART_SHIP, &start, NULL, 0) != 0 ||
        cs__system_trim(s, CS_PART_WINCH, &start, NULL, 0) != 0)
        return -1;
    s->tip_mode = s->m.constraint.tip_mode;
    cs_cable_set_shape(&s->m.cable, cs_system_cable_state(s), rod_dir);

    cs_cable_env_t env = {.t_s = 0.0};
    tow_pos(s, env.tow_pos_m);
    env.tow_vel_mps[0] = ship_speed_mps;
    cs_cable_kinematics(&s->m.cable, cs_system_cable_state(s), &env, s->node_pos, s->node_vel);
    const double *P = s->node_pos + 3 * n;
    cs__system_vehicle_on_tip(s);
    for (int i = 0; i < 3; i++)
        s->tip_offset[i] = P[i] - env.tow_pos_m[i];
    s->cmd = (cs_system_cmd_t){.ship_speed_cmd_mps = ship_speed_mps,
                               .payout_rate_cmd_mps = 0.0,
                               .vehicle_speed_cmd_mps = ship_speed_mps,
                               .vehicle_depth_cmd_m = -P[2],
                               .ship_heading_cmd_rad = s->m.ship.heading0_rad,
                               .ship_turn_rate_max_rps = s->m.ship.max_turn_rate_rps,
                               .vehicle_offset_cmd_m = 0.0};
    memset(s->lambda_warm, 0, sizeof s->lambda_warm);
    s->iters_step = 0;
    restart_counters(s);
    /* the vehicle trimmed for the ship's speed, the cable not yet felt */
    if (trim_vehicle(s, ship_speed_mps, NULL, NULL, 0) != 0)
        return -1;
    return cs__system_eval_here(s);
}

int cs_system_init_shape(cs_system_t *s, double scope_m, double ship_speed_mps, const double *rod_dir)
{
    const cs_current_model_t saved = s->m.current;
    turn_current(&s->m.current, -s->m.ship.heading0_rad);
    int rc = init_shape_core(s, scope_m, ship_speed_mps, rod_dir);
    s->m.current = saved;
    return rc != 0 ? rc : turn_onto_heading0(s);
}

int cs_system_init_straight(cs_system_t *s, double scope_m, double ship_speed_mps, const double dir[3])
{
    for (int j = 0; j < s->n; j++)
        memcpy(s->rod_dir + 3 * j, dir, 3 * sizeof(double));
    return cs_system_init_shape(s, scope_m, ship_speed_mps, s->rod_dir);
}

static double rel_kinetic(const cs_system_t *s)
{
    /* Sum of squared node speeds relative to the tow point (and the holder's,
     * when moored): a kinetic-energy proxy, enough to find its peaks. */
    cs_part_io_t io;
    cs__system_load(s, &io);
    const double psi = io.ship.heading_rad, V = io.ship.speed_mps;
    double k = 0.0, vt = V * cos(psi), vy = V * sin(psi);
    for (int i = 1; i <= s->n; i++) {
        const double *v = s->node_vel + 3 * i;
        k += (v[0] - vt) * (v[0] - vt) + (v[1] - vy) * (v[1] - vy) + v[2] * v[2];
    }
    if (s->tip_mode == CS_TIP_MOORED_) {
        const double *v = io.uuv.vel_mps;
        k += (v[0] - vt) * (v[0] - vt) + (v[1] - vy) * (v[1] - vy) + v[2] * v[2];
    }
    return k;
}

/* Kinetic damping: integrate, and at every kinetic-energy peak stop the cable
 * (and the holder) where they are, relative to the ship. Converges to the
 * static equilibrium in the ship's frame; the path is not physical, the end
 * point is. keep_offset: the mooring point is already in tip_offset. */
static int relax_core(cs_system_t *s, double max_time_s, double vel_tol_mps, int keep_offset, char *err,
                      size_t err_len);

/* The relaxation finds the calm-water rest state (the waves ramp in from
 * the run's t = 0 on, waves.h). */
static int relax_calm(cs_system_t *s, double max_time_s, double vel_tol_mps, int keep_offset, char *err,
                      size_t err_len)
{
    const int paused = s->waves_paused;
    s->waves_paused = 1;
    const int rc = relax_core(s, max_time_s, vel_tol_mps, keep_offset, err, err_len);
    s->waves_paused = paused;
    return rc;
}

/* At a kinetic-energy peak: the cable stopped where it is, the holder moving
 * with the ship. */
static int stop_at_peak(cs_system_t *s, char *err, size_t err_len)
{
    cs__system_cable_stop(s);
    if (s->tip_mode == CS_TIP_MOORED_) {
        cs_part_io_t io;
        cs__system_load(s, &io);
        const double psi = io.ship.heading_rad;
        io.uuv.vel_mps[0] = io.ship.speed_mps * cos(psi);
        io.uuv.vel_mps[1] = io.ship.speed_mps * sin(psi);
        io.uuv.vel_mps[2] = 0.0;
        cs__system_store(s, CS_PART_VEHICLE, &io);
    }
    s->have_k1 = 0;
    if (cs__system_eval_here(s) != 0) {
        set_err(err, err_len, "%s", s->fail_msg);
        return -1;
    }
    return 0;
}

/* Steps, stopping at every kinetic-energy peak, until a peak is below
 * vel_tol_mps (rms over the nodes): the steps taken, or -1. */
static int damp_to_rest(cs_system_t *s, double max_time_s, double vel_tol_mps, char *err, size_t err_len)
{
    double t0 = s->t, kprev = 0.0;
    int steps = 0;
    while (s->t - t0 < max_time_s) {
        if (s->cancel && *s->cancel) {
            set_err(err, err_len, "stopped while relaxing to the initial state at step %d", steps);
            return -1;
        }
        if (cs_system_step(s, err, err_len) != 0)
            return -1;
        steps++;
        double k = rel_kinetic(s);
        if (k < kprev) {
            if (stop_at_peak(s, err, err_len) != 0)
                return -1;
            if (sqrt(kprev / s->n) < vel_tol_mps)
                return steps;
            k = 0.0;
        }
        kprev = k;
    }
    set_err(err, err_len, "relaxation did not settle to %.3g m/s within %.1f s", vel_tol_mps, max_time_s);
    return -1;
}

/* The vehicle back on the tip after a relaxation (rc its result so far):
 * evaluated, trimmed unless inside init_steady (keep_offset: the trim waits
 * for the final stand-off), evaluated again. */
static int vehicle_back(cs_system_t *s, int rc, int keep_offset, char *err, size_t err_len)
{
    s->tip_mode = CS_TIP_VEHICLE;
    memset(cs__system_eint(s), 0, 3 * sizeof(double));
    s->have_k1 = 0;
    if (rc == 0 && cs__system_eval_here(s) != 0) {
        set_err(err, err_len, "%s", s->fail_msg);
        rc = -1;
    }
    if (rc == 0 && !keep_offset)
        rc = trim_vehicle(s, 0.0, s->lambda_static, err, err_len);
    s->have_k1 = 0;
    if (rc == 0 && cs__system_eval_here(s) != 0) {
        set_err(err, err_len, "%s", s->fail_msg);
        rc = -1;
    }
    return rc;
}

static int relax_core(cs_system_t *s, double max_time_s, double vel_tol_mps, int keep_offset, char *err,
                      size_t err_len)
{
    const int was_vehicle = s->tip_mode == CS_TIP_VEHICLE;
    if (was_vehicle) {
        if (!keep_offset) {
            double tp[3];
            tow_pos(s, tp);
            cs_part_io_t io;
            cs__system_load(s, &io);
            for (int i = 0; i < 3; i++)
                s->tip_offset[i] = io.uuv.pos_m[i] - tp[i];
        }
        s->tip_mode = CS_TIP_MOORED_;
        s->have_k1 = 0;
    }
    const int steps = damp_to_rest(s, max_time_s, vel_tol_mps, err, err_len);
    int rc = steps < 0 ? -1 : 0;
    /* The static equilibrium's tip force: the vehicle is trimmed to carry it. */
    memcpy(s->lambda_static, s->lambda, sizeof s->lambda_static);
    if (was_vehicle)
        rc = vehicle_back(s, rc, keep_offset, err, err_len);
    return rc == 0 ? steps : -1;
}

void cs_system_set_cancel(cs_system_t *s, volatile sig_atomic_t *cancel)
{
    s->cancel = cancel;
}

int cs_system_relax(cs_system_t *s, double max_time_s, double vel_tol_mps, char *err, size_t err_len)
{
    return relax_calm(s, max_time_s, vel_tol_mps, 0, err, err_len);
}

static void progress(cs_system_t *s, const char *phase, double frac)
{
    if (s->progress)
        s->progress(s->progress_ctx, phase, frac);
}

void cs_system_set_progress(cs_system_t *s, cs_progress_fn fn, void *ctx)
{
    s->progress = fn;
    s->progress_ctx = ctx;
}

/* The steady tow into rod_dir, and the tip force it implies. The continuum
 * answer (cs_steady_solve) says whether a steady state exists and why not;
 * the same shooting on the model's own n rods gives the discrete model's
 * equilibrium, which the relaxation then only polishes (hinge springs). Long
 * rods in strong drag may find no rest direction: then the continuum shape's
 * chords. */
static int continuum_shape(cs_system_t *s, double scope_m, double ship_speed_mps, double depth_m,
                           double tension_n, double lambda[3], char *err, size_t err_len)
{
    const int n = s->n;
    const cs_system_model_t *m = &s->m;
    if (!(scope_m > 0.0) || !isfinite(scope_m) || !isfinite(ship_speed_mps) || !isfinite(depth_m) ||
        !(tension_n > 0.0) || !isfinite(tension_n)) {
        set_err(err, err_len, "init_steady: need scope > 0, finite speed and depth, tension > 0");
        return -1;
    }
    if (m->constraint.tip_mode == CS_TIP_FREE) {
        set_err(err, err_len, "init_steady: a free tip carries no tension");
        return -1;
    }
    progress(s, "steady tow (continuum)", 0.0);
    cs_steady_req_t rq = {
        .ship_speed_mps = ship_speed_mps, .depth_m = depth_m, .scope_m = scope_m, .tension_n = tension_n};
    cs_steady_result_t r;
    if (cs_steady_solve(m, &rq, &r) != 0 || !r.exists) {
        set_err(err, err_len, "no steady state: %s", r.reason);
        return -1;
    }
    memcpy(lambda, r.lambda_n, 3 * sizeof(double));
    progress(s, "steady tow on the rods", 0.2);
    /* the continuum's chords at the rods: the shape to start from */
    const int per = (1000 + n - 1) / n;
    double *fine = malloc(3 * (size_t)(n * per) * sizeof(double));
    if (!fine) {
        set_err(err, err_len, "out of memory");
        return -1;
    }
    cs_steady_result_t rd;
    rq.n_rods = n * per;
    rq.rod_dir = fine;
    if (cs_steady_solve(m, &rq, &rd) != 0 || !rd.exists) {
        free(fine);
        set_err(err, err_len, "no steady state on %d rods: %s", n * per, rd.reason);
        return -1;
    }
    for (int j = 0; j < n; j++)
        for (int i = 0; i < 3; i++) {
            double c = 0.0;
            for (int k = 0; k < per; k++)
                c += fine[3 * (j * per + k) + i];
            s->rod_dir[3 * j + i] = c;
        }
    memcpy(fine, s->rod_dir, 3 * (size_t)n * sizeof(double));
    /* the rods' own rest shape next to it (the relaxation then only polishes
     * the hinge springs); else the chords, relaxed */
    rq.n_rods = n;
    rq.rod_dir = s->rod_dir;
    rq.rod_guess = fine;
    rq.tip_angle_guess_deg = rd.tip_angle_deg;
    rq.lateral_angle_guess_deg = rd.lateral_angle_deg;
    if (cs_steady_solve(m, &rq, &rd) == 0 && rd.exists &&
        fabs(rd.standoff_m - r.standoff_m) + fabs(rd.lateral_m - r.lateral_m) < 0.05 * scope_m) {
        memcpy(lambda, rd.lambda_n, 3 * sizeof(double));
        free(fine);
        return 0;
    }
    memcpy(s->rod_dir, fine, 3 * (size_t)n * sizeof(double));
    free(fine);
    return 0;
}

/* The mooring point of the relaxation's holder, placed so that the spring
 * already carries the tip force: the start is then at rest. */
static void moor_for(cs_system_t *s, const double lambda[3])
{
    const double mass = s->part[CS_PART_VEHICLE]->inertia_kg(&s->m), w0 = CS_MOOR_OMEGA_RADPS;
    for (int i = 0; i < 3; i++)
        s->tip_offset[i] += lambda[i] / (mass * w0 * w0);
}

static int continuum_core(cs_system_t *s, double scope_m, double ship_speed_mps, double depth_m,
                          double tension_n, char *err, size_t err_len)
{
    double lambda[3];
    if (continuum_shape(s, scope_m, ship_speed_mps, depth_m, tension_n, lambda, err, err_len) != 0)
        return -1;
    if (init_shape_core(s, scope_m, ship_speed_mps, s->rod_dir) != 0) {
        set_err(err, err_len, "init_continuum: %s", s->fail_msg);
        return -1;
    }
    cs_part_io_t io;
    cs__system_load(s, &io);
    s->cmd.vehicle_depth_cmd_m = -io.uuv.pos_m[2];
    memcpy(s->lambda_warm, lambda, sizeof s->lambda_warm);
    if (s->tip_mode == CS_TIP_VEHICLE && trim_vehicle(s, ship_speed_mps, lambda, err, err_len) != 0)
        return -1;
    restart_counters(s);
    if (cs__system_eval_here(s) != 0) {
        set_err(err, err_len, "init_continuum: %s", s->fail_msg);
        return -1;
    }
    return 0;
}

/* Coarse rods: a rod whose drag across it (at full incidence) is more than
 * half the tension cannot follow the continuum's curve; the advice an error
 * then ends with ("" otherwise). */
static void coarse_rod_advice(const cs_system_t *s, double scope_m, double ship_speed_mps, double tension_n,
                              char *advice, size_t len)
{
    const int n = s->n;
    const cs_cable_model_t *cm = &s->m.cable;
    const double qn = 0.5 * cm->water_density_kgpm3 * cm->diameter_m * cm->normal_drag_coeff *
                      ship_speed_mps * ship_speed_mps;
    const int n_fine = (int)ceil(2.0 * scope_m * qn / tension_n);
    advice[0] = '\0';
    if (n < n_fine)
        snprintf(
            advice, len,
            "; rods of %.1f m carry up to %.0f N of drag across them against %.0f N of tension: use n >= %d",
            scope_m / n, qn * scope_m / n, tension_n, n_fine);
}

/* Broyden's secant on the holder's offset x (stand-off, lateral) for the
 * residual F (tension, lateral). */
typedef struct {
    double J[2][2], F_prev[2], x_prev[2];
} secant_t;

/* The next step d after iteration it (0: the probe of the stand-off, more
 * stand-off giving more tension), capped at 2 % of the scope; -1 when the
 * tension does not grow with the stand-off (J[0][0] <= 0). */
static int secant_step(secant_t *b, int it, int lateral, double scope_m, double T, double tension_n,
                       const double F[2], const double x[2], double d[2])
{
    if (it == 0) {
        d[0] = 1e-3 * scope_m * (T < tension_n ? 1.0 : -1.0);
        d[1] = 0.0;
    } else {
        double(*J)[2] = b->J;
        /* Broyden's update from the last step */
        double dx[2] = {x[0] - b->x_prev[0], x[1] - b->x_prev[1]},
               dF[2] = {F[0] - b->F_prev[0], F[1] - b->F_prev[1]};
        double nn = dx[0] * dx[0] + dx[1] * dx[1];
        if (it == 1 && dx[0] != 0.0) {
            J[0][0] = dF[0] / dx[0];
            J[1][0] = dF[1] / dx[0];
        } else if (nn > 0.0) {
            for (int r = 0; r < 2; r++) {
                double res = dF[r] - J[r][0] * dx[0] - J[r][1] * dx[1];
                J[r][0] += res * dx[0] / nn;
                J[r][1] += res * dx[1] / nn;
            }
        }
        if (!(J[0][0] > 0.0))
            return -1;
        double det = J[0][0] * J[1][1] - J[0][1] * J[1][0];
        if (!lateral || !(fabs(det) > 1e-12 * fabs(J[0][0] * J[1][1]))) {
            d[0] = -F[0] / J[0][0];
            d[1] = 0.0;
        } else {
            d[0] = -(J[1][1] * F[0] - J[0][1] * F[1]) / det;
            d[1] = -(J[0][0] * F[1] - J[1][0] * F[0]) / det;
        }
        double cap = 0.02 * scope_m;
        for (int i = 0; i < 2; i++)
            d[i] = d[i] > cap ? cap : (d[i] < -cap ? -cap : d[i]);
    }
    memcpy(b->x_prev, x, sizeof b->x_prev);
    memcpy(b->F_prev, F, sizeof b->F_prev);
    return 0;
}

/* Where the rods' own equilibrium was not found directly: relaxations and a
 * secant (Broyden) on the holder's offset until the tension is the one
 * asked and, with the vehicle, it is on its track (lateral control: the
 * start has the whole current) or the cable does not pull it sideways
 * (lambda_y = 0; the start has no cross-track current). */
static int rest_at_tension(cs_system_t *s, double scope_m, double tension_n, int lateral, int on_track,
                           const char *advice, char *err, size_t err_len)
{
    const int n = s->n;
    /* on the track: the vehicle's y (the ship on y = 0, its track), which
     * follows the holder's nearly one to one */
    secant_t b = {.J = {{0.0, 0.0}, {0.0, on_track ? 1.0 : tension_n / scope_m}}};
    const double lat_tol = on_track ? 1e-5 * scope_m : 1e-3 * tension_n;
    for (int it = 0; it < 20; it++) {
        progress(s, "relaxing on the rods", 0.3 + 0.03 * it);
        if (relax_calm(s, 3000.0, 1e-4, 1, err, err_len) < 0)
            return -1;
        cs_part_io_t io;
        cs__system_load(s, &io);
        double T = norm3(s->lambda_static),
               F[2] = {T - tension_n, on_track ? io.uuv.pos_m[1] : (lateral ? s->lambda_static[1] : 0.0)};
        double x[2] = {s->tip_offset[0], s->tip_offset[1]};
        if (fabs(F[0]) <= 1e-3 * tension_n && fabs(F[1]) <= lat_tol)
            return 0;
        if (it == 19) {
            set_err(err, err_len,
                    "init_steady: the %d-rod model has no rest state next to the steady tow (tension %.2f N, "
                    "wanted %.2f N, %s %.2f %s after %d relaxations)%s",
                    n, T, tension_n, on_track ? "off the track by" : "lateral pull", F[1],
                    on_track ? "m" : "N", it + 1, advice);
            return -1;
        }
        double d[2];
        if (secant_step(&b, it, lateral, scope_m, T, tension_n, F, x, d) != 0) {
            set_err(err, err_len,
                    "init_steady: the %d-rod model has no rest state next to the steady tow (tension does "
                    "not grow with stand-off there: %.3g N/m)%s",
                    n, b.J[0][0], advice);
            return -1;
        }
        double off[3] = {x[0] + d[0], x[1] + d[1], s->tip_offset[2]};
        cs_system_set_tip_offset(s, off);
    }
    return 0;
}

/* Ship back to the origin, clock to zero, vehicle on the tip and trimmed. */
static int start_at_origin(cs_system_t *s, int mode, double ship_speed_mps, char *err, size_t err_len)
{
    cs_part_io_t io;
    cs__system_load(s, &io);
    double shift = io.ship.pos_m[0];
    io.ship.pos_m[0] = 0.0;
    io.uuv.pos_m[0] -= shift;
    cs__system_store(s, CS_PART_SHIP, &io);
    cs__system_store(s, CS_PART_VEHICLE, &io);
    s->t = 0.0;
    s->tip_mode = mode;
    s->have_k1 = 0;
    if (cs__system_eval_here(s) != 0) {
        set_err(err, err_len, "init_steady: %s", s->fail_msg);
        return -1;
    }
    cs__system_vehicle_on_tip(s);
    memset(cs__system_eint(s), 0, 3 * sizeof(double));
    s->cmd.vehicle_depth_cmd_m = -s->node_pos[3 * s->n + 2];
    if (mode == CS_TIP_VEHICLE && trim_vehicle(s, ship_speed_mps, s->lambda_static, err, err_len) != 0)
        return -1;
    restart_counters(s);
    if (cs__system_eval_here(s) != 0) {
        set_err(err, err_len, "init_steady: %s", s->fail_msg);
        return -1;
    }
    return 0;
}

/* The continuum's shape on the rods, relaxed (the tip on the moored mass in
 * vehicle mode, rigidly held in held mode) to the tension asked, then the
 * start at the origin. */
static int steady_core(cs_system_t *s, double scope_m, double ship_speed_mps, double depth_m,
                       double tension_n, char *err, size_t err_len)
{
    const cs_system_model_t *m = &s->m;
    double lambda0[3];
    if (continuum_shape(s, scope_m, ship_speed_mps, depth_m, tension_n, lambda0, err, err_len) != 0)
        return -1;
    const int mode = m->constraint.tip_mode;
    int rc = init_shape_core(s, scope_m, ship_speed_mps, s->rod_dir);
    if (rc != 0)
        set_err(err, err_len, "init_steady: %s", s->fail_msg);
    if (mode == CS_TIP_VEHICLE)
        moor_for(s, lambda0);
    s->cmd.vehicle_depth_cmd_m = depth_m;
    const int lateral = mode == CS_TIP_VEHICLE,
              on_track = lateral && s->part[CS_PART_VEHICLE]->holds_track(m);
    char advice[200];
    coarse_rod_advice(s, scope_m, ship_speed_mps, tension_n, advice, sizeof advice);
    if (rc != 0 || rest_at_tension(s, scope_m, tension_n, lateral, on_track, advice, err, err_len) != 0 ||
        start_at_origin(s, mode, ship_speed_mps, err, err_len) != 0)
        return -1;
    progress(s, "steady state found", 1.0);
    return 0;
}

/* The steady starts of a vehicle that holds its track are the steady tow
 * in the whole current: the solver's shape, bowed across by the current, the
 * vehicle on its track, its sway force carrying the cable's lateral pull.
 * Any other tip (held, or a vehicle without lateral control, which the cable
 * would pull across to wherever it drifts) starts in the along-track current
 * alone; the cross-track part acts from t = 0 (sim/src/system/README.md). */
static void along_track_only(const cs_system_t *s, cs_current_model_t *c)
{
    if (s->m.constraint.tip_mode == CS_TIP_VEHICLE && cs_part_of(&s->m, CS_PART_VEHICLE)->holds_track(&s->m))
        return;
    for (int i = 0; i < c->n_points; i++)
        c->vel_mps[i][1] = 0.0;
}

int cs_system_init_continuum(cs_system_t *s, double scope_m, double ship_speed_mps, double depth_m,
                             double tension_n, char *err, size_t err_len)
{
    const cs_current_model_t saved = s->m.current;
    turn_current(&s->m.current, -s->m.ship.heading0_rad);
    along_track_only(s, &s->m.current);
    int rc = continuum_core(s, scope_m, ship_speed_mps, depth_m, tension_n, err, err_len);
    s->m.current = saved;
    if (rc == 0 && turn_onto_heading0(s) != 0) {
        set_err(err, err_len, "init_continuum: %s", s->fail_msg);
        rc = -1;
    }
    return rc;
}

int cs_system_init_steady(cs_system_t *s, double scope_m, double ship_speed_mps, double depth_m,
                          double tension_n, char *err, size_t err_len)
{
    const cs_current_model_t saved = s->m.current;
    turn_current(&s->m.current, -s->m.ship.heading0_rad);
    along_track_only(s, &s->m.current);
    int rc = steady_core(s, scope_m, ship_speed_mps, depth_m, tension_n, err, err_len);
    s->m.current = saved;
    if (rc == 0 && turn_onto_heading0(s) != 0) {
        set_err(err, err_len, "init_steady: %s", s->fail_msg);
        rc = -1;
    }
    return rc;
}
