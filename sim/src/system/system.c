/* Ship + winch + cable + UUV composed: the one file that knows the state
 * layout. Each part (sys_part.h) has its slice, the cable its own
 * (cable_slice), the tip constraint the integral of its error; the parts
 * exchange the rest through cs_part_io_t in each evaluation of the
 * derivative. The steps over this: system_step.c. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "system_internal.h"

/* ---- the layout ----------------------------------------------------------- */

/* The cable's slice: its 2n hinge angles, then their rates; an elastic
 * cable's n strains and their rates after them. The one place that sizes it;
 * the rest that knows its layout is here too: its view for the cable library
 * (cable_views), its update in the linearly implicit step (cable_advance), its
 * stop at a kinetic-energy peak (cs__system_cable_stop), and its derivative
 * (cable_deriv, with the derivative below). A new cable degree of freedom
 * changes these five. */
static int cable_slice(int n, int elastic)
{
    return (elastic ? 6 : 4) * n;
}

/* The slices in order: the ship, the winch, the cable, the vehicle, the
 * constraint's integral. */
static void layout(const cs_system_t *s, cs_layout_t *l)
{
    int at = 0;
    l->part[CS_PART_SHIP] = at;
    at += s->part[CS_PART_SHIP]->n_states(&s->m);
    l->part[CS_PART_WINCH] = at;
    at += s->part[CS_PART_WINCH]->n_states(&s->m);
    l->cable = at;
    at += cable_slice(s->n, s->elastic);
    l->part[CS_PART_VEHICLE] = at;
    at += s->part[CS_PART_VEHICLE]->n_states(&s->m);
    l->eint = at;
    at += 3;
    l->nx = at;
}

static void cable_views(const cs_system_t *s, double *x, const cs_part_io_t *io, cs_cable_state_t *cs)
{
    cs->q_rad = x + s->lay.cable;
    cs->qd_radps = x + s->lay.cable + 2 * s->n;
    cs->scope_m = io->scope_m;
    cs->scope_rate_mps = io->scope_rate_mps;
    cs->scope_acc_mps2 = io->scope_acc_mps2;
    cs->strain = s->elastic ? x + s->lay.cable + 4 * s->n : NULL;
    cs->strain_rate_ps = s->elastic ? x + s->lay.cable + 5 * s->n : NULL;
}

const cs_cable_model_t *cs__system_cable(const cs_system_t *s)
{
    return s->rigid_init ? &s->m_rigid : &s->m.cable;
}

cs_cable_work_t *cs__system_work(const cs_system_t *s)
{
    return s->rigid_init ? s->w_rigid : s->w;
}

double *cs__system_strains(cs_system_t *s)
{
    return s->elastic ? s->x + s->lay.cable + 4 * s->n : NULL;
}

/* the rates first, the angles (and strains) from the new rates */
static void cable_advance(const cs_system_t *s, double *x, const double *dx, double h)
{
    const int nq = 2 * s->n;
    double *q = x + s->lay.cable, *qd = q + nq;
    const double *qdd = dx + s->lay.cable + nq;
    for (int i = 0; i < nq; i++) {
        qd[i] += h * qdd[i];
        q[i] += h * qd[i];
    }
    if (s->elastic) {
        const int ne = s->n;
        double *e = x + s->lay.cable + 4 * ne, *ed = e + ne;
        const double *edd = dx + s->lay.cable + 5 * ne;
        for (int i = 0; i < ne; i++) {
            ed[i] += h * edd[i];
            e[i] += h * ed[i];
        }
    }
}

void cs__system_cable_stop(cs_system_t *s)
{
    memset(s->x + s->lay.cable + 2 * s->n, 0, 2 * (size_t)s->n * sizeof(double));
}

double *cs__system_eint(cs_system_t *s)
{
    return s->x + s->lay.eint;
}

void cs__system_clear_state(cs_system_t *s)
{
    memset(s->x, 0, (size_t)s->nx * sizeof(double));
}

/* ---- life cycle ----------------------------------------------------------- */

cs_system_t *cs_system_new(const cs_system_model_t *m, char *err, size_t err_len)
{
    if (cs__system_model_check(m, err, err_len) != 0)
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
    for (int r = 0; r < CS_PART_ROLES; r++)
        s->part[r] = cs_part_of(m, r);
    layout(s, &s->lay);
    s->nx = s->lay.nx;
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
    s->xs = s->x + nx;
    for (int i = 0; i < 4; i++)
        s->k[i] = s->xs + (size_t)(i + 1) * nx;
    s->node_pos = s->x + 6 * nx;
    s->node_vel = s->node_pos + nn;
    s->rod_dir = s->node_vel + nn;
    s->t_used = s->rod_dir + 3 * (size_t)s->n;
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

/* ---- the parts' exchange -------------------------------------------------- */

/* |force of the ship on the cable| at the last observation (0 before one,
 * or with the dense oracle, which does not give it). */
static double line_tension(const cs_system_t *s)
{
    const double *f = s->tow_force, t = sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
    return isfinite(t) ? t : 0.0;
}

/* with_sea 0: the parts' state alone is wanted (the sea's motion of the tow
 * point, a sum over the spectrum's components, is left out). */
static void io_begin(const cs_system_t *s, double t, int with_sea, cs_part_io_t *io)
{
    memset(io, 0, sizeof *io);
    io->t_s = t;
    io->cmd = &s->cmd;
    io->ship_heading_cmd_rad = s->guide.ship_heading_cmd_rad;
    io->line_tension_n = line_tension(s);
    io->waves = with_sea && cs_waves_active(&s->waves) && !s->waves_paused ? &s->waves : NULL;
}

/* The vehicle's references: its commands, its track from the guidance, the
 * current at it. */
static void vehicle_refs(const cs_system_t *s, double t, const cs_ship_state_t *ship, const cs_uuv_state_t *u,
                         cs_uuv_ref_t *r)
{
    r->speed_cmd_mps = s->cmd.vehicle_speed_cmd_mps;
    r->depth_cmd_m = s->cmd.vehicle_depth_cmd_m;
    r->cross_track_m = cs__guidance_vehicle_track(&s->guide, t, ship, u->pos_m, s->cmd.vehicle_offset_cmd_m,
                                                  &r->track_heading_rad);
    r->current_mps[0] = r->current_mps[1] = r->current_mps[2] = 0.0;
    if (s->m.current.n_points > 0)
        cs__system_current_at((void *)&s->m.current, u->pos_m, t, r->current_mps);
}

/* Every part's load at x; with_refs, then the vehicle's references (the
 * guidance's nearest point of its track: a walk along a turn's path). */
static void load_parts_sea(const cs_system_t *s, const double *x, double t, int with_sea, int with_refs,
                           cs_part_io_t *io)
{
    io_begin(s, t, with_sea, io);
    for (int r = 0; r < CS_PART_ROLES; r++)
        s->part[r]->load(&s->m, x + s->lay.part[r], io);
    if (with_refs)
        vehicle_refs(s, t, &io->ship, &io->uuv, &io->uuv_ref);
}

/* all an evaluation needs */
static void load_parts(const cs_system_t *s, const double *x, double t, cs_part_io_t *io)
{
    load_parts_sea(s, x, t, 1, 1, io);
}

/* the parts' state alone at the current x: no sea, no references */
static void load_state(const cs_system_t *s, cs_part_io_t *io)
{
    load_parts_sea(s, s->x, s->t, 0, 0, io);
}

void cs__system_load(const cs_system_t *s, cs_part_io_t *io)
{
    load_state(s, io);
}

void cs__system_store(cs_system_t *s, int role, const cs_part_io_t *io)
{
    s->part[role]->store(&s->m, io, s->x + s->lay.part[role]);
}

int cs__system_trim(cs_system_t *s, int role, const cs_part_trim_t *t, char *err, size_t err_len)
{
    return s->part[role]->trim(&s->m, t, s->x + s->lay.part[role], err, err_len);
}

void cs__system_uuv_at(const cs_system_t *s, double t, cs_uuv_state_t *u, cs_uuv_ref_t *r)
{
    cs_part_io_t io;
    load_parts_sea(s, s->x, t, 0, 1, &io);
    *u = io.uuv;
    *r = io.uuv_ref;
}

void cs__system_guidance_reset(cs_system_t *s)
{
    cs_part_io_t io;
    load_state(s, &io);
    cs__guidance_reset(&s->guide, &s->m.uuv, io.ship.pos_m, io.ship.heading_rad);
}

int cs__system_guidance_advance(cs_system_t *s)
{
    cs_part_io_t io;
    load_state(s, &io);
    return cs__guidance_advance(&s->guide, &io.ship, io.uuv.pos_m);
}

/* The vehicle rides on the tip (node n of the last kinematics). */
static void vehicle_to(cs_system_t *s, const double pos[3], const double vel[3])
{
    cs_part_io_t io;
    load_state(s, &io);
    memcpy(io.uuv.pos_m, pos, sizeof io.uuv.pos_m);
    memcpy(io.uuv.vel_mps, vel, sizeof io.uuv.vel_mps);
    cs__system_store(s, CS_PART_VEHICLE, &io);
}

void cs__system_vehicle_on_tip(cs_system_t *s)
{
    vehicle_to(s, s->node_pos + 3 * s->n, s->node_vel + 3 * s->n);
}

/* The cable's root and the water at the parts' state. */
static void make_env(const cs_system_t *s, const cs_part_io_t *io, cs_cable_env_t *env)
{
    env->t_s = io->t_s;
    memcpy(env->tow_pos_m, io->tow_pos_m, sizeof env->tow_pos_m);
    memcpy(env->tow_vel_mps, io->tow_vel_mps, sizeof env->tow_vel_mps);
    memcpy(env->tow_acc_mps2, io->tow_acc_mps2, sizeof env->tow_acc_mps2);
    env->current = s->m.current.n_points > 0 ? cs__system_current_at : NULL;
    env->current_ctx = (void *)&s->m.current;
}

/* ---- the derivative ------------------------------------------------------- */

typedef struct {
    const cs_system_t *s;
    const cs_part_io_t *io;
    const double *held_acc;       /* HELD: the target's acceleration */
    double moor_f[3], moor_inv_m; /* MOORED: spring-damper force and 1/mass */
    const double *tow_acc;
    double h; /* > 0: the semi-implicit step's vehicle, a at v + h a */
    cs_uuv_out_t out;
} tip_ctx_t;

/* What holds the tip, as a function of lambda: the held point, the
 * relaxation's moored mass, or the vehicle part (its Jacobian). */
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
    c->s->part[CS_PART_VEHICLE]->tip_accel(&c->s->m, c->io, l, c->h, &c->out);
    memcpy(a, c->out.acc_mps2, 3 * sizeof(double));
    memcpy(da, c->out.dacc_dlambda, 9 * sizeof(double));
}

/* The cable's G, H (a_P = G + H lambda) and its tip's position and velocity
 * at the parts' state; with observe, the node positions too. */
static int cable_tip(cs_system_t *s, cs_cable_state_t *cs, const cs_cable_env_t *env, double h, int observe,
                     double G[3], double H[9], double P[3], double vP[3])
{
    const cs_system_model_t *m = &s->m;
    const cs_cable_model_t *cm = cs__system_cable(s);
    cs_cable_work_t *w = cs__system_work(s);
    const int n = s->n;
    if (s->dense) {
        /* The oracle's own tip acceleration (benchmarks, cross-checks). */
        cs_cable_kinematics(cm, cs, env, s->node_pos, s->node_vel);
        memcpy(P, s->node_pos + 3 * n, 3 * sizeof(double));
        memcpy(vP, s->node_vel + 3 * n, 3 * sizeof(double));
        if (cs_cable_dense_tip(cm, cs, env, s->dense, G, H) != 0) {
            snprintf(s->fail_msg, sizeof s->fail_msg, "dense mass matrix not positive definite at t=%.4f s",
                     env->t_s);
            return -1;
        }
        return 0;
    }
    cs_cable_work_set_step(w, h);
    if (cs_cable_aba(cm, cs, env, w, G, H) != 0) {
        snprintf(s->fail_msg, sizeof s->fail_msg,
                 "cable recursion failed at t=%.4f s: hinge of rod %d at its chart's singularity", env->t_s,
                 cs_cable_work_singular_rod(w) + 1);
        return -1;
    }
    cs_cable_work_tip(w, P, vP);
    /* the semi-implicit step observes its new state itself */
    if (observe && !(h > 0.0))
        cs_cable_kinematics(cm, cs, env, s->node_pos, s->node_vel);
    /* Explicit RK4 sees the elastic cable's axial modes as well as the drag;
     * the stiff-stable steps take the axial joint at the step's end exactly
     * (cs_cable_work_set_step), so only the drag rate is theirs to report. */
    int axial = 0;
    const double rate = m->integrator == CS_INTEGRATOR_RK4 ? cs_cable_work_stiffness_rate(w, &axial)
                                                           : cs_cable_work_drag_rate(w);
    double rate_dt = rate * m->dt_s;
    if (rate_dt > s->stiff_step) {
        s->stiff_step = rate_dt;
        s->stiff_axial = axial;
    }
    return 0;
}

/* The cable's slice of dx: the angles' rates, the hinge accelerations for
 * lambda (an elastic cable's strain rates and accelerations after them). */
static int cable_deriv(cs_system_t *s, cs_cable_state_t *cs, const cs_cable_env_t *env, const double *x,
                       const double lambda[3], double *dx)
{
    const int n = s->n;
    const cs_cable_model_t *cm = cs__system_cable(s);
    double *dq = dx + s->lay.cable;
    memcpy(dq, x + s->lay.cable + 2 * n, 2 * (size_t)n * sizeof(double));
    if (s->dense) {
        if (cs_cable_dense_qdd(cm, cs, env, s->dense, lambda, dq + 2 * n) != 0) {
            snprintf(s->fail_msg, sizeof s->fail_msg, "dense mass matrix not positive definite at t=%.4f s",
                     env->t_s);
            return -1;
        }
        if (s->elastic)
            cs_cable_dense_strain_acc(s->dense, dq + 5 * n);
    } else {
        cs_cable_aba_qdd(cm, cs__system_work(s), lambda, dq + 2 * n);
        if (s->elastic)
            cs_cable_aba_strain_acc(cm, cs__system_work(s), lambda, dq + 5 * n);
    }
    if (s->elastic) {
        memcpy(dq + 4 * n, x + s->lay.cable + 5 * n, (size_t)n * sizeof(double));
        if (s->rigid_init) /* the strains wait for the prestrain */
            memset(dq + 4 * n, 0, 2 * (size_t)n * sizeof(double));
    }
    return 0;
}

/* What holds the tip: the vehicle (or the relaxation's moored mass, at the
 * vehicle's state) or the held point at its offset from the tow point; its
 * position and velocity, and ctx set for tip_accel. */
static void tip_target(const cs_system_t *s, const cs_part_io_t *io, const cs_cable_env_t *env,
                       tip_ctx_t *ctx, double tgt[3], double vtgt[3])
{
    if (s->tip_mode == CS_TIP_VEHICLE || s->tip_mode == CS_TIP_MOORED_) {
        memcpy(tgt, io->uuv.pos_m, 3 * sizeof(double));
        memcpy(vtgt, io->uuv.vel_mps, 3 * sizeof(double));
        if (s->tip_mode == CS_TIP_MOORED_) {
            const double mass = s->part[CS_PART_VEHICLE]->inertia_kg(&s->m), w0 = CS_MOOR_OMEGA_RADPS;
            ctx->moor_inv_m = 1.0 / mass;
            ctx->tow_acc = env->tow_acc_mps2;
            for (int i = 0; i < 3; i++)
                ctx->moor_f[i] = -mass * w0 * w0 * (io->uuv.pos_m[i] - env->tow_pos_m[i] - s->tip_offset[i]) -
                                 2.0 * mass * w0 * (io->uuv.vel_mps[i] - env->tow_vel_mps[i]);
        }
    } else {
        for (int i = 0; i < 3; i++) {
            tgt[i] = env->tow_pos_m[i] + s->tip_offset[i];
            vtgt[i] = env->tow_vel_mps[i];
        }
        ctx->held_acc = env->tow_acc_mps2;
    }
}

/* The cable's tip against its target at one evaluation. */
typedef struct {
    const double *G, *H, *P, *vP; /* a_P = G + H lambda; the tip's position, velocity */
    const double *tgt, *vtgt;     /* the target's */
    const double *eint;           /* the integral of e (the state) */
} tip_kin_t;

/* The tip constraint's lambda (Eq. 30 stabilized; at the end of a linearly
 * implicit step of h > 0), the error e, and the step's predicted e at its end;
 * ctx->out the vehicle's response at the solution. 0, or -1 with s->fail_msg
 * (counted). */
static int solve_tip(cs_system_t *s, double t, const tip_kin_t *k, double h, tip_ctx_t *ctx, double lambda[3],
                     double e[3], int *iters)
{
    const cs_system_model_t *m = &s->m;
    const double *G = k->G, *H = k->H, *ei = k->eint;
    const double k1 = m->constraint.k1, k2 = m->constraint.k2, k3 = m->constraint.k3;
    /* Semi-implicit: e'' + k1 e' + k2 e + k3 int e = 0 at the end of the
     * step, with e'_1 = e' + h e'', e_1 = e + h e'_1, (int e)_1 = int e + h e_1. */
    const double kscale = h > 0.0 ? 1.0 / (1.0 + h * (k1 + h * (k2 + h * k3))) : 1.0;
    double kterm[3], ed[3];
    for (int i = 0; i < 3; i++) {
        e[i] = k->P[i] - k->tgt[i];
        ed[i] = k->vP[i] - k->vtgt[i];
        kterm[i] = kscale * (k1 * ed[i] + k2 * (e[i] + h * ed[i]) + k3 * (ei[i] + h * (e[i] + h * ed[i])));
    }
    if (s->tip_mode == CS_TIP_FREE) {
        lambda[0] = lambda[1] = lambda[2] = 0.0;
        e[0] = e[1] = e[2] = 0.0;
        memset(s->e_pred, 0, sizeof s->e_pred);
        return 0;
    }
    cs_lambda_result_t res;
    memcpy(lambda, s->lambda_warm, 3 * sizeof(double));
    const int rc = cs_lambda_solve(&m->constraint, G, H, kterm, tip_accel, ctx, lambda, &res);
    *iters += res.iterations;
    s->solves++;
    s->roundoff_solves += res.at_roundoff;
    if (rc != 0) {
        s->failures++;
        snprintf(s->fail_msg, sizeof s->fail_msg,
                 "lambda solve (%s) did not converge at t=%.4f s: %s after %d iterations, residual %.3g N",
                 m->constraint.solver == CS_LAMBDA_EQ33 ? "Eq. 33" : "Newton", t, res.why, res.iterations,
                 res.residual_n);
    } else {
        memcpy(s->lambda_warm, lambda, 3 * sizeof(double));
    }
    /* The vehicle's outputs at the solution (the solver's last evaluation
     * may have been a trial point). */
    double a[3], da[9];
    tip_accel(ctx, lambda, a, da);
    /* the semi-implicit step's e at its end, as the k-term assumed it:
     * e_1 = e + h (e' + h e''), e'' = a_P - a_target */
    for (int i = 0; i < 3; i++) {
        const double aP = G[i] + H[3 * i] * lambda[0] + H[3 * i + 1] * lambda[1] + H[3 * i + 2] * lambda[2];
        s->e_pred[i] = e[i] + h * (ed[i] + h * (aP - a[i]));
    }
    return rc;
}

/* dx = f(t, x). Fills lambda, e and (if uo) the vehicle's outputs; with uo
 * also the node positions (the observation), else only the tip is computed.
 * h > 0: the semi-implicit step of that length instead: the accelerations in
 * dx are (v' - v)/h of the linearly implicit step and the constraint is met
 * at its end (README.md). -1 when the cable or the lambda solve fails
 * (message in s->fail_msg). */
int cs__system_deriv(cs_system_t *s, double t, double *x, double *dx, double lambda[3], double e[3],
                     int *iters, cs_uuv_out_t *uo, double h)
{
    const cs_system_model_t *m = &s->m;
    cs_part_io_t io;
    load_parts(s, x, t, &io);
    cs_cable_state_t cs;
    cs_cable_env_t env;
    cable_views(s, x, &io, &cs);
    make_env(s, &io, &env);
    double G[3], H[9], P[3], vP[3];
    if (cable_tip(s, &cs, &env, h, uo != NULL, G, H, P, vP) != 0)
        return -1;

    tip_ctx_t ctx = {.s = s, .io = &io, .held_acc = NULL, .h = h};
    memset(&ctx.out, 0, sizeof ctx.out);
    const int on_vehicle = s->tip_mode == CS_TIP_VEHICLE || s->tip_mode == CS_TIP_MOORED_;
    double tgt[3], vtgt[3];
    tip_target(s, &io, &env, &ctx, tgt, vtgt);
    const tip_kin_t kin = {
        .G = G, .H = H, .P = P, .vP = vP, .tgt = tgt, .vtgt = vtgt, .eint = x + s->lay.eint};
    int rc = solve_tip(s, t, &kin, h, &ctx, lambda, e, iters);
    /* an elastic cable's clip N >= 0 on the branch of the step's end
     * (cs_cable_work_axial_branches): evaluate again until no rod's branch
     * changes (a few rounds at a snap, none while all stay taut) */
    for (int round = 0;
         rc == 0 && h > 0.0 && !s->dense && round < 8 &&
         cs_cable_work_axial_branches(cs__system_cable(s), &cs, cs__system_work(s), lambda) > 0;
         round++) {
        if (cs_cable_aba(cs__system_cable(s), &cs, &env, cs__system_work(s), G, H) != 0) {
            snprintf(s->fail_msg, sizeof s->fail_msg,
                     "cable recursion failed at t=%.4f s: hinge of rod %d at its chart's singularity", t,
                     cs_cable_work_singular_rod(cs__system_work(s)) + 1);
            return -1;
        }
        rc = solve_tip(s, t, &kin, h, &ctx, lambda, e, iters);
    }
    /* the geometric stiffness of the next semi-implicit step */
    if (rc == 0 && !s->dense && (h > 0.0 || uo))
        cs_cable_work_keep_tension(cs__system_work(s), lambda);
    if (!s->dense && h > 0.0)
        s->slack_seen += cs_cable_work_slack_rods(cs__system_work(s));

    /* the parts' slices; outside the vehicle modes the vehicle rides on the
     * tip and has none */
    io.uuv_out = ctx.out;
    for (int r = 0; r < CS_PART_ROLES; r++) {
        double *dxr = dx + s->lay.part[r];
        if (r == CS_PART_VEHICLE && !on_vehicle)
            memset(dxr, 0, (size_t)s->part[r]->n_states(m) * sizeof(double));
        else
            s->part[r]->deriv(m, x + s->lay.part[r], &io, dxr);
    }
    if (cable_deriv(s, &cs, &env, x, lambda, dx) != 0)
        return -1;
    if (uo && !s->dense)
        cs_cable_tow_force(cs__system_work(s), lambda, s->tow_force);
    else if (uo)
        s->tow_force[0] = s->tow_force[1] = s->tow_force[2] = NAN;
    for (int i = 0; i < 3; i++)
        dx[s->lay.eint + i] = s->tip_mode == CS_TIP_FREE ? 0.0 : e[i];
    if (uo)
        *uo = ctx.out;
    return rc;
}

/* Evaluates at x and caches it as the next step's first stage. */
int cs__system_eval_here(cs_system_t *s)
{
    int iters = 0;
    int rc = cs__system_deriv(s, s->t, s->x, s->k[0], s->lambda, s->e, &iters, &s->uuv, 0.0);
    s->iters_step += iters;
    s->have_k1 = rc == 0;
    /* Outside the vehicle mode the vehicle rides on the tip. */
    if (s->tip_mode == CS_TIP_HELD || s->tip_mode == CS_TIP_FREE)
        cs__system_vehicle_on_tip(s);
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

int cs__system_check_after_step(cs_system_t *s, char *err, size_t err_len)
{
    cs_part_io_t io;
    load_state(s, &io);
    if (io.scope_m < s->m.min_scope_m || !(io.scope_m > 0.0)) {
        set_err(err, err_len, "scope %.3f m fell below the minimum %.3f m at t=%.3f s", io.scope_m,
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

void cs__system_observe_state(cs_system_t *s)
{
    const int n = s->n;
    cs_part_io_t io;
    load_parts_sea(s, s->x, s->t, 1, 0, &io);
    cs_cable_state_t cs;
    cs_cable_env_t env;
    cable_views(s, s->x, &io, &cs);
    make_env(s, &io, &env);
    cs_cable_kinematics(cs__system_cable(s), &cs, &env, s->node_pos, s->node_vel);
    const double *P = s->node_pos + 3 * n;
    double tgt[3];
    if (s->tip_mode == CS_TIP_HELD || s->tip_mode == CS_TIP_FREE)
        cs__system_vehicle_on_tip(s);
    else
        memcpy(tgt, io.uuv.pos_m, sizeof tgt);
    for (int i = 0; i < 3; i++) {
        if (s->tip_mode == CS_TIP_HELD)
            tgt[i] = env.tow_pos_m[i] + s->tip_offset[i];
        else if (s->tip_mode == CS_TIP_FREE)
            tgt[i] = P[i];
        s->e[i] = s->tip_mode == CS_TIP_FREE ? 0.0 : P[i] - tgt[i];
    }
}

/* One linearly implicit Euler step of length h (README.md, "The
 * semi-implicit step"): velocities v' = v + h a with a from the implicit
 * recursion and lambda met at the step's end, then positions x' = x + h v'
 * (symplectic order: each part's advance, cable_advance), the vehicle's
 * integrators and int e with the end-of-step rates. The step's lambda, e and
 * vehicle outputs are the observation's; the node positions are those of the
 * new state. One cable evaluation. -1 with s->fail_msg on a failed
 * evaluation. */
/* The largest rise, over the rods, of the geometric stiffness the step
 * solved with against the step's own, h^2 (T_new - T_used) L, per the rod's
 * angular inertia mu_n L^3 / 3. */
static double stiffness_rise(const cs_system_t *s, const double *t_used, double h, double scope_m)
{
    const cs_cable_model_t *cm = &s->m.cable;
    const double *t_new = cs_cable_work_tension(cs__system_work(s));
    const double area = M_PI * cm->diameter_m * cm->diameter_m / 4.0;
    const double added =
        (cm->flags & CS_CABLE_NO_ADDED_MASS) ? 0.0 : cm->added_mass_coeff * cm->water_density_kgpm3;
    const double mu_n = (cm->cable_density_kgpm3 + added) * area, L = scope_m / s->n;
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
        if (cs__system_deriv(s, s->t, x, dx, l, e, &s->iters_step, uo, h) != 0)
            return -1;
        cs_part_io_t io;
        cs__system_load(s, &io);
        if (!kept || round == 3 || s->dense ||
            stiffness_rise(s, t_used, h, io.scope_m) <= CS_STIFFNESS_RISE_MAX)
            return 0;
        memcpy(t_used, cs_cable_work_tension(w), (size_t)s->n * sizeof(double));
        memcpy(s->lambda_warm, warm, sizeof warm);
        s->relinearized++;
    }
}

int cs__system_euler_substep(cs_system_t *s, double h)
{
    double *x = s->x, *dx = s->k[1];
    double l[3], e[3];
    cs_uuv_out_t uo;
    if (deriv_relinearized(s, x, dx, l, e, &uo, h) != 0)
        return -1;
    for (int r = 0; r < CS_PART_ROLES; r++)
        s->part[r]->advance(x + s->lay.part[r], dx + s->lay.part[r], h);
    cable_advance(s, x, dx, h);
    s->t += h;
    memcpy(s->lambda, l, sizeof s->lambda);
    s->uuv = uo;
    /* the backward-Euler quadrature of int e, with e at the step's end as the
     * step's linearization has it (the node positions are computed once, by
     * the caller, for the observation) */
    if (s->tip_mode != CS_TIP_FREE)
        for (int i = 0; i < 3; i++)
            x[s->lay.eint + i] += h * s->e_pred[i];
    return 0;
}

/* ---- state, commands, views ----------------------------------------------- */

int cs_system_copy_state(cs_system_t *dst, const cs_system_t *src)
{
    if (dst->n != src->n || dst->nx != src->nx)
        return -1;
    memcpy(dst->x, src->x, (size_t)src->nx * sizeof(double));
    memcpy(dst->node_pos, src->node_pos, 3 * (size_t)(src->n + 1) * sizeof(double));
    memcpy(dst->node_vel, src->node_vel, 3 * (size_t)(src->n + 1) * sizeof(double));
    dst->t = src->t;
    dst->tip_mode = src->tip_mode;
    dst->cmd = src->cmd;
    dst->guide = src->guide;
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
    cs_part_io_t io;
    load_state(s, &io);
    cs__guidance_command(&s->guide, &s->m.ship, io.ship.speed_mps, io.ship.pos_m, io.uuv.pos_m, cmd, s->t);
    s->cmd = *cmd;
}

cs_cable_state_t *cs_system_cable_state(cs_system_t *s)
{
    /* The scope acceleration the winch has at this state and command. */
    cs_part_io_t io;
    load_state(s, &io);
    cable_views(s, s->x, &io, &s->cview);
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
    cs_part_io_t io;
    cs_cable_state_t cs;
    memset(tip, 0, sizeof *tip);
    load_parts(s, s->x, s->t, &io);
    cable_views(s, s->x, &io, &cs);
    make_env(s, &io, &tip->env);
    double *pos = malloc(6 * (size_t)(n + 1) * sizeof(double));
    if (!pos)
        return;
    cs_cable_kinematics(cs__system_cable(s), &cs, &tip->env, pos, pos + 3 * (n + 1));
    memcpy(tip->uuv_pos_m, io.uuv.pos_m, sizeof tip->uuv_pos_m);
    memcpy(tip->uuv_vel_mps, io.uuv.vel_mps, sizeof tip->uuv_vel_mps);
    tip->uuv_speed_int_m = io.uuv.speed_int_m;
    tip->uuv_depth_int_ms = io.uuv.depth_int_ms;
    tip->uuv_heading_rad = io.uuv.heading_rad;
    tip->uuv_sway_int_ms = io.uuv.sway_int_ms;
    tip->track_heading_rad = io.uuv_ref.track_heading_rad;
    tip->cross_track_m = io.uuv_ref.cross_track_m;
    memcpy(tip->current_at_uuv_mps, io.uuv_ref.current_mps, sizeof io.uuv_ref.current_mps);
    for (int i = 0; i < 3; i++) {
        tip->e[i] = pos[3 * n + i] - tip->uuv_pos_m[i];
        tip->edot[i] = pos[3 * (n + 1) + 3 * n + i] - tip->uuv_vel_mps[i];
        tip->eint[i] = s->x[s->lay.eint + i];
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
    cs_part_io_t io;
    load_parts_sea(s, s->x, s->t, 1, 0, &io);
    memset(o, 0, sizeof *o);
    o->t_s = s->t;
    o->scope_m = io.scope_m;
    o->payout_rate_mps = io.scope_rate_mps;
    memcpy(o->lambda_n, s->lambda, sizeof o->lambda_n);
    o->tension_n =
        sqrt(s->lambda[0] * s->lambda[0] + s->lambda[1] * s->lambda[1] + s->lambda[2] * s->lambda[2]);
    o->ship_pos_m[0] = io.ship.pos_m[0];
    o->ship_speed_mps = io.ship.speed_mps;
    memcpy(o->uuv_pos_m, io.uuv.pos_m, sizeof o->uuv_pos_m);
    memcpy(o->uuv_vel_mps, io.uuv.vel_mps, sizeof o->uuv_vel_mps);
    o->constraint_error_m = sqrt(s->e[0] * s->e[0] + s->e[1] * s->e[1] + s->e[2] * s->e[2]);
    o->lambda_iterations = s->iters_step;
    o->lambda_failures = s->failures;
    o->lambda_solves = s->solves;
    o->lambda_roundoff = s->roundoff_solves;
    o->tow_tension_n = sqrt(s->tow_force[0] * s->tow_force[0] + s->tow_force[1] * s->tow_force[1] +
                            s->tow_force[2] * s->tow_force[2]);
    o->stretched_length_m = io.scope_m;
    if (s->elastic && !s->rigid_init) {
        /* the ship end's tension is the first rod's axial force: a slack
         * first rod holds nothing along it */
        cs_cable_state_t cs;
        cable_views(s, s->x, &io, &cs);
        o->tow_tension_n = cs_cable_axial_force(&s->m.cable, &cs, 0);
        o->stretched_length_m = cs_cable_stretched_length(&s->m.cable, &cs);
    }
    o->drag_rate_dt = s->last_stiff_step;
    o->stiff_axial = s->last_stiff_axial;
    o->stiff_steps = s->stiff_steps;
    o->uuv_thrust_n = s->uuv.thrust_n;
    o->uuv_vertical_force_n = s->uuv.vertical_force_n;
    o->n_nodes = n + 1;
    o->node_pos_m = s->node_pos;
    o->ship_pos_m[1] = io.ship.pos_m[1];
    o->ship_heading_rad = io.ship.heading_rad;
    o->ship_yaw_rate_rps = io.ship.yaw_rate_rps;
    o->uuv_heading_rad = io.uuv.heading_rad;
    o->lateral_offset_m = cs__guidance_lateral(&s->guide, o->uuv_pos_m, NULL);
    o->cross_track_m = o->lateral_offset_m - s->cmd.vehicle_offset_cmd_m;
    o->uuv_sway_force_n = s->uuv.sway_force_n;
    /* the tow point as the cable's root sees it, the sea surface */
    memcpy(o->tow_pos_m, io.tow_pos_m, sizeof o->tow_pos_m);
    memcpy(o->tow_vel_mps, io.tow_vel_mps, sizeof o->tow_vel_mps);
    o->wave_elevation_m = io.wave_elevation_m;
}
