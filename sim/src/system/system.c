/* Ship + winch + cable + UUV: one flat state vector, one derivative function,
 * three fixed-step integrators (README.md derives them).
 * - extrapolated (default): the semi-implicit step Richardson-extrapolated.
 * - semi-implicit: one linearly implicit Euler step, the cable's
 *   drag Jacobian and geometric stiffness in the recursion, the tip constraint
 *   discretised for the step; one cable evaluation per step.
 * - rk4: classical RK4 with the lambda solve in every stage; the derivative at
 *   the end of a step is kept as the first stage of the next one (and gives the
 *   observation its lambda, constraint error and node positions), so a step
 *   costs four cable evaluations. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "system_internal.h"

/* ---- current profile ------------------------------------------------------ */

void cs__system_current_at(void *ctx, const double pos[3], double t_s, double vel[3])
{
    (void)t_s;
    const cs_current_model_t *c = ctx;
    double d = -pos[2];
    int k = c->n_points;
    if (k == 1 || d <= c->depth_m[0]) {
        memcpy(vel, c->vel_mps[0], 3 * sizeof(double));
        return;
    }
    if (d >= c->depth_m[k - 1]) {
        memcpy(vel, c->vel_mps[k - 1], 3 * sizeof(double));
        return;
    }
    int i = 0;
    while (d > c->depth_m[i + 1])
        i++;
    double f = (d - c->depth_m[i]) / (c->depth_m[i + 1] - c->depth_m[i]);
    for (int j = 0; j < 3; j++)
        vel[j] = (1 - f) * c->vel_mps[i][j] + f * c->vel_mps[i + 1][j];
}

/* ---- validation ----------------------------------------------------------- */

#define CHECK(cond, ...)                                                                                     \
    do {                                                                                                     \
        if (!(cond)) {                                                                                       \
            set_err(err, err_len, __VA_ARGS__);                                                              \
            return -1;                                                                                       \
        }                                                                                                    \
    } while (0)

static int pos_finite(double v)
{
    return isfinite(v) && v > 0.0;
}

static int nonneg_finite(double v)
{
    return isfinite(v) && v >= 0.0;
}

static int model_check(const cs_system_model_t *m, char *err, size_t err_len)
{
    char cerr[200];
    if (cs_cable_model_check(&m->cable, cerr, sizeof cerr) != 0) {
        set_err(err, err_len, "cable: %s", cerr);
        return -1;
    }
    CHECK(isfinite(m->dt_s) && m->dt_s >= CS_DT_MIN_S * (1.0 - 1e-9),
          "dt_s must be at least %g s (the lower bound: finer steps gain nothing measurable), "
          "got %g",
          CS_DT_MIN_S, m->dt_s);
    CHECK(m->dt_s <= CS_DT_MAX_S * (1.0 + 1e-9),
          "dt_s must be at most %g s (the upper bound: the control period), got %g", CS_DT_MAX_S, m->dt_s);
    CHECK(cs_integrator_name(m->integrator) != NULL,
          "integrator must be %d (semi-implicit), %d (rk4) or %d (extrapolated), got %d",
          CS_INTEGRATOR_SEMI_IMPLICIT, CS_INTEGRATOR_RK4, CS_INTEGRATOR_EXTRAPOLATED, m->integrator);
    CHECK(!m->dense_oracle || m->integrator == CS_INTEGRATOR_RK4,
          "dense_oracle evaluates plain accelerations: it needs integrator rk4");
    CHECK(nonneg_finite(m->min_scope_m), "min_scope_m must be >= 0, got %g", m->min_scope_m);
    CHECK(pos_finite(m->ship.speed_time_constant_s), "ship.speed_time_constant_s must be > 0, got %g",
          m->ship.speed_time_constant_s);
    for (int i = 0; i < 3; i++)
        CHECK(isfinite(m->ship.tow_point_m[i]), "ship.tow_point_m[%d] is not finite", i);
    CHECK(m->ship.tow_point_m[2] <= 0.0, "ship.tow_point_m[2] must be <= 0 (the cable is all submerged)");
    CHECK(pos_finite(m->ship.yaw_time_constant_s), "ship.yaw_time_constant_s must be > 0, got %g",
          m->ship.yaw_time_constant_s);
    CHECK(pos_finite(m->ship.max_turn_rate_rps), "ship.max_turn_rate_rps must be > 0, got %g",
          m->ship.max_turn_rate_rps);
    CHECK(pos_finite(m->ship.heading_gain_per_s), "ship.heading_gain_per_s must be > 0, got %g",
          m->ship.heading_gain_per_s);
    CHECK(isfinite(m->ship.heading0_rad) && fabs(m->ship.heading0_rad) <= 4.0 * M_PI,
          "ship.heading0_rad must be finite and within +-4 pi, got %g", m->ship.heading0_rad);
    const cs_uuv_model_t *u = &m->uuv;
    CHECK(pos_finite(u->mass_kg), "uuv.mass_kg must be > 0, got %g", u->mass_kg);
    CHECK(nonneg_finite(u->added_mass_kg), "uuv.added_mass_kg must be >= 0, got %g", u->added_mass_kg);
    CHECK(pos_finite(u->max_thrust_n), "uuv.max_thrust_n must be > 0, got %g", u->max_thrust_n);
    CHECK(nonneg_finite(u->max_reverse_thrust_n), "uuv.max_reverse_thrust_n must be >= 0, got %g",
          u->max_reverse_thrust_n);
    CHECK(pos_finite(u->drag_coeff_n_per_mps2), "uuv.drag_coeff_n_per_mps2 must be > 0, got %g",
          u->drag_coeff_n_per_mps2);
    CHECK(nonneg_finite(u->speed_kp), "uuv.speed_kp must be >= 0, got %g", u->speed_kp);
    CHECK(nonneg_finite(u->speed_ki), "uuv.speed_ki must be >= 0, got %g", u->speed_ki);
    CHECK(pos_finite(u->max_vertical_force_n), "uuv.max_vertical_force_n must be > 0, got %g",
          u->max_vertical_force_n);
    CHECK(nonneg_finite(u->depth_kp), "uuv.depth_kp must be >= 0, got %g", u->depth_kp);
    CHECK(nonneg_finite(u->depth_kd), "uuv.depth_kd must be >= 0, got %g", u->depth_kd);
    CHECK(nonneg_finite(u->depth_ki), "uuv.depth_ki must be >= 0, got %g", u->depth_ki);
    CHECK(nonneg_finite(u->vertical_drag_coeff_n_per_mps2),
          "uuv.vertical_drag_coeff_n_per_mps2 must be >= 0");
    CHECK(nonneg_finite(u->lateral_drag_coeff_n_per_mps2), "uuv.lateral_drag_coeff_n_per_mps2 must be >= 0");
    CHECK(isfinite(u->tension_feedforward) && u->tension_feedforward >= 0.0 && u->tension_feedforward < 1.0,
          "uuv.tension_feedforward must be in [0, 1) (1 makes the vehicle rigid and lambda indeterminate "
          "on a straight cable), got %g",
          u->tension_feedforward);
    CHECK(pos_finite(u->antiwindup_time_s), "uuv.antiwindup_time_s must be > 0, got %g",
          u->antiwindup_time_s);
    CHECK(pos_finite(u->max_sway_force_n), "uuv.max_sway_force_n must be > 0, got %g", u->max_sway_force_n);
    CHECK(nonneg_finite(u->sway_kp), "uuv.sway_kp must be >= 0, got %g", u->sway_kp);
    CHECK(nonneg_finite(u->sway_kd), "uuv.sway_kd must be >= 0, got %g", u->sway_kd);
    CHECK(nonneg_finite(u->sway_ki), "uuv.sway_ki must be >= 0, got %g", u->sway_ki);
    CHECK(pos_finite(u->heading_gain_per_s), "uuv.heading_gain_per_s must be > 0, got %g",
          u->heading_gain_per_s);
    CHECK(pos_finite(u->max_turn_rate_rps), "uuv.max_turn_rate_rps must be > 0, got %g",
          u->max_turn_rate_rps);
    CHECK(nonneg_finite(u->max_crab_rad) && u->max_crab_rad < 0.5 * M_PI,
          "uuv.max_crab_rad must be in [0, pi/2), got %g", u->max_crab_rad);
    CHECK(pos_finite(u->los_lookahead_m), "uuv.los_lookahead_m must be > 0, got %g", u->los_lookahead_m);
    const cs_winch_model_t *wm = &m->winch;
    CHECK(pos_finite(wm->max_rate_mps), "winch.max_rate_mps must be > 0, got %g", wm->max_rate_mps);
    CHECK(pos_finite(wm->max_accel_mps2), "winch.max_accel_mps2 must be > 0, got %g", wm->max_accel_mps2);
    CHECK(pos_finite(wm->time_constant_s), "winch.time_constant_s must be > 0, got %g", wm->time_constant_s);
    const cs_current_model_t *c = &m->current;
    CHECK(c->n_points >= 0 && c->n_points <= 16, "current.n_points must be 0..16, got %d", c->n_points);
    for (int i = 0; i < c->n_points; i++) {
        CHECK(nonneg_finite(c->depth_m[i]), "current.depth_m[%d] must be >= 0", i);
        CHECK(i == 0 || c->depth_m[i] > c->depth_m[i - 1], "current.depth_m must increase (point %d)", i);
        for (int j = 0; j < 3; j++)
            CHECK(isfinite(c->vel_mps[i][j]), "current.vel_mps[%d][%d] is not finite", i, j);
    }
    const cs_constraint_model_t *k = &m->constraint;
    CHECK(nonneg_finite(k->k1) && nonneg_finite(k->k2) && nonneg_finite(k->k3),
          "constraint.k1, k2, k3 must be >= 0");
    /* Routh-Hurwitz for s^3 + k1 s^2 + k2 s + k3: the error must decay. */
    CHECK(k->k1 > 0.0 && k->k2 > 0.0 && k->k1 * k->k2 > k->k3,
          "constraint gains make e'' + k1 e' + k2 e + k3 int e = 0 unstable (need k1, k2 > 0, k1 k2 > k3)");
    CHECK(k->solver == CS_LAMBDA_NEWTON || k->solver == CS_LAMBDA_EQ33, "constraint.solver must be 0 or 1");
    CHECK(pos_finite(k->tol_n), "constraint.tol_n must be > 0, got %g", k->tol_n);
    CHECK(k->max_iter >= 1 && k->max_iter <= 10000, "constraint.max_iter must be 1..10000, got %d",
          k->max_iter);
    CHECK(k->tip_mode >= CS_TIP_VEHICLE && k->tip_mode <= CS_TIP_FREE, "constraint.tip_mode must be 0..2");
    return cs_waves_model_check(&m->waves, err, err_len);
}

/* ---- integrators ---------------------------------------------------------- */

const char *cs_integrator_name(int integrator)
{
    switch (integrator) {
    case CS_INTEGRATOR_SEMI_IMPLICIT:
        return "semi-implicit";
    case CS_INTEGRATOR_RK4:
        return "rk4";
    case CS_INTEGRATOR_EXTRAPOLATED:
        return "extrapolated";
    default:
        return NULL;
    }
}

int cs_integrator_from_name(const char *name)
{
    for (int i = CS_INTEGRATOR_SEMI_IMPLICIT; i <= CS_INTEGRATOR_EXTRAPOLATED; i++)
        if (name && !strcmp(name, cs_integrator_name(i)))
            return i;
    return -1;
}

int cs_system_dt_check(double dt_s, double *snapped_s, char *err, size_t err_len)
{
    if (!isfinite(dt_s) || dt_s <= 0.0) {
        set_err(err, err_len, "dt %g s is not a positive time", dt_s);
        return -1;
    }
    if (dt_s < CS_DT_MIN_S * (1.0 - 1e-9)) {
        set_err(err, err_len,
                "dt %g s is below the lower bound %g s (a finer step gains nothing measurable here and "
                "takes more than 10^7 steps for a 900 s run)",
                dt_s, CS_DT_MIN_S);
        return -1;
    }
    if (dt_s > CS_DT_MAX_S * (1.0 + 1e-9)) {
        set_err(err, err_len, "dt %g s is above the upper bound %g s (the control period)", dt_s,
                CS_DT_MAX_S);
        return -1;
    }
    const double steps = CS_DT_MAX_S / dt_s, k = floor(steps + 0.5);
    if (fabs(steps - k) > 1e-5 * steps) {
        const double lo = floor(steps), hi = lo + 1.0;
        set_err(
            err, err_len,
            "dt %.9g s does not divide the %g s control period; the nearest steps that do are %g s and %g s",
            dt_s, CS_DT_MAX_S, CS_DT_MAX_S / hi, CS_DT_MAX_S / lo);
        return -1;
    }
    if (snapped_s)
        *snapped_s = CS_DT_MAX_S / k;
    return 0;
}

/* ---- life cycle ----------------------------------------------------------- */

cs_system_t *cs_system_new(const cs_system_model_t *m, char *err, size_t err_len)
{
    if (model_check(m, err, err_len) != 0)
        return NULL;
    cs_system_t *s = calloc(1, sizeof *s);
    if (!s) {
        set_err(err, err_len, "out of memory");
        return NULL;
    }
    s->m = *m;
    if (cs_waves_realise(&m->waves, &s->waves, err, err_len) != 0) {
        free(s);
        return NULL;
    }
    s->n = m->cable.n;
    s->elastic = cs_cable_is_elastic(&m->cable);
    s->nx = NX(s->n) + (s->elastic ? 2 * s->n : 0);
    s->tip_mode = m->constraint.tip_mode;
    size_t nx = (size_t)s->nx, nn = 3 * (size_t)(s->n + 1);
    s->x = calloc(6 * nx + 2 * nn + 4 * (size_t)s->n, sizeof(double));
    s->w = cs_cable_work_new(&m->cable);
    if (m->dense_oracle)
        s->dense = cs_cable_dense_new(&m->cable);
    if (s->elastic) {
        s->m_rigid = m->cable;
        s->m_rigid.ea_n = INFINITY;
        s->w_rigid = cs_cable_work_new(&s->m_rigid);
    }
    if (!s->x || !s->w || (m->dense_oracle && !s->dense) || (s->elastic && !s->w_rigid)) {
        set_err(err, err_len, "out of memory");
        cs_system_free(s);
        return NULL;
    }
    s->t_used = s->x + 6 * nx + 2 * nn + 3 * (size_t)s->n;
    s->xs = s->x + nx;
    for (int i = 0; i < 4; i++)
        s->k[i] = s->xs + (size_t)(i + 1) * nx;
    s->node_pos = s->x + 6 * nx;
    s->node_vel = s->node_pos + nn;
    s->rod_dir = s->node_vel + nn;
    return s;
}

void cs_system_free(cs_system_t *s)
{
    if (!s)
        return;
    cs_cable_work_free(s->w);
    cs_cable_work_free(s->w_rigid);
    cs_cable_dense_free(s->dense);
    free(s->x);
    free(s);
}

const cs_system_model_t *cs_system_model(const cs_system_t *s)
{
    return &s->m;
}

/* ---- the derivative ------------------------------------------------------- */

typedef struct {
    const cs_system_t *s;
    const cs_uuv_state_t *u;
    const cs_uuv_ref_t *ref;
    const double *held_acc;       /* HELD: the target's acceleration */
    double moor_f[3], moor_inv_m; /* MOORED: spring-damper force and 1/mass */
    const double *tow_acc;
    double h; /* > 0: the semi-implicit step's vehicle, a at v + h a */
    cs_uuv_out_t out;
} tip_ctx_t;

static void tip_accel(void *vctx, const double l[3], double a[3], double da[9])
{
    tip_ctx_t *c = vctx;
    if (c->held_acc) {
        memcpy(a, c->held_acc, 3 * sizeof(double));
        memset(da, 0, 9 * sizeof(double));
        return;
    }
    if (c->moor_inv_m > 0.0) {
        /* the mooring's damper 2 m w0 taken at the step's end */
        const double sc = 1.0 / (1.0 + 2.0 * CS_MOOR_OMEGA_RADPS * c->h);
        memset(da, 0, 9 * sizeof(double));
        for (int i = 0; i < 3; i++) {
            a[i] = sc * (c->tow_acc[i] + (c->moor_f[i] - l[i]) * c->moor_inv_m);
            da[4 * i] = -sc * c->moor_inv_m;
        }
        memset(&c->out, 0, sizeof c->out);
        memcpy(c->out.acc_mps2, a, 3 * sizeof(double));
        return;
    }
    /* h > 0: the vehicle's own damping (drag, the loops' D terms) at the
     * step's end, a = a(v + h a), each limiter on the branch of the step's end
     * demand: a(lambda) stays continuous (deciding the branch at the start
     * made it jump at the limit, where the Newton then had no root). */
    cs_uuv_eval_implicit(&c->s->m.uuv, c->u, c->ref, l, c->h, &c->out);
    memcpy(a, c->out.acc_mps2, 3 * sizeof(double));
    memcpy(da, c->out.dacc_dlambda, 9 * sizeof(double));
}

static void cable_views(const cs_system_t *s, double *x, cs_cable_state_t *cs, double *scope_acc)
{
    cs->q_rad = x + IX_Q;
    cs->qd_radps = x + IX_QD(s->n);
    cs->scope_m = x[IX_SCOPE];
    cs->scope_rate_mps = x[IX_RATE];
    cs->scope_acc_mps2 = *scope_acc;
    cs->strain = s->elastic ? x + IX_EPS(s->n) : NULL;
    cs->strain_rate_ps = s->elastic ? x + IX_EPSD(s->n) : NULL;
}

const cs_cable_model_t *cs__system_cable(const cs_system_t *s)
{
    return s->rigid_init ? &s->m_rigid : &s->m.cable;
}

cs_cable_work_t *cs__system_work(const cs_system_t *s)
{
    return s->rigid_init ? s->w_rigid : s->w;
}

/* The ship at x and its speed and yaw accelerations under the commands. */
static void ship_at(const cs_system_t *s, const double *x, cs_ship_state_t *sh, double *speed_acc,
                    double *yaw_acc)
{
    const int n = s->n;
    sh->pos_m[0] = x[IX_SHIP_X];
    sh->pos_m[1] = x[IX_SHIP_Y(n)];
    sh->heading_rad = x[IX_SHIP_PSI(n)];
    sh->yaw_rate_rps = x[IX_SHIP_R(n)];
    sh->speed_mps = x[IX_SHIP_V];
    *speed_acc = cs_ship_accel(&s->m.ship, x[IX_SHIP_V], s->cmd.ship_speed_cmd_mps);
    *yaw_acc = cs_ship_yaw_accel(&s->m.ship, sh->heading_rad, sh->yaw_rate_rps, s->form.ship_heading_cmd_rad,
                                 cs_ship_turn_limit(&s->m.ship, s->cmd.ship_turn_rate_max_rps));
}

/* The sea's motion of the tow point (waves.h), rotated from the ship's frame
 * (surge along its heading) into the inertial one; nothing in calm water or
 * while relaxing to the initial state. The wave motion is small against the
 * lever arm: its part of the rotating frame's terms is left out. */
static void add_waves(const cs_system_t *s, const double *x, double t, cs_cable_env_t *env,
                      double *elevation_m)
{
    if (!cs_waves_active(&s->waves) || s->waves_paused)
        return;
    const int n = s->n;
    const double heading = x[IX_SHIP_PSI(n)];
    const double c = cos(heading), sn = sin(heading);
    const double pos[2] = {x[IX_SHIP_X], x[IX_SHIP_Y(n)]}, vel[2] = {x[IX_SHIP_V] * c, x[IX_SHIP_V] * sn};
    cs_wave_motion_t w;
    cs_waves_tow_motion(&s->waves, t, pos, vel, heading, s->m.ship.tow_point_m, &w);
    env->tow_pos_m[0] += c * w.disp_m[0];
    env->tow_pos_m[1] += sn * w.disp_m[0];
    env->tow_pos_m[2] += w.disp_m[2];
    env->tow_vel_mps[0] += c * w.vel_mps[0];
    env->tow_vel_mps[1] += sn * w.vel_mps[0];
    env->tow_vel_mps[2] += w.vel_mps[2];
    env->tow_acc_mps2[0] += c * w.acc_mps2[0];
    env->tow_acc_mps2[1] += sn * w.acc_mps2[0];
    env->tow_acc_mps2[2] += w.acc_mps2[2];
    if (elevation_m)
        *elevation_m = w.elevation_m;
}

static void make_env(const cs_system_t *s, const double *x, double t, cs_cable_env_t *env)
{
    cs_ship_state_t sh;
    double speed_acc, yaw_acc;
    ship_at(s, x, &sh, &speed_acc, &yaw_acc);
    env->t_s = t;
    cs_ship_tow_kinematics(&s->m.ship, &sh, speed_acc, yaw_acc, env->tow_pos_m, env->tow_vel_mps,
                           env->tow_acc_mps2);
    env->current = s->m.current.n_points > 0 ? cs__system_current_at : NULL;
    env->current_ctx = (void *)&s->m.current;
    add_waves(s, x, t, env, NULL);
}

/* The vehicle's state and references at x. */
void cs__system_uuv_at(const cs_system_t *s, const double *x, double t, cs_uuv_state_t *u, cs_uuv_ref_t *r)
{
    const int n = s->n;
    memcpy(u->pos_m, x + IX_UPOS(n), sizeof u->pos_m);
    memcpy(u->vel_mps, x + IX_UVEL(n), sizeof u->vel_mps);
    u->speed_int_m = x[IX_SINT(n)];
    u->depth_int_ms = x[IX_DINT(n)];
    u->heading_rad = x[IX_UPSI(n)];
    u->sway_int_ms = x[IX_YINT(n)];
    r->speed_cmd_mps = s->cmd.vehicle_speed_cmd_mps;
    r->depth_cmd_m = s->cmd.vehicle_depth_cmd_m;
    r->cross_track_m =
        cs__formation_lateral(s, u->pos_m, &r->track_heading_rad) - s->cmd.vehicle_offset_cmd_m;
    r->current_mps[0] = r->current_mps[1] = r->current_mps[2] = 0.0;
    if (s->m.current.n_points > 0)
        cs__system_current_at((void *)&s->m.current, u->pos_m, t, r->current_mps);
}

/* dx = f(t, x). Fills lambda, e and (if uo) the vehicle's outputs; with uo
 * also the node positions (the observation), else only the tip is computed.
 * h > 0: the semi-implicit step of that length instead: the accelerations in
 * dx are (v' - v)/h of the linearly implicit step and the constraint is met
 * at its end (README.md). -1 when the cable or the lambda solve fails
 * (message in s->fail_msg). */
static int deriv(cs_system_t *s, double t, double *x, double *dx, double lambda[3], double e[3], int *iters,
                 cs_uuv_out_t *uo, double h)
{
    const int n = s->n;
    const cs_system_model_t *m = &s->m;
    const cs_cable_model_t *cm = cs__system_cable(s);
    cs_cable_work_t *w = cs__system_work(s);
    cs_ship_state_t sh;
    double ship_acc, yaw_acc;
    ship_at(s, x, &sh, &ship_acc, &yaw_acc);
    double scope_acc = cs_winch_accel(&m->winch, x[IX_RATE], s->cmd.payout_rate_cmd_mps);
    cs_cable_state_t cs;
    cs_cable_env_t env;
    cable_views(s, x, &cs, &scope_acc);
    make_env(s, x, t, &env);
    double G[3], H[9], P[3], vP[3];
    if (s->dense) {
        /* The oracle's own tip acceleration (benchmarks, cross-checks). */
        cs_cable_kinematics(cm, &cs, &env, s->node_pos, s->node_vel);
        memcpy(P, s->node_pos + 3 * n, sizeof P);
        memcpy(vP, s->node_vel + 3 * n, sizeof vP);
        if (cs_cable_dense_tip(cm, &cs, &env, s->dense, G, H) != 0) {
            snprintf(s->fail_msg, sizeof s->fail_msg, "dense mass matrix not positive definite at t=%.4f s",
                     t);
            return -1;
        }
    } else {
        cs_cable_work_set_step(w, h);
        if (cs_cable_aba(cm, &cs, &env, w, G, H) != 0) {
            snprintf(s->fail_msg, sizeof s->fail_msg,
                     "cable recursion failed at t=%.4f s: hinge of rod %d at its chart's singularity", t,
                     cs_cable_work_singular_rod(w) + 1);
            return -1;
        }
        cs_cable_work_tip(w, P, vP);
        /* the semi-implicit step observes its new state itself */
        if (uo && !(h > 0.0))
            cs_cable_kinematics(cm, &cs, &env, s->node_pos, s->node_vel);
        double rate_dt = cs_cable_work_drag_rate(w) * m->dt_s;
        if (rate_dt > s->stiff_step)
            s->stiff_step = rate_dt;
    }

    cs_uuv_state_t u;
    cs_uuv_ref_t uref;
    cs__system_uuv_at(s, x, t, &u, &uref);
    tip_ctx_t ctx = {.s = s, .u = &u, .ref = &uref, .held_acc = NULL, .h = h};
    memset(&ctx.out, 0, sizeof ctx.out);

    double tgt[3], vtgt[3];
    if (s->tip_mode == CS_TIP_VEHICLE || s->tip_mode == CS_TIP_MOORED_) {
        memcpy(tgt, u.pos_m, sizeof tgt);
        memcpy(vtgt, u.vel_mps, sizeof vtgt);
        if (s->tip_mode == CS_TIP_MOORED_) {
            const double mass = m->uuv.mass_kg + m->uuv.added_mass_kg, w0 = CS_MOOR_OMEGA_RADPS;
            ctx.moor_inv_m = 1.0 / mass;
            ctx.tow_acc = env.tow_acc_mps2;
            for (int i = 0; i < 3; i++)
                ctx.moor_f[i] = -mass * w0 * w0 * (u.pos_m[i] - env.tow_pos_m[i] - s->tip_offset[i]) -
                                2.0 * mass * w0 * (u.vel_mps[i] - env.tow_vel_mps[i]);
        }
    } else {
        for (int i = 0; i < 3; i++) {
            tgt[i] = env.tow_pos_m[i] + s->tip_offset[i];
            vtgt[i] = env.tow_vel_mps[i];
        }
        ctx.held_acc = env.tow_acc_mps2;
    }
    const double *ei = x + IX_EINT(n);
    const double k1 = m->constraint.k1, k2 = m->constraint.k2, k3 = m->constraint.k3;
    /* Semi-implicit: e'' + k1 e' + k2 e + k3 int e = 0 at the end of the
     * step, with e'_1 = e' + h e'', e_1 = e + h e'_1, (int e)_1 = int e + h e_1. */
    const double kscale = h > 0.0 ? 1.0 / (1.0 + h * (k1 + h * (k2 + h * k3))) : 1.0;
    double kterm[3], ed[3];
    for (int i = 0; i < 3; i++) {
        e[i] = P[i] - tgt[i];
        ed[i] = vP[i] - vtgt[i];
        kterm[i] = kscale * (k1 * ed[i] + k2 * (e[i] + h * ed[i]) + k3 * (ei[i] + h * (e[i] + h * ed[i])));
    }

    int rc = 0;
    if (s->tip_mode == CS_TIP_FREE) {
        lambda[0] = lambda[1] = lambda[2] = 0.0;
        e[0] = e[1] = e[2] = 0.0;
        memset(s->e_pred, 0, sizeof s->e_pred);
    } else {
        cs_lambda_result_t res;
        memcpy(lambda, s->lambda_warm, 3 * sizeof(double));
        rc = cs_lambda_solve(&m->constraint, G, H, kterm, tip_accel, &ctx, lambda, &res);
        *iters += res.iterations;
        s->solves++;
        s->roundoff_solves += res.at_roundoff;
        /* an elastic cable's clip N >= 0 on the branch of the step's end
         * (cs_cable_work_axial_branches): evaluate again until no rod's
         * branch changes (a few rounds at a snap, none while all stay taut) */
        for (int round = 0; rc == 0 && h > 0.0 && !s->dense && round < 8 &&
                            cs_cable_work_axial_branches(cm, &cs, w, lambda) > 0;
             round++) {
            if (cs_cable_aba(cm, &cs, &env, w, G, H) != 0) {
                snprintf(s->fail_msg, sizeof s->fail_msg,
                         "cable recursion failed at t=%.4f s: hinge of rod %d at its chart's singularity", t,
                         cs_cable_work_singular_rod(w) + 1);
                return -1;
            }
            rc = cs_lambda_solve(&m->constraint, G, H, kterm, tip_accel, &ctx, lambda, &res);
            *iters += res.iterations;
            s->solves++;
            s->roundoff_solves += res.at_roundoff;
        }
        if (rc != 0) {
            s->failures++;
            snprintf(
                s->fail_msg, sizeof s->fail_msg,
                "lambda solve (%s) did not converge at t=%.4f s: %s after %d iterations, residual %.3g N",
                m->constraint.solver == CS_LAMBDA_EQ33 ? "Eq. 33" : "Newton", t, res.why, res.iterations,
                res.residual_n);
        } else {
            memcpy(s->lambda_warm, lambda, 3 * sizeof(double));
        }
        /* The vehicle's outputs at the solution (the solver's last evaluation
         * may have been a trial point). */
        double a[3], da[9];
        tip_accel(&ctx, lambda, a, da);
        /* the semi-implicit step's e at its end, as the k-term assumed it:
         * e_1 = e + h (e' + h e''), e'' = a_P - a_target */
        for (int i = 0; i < 3; i++) {
            const double aP =
                G[i] + H[3 * i] * lambda[0] + H[3 * i + 1] * lambda[1] + H[3 * i + 2] * lambda[2];
            s->e_pred[i] = e[i] + h * (ed[i] + h * (aP - a[i]));
        }
    }
    /* the geometric stiffness of the next semi-implicit step */
    if (rc == 0 && !s->dense && (h > 0.0 || uo))
        cs_cable_work_keep_tension(w, lambda);
    if (!s->dense && h > 0.0)
        s->slack_seen += cs_cable_work_slack_rods(w);

    dx[IX_SHIP_X] = x[IX_SHIP_V] * cos(sh.heading_rad);
    dx[IX_SHIP_Y(n)] = x[IX_SHIP_V] * sin(sh.heading_rad);
    dx[IX_SHIP_V] = ship_acc;
    dx[IX_SHIP_PSI(n)] = sh.yaw_rate_rps;
    dx[IX_SHIP_R(n)] = yaw_acc;
    dx[IX_SCOPE] = x[IX_RATE];
    dx[IX_RATE] = scope_acc;
    memcpy(dx + IX_Q, x + IX_QD(n), 2 * (size_t)n * sizeof(double));
    if (s->dense) {
        if (cs_cable_dense_qdd(cm, &cs, &env, s->dense, lambda, dx + IX_QD(n)) != 0) {
            snprintf(s->fail_msg, sizeof s->fail_msg, "dense mass matrix not positive definite at t=%.4f s",
                     t);
            return -1;
        }
        if (s->elastic)
            cs_cable_dense_strain_acc(s->dense, dx + IX_EPSD(n));
    } else {
        cs_cable_aba_qdd(cm, w, lambda, dx + IX_QD(n));
        if (s->elastic)
            cs_cable_aba_strain_acc(cm, w, lambda, dx + IX_EPSD(n));
    }
    if (s->elastic) {
        memcpy(dx + IX_EPS(n), x + IX_EPSD(n), (size_t)n * sizeof(double));
        if (s->rigid_init) /* the strains wait for the prestrain */
            memset(dx + IX_EPS(n), 0, 2 * (size_t)n * sizeof(double));
    }
    if (uo && !s->dense)
        cs_cable_tow_force(w, lambda, s->tow_force);
    else if (uo)
        s->tow_force[0] = s->tow_force[1] = s->tow_force[2] = NAN;
    if (s->tip_mode == CS_TIP_VEHICLE || s->tip_mode == CS_TIP_MOORED_) {
        memcpy(dx + IX_UPOS(n), u.vel_mps, 3 * sizeof(double));
        memcpy(dx + IX_UVEL(n), ctx.out.acc_mps2, 3 * sizeof(double));
        dx[IX_SINT(n)] = ctx.out.speed_int_rate;
        dx[IX_DINT(n)] = ctx.out.depth_int_rate;
        dx[IX_UPSI(n)] = ctx.out.heading_rate_rps;
        dx[IX_YINT(n)] = ctx.out.sway_int_rate;
    } else {
        memset(dx + IX_UPOS(n), 0, 8 * sizeof(double));
        dx[IX_UPSI(n)] = dx[IX_YINT(n)] = 0.0;
    }
    for (int i = 0; i < 3; i++)
        dx[IX_EINT(n) + i] = s->tip_mode == CS_TIP_FREE ? 0.0 : e[i];
    if (uo)
        *uo = ctx.out;
    return rc;
}

/* Evaluates at x and caches it as the next step's first stage. */
int cs__system_eval_here(cs_system_t *s)
{
    int iters = 0;
    int rc = deriv(s, s->t, s->x, s->k[0], s->lambda, s->e, &iters, &s->uuv, 0.0);
    s->iters_step += iters;
    s->have_k1 = rc == 0;
    /* Outside the vehicle mode the vehicle rides on the tip. */
    if (s->tip_mode == CS_TIP_HELD || s->tip_mode == CS_TIP_FREE) {
        memcpy(s->x + IX_UPOS(s->n), s->node_pos + 3 * s->n, 3 * sizeof(double));
        memcpy(s->x + IX_UVEL(s->n), s->node_vel + 3 * s->n, 3 * sizeof(double));
    }
    return rc;
}

int cs_system_eval(cs_system_t *s, char *err, size_t err_len)
{
    s->iters_step = 0;
    if (cs__system_eval_here(s) != 0) {
        set_err(err, err_len, "%s", s->fail_msg);
        return -1;
    }
    return 0;
}

static int check_after_step(cs_system_t *s, char *err, size_t err_len)
{
    if (s->x[IX_SCOPE] < s->m.min_scope_m || !(s->x[IX_SCOPE] > 0.0)) {
        set_err(err, err_len, "scope %.3f m fell below the minimum %.3f m at t=%.3f s", s->x[IX_SCOPE],
                s->m.min_scope_m, s->t);
        return -1;
    }
    for (int i = 0; i < s->nx; i++)
        if (!isfinite(s->x[i])) {
            set_err(err, err_len, "state became non-finite at t=%.3f s (index %d)", s->t, i);
            return -1;
        }
    return 0;
}

/* The observation at the current state x: node positions, the vehicle on
 * the tip outside the vehicle modes, the constraint error e. */
static void observe_state(cs_system_t *s)
{
    const cs_system_model_t *m = &s->m;
    const int n = s->n;
    double *x = s->x;
    double scope_acc = cs_winch_accel(&m->winch, x[IX_RATE], s->cmd.payout_rate_cmd_mps);
    cs_cable_state_t cs;
    cs_cable_env_t env;
    cable_views(s, x, &cs, &scope_acc);
    make_env(s, x, s->t, &env);
    cs_cable_kinematics(cs__system_cable(s), &cs, &env, s->node_pos, s->node_vel);
    const double *P = s->node_pos + 3 * n;
    if (s->tip_mode == CS_TIP_HELD || s->tip_mode == CS_TIP_FREE) {
        memcpy(x + IX_UPOS(n), P, 3 * sizeof(double));
        memcpy(x + IX_UVEL(n), s->node_vel + 3 * n, 3 * sizeof(double));
    }
    for (int i = 0; i < 3; i++) {
        double tgt = s->tip_mode == CS_TIP_HELD ? env.tow_pos_m[i] + s->tip_offset[i] : x[IX_UPOS(n) + i];
        s->e[i] = s->tip_mode == CS_TIP_FREE ? 0.0 : P[i] - tgt;
    }
}

/* The largest rise, over the rods, of the geometric stiffness the step
 * solved with against the step's own, h^2 (T_new - T_used) L, per the rod's
 * angular inertia mu_n L^3 / 3. */
static double stiffness_rise(const cs_system_t *s, const double *t_used, double h)
{
    const cs_cable_model_t *cm = &s->m.cable;
    const double *t_new = cs_cable_work_tension(cs__system_work(s));
    const double area = M_PI * cm->diameter_m * cm->diameter_m / 4.0;
    const double added =
        (cm->flags & CS_CABLE_NO_ADDED_MASS) ? 0.0 : cm->added_mass_coeff * cm->water_density_kgpm3;
    const double mu_n = (cm->cable_density_kgpm3 + added) * area, L = s->x[IX_SCOPE] / s->n;
    double rise = 0.0;
    for (int j = 0; t_new && j < s->n; j++)
        rise = fmax(rise, t_new[j] - t_used[j]);
    return 3.0 * h * h * rise / (mu_n * L * L);
}

/* The step's evaluation, its geometric stiffness relinearized: it takes the
 * rods' tensions of the last solve (a lagged Jacobian). When a rod's tension
 * rises within the step so much that the stiffness the step folded falls short
 * of the step's own by more than the rod's angular inertia, the step is
 * evaluated again with the tensions it just solved (up to 3 times). Why: on a
 * violent transient (the straight start of stationkeep.ini, its tension rising
 * from 0 to 340 N in seconds) the under-folded rods' modes are integrated
 * explicitly and the step diverged at n >= 90 on 0.1 s (README.md). A smooth
 * run never triggers it: its lagged tensions are the step's to well within it
 * (the paper cases: at most 0.51, at their first step; the straight start at
 * n = 100 on 0.1 s: 2.2 to 3.4 in its first second). */
#define CS_STIFFNESS_RISE_MAX 1.0
static int deriv_relinearized(cs_system_t *s, double *x, double *dx, double l[3], double e[3],
                              cs_uuv_out_t *uo, double h)
{
    double *t_used = s->t_used;
    cs_cable_work_t *w = cs__system_work(s);
    const double *kept = cs_cable_work_tension(w);
    if (kept)
        memcpy(t_used, kept, (size_t)s->n * sizeof(double));
    const double warm[3] = {s->lambda_warm[0], s->lambda_warm[1], s->lambda_warm[2]};
    for (int round = 0;; round++) {
        if (deriv(s, s->t, x, dx, l, e, &s->iters_step, uo, h) != 0)
            return -1;
        if (!kept || round == 3 || s->dense || stiffness_rise(s, t_used, h) <= CS_STIFFNESS_RISE_MAX)
            return 0;
        memcpy(t_used, cs_cable_work_tension(w), (size_t)s->n * sizeof(double));
        memcpy(s->lambda_warm, warm, sizeof warm);
        s->relinearized++;
    }
}

/* One linearly implicit Euler step of length h (README.md, "The
 * semi-implicit step"): velocities v' = v + h a with a from the implicit
 * recursion and lambda met at the step's end, then positions x' = x + h v'
 * (symplectic order), the vehicle's integrators and int e with the
 * end-of-step rates. The step's lambda, e and vehicle outputs are the
 * observation's; the node positions are those of the new state. One cable
 * evaluation. -1 with s->fail_msg on a failed evaluation. */
static int euler_substep(cs_system_t *s, double h)
{
    const int n = s->n;
    double *x = s->x, *dx = s->k[1];
    double l[3], e[3];
    cs_uuv_out_t uo;
    if (deriv_relinearized(s, x, dx, l, e, &uo, h) != 0)
        return -1;
    /* velocity pairs (position index, velocity index, count) */
    const int pairs[4][3] = {{IX_SCOPE, IX_RATE, 1},
                             {IX_Q, IX_QD(n), 2 * n},
                             {IX_UPOS(n), IX_UVEL(n), 3},
                             {IX_EPS(n), IX_EPSD(n), s->elastic ? n : 0}};
    /* the ship: its rates first, then heading and position from the new
     * ones (as the pairs below) */
    x[IX_SHIP_V] += h * dx[IX_SHIP_V];
    x[IX_SHIP_R(n)] += h * dx[IX_SHIP_R(n)];
    x[IX_SHIP_PSI(n)] += h * x[IX_SHIP_R(n)];
    x[IX_SHIP_X] += h * (x[IX_SHIP_V] * cos(x[IX_SHIP_PSI(n)]));
    x[IX_SHIP_Y(n)] += h * (x[IX_SHIP_V] * sin(x[IX_SHIP_PSI(n)]));
    for (int p = 0; p < 4; p++)
        for (int i = 0; i < pairs[p][2]; i++) {
            const int ip = pairs[p][0] + i, iv = pairs[p][1] + i;
            x[iv] += h * dx[iv];
            x[ip] += h * x[iv];
        }
    x[IX_SINT(n)] += h * dx[IX_SINT(n)];
    x[IX_DINT(n)] += h * dx[IX_DINT(n)];
    x[IX_UPSI(n)] += h * dx[IX_UPSI(n)];
    x[IX_YINT(n)] += h * dx[IX_YINT(n)];
    s->t += h;
    memcpy(s->lambda, l, sizeof s->lambda);
    s->uuv = uo;
    /* the backward-Euler quadrature of int e, with e at the step's end as the
     * step's linearization has it (the node positions are computed once, by
     * the caller, for the observation) */
    if (s->tip_mode != CS_TIP_FREE)
        for (int i = 0; i < 3; i++)
            x[IX_EINT(n) + i] += h * s->e_pred[i];
    return 0;
}

/* The two stiff-stable steps start from a solved state (the geometric
 * stiffness needs its tensions) and end alike: observe, keep the step's
 * stiffness, drop the reusable stage. */
static int stiff_step_begin(cs_system_t *s)
{
    s->iters_step = 0;
    s->stiff_step = 0.0;
    return !cs_cable_work_tension(cs__system_work(s)) && cs__system_eval_here(s) != 0 ? -1 : 0;
}

static int stiff_step_end(cs_system_t *s, int failed, char *err, size_t err_len)
{
    s->have_k1 = 0;
    if (failed) {
        set_err(err, err_len, "%s", s->fail_msg);
        return -1;
    }
    observe_state(s);
    s->last_stiff_step = s->stiff_step;
    return check_after_step(s, err, err_len);
}

static int step_semi_implicit(cs_system_t *s, char *err, size_t err_len)
{
    const int failed = stiff_step_begin(s) != 0 || euler_substep(s, s->m.dt_s) != 0;
    return stiff_step_end(s, failed, err, err_len);
}

/* Richardson extrapolation of the semi-implicit step (README.md): one step
 * of h and two of h/2 from the same state, x = 2 x_{h/2,h/2} - x_h, which
 * cancels the first-order error (the extrapolated linearly implicit Euler of
 * LIMEX/SEULEX, its second column). Stability function 2/(1 - z/2)^2 -
 * 1/(1 - z): below 1 in modulus on the left half-plane, 0 at infinity. Both
 * branches start from the same tensions (one W matrix per step size). Three
 * cable evaluations. */
static int step_extrapolated(cs_system_t *s, char *err, size_t err_len)
{
    const double h = s->m.dt_s, t0 = s->t;
    const int nx = s->nx, n = s->n;
    double *x0 = s->xs, *xh = s->k[2], *T0 = s->k[3];
    if (stiff_step_begin(s) != 0)
        return stiff_step_end(s, 1, err, err_len);
    memcpy(x0, s->x, (size_t)nx * sizeof(double));
    memcpy(T0, cs_cable_work_tension(cs__system_work(s)), (size_t)n * sizeof(double));
    double warm0[3], lh[3];
    memcpy(warm0, s->lambda_warm, sizeof warm0);
    s->slack_seen = 0;
    if (euler_substep(s, h) != 0)
        return stiff_step_end(s, 1, err, err_len);
    memcpy(xh, s->x, (size_t)nx * sizeof(double));
    memcpy(lh, s->lambda, sizeof lh);
    memcpy(s->x, x0, (size_t)nx * sizeof(double));
    s->t = t0;
    memcpy(s->lambda_warm, warm0, sizeof warm0);
    cs_cable_work_set_tension(cs__system_work(s), T0);
    if (euler_substep(s, 0.5 * h) != 0 || euler_substep(s, 0.5 * h) != 0)
        return stiff_step_end(s, 1, err, err_len);
    /* A slack rod in any of the three makes the step non-smooth (the clip's
     * kink): the extrapolation's error cancellation needs a smooth step and
     * doubles the branches' disagreement instead, so the step keeps the two
     * half steps' result there (first order across the snap). */
    if (s->slack_seen > 0) {
        s->unextrapolated++;
    } else {
        for (int i = 0; i < nx; i++)
            s->x[i] = 2.0 * s->x[i] - xh[i];
        for (int i = 0; i < 3; i++)
            s->lambda[i] = 2.0 * s->lambda[i] - lh[i];
    }
    s->t = t0 + h;
    return stiff_step_end(s, 0, err, err_len);
}

static int step_rk4(cs_system_t *s, char *err, size_t err_len)
{
    const double h = s->m.dt_s;
    const int nx = s->nx;
    double l[3], e[3];
    s->iters_step = 0;
    s->stiff_step = 0.0;
    if (!s->have_k1 && cs__system_eval_here(s) != 0)
        goto failed;
    static const double c[3] = {0.5, 0.5, 1.0};
    for (int st = 1; st < 4; st++) {
        for (int i = 0; i < nx; i++)
            s->xs[i] = s->x[i] + c[st - 1] * h * s->k[st - 1][i];
        if (deriv(s, s->t + c[st - 1] * h, s->xs, s->k[st], l, e, &s->iters_step, NULL, 0.0) != 0)
            goto failed;
    }
    for (int i = 0; i < nx; i++)
        s->x[i] += h / 6.0 * (s->k[0][i] + 2.0 * (s->k[1][i] + s->k[2][i]) + s->k[3][i]);
    s->t += h;
    if (check_after_step(s, err, err_len) != 0)
        return -1;
    if (cs__system_eval_here(s) != 0)
        goto failed;
    /* RK4's real-axis stability bound: beyond it the drag relaxation of
     * some rod is integrated unstably (reported, see PARAMETERS.md). */
    s->last_stiff_step = s->stiff_step;
    if (s->stiff_step > 2.785)
        s->stiff_steps++;
    return check_after_step(s, err, err_len);
failed:
    s->have_k1 = 0;
    set_err(err, err_len, "%s", s->fail_msg);
    return -1;
}

int cs_system_step(cs_system_t *s, char *err, size_t err_len)
{
    if (cs__formation_advance(s))
        s->have_k1 = 0;
    if (s->m.integrator == CS_INTEGRATOR_RK4)
        return step_rk4(s, err, err_len);
    if (s->m.integrator == CS_INTEGRATOR_EXTRAPOLATED)
        return step_extrapolated(s, err, err_len);
    return step_semi_implicit(s, err, err_len);
}

int cs_system_copy_state(cs_system_t *dst, const cs_system_t *src)
{
    if (dst->n != src->n)
        return -1;
    memcpy(dst->x, src->x, (size_t)src->nx * sizeof(double));
    memcpy(dst->node_pos, src->node_pos, 3 * (size_t)(src->n + 1) * sizeof(double));
    memcpy(dst->node_vel, src->node_vel, 3 * (size_t)(src->n + 1) * sizeof(double));
    dst->t = src->t;
    dst->tip_mode = src->tip_mode;
    dst->cmd = src->cmd;
    dst->form = src->form;
    memcpy(dst->tip_offset, src->tip_offset, sizeof dst->tip_offset);
    memcpy(dst->lambda_warm, src->lambda_warm, sizeof dst->lambda_warm);
    memcpy(dst->lambda, src->lambda, sizeof dst->lambda);
    memcpy(dst->e, src->e, sizeof dst->e);
    memcpy(dst->lambda_static, src->lambda_static, sizeof dst->lambda_static);
    memcpy(dst->tow_force, src->tow_force, sizeof dst->tow_force);
    dst->uuv = src->uuv;
    dst->rigid_init = src->rigid_init;
    cs_cable_work_set_tension(cs__system_work(dst), cs_cable_work_tension(cs__system_work(src)));
    dst->have_k1 = 0;
    return 0;
}

void cs_system_set_integrator(cs_system_t *s, int integrator, double dt_s)
{
    s->m.integrator = integrator;
    s->m.dt_s = dt_s;
    s->have_k1 = 0;
}

void cs_system_set_cmd(cs_system_t *s, const cs_system_cmd_t *cmd)
{
    if (memcmp(&s->cmd, cmd, sizeof *cmd) != 0)
        s->have_k1 = 0;
    cs__formation_command(s, cmd);
    s->cmd = *cmd;
}

cs_cable_state_t *cs_system_cable_state(cs_system_t *s)
{
    /* The scope acceleration the winch has at this state and command. */
    double acc = cs_winch_accel(&s->m.winch, s->x[IX_RATE], s->cmd.payout_rate_cmd_mps);
    cable_views(s, s->x, &s->cview, &acc);
    return &s->cview;
}

void cs_system_set_tip_offset(cs_system_t *s, const double offset_m[3])
{
    memcpy(s->tip_offset, offset_m, sizeof s->tip_offset);
    s->have_k1 = 0;
}

void cs_system_tip_state(cs_system_t *s, cs_system_tip_t *tip)
{
    const int n = s->n;
    double scope_acc = cs_winch_accel(&s->m.winch, s->x[IX_RATE], s->cmd.payout_rate_cmd_mps);
    cs_cable_state_t cs;
    memset(tip, 0, sizeof *tip);
    cable_views(s, s->x, &cs, &scope_acc);
    make_env(s, s->x, s->t, &tip->env);
    double *pos = malloc(6 * (size_t)(n + 1) * sizeof(double));
    if (!pos)
        return;
    cs_cable_kinematics(cs__system_cable(s), &cs, &tip->env, pos, pos + 3 * (n + 1));
    memcpy(tip->uuv_pos_m, s->x + IX_UPOS(n), sizeof tip->uuv_pos_m);
    memcpy(tip->uuv_vel_mps, s->x + IX_UVEL(n), sizeof tip->uuv_vel_mps);
    tip->uuv_speed_int_m = s->x[IX_SINT(n)];
    tip->uuv_depth_int_ms = s->x[IX_DINT(n)];
    cs_uuv_state_t u;
    cs_uuv_ref_t r;
    cs__system_uuv_at(s, s->x, s->t, &u, &r);
    tip->uuv_heading_rad = u.heading_rad;
    tip->uuv_sway_int_ms = u.sway_int_ms;
    tip->track_heading_rad = r.track_heading_rad;
    tip->cross_track_m = r.cross_track_m;
    memcpy(tip->current_at_uuv_mps, r.current_mps, sizeof r.current_mps);
    for (int i = 0; i < 3; i++) {
        tip->e[i] = pos[3 * n + i] - tip->uuv_pos_m[i];
        tip->edot[i] = pos[3 * (n + 1) + 3 * n + i] - tip->uuv_vel_mps[i];
        tip->eint[i] = s->x[IX_EINT(n) + i];
    }
    free(pos);
}

void cs_system_set_solver(cs_system_t *s, int solver)
{
    s->m.constraint.solver = solver;
    s->have_k1 = 0;
}

void cs_system_observe(const cs_system_t *s, cs_system_obs_t *o)
{
    const int n = s->n;
    memset(o, 0, sizeof *o);
    o->t_s = s->t;
    o->scope_m = s->x[IX_SCOPE];
    o->payout_rate_mps = s->x[IX_RATE];
    memcpy(o->lambda_n, s->lambda, sizeof o->lambda_n);
    o->tension_n =
        sqrt(s->lambda[0] * s->lambda[0] + s->lambda[1] * s->lambda[1] + s->lambda[2] * s->lambda[2]);
    o->ship_pos_m[0] = s->x[IX_SHIP_X];
    o->ship_speed_mps = s->x[IX_SHIP_V];
    memcpy(o->uuv_pos_m, s->x + IX_UPOS(n), sizeof o->uuv_pos_m);
    memcpy(o->uuv_vel_mps, s->x + IX_UVEL(n), sizeof o->uuv_vel_mps);
    o->constraint_error_m = sqrt(s->e[0] * s->e[0] + s->e[1] * s->e[1] + s->e[2] * s->e[2]);
    o->lambda_iterations = s->iters_step;
    o->lambda_failures = s->failures;
    o->lambda_solves = s->solves;
    o->lambda_roundoff = s->roundoff_solves;
    o->tow_tension_n = sqrt(s->tow_force[0] * s->tow_force[0] + s->tow_force[1] * s->tow_force[1] +
                            s->tow_force[2] * s->tow_force[2]);
    o->stretched_length_m = s->x[IX_SCOPE];
    if (s->elastic && !s->rigid_init) {
        /* the ship end's tension is the first rod's axial force: a slack
         * first rod holds nothing along it */
        double acc = 0.0;
        cs_cable_state_t cs;
        cable_views(s, s->x, &cs, &acc);
        o->tow_tension_n = cs_cable_axial_force(&s->m.cable, &cs, 0);
        o->stretched_length_m = cs_cable_stretched_length(&s->m.cable, &cs);
    }
    o->drag_rate_dt = s->last_stiff_step;
    o->stiff_steps = s->stiff_steps;
    o->uuv_thrust_n = s->uuv.thrust_n;
    o->uuv_vertical_force_n = s->uuv.vertical_force_n;
    o->n_nodes = n + 1;
    o->node_pos_m = s->node_pos;
    o->ship_pos_m[1] = s->x[IX_SHIP_Y(n)];
    o->ship_heading_rad = s->x[IX_SHIP_PSI(n)];
    o->ship_yaw_rate_rps = s->x[IX_SHIP_R(n)];
    o->uuv_heading_rad = s->x[IX_UPSI(n)];
    o->lateral_offset_m = cs__formation_lateral(s, o->uuv_pos_m, NULL);
    o->cross_track_m = o->lateral_offset_m - s->cmd.vehicle_offset_cmd_m;
    o->uuv_sway_force_n = s->uuv.sway_force_n;
    cs_ship_state_t sh;
    double speed_acc, yaw_acc, tow_acc[3];
    ship_at(s, s->x, &sh, &speed_acc, &yaw_acc);
    /* the tow point as the cable's root sees it (make_env's, at the state) */
    cs_cable_env_t env;
    memset(&env, 0, sizeof env);
    cs_ship_tow_kinematics(&s->m.ship, &sh, speed_acc, yaw_acc, env.tow_pos_m, env.tow_vel_mps, tow_acc);
    add_waves(s, s->x, s->t, &env, &o->wave_elevation_m);
    memcpy(o->tow_pos_m, env.tow_pos_m, sizeof o->tow_pos_m);
    memcpy(o->tow_vel_mps, env.tow_vel_mps, sizeof o->tow_vel_mps);
}
