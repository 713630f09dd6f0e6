/* A floating-point reference of the cable management law and its
 * supervisor, written from the specification (firmware/README.md) in double
 * and SI with the paper's gains, driven with the scripted 600 s history next
 * to the fixed-point core. At every tick the outputs agree within a bound
 * derived from the scaling, and every status bit and the mode agree exactly.
 *
 * The bound, carried along by the reference tick by tick (bnd_u, bnd_i):
 *   payout = round(P + I):  0.5 um/s output rounding, 0.005 um/s for P and
 *     0.01 um/s for I at their 1e-8 m/s LSB, |K_T - K_T,fixed| |e| for the
 *     gain's quantisation, K_T * 0.5e-4 N because the law's T_c is rounded
 *     to its 1e-4 N LSB, plus the integrator's own bound bnd_i;
 *   bnd_i grows by (K_I * 0.5e-4 N + |K_I - K_I,fixed| |e|) dt per
 *     integrating period (the integrator integrates the T_c rounding; with
 *     T_c at the output's 0.01 N LSB this term alone would reach 1 mm/s in
 *     ten minutes, hence the two extra digits), is inherited from the last
 *     output's bound at a bumpless preload, and never grows by a clamp
 *     (clamping is 1-Lipschitz);
 *   manual and hold outputs are exact integers (bound 0).
 *   vehicle: 0.5 um/s rounding + K_V * 0.5e-5 m (L_c rounded to 1e-5 m).
 * The limit decisions are made on the same integer samples; the ticks where
 * the reference's P + I lies within its bound of a limit (where the two could
 * legitimately decide differently) are counted and reported; the status
 * words must still agree at every tick. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <math.h>
#include <stdlib.h>
#include <cmocka.h>

#include "cablemgr/cablemgr.h"
#include "portable/fwt_script.h"

#define TC_LSB_N 1e-4 /* the fine LSB the law uses for an interpolated T_c */
#define LC_LSB_M 1e-5 /* and for L_c */

typedef struct {
    /* parameters, SI */
    double kt, ki, ls, rmax, kv, vlim, render, hyst, smin, smax, jump;
    int stale_n, clear_n;
    const cm_goal_table_t *g;
    /* state */
    int mode, law, have_scope, op_rejected, tinv, tstale, scope_bad, rend;
    int stale_count, good_count;
    uint32_t last_op_seq;
    cm_operator_t op;
    double integ, tension, prev_scope, ship, lc_tab, tc_tab, u_prev;
    double kt_q, ki_q;   /* |gain - fixed-point gain| */
    double bnd_u, bnd_i; /* error bounds of the last output and of I */
    int ties;
    uint16_t dont_care;            /* status bits of this tick at a tie (either value agrees) */
    double e_law;                  /* the tension error of this tick when the law ran */
    double bump, bump_step, bnd_b; /* the preload's excess beyond +-L_s, fading out */
    int bump_left;                 /* periods of the fade left */
    int fades;                     /* entries with an excess */
    int int_ties;
} ref_t;

/* v in the raw range of a row of the signal table (cm_signals.h) */
#define in_sig(v, row) ((v) >= CM_SIG_MIN(row) && (v) <= CM_SIG_MAX(row))

static double clamp(double x, double lo, double hi)
{
    return x < lo ? lo : (x > hi ? hi : x);
}

/* multilinear interpolation on one axis set, in double */
static void bracket(const int32_t *ax, int n, double x, double lsb, int *i0, int *i1, double *w, int *cl)
{
    *i0 = *i1 = 0;
    *w = 0;
    if (x < ax[0] * lsb) {
        *cl = 1;
        return;
    }
    if (x > ax[n - 1] * lsb) {
        *i0 = *i1 = n - 1;
        *cl = 1;
        return;
    }
    for (int i = 0; i + 1 < n; i++) {
        if (x <= ax[i + 1] * lsb) {
            *i0 = i;
            *i1 = i + 1;
            *w = (x - ax[i] * lsb) / ((ax[i + 1] - ax[i]) * lsb);
            return;
        }
    }
}

static void ref_goal(const ref_t *r, double v, double d, double lat, double *lc, double *tc, int *clamped)
{
    const cm_goal_table_t *g = r->g;
    int s0, s1, d0, d1, l0, l1, cl = 0;
    double ws, wd, wl;
    bracket(g->speed_mmps, g->n_speed, v, 1e-3, &s0, &s1, &ws, &cl);
    bracket(g->depth_cm, g->n_depth, d, 1e-2, &d0, &d1, &wd, &cl);
    bracket(g->lateral_dm, g->n_lateral, lat, 1e-1, &l0, &l1, &wl, &cl);
    double out[2];
    for (int q = 0; q < 2; q++) {
        const int32_t *vals = q ? g->tension_cn : g->scope_mm;
        double lsb = q ? 1e-2 : 1e-3;
        double acc = 0;
        int si[2] = {s0, s1}, di[2] = {d0, d1}, li[2] = {l0, l1};
        double sw[2] = {1 - ws, ws}, dw[2] = {1 - wd, wd}, lw[2] = {1 - wl, wl};
        for (int a = 0; a < 2; a++)
            for (int b = 0; b < 2; b++)
                for (int c = 0; c < 2; c++)
                    acc += sw[a] * dw[b] * lw[c] * vals[(si[a] * g->n_depth + di[b]) * g->n_lateral + li[c]] *
                           lsb;
        out[q] = acc;
    }
    *lc = out[0];
    *tc = out[1];
    *clamped = cl;
}

static void ref_init(ref_t *r, const cm_params_t *p)
{
    ref_t z = {0};
    *r = z;
    const double ft = 0.3048, lbf = 4.448222;
    r->kt = 0.1 * ft / lbf; /* the paper's values, not the firmware's integers */
    r->ki = 0.005 * ft / lbf;
    r->ls = 1.0 * ft;
    r->rmax = 2.5 * ft;
    r->vlim = 1.5 * ft;
    r->kv = p->kv_uhz * 1e-6;
    r->render = p->render_cn * 1e-2;
    r->hyst = p->render_hyst_cn * 1e-2;
    r->smin = p->scope_min_mm * 1e-3;
    r->smax = p->scope_max_mm * 1e-3;
    r->jump = p->scope_jump_max_mm * 1e-3;
    r->stale_n = p->stale_periods;
    r->clear_n = p->clear_periods;
    r->g = &p->goal;
    r->kt_q = fabs(r->kt - p->kt_nmps_per_n * 1e-9);
    r->ki_q = fabs(r->ki - p->ki_pmps_per_ns * 1e-12);
    r->tstale = 1;
    r->lc_tab = p->goal.scope_mm[0] * 1e-3;
    r->tc_tab = p->goal.tension_cn[0] * 1e-2;
}

/* One period of the reference; returns the status word it expects. */
static uint16_t ref_step(ref_t *r, const cm_sensor_t *s, const cm_operator_t *op, double *payout,
                         double *vehicle, double *lc_out, double *tc_out, int *mode_out, double *bnd_u,
                         double *bnd_v)
{
    uint16_t st = 0;
    int reset = 0;
    r->dont_care = 0;
    if (op->op_seq != r->last_op_seq) {
        r->last_op_seq = op->op_seq;
        double lim_hi = r->render - r->hyst;
        int ok =
            op->mode_request <= 3 && op->override_scope <= 1 && op->override_tension <= 1 &&
            op->fault_reset <= 1 &&
            (!op->override_scope ||
             (op->scope_goal_mm * 1e-3 >= r->smin && op->scope_goal_mm * 1e-3 <= r->smax)) &&
            (!op->override_tension || (op->tension_goal_cn >= 1 && op->tension_goal_cn * 1e-2 < lim_hi)) &&
            op->manual_payout_umps >= CM_SIG_MIN(CM_SIG_MANUAL_PAYOUT_UMPS) &&
            op->manual_payout_umps <= CM_SIG_MAX(CM_SIG_MANUAL_PAYOUT_UMPS);
        if (ok) {
            r->op = *op;
            r->op_rejected = 0;
            reset = op->fault_reset;
        } else {
            r->op_rejected = 1;
        }
    }
    if (r->op_rejected)
        st |= CM_ST_OP_REJECTED;
    /* tension */
    if (s->tension_fresh) {
        r->stale_count = 0;
        if (s->tension_valid != 1 || s->tension_fresh != 1 || s->tension_cn < CM_SIG_MIN(CM_SIG_TENSION_CN) ||
            s->tension_cn > CM_SIG_MAX(CM_SIG_TENSION_CN)) {
            r->tinv = 1;
            r->good_count = 0;
        } else {
            r->tension = s->tension_cn * 1e-2;
            r->good_count++;
            r->tstale = 0;
            if (r->good_count >= r->clear_n)
                r->tinv = 0;
        }
    } else if (++r->stale_count >= r->stale_n) {
        r->tstale = 1;
    }
    int t_ok = !r->tinv && !r->tstale;
    /* scope */
    double L = s->scope_mm * 1e-3;
    int in_range = s->scope_mm >= CM_SIG_MIN(CM_SIG_SCOPE_MM) && s->scope_mm <= CM_SIG_MAX(CM_SIG_SCOPE_MM);
    int bad = !in_range || (r->have_scope && fabs(L - r->prev_scope) > r->jump + 1e-9);
    if (in_range) {
        r->prev_scope = L;
        r->have_scope = 1;
    }
    if (bad)
        r->scope_bad = 1;
    else if (reset)
        r->scope_bad = 0;
    int s_ok = !r->scope_bad;
    /* operating point */
    int aux = in_sig(s->ship_speed_mmps, CM_SIG_SHIP_SPEED_MMPS) &&
              in_sig(s->vehicle_depth_cm, CM_SIG_VEHICLE_DEPTH_CM) &&
              in_sig(s->lateral_offset_dm, CM_SIG_LATERAL_OFFSET_DM);
    if (aux) {
        int cl;
        r->ship = s->ship_speed_mmps * 1e-3;
        ref_goal(r, r->ship, s->vehicle_depth_cm * 1e-2, s->lateral_offset_dm * 1e-1, &r->lc_tab, &r->tc_tab,
                 &cl);
        if (cl)
            st |= CM_ST_GOAL_CLAMPED;
    } else {
        st |= CM_ST_AUX_INVALID;
    }
    double lc = r->op.override_scope ? r->op.scope_goal_mm * 1e-3 : r->lc_tab;
    double tc = r->op.override_tension ? r->op.tension_goal_cn * 1e-2 : r->tc_tab;
    if (r->op.override_scope || r->op.override_tension)
        st |= CM_ST_OVERRIDE;
    /* render */
    if (!t_ok)
        r->rend = 0;
    else if (r->tension >= r->render)
        r->rend = 1;
    else if (r->tension < r->render - r->hyst)
        r->rend = 0;
    /* mode */
    int req = r->op.op_seq ? r->op.mode_request : CM_MODE_OFF;
    if (req == CM_MODE_ESTOP)
        r->mode = CM_MODE_ESTOP;
    else if (r->mode != CM_MODE_ESTOP || reset)
        r->mode = req;
    double u = 0, bnd = 0;
    int running = 0, law = 0;
    if (r->mode == CM_MODE_AUTO && t_ok && s_ok && aux) {
        running = law = 1;
        double e = r->tension - tc;
        r->e_law = e;
        double dp = 0.5e-6 + 0.005e-6 + 0.01e-6 + r->kt_q * fabs(e) + r->kt * 0.5 * TC_LSB_N;
        if (!r->law) {
            double want = r->u_prev - r->kt * e;
            r->integ = clamp(want, -r->ls, r->ls);
            r->bnd_i = r->bnd_u + dp;
            /* the excess fades out in CM_BUMP_PERIODS; the fixed point's
             * excess differs by I's bound at entry, its integer step (rounded
             * up) by at most 1e-8 m/s per period */
            r->bump = want - r->integ;
            r->bump_step = fabs(r->bump) / CM_BUMP_PERIODS;
            r->bump_left = CM_BUMP_PERIODS;
            r->fades += fabs(r->bump) > 1e-3;
            r->bnd_b = r->bnd_i + CM_BUMP_PERIODS * 1e-8;
        }
        double raw = r->kt * e + r->integ + r->bump;
        bnd = dp + r->bnd_i + (r->bump_left > 0 ? r->bnd_b : 0);
        if (r->bump_left > 0 && --r->bump_left == 0)
            r->bump = 0;
        else if (r->bump > 0)
            r->bump = fmax(r->bump - r->bump_step, 0);
        else
            r->bump = fmin(r->bump + r->bump_step, 0);
        if (fabs(fabs(raw) - r->rmax) < bnd || ((L < r->smin || L > r->smax) && fabs(raw) < bnd))
            r->ties++;
        u = clamp(raw, -r->rmax, r->rmax);
        if (fabs(raw) > r->rmax)
            st |= CM_ST_RATE_LIMIT;
        double v = r->rend ? r->rmax : u;
        if (L < r->smin) {
            st |= CM_ST_SCOPE_MIN;
            v = v < 0 ? 0 : v;
        }
        if (L > r->smax) {
            st |= CM_ST_SCOPE_MAX;
            v = (v > 0 && !r->rend) ? 0 : v;
        }
        u = v;
        /* frozen when a limit holds the output and integrating would push
         * the law further into it; frozen outright during render */
        int freeze = r->rend || (u < raw && e > 0) || (u > raw && e < 0);
        if (freeze)
            st |= CM_ST_INT_FROZEN;
        else {
            double dt = CM_PERIOD_MS * 1e-3;
            r->integ = clamp(r->integ + r->ki * e * dt, -r->ls, r->ls);
            r->bnd_i += (r->ki * 0.5 * TC_LSB_N + r->ki_q * fabs(e)) * dt;
        }
        /* I at +-L_s; within its bound of the limit the two may differ */
        double gap = r->ls - fabs(r->integ);
        if (gap <= 0)
            st |= CM_ST_INT_AT_LIMIT;
        if (gap > 0 && gap <= r->bnd_i + 1e-12) {
            r->dont_care |= CM_ST_INT_AT_LIMIT;
            r->int_ties++;
        }
    } else if (r->mode == CM_MODE_MANUAL && aux) {
        running = 1;
        double m = r->op.manual_payout_umps * 1e-6;
        u = clamp(m, -r->rmax, r->rmax);
        if (u != m)
            st |= CM_ST_RATE_LIMIT;
        if (r->rend)
            u = r->rmax;
        if (s_ok && L < r->smin) {
            st |= CM_ST_SCOPE_MIN;
            u = u < 0 ? 0 : u;
        }
        if (s_ok && L > r->smax) {
            st |= CM_ST_SCOPE_MAX;
            u = (u > 0 && !r->rend) ? 0 : u;
        }
    }
    /* a trusted render beats the scope and aux faults that hold the mode */
    int rendering = !running && (r->mode == CM_MODE_AUTO || r->mode == CM_MODE_MANUAL) && r->rend;
    if (rendering) {
        u = r->rmax;
        if (s_ok && L < r->smin)
            st |= CM_ST_SCOPE_MIN;
        if (s_ok && L > r->smax)
            st |= CM_ST_SCOPE_MAX;
    }
    double veh = r->ship;
    if (running && s_ok) {
        double corr = r->kv * (lc - L);
        if (fabs(corr) > r->vlim)
            st |= CM_ST_SPEED_LIMIT;
        veh = r->ship + clamp(corr, -r->vlim, r->vlim);
        if (veh > 8.388607 || veh < -8.388608)
            st |= CM_ST_OUTPUT_SAT;
    } else if (veh > 8.388607 || veh < -8.388608)
        st |= CM_ST_OUTPUT_SAT; /* the ship's speed passed through */
    veh = clamp(veh, -8.388608, 8.388607);
    if ((running || rendering) && r->rend)
        st |= CM_ST_RENDER;
    if (!running && !rendering && (r->mode == CM_MODE_AUTO || r->mode == CM_MODE_MANUAL))
        st |= CM_ST_SAFE_HOLD;
    if (r->tinv)
        st |= CM_ST_TENSION_INVALID;
    if (r->tstale)
        st |= CM_ST_TENSION_STALE;
    if (r->scope_bad)
        st |= CM_ST_SCOPE_IMPLAUSIBLE;
    r->law = law;
    r->u_prev = u;
    r->bnd_u = bnd;
    *payout = u;
    *vehicle = veh;
    *lc_out = lc;
    *tc_out = tc;
    *mode_out = r->mode;
    *bnd_u = bnd;
    *bnd_v = (running && s_ok) ? 0.5e-6 + r->kv * 0.5 * LC_LSB_M : 0;
    return st;
}

/* The a-priori bounds, derived in firmware/README.md ("Fixed-point error"):
 * every entry into the law starts from an exact output (hold, manual, render:
 * integers), so the integrator's bound restarts at one P bound; with |e| <=
 * E_MAX while the law runs, dp <= 0.5 + 0.015 + K_T 0.5e-4 N + |dK_T| E_MAX
 * = 0.872 um/s and I's bound grows <= (K_I 0.5e-4 N + |dK_I| E_MAX) = 0.0178
 * um/s per second of law; the fading preload excess adds <= dp + 0.1 um/s in
 * the first second. So payout <= 3 dp + 0.1 + 0.0178 um/s/s * LAW_RUN_MAX
 * = 2.72 + 7.13 < 10 um/s. Vehicle: 0.5 um/s + K_V 0.5e-5 m <= 1 um/s for
 * K_V <= 0.1 1/s. The test checks that the script stays inside E_MAX,
 * LAW_RUN_MAX and K_V's range, so the bounds are independent of the run. */
#define PAYOUT_BOUND_MPS 10e-6
#define VEHICLE_BOUND_MPS 1e-6
#define E_MAX_N 2000.0
#define LAW_RUN_MAX_S 400.0
#define KV_MAX_PER_S 0.1

typedef struct {
    ref_t r;
    double worst_u, worst_v, worst_lc, worst_tc, worst_bu, worst_bv;
    unsigned seen[CM_STB_COUNT], modes[4], at_ls;
    int failed;
    unsigned law_run, longest_law_run; /* periods */
    double max_e_law;
} run_t;

static void ref_visit(void *ctx, uint32_t k, const cm_sensor_t *s, const cm_operator_t *op,
                      const cm_command_t *out)
{
    run_t *x = ctx;
    ref_t *r = &x->r;
    double u, v, lc, tc, bu, bv;
    int mode;
    uint16_t st = ref_step(r, s, op, &u, &v, &lc, &tc, &mode, &bu, &bv);
    double du = fabs(out->payout_rate_cmd_umps * 1e-6 - u);
    double dv = fabs(out->vehicle_speed_cmd_umps * 1e-6 - v);
    x->worst_u = fmax(x->worst_u, du);
    x->worst_v = fmax(x->worst_v, dv);
    x->worst_lc = fmax(x->worst_lc, fabs(out->scope_goal_mm * 1e-3 - lc));
    x->worst_tc = fmax(x->worst_tc, fabs(out->tension_goal_cn * 1e-2 - tc));
    x->worst_bu = fmax(x->worst_bu, bu);
    x->worst_bv = fmax(x->worst_bv, bv);
    uint16_t care = (uint16_t)~r->dont_care;
    if (!x->failed &&
        (du > bu + 1e-12 || dv > bv + 1e-12 || (st & care) != (out->status & care) || mode != out->mode)) {
        print_error("t = %.1f s: payout %d um/s vs %.3f (bound %.3f), vehicle %d vs %.3f (bound %.3f), "
                    "status 0x%04x vs 0x%04x, mode %d vs %d\n",
                    k * 0.1, out->payout_rate_cmd_umps, u * 1e6, bu * 1e6, out->vehicle_speed_cmd_umps,
                    v * 1e6, bv * 1e6, out->status, st, out->mode, mode);
        x->failed = 1;
    }
    for (unsigned b = 0; b < CM_STB_COUNT; b++)
        x->seen[b] += (out->status >> b) & 1u;
    x->modes[out->mode]++;
    x->at_ls += fabs(fabs(r->integ) - r->ls) < 1e-12;
    if (r->law) {
        x->law_run++;
        x->max_e_law = fmax(x->max_e_law, fabs(r->e_law));
        if (x->law_run > x->longest_law_run)
            x->longest_law_run = x->law_run;
    } else {
        x->law_run = 0;
    }
}

static void fixed_matches_reference(void **state)
{
    (void)state;
    cm_params_t p;
    fwt_script_params(&p);
    cm_ctrl_t c;
    static run_t x; /* large; zeroed */
    ref_init(&x.r, &p);
    assert_int_equal(fwt_script_run(&p, &c, ref_visit, &x), CM_OK);
    assert_false(x.failed);
    print_message("fixed vs. float over 600 s: payout %.3f um/s (largest bound %.3f, a priori %.1f), "
                  "vehicle %.3f um/s (bound %.3f, a priori %.1f), L_c %.4f mm, T_c %.4f cN, "
                  "ticks near a limit decision %d, near I = +-L_s %d\n",
                  x.worst_u * 1e6, x.worst_bu * 1e6, PAYOUT_BOUND_MPS * 1e6, x.worst_v * 1e6,
                  x.worst_bv * 1e6, VEHICLE_BOUND_MPS * 1e6, x.worst_lc * 1e3, x.worst_tc * 1e2, x.r.ties,
                  x.r.int_ties);
    /* the conditions of the a-priori bounds hold for the script ... */
    print_message("law runs at most %.1f s uninterrupted, |e| <= %.1f N while it runs\n",
                  x.longest_law_run * CM_PERIOD_MS * 1e-3, x.max_e_law);
    assert_true(x.longest_law_run * CM_PERIOD_MS * 1e-3 <= LAW_RUN_MAX_S);
    assert_true(x.max_e_law <= E_MAX_N);
    assert_true(x.r.kv <= KV_MAX_PER_S);
    /* ... and the run-time bound never exceeds the stated one */
    assert_true(x.worst_bu <= PAYOUT_BOUND_MPS);
    assert_true(x.worst_bv <= VEHICLE_BOUND_MPS);
    assert_true(x.worst_u <= PAYOUT_BOUND_MPS);
    assert_true(x.worst_v <= VEHICLE_BOUND_MPS);
    /* the goals in force, rounded to their output LSB from the fine value */
    assert_true(x.worst_lc <= 0.505e-3 + 1e-12);
    assert_true(x.worst_tc <= 0.505e-2 + 1e-12);
    /* the history visits what it claims to visit */
    const unsigned must[] = {
        CM_STB_RATE_LIMIT,    CM_STB_INT_FROZEN,        CM_STB_RENDER,       CM_STB_TENSION_INVALID,
        CM_STB_TENSION_STALE, CM_STB_SCOPE_IMPLAUSIBLE, CM_STB_SAFE_HOLD,    CM_STB_SCOPE_MIN,
        CM_STB_SCOPE_MAX,     CM_STB_SPEED_LIMIT,       CM_STB_GOAL_CLAMPED, CM_STB_AUX_INVALID,
        CM_STB_OP_REJECTED,   CM_STB_OVERRIDE,          CM_STB_OUTPUT_SAT,   CM_STB_INT_AT_LIMIT};
    for (size_t i = 0; i < sizeof must / sizeof must[0]; i++) {
        if (!x.seen[must[i]])
            print_error("status bit %u never set by the script\n", must[i]);
        assert_true(x.seen[must[i]] > 0);
        assert_int_equal(cm_status_count(&c, must[i]), x.seen[must[i]]);
    }
    assert_true(x.modes[CM_MODE_OFF] > 0 && x.modes[CM_MODE_AUTO] > 0 && x.modes[CM_MODE_MANUAL] > 0 &&
                x.modes[CM_MODE_ESTOP] > 0);
    assert_true(x.at_ls > 0);   /* the integrator reached its limit */
    assert_true(x.r.fades > 0); /* and a bumpless entry needed more than L_s */
    print_message("bumpless entries with an excess beyond L_s: %d\n", x.r.fades);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(fixed_matches_reference),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
