/* Portable firmware tests: integer only, run on the host (CMocka wrapper)
 * and on the emulated Cortex-M0 and Cortex-M4. Expected values are worked
 * out from the law and the scaling by hand (see the comments). */
#include "fwt.h"
#include "fwt_script.h"
#include "fw_rig.h"
#include "cablemgr/cablemgr.h"
#include "cablemgr/cm_fixed.h"
#include "cablemgr/cm_law.h"

/* ---- saturating arithmetic ------------------------------------------------ */
static void t_fixed_edges(fwt_t *t)
{
    FWT_EQ(t, cm_add32(INT32_MAX, 1), INT32_MAX);
    FWT_EQ(t, cm_add32(INT32_MIN, -1), INT32_MIN);
    FWT_EQ(t, cm_sub32(INT32_MIN, 1), INT32_MIN);
    FWT_EQ(t, cm_sub32(INT32_MAX, -1), INT32_MAX);
    FWT_EQ(t, cm_sub32(0, INT32_MIN), INT32_MAX);
    FWT_EQ(t, cm_abs32(INT32_MIN), INT32_MAX);
    FWT_EQ(t, cm_abs32(-7), 7);
    FWT_EQ(t, cm_sat32(INT64_MAX), INT32_MAX);
    FWT_EQ(t, cm_sat32(INT64_MIN), INT32_MIN);
    FWT_EQ(t, cm_sat32(-5), -5);
    FWT_EQ(t, cm_clamp32(INT32_MIN, -3, 3), -3);
    FWT_EQ(t, cm_clamp32(INT32_MAX, -3, 3), 3);
    FWT_CHECK(t, cm_add64(INT64_MAX, 1) == INT64_MAX);
    FWT_CHECK(t, cm_add64(INT64_MIN, -1) == INT64_MIN);
    FWT_CHECK(t, cm_mul64(INT64_MAX, 2) == INT64_MAX);
    FWT_CHECK(t, cm_mul64(INT64_MIN, -1) == INT64_MAX);
    FWT_CHECK(t, cm_mul64(INT64_MIN, 2) == INT64_MIN);
    FWT_CHECK(t, cm_mul64(-3, INT64_MAX) == INT64_MIN);
    FWT_EQ(t, cm_mul64(INT32_MIN, INT32_MIN), (int64_t)1 << 62);
}

static void t_fixed_division(fwt_t *t)
{
    /* zero divisor guarded: the saturated sign of the numerator */
    FWT_CHECK(t, cm_div_round64(5, 0) == INT64_MAX);
    FWT_CHECK(t, cm_div_round64(-5, 0) == INT64_MIN);
    FWT_EQ(t, cm_div_round64(0, 0), 0);
    FWT_EQ(t, cm_div_round32(1, 0), INT32_MAX);
    FWT_EQ(t, cm_div_round32(-1, 0), INT32_MIN);
    /* the one overflowing quotient */
    FWT_CHECK(t, cm_div_round64(INT64_MIN, -1) == INT64_MAX);
    FWT_CHECK(t, cm_div_round64(INT64_MAX, -1) == -INT64_MAX);
    /* round half away from zero, all sign combinations */
    FWT_EQ(t, cm_div_round64(5, 2), 3);
    FWT_EQ(t, cm_div_round64(-5, 2), -3);
    FWT_EQ(t, cm_div_round64(5, -2), -3);
    FWT_EQ(t, cm_div_round64(-5, -2), 3);
    FWT_EQ(t, cm_div_round64(4, 3), 1);
    FWT_EQ(t, cm_div_round64(-4, 3), -1);
    FWT_EQ(t, cm_div_round64(2, 3), 1);
    FWT_EQ(t, cm_div_round64(-2, 3), -1);
    FWT_EQ(t, cm_div_round64(1, 3), 0);
    /* extreme operands round correctly without overflow */
    FWT_CHECK(t, cm_div_round64(INT64_MAX, INT64_MAX) == 1);
    FWT_CHECK(t, cm_div_round64(INT64_MIN, INT64_MAX) == -1);
    FWT_CHECK(t, cm_div_round64(INT64_MAX / 2 + 1, INT64_MAX) == 1);
    FWT_CHECK(t, cm_div_round64(INT64_MAX / 2, INT64_MAX) == 0);
    FWT_CHECK(t, cm_div_round64(INT64_MIN, 2) == INT64_MIN / 2);
    FWT_EQ(t, cm_div_round32(INT64_MAX, 1), INT32_MAX);
    FWT_EQ(t, cm_div_round32((int64_t)INT32_MIN * 4, 4), INT32_MIN);
    FWT_CHECK(t, cm_div_round64(INT64_MIN, 1) == INT64_MIN);
    FWT_CHECK(t, cm_div_round64(INT64_MIN, INT64_MIN) == 1);
    FWT_CHECK(t, cm_div_round64(INT64_MAX, INT64_MIN) == -1);
    /* truncation is C's division on every sign; its one overflow saturates */
    FWT_EQ(t, cm_div_trunc64(7, 2), 3);
    FWT_EQ(t, cm_div_trunc64(-7, 2), -3);
    FWT_EQ(t, cm_div_trunc64(7, -2), -3);
    FWT_EQ(t, cm_div_trunc64(-7, -2), 3);
    FWT_EQ(t, cm_div_trunc64(-1999999999, 1000000000), -1);
    FWT_CHECK(t, cm_div_trunc64(INT64_MIN, 1) == INT64_MIN);
    FWT_CHECK(t, cm_div_trunc64(INT64_MIN, -1) == INT64_MAX);
    FWT_CHECK(t, cm_div_trunc64(INT64_MIN, 3) == INT64_MIN / 3);
}

/* ---- parameters ------------------------------------------------------------ */
static void t_params_default(fwt_t *t)
{
    cm_params_t p;
    cm_params_default(&p);
    FWT_EQ(t, cm_params_check(&p), CM_OK);
    /* the paper's values, SI: 0.1 ft/s/lb, 0.005 ft/s/(lb s), 1, 2.5, 1.5 ft/s, 0.01 1/s */
    FWT_EQ(t, p.kt_nmps_per_n, 6852176);
    FWT_EQ(t, p.ki_pmps_per_ns, 342608800);
    FWT_EQ(t, p.int_limit_umps, 304800);
    FWT_EQ(t, p.rate_max_umps, 762000);
    FWT_EQ(t, p.speed_limit_umps, 457200);
    FWT_EQ(t, p.kv_uhz, 10000);
    /* the paper's operating point: 6 ft/s at 50 m -> 1600 ft, 70 lb */
    cm_goal_t g = cm_goal_lookup(&p.goal, 1829, 5000, 0);
    FWT_EQ(t, g.scope_mm, 487680);
    FWT_EQ(t, g.tension_cn, 31138);
    /* near the surface less: a taut shallow cable would run under the hull */
    g = cm_goal_lookup(&p.goal, 1829, 1000, 0);
    FWT_EQ(t, g.scope_mm, 487680);
    FWT_CHECK(t, g.tension_cn < 31138);
    g = cm_goal_lookup(&p.goal, 1829, 7777, 0);
    FWT_EQ(t, g.scope_mm, 487680);
    FWT_EQ(t, g.clamped, 0);
    cm_params_t sp;
    fwt_script_params(&sp);
    FWT_EQ(t, cm_params_check(&sp), CM_OK);
}

static void t_params_invalid(fwt_t *t)
{
    cm_params_t d, p;
    cm_params_default(&d);
    cm_ctrl_t c;
#define BAD(field, value, code)                                                                              \
    do {                                                                                                     \
        p = d;                                                                                               \
        p.field = value;                                                                                     \
        FWT_EQ(t, cm_init(&c, &p), code);                                                                    \
    } while (0)
    BAD(kt_nmps_per_n, 0, CM_E_KT);
    BAD(kt_nmps_per_n, 1000000001, CM_E_KT);
    BAD(ki_pmps_per_ns, -1, CM_E_KI);
    BAD(int_limit_umps, 762001, CM_E_INT_LIMIT);
    BAD(int_limit_umps, -1, CM_E_INT_LIMIT);
    BAD(rate_max_umps, 0, CM_E_RATE_MAX);
    BAD(rate_max_umps, 8388608, CM_E_RATE_MAX);
    BAD(kv_uhz, 0, CM_E_KV);
    BAD(speed_limit_umps, 0, CM_E_SPEED_LIMIT);
    BAD(render_cn, 0, CM_E_RENDER);
    BAD(render_cn, 16777216, CM_E_RENDER);
    BAD(render_hyst_cn, 200000, CM_E_RENDER_HYST);
    BAD(scope_min_mm, 800000, CM_E_SCOPE_MIN);
    BAD(scope_max_mm, 8388608, CM_E_SCOPE_MAX);
    BAD(scope_jump_max_mm, 77, CM_E_SCOPE_JUMP); /* 0.762 m/s * 0.1 s = 76.2 mm, +1 */
    BAD(stale_periods, 0, CM_E_STALE);
    BAD(clear_periods, 1001, CM_E_CLEAR);
    BAD(goal.n_speed, 0, CM_E_GOAL_DIMS);
    BAD(goal.n_speed, 9, CM_E_GOAL_DIMS);
    BAD(goal.n_lateral, 5, CM_E_GOAL_DIMS);
    BAD(goal.n_scope, 5, CM_E_GOAL_COUNT);
    BAD(goal.speed_mmps[1], 1219, CM_E_GOAL_SPEED); /* not strictly increasing */
    BAD(goal.speed_mmps[0], -40000, CM_E_GOAL_SPEED);
    BAD(goal.depth_cm[0], -1, CM_E_GOAL_DEPTH);
    BAD(goal.depth_cm[1], 1000, CM_E_GOAL_DEPTH);
    BAD(goal.scope_mm[3], 249999, CM_E_GOAL_SCOPE);
    BAD(goal.tension_cn[2], 0, CM_E_GOAL_TENSION);
    BAD(goal.tension_cn[2], 180000, CM_E_GOAL_TENSION); /* not below render release 1800 N */
#undef BAD
    p = d;
    p.goal.n_speed = 6;
    p.goal.n_depth = 7; /* 42 > 36 points */
    FWT_EQ(t, cm_init(&c, &p), CM_E_GOAL_DIMS);
    FWT_EQ(t, cm_init(&c, (const cm_params_t *)0), CM_E_NULL);
    FWT_EQ(t, cm_init((cm_ctrl_t *)0, &d), CM_E_NULL);
    /* a controller that failed init emits the safe output */
    cm_sensor_t s = {.seq = 7,
                     .tension_cn = 31138,
                     .tension_valid = 1,
                     .tension_fresh = 1,
                     .scope_mm = 487680,
                     .ship_speed_mmps = 1829,
                     .vehicle_depth_cm = 5000,
                     .lateral_offset_dm = 0};
    cm_operator_t op = {1, CM_MODE_AUTO, 0, 0, 0, 0, 0, 0};
    cm_command_t out;
    p = d;
    p.kt_nmps_per_n = 0;
    FWT_CHECK(t, cm_init(&c, &p) < 0);
    cm_step(&c, &s, &op, &out);
    FWT_EQ(t, out.seq, 7);
    FWT_EQ(t, out.payout_rate_cmd_umps, 0);
    FWT_EQ(t, out.vehicle_speed_cmd_umps, 1829000);
    FWT_EQ(t, out.mode, CM_MODE_OFF);
    FWT_CHECK(t, out.status & CM_ST_SAFE_HOLD);
    FWT_CHECK(t, cm_strerror(CM_E_GOAL_SCOPE)[0] != 0);
}

/* ---- goal table ------------------------------------------------------------ */
/* A 3 x 2 (x 2 lateral) table of v = 1000 + 2 s + 3 d (+ 5 l): bilinear
 * interpolation reproduces such a function exactly inside the grid. */
static void fill_linear(cm_goal_table_t *g, int lateral)
{
    const int32_t sp[3] = {1000, 2000, 4000}, dp[2] = {0, 10000}, la[2] = {-100, 100};
    g->n_speed = 3;
    g->n_depth = 2;
    g->n_lateral = (uint8_t)(lateral ? 2 : 1);
    for (int i = 0; i < 3; i++)
        g->speed_mmps[i] = sp[i];
    for (int j = 0; j < 2; j++)
        g->depth_cm[j] = dp[j];
    g->lateral_dm[0] = lateral ? la[0] : 0;
    g->lateral_dm[1] = la[1];
    unsigned n = 0;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 2; j++)
            for (int l = 0; l < g->n_lateral; l++) {
                int32_t lv = lateral ? 5 * la[l] : 0;
                g->scope_mm[n] = 300000 + 2 * sp[i] + 3 * dp[j] + lv;
                g->tension_cn[n] = 10000 + sp[i] + dp[j] / 2 + lv;
                n++;
            }
    g->n_scope = g->n_tension = (uint8_t)n;
}

static void t_goal_interpolation(fwt_t *t)
{
    cm_goal_table_t g = {0};
    fill_linear(&g, 0);
    FWT_EQ(t, cm_goal_check(&g, 0, 8388607, 16777215), CM_OK);
    /* corners */
    cm_goal_t r = cm_goal_lookup(&g, 1000, 0, 0);
    FWT_EQ(t, r.scope_mm, 302000);
    FWT_EQ(t, r.clamped, 0);
    r = cm_goal_lookup(&g, 4000, 10000, 0);
    FWT_EQ(t, r.scope_mm, 300000 + 8000 + 30000);
    FWT_EQ(t, r.tension_cn, 10000 + 4000 + 5000);
    /* an inner grid line and an edge */
    r = cm_goal_lookup(&g, 2000, 5000, 0);
    FWT_EQ(t, r.scope_mm, 300000 + 4000 + 15000);
    r = cm_goal_lookup(&g, 1500, 0, 0);
    FWT_EQ(t, r.scope_mm, 300000 + 3000);
    /* interior, second cell */
    r = cm_goal_lookup(&g, 3000, 2500, 0);
    FWT_EQ(t, r.scope_mm, 300000 + 6000 + 7500);
    FWT_EQ(t, r.tension_cn, 10000 + 3000 + 1250);
    /* an exact grid value carries zero fine digits */
    r = cm_goal_lookup(&g, 1001, 0, 0);
    FWT_EQ(t, r.scope_mm, 302002);
    FWT_EQ(t, r.scope_10um, 30200200);
    FWT_EQ(t, r.tension_100un, 1100100);
    /* outside: clamped at the edges and flagged */
    r = cm_goal_lookup(&g, -5000, -3, 0);
    FWT_EQ(t, r.scope_mm, 302000);
    FWT_EQ(t, r.clamped, 1);
    r = cm_goal_lookup(&g, 30000, 65535, 0);
    FWT_EQ(t, r.scope_mm, 338000);
    FWT_EQ(t, r.clamped, 1);
    r = cm_goal_lookup(&g, 3000, 20000, 0);
    FWT_EQ(t, r.scope_mm, 300000 + 6000 + 30000);
    FWT_EQ(t, r.clamped, 1);
    /* a non-bilinear table: the cell's own corners weigh in (centre = mean) */
    g.scope_mm[2] += 4000; /* (i=1, j=0) */
    r = cm_goal_lookup(&g, 1500, 5000, 0);
    FWT_EQ(t, r.scope_mm, 300000 + 3000 + 15000 + 1000);
}

static void t_goal_lateral_and_single(fwt_t *t)
{
    cm_goal_table_t g = {0};
    fill_linear(&g, 1);
    FWT_EQ(t, cm_goal_check(&g, 0, 8388607, 16777215), CM_OK);
    cm_goal_t r = cm_goal_lookup(&g, 3000, 2500, 0);
    FWT_EQ(t, r.scope_mm, 300000 + 6000 + 7500);
    r = cm_goal_lookup(&g, 3000, 2500, 50);
    FWT_EQ(t, r.scope_mm, 300000 + 6000 + 7500 + 250);
    r = cm_goal_lookup(&g, 3000, 2500, 32767);
    FWT_EQ(t, r.scope_mm, 300000 + 6000 + 7500 + 500);
    FWT_EQ(t, r.clamped, 1);
    /* thirds: the fine value keeps two digits, the output rounds */
    cm_goal_table_t th = {0};
    th.n_speed = 2;
    th.n_depth = th.n_lateral = 1;
    th.n_scope = th.n_tension = 2;
    th.speed_mmps[1] = 3;
    th.scope_mm[1] = 1;
    th.tension_cn[0] = 10;
    th.tension_cn[1] = 12;
    r = cm_goal_lookup(&th, 1, 0, 0);
    FWT_EQ(t, r.scope_10um, 33);
    FWT_EQ(t, r.scope_mm, 0);
    FWT_EQ(t, r.tension_100un, 1067);
    FWT_EQ(t, r.tension_cn, 11);
    r = cm_goal_lookup(&th, 2, 0, 0);
    FWT_EQ(t, r.scope_10um, 67);
    FWT_EQ(t, r.scope_mm, 1);
    /* one point per axis: constant */
    cm_goal_table_t one = {0};
    one.n_speed = one.n_depth = one.n_lateral = one.n_scope = one.n_tension = 1;
    one.scope_mm[0] = 400000;
    one.tension_cn[0] = 20000;
    FWT_EQ(t, cm_goal_check(&one, 0, 8388607, 16777215), CM_OK);
    r = cm_goal_lookup(&one, 0, 0, 0);
    FWT_EQ(t, r.scope_mm, 400000);
    FWT_EQ(t, r.clamped, 0);
    r = cm_goal_lookup(&one, 100, 0, 0);
    FWT_EQ(t, r.tension_cn, 20000);
    FWT_EQ(t, r.clamped, 1);
    /* checks */
    g.lateral_dm[1] = -100;
    FWT_EQ(t, cm_goal_check(&g, 0, 8388607, 16777215), CM_E_GOAL_LATERAL);
    fill_linear(&g, 1);
    FWT_EQ(t, cm_goal_check(&g, 0, 300000, 16777215), CM_E_GOAL_SCOPE);
    FWT_EQ(t, cm_goal_check(&g, 0, 8388607, 10000), CM_E_GOAL_TENSION);
}

/* ---- the law's pieces ------------------------------------------------------ */
static void t_law_limiters(fwt_t *t)
{
    cm_params_t p;
    cm_params_default(&p);
    uint8_t held = 9;
    FWT_EQ(t, cm_law_limit(762000, 762000, &held), 762000);
    FWT_EQ(t, held, 0);
    FWT_EQ(t, cm_law_limit(762001, 762000, &held), 762000);
    FWT_EQ(t, held, 1);
    FWT_EQ(t, cm_law_limit(INT32_MIN, 762000, &held), -762000);
    FWT_EQ(t, held, 1);
    /* P: 10 N (100000 x 1e-4 N) * 0.006852176 (m/s)/N = 68521.76 um/s */
    FWT_EQ(t, cm_law_pi_umps(&p, 0, 100000), 68522);
    FWT_EQ(t, cm_law_pi_umps(&p, 0, -100000), -68522);
    FWT_EQ(t, cm_law_p_e8(&p, 100000), 6852176);
    FWT_EQ(t, cm_law_p_e8(&p, 1), 69); /* 1e-4 N -> 6.852e-7 m/s */
    FWT_EQ(t, cm_law_p_e8(&p, -1), -69);
    FWT_EQ(t, cm_law_p_e8(&p, 73), 5002); /* 73e-4 N -> 5.00209e-5 m/s */
    /* P + I: I = 0.3048 m/s */
    FWT_EQ(t, cm_law_pi_umps(&p, 30480000, 100000), 373322);
    /* the whole tension range does not overflow: P saturates at the int32
     * range of its 1e-8 m/s LSB (21.47 m/s), far beyond any rate limit */
    FWT_EQ(t, cm_law_p_e8(&p, 1677721500), INT32_MAX);
    FWT_EQ(t, cm_law_pi_umps(&p, 30480000, 1677721500), 21779636);
    FWT_EQ(t, cm_law_pi_umps(&p, -30480000, -1677721500), -21779636);
    FWT_EQ(t, cm_law_pi_umps(&p, 0, INT32_MIN), -21474836);
    /* scope loop (goal in 1e-5 m): 10 m short at K_V 0.01 -> +0.1 m/s on top of the ship */
    uint8_t lim = 9, sat = 9;
    FWT_EQ(t, cm_law_vehicle_umps(&p, 1829, 49768000, 487680, &lim, &sat), 1829000 + 100000);
    FWT_EQ(t, lim, 0);
    FWT_EQ(t, sat, 0);
    /* 100 m short: limited to 1.5 ft/s */
    FWT_EQ(t, cm_law_vehicle_umps(&p, 1829, 48768050, 487680, &lim, &sat), 1829005); /* 0.5 mm: 5 um/s */
    FWT_EQ(t, cm_law_vehicle_umps(&p, 1829, 58768000, 487680, &lim, &sat), 1829000 + 457200);
    FWT_EQ(t, lim, 1);
    FWT_EQ(t, cm_law_vehicle_umps(&p, 1829, 0, 8388607, &lim, &sat), 1829000 - 457200);
    FWT_EQ(t, lim, 1);
    /* the output range saturates (and says so) */
    FWT_EQ(t, cm_law_vehicle_umps(&p, 32767, 48768000, 487680, &lim, &sat), 8388607);
    FWT_EQ(t, sat, 1);
    FWT_EQ(t, cm_law_vehicle_umps(&p, -32768, 0, 8388607, &lim, &sat), -8388608);
    FWT_EQ(t, sat, 1);
}

static void t_law_integrator(fwt_t *t)
{
    cm_params_t p;
    cm_params_default(&p);
    /* e = 10 N: each step adds ki e dt = 3.426088e-4 * 10 * 0.1 = 34260.88e-8 m/s;
     * the remainder makes k steps exactly trunc(34260.88 k) */
    int32_t i = 0, rem = 0;
    for (int k = 0; k < 100; k++)
        cm_law_integrate(&p, &i, &rem, 100000);
    FWT_EQ(t, i, 3426088);
    FWT_EQ(t, rem, 0);
    for (int k = 0; k < 3; k++)
        cm_law_integrate(&p, &i, &rem, 100000);
    FWT_EQ(t, i, 3426088 + 102782); /* 3 * 34260.88 = 102782.64 */
    FWT_EQ(t, rem, 640000000);
    /* windup: the largest error drives I to +L_s and it stays there */
    i = 0;
    rem = 0;
    for (int k = 0; k < 200; k++)
        cm_law_integrate(&p, &i, &rem, 1677721500);
    FWT_EQ(t, i, 30480000);
    FWT_EQ(t, rem, 0);
    /* recovery starts at once: no hidden windup beyond the limit */
    cm_law_integrate(&p, &i, &rem, -100000);
    FWT_EQ(t, i, 30480000 - 34260);
    FWT_EQ(t, rem, -880000000);
    i = 0;
    rem = 0;
    for (int k = 0; k < 200; k++)
        cm_law_integrate(&p, &i, &rem, -1677721500);
    FWT_EQ(t, i, -30480000);
    /* L_s = 0: a pure P controller */
    p.int_limit_umps = 0;
    i = 0;
    cm_law_integrate(&p, &i, &rem, 1677721500);
    FWT_EQ(t, i, 0);
    /* the extreme operands saturate instead of wrapping */
    p.int_limit_umps = 762000;
    p.ki_pmps_per_ns = 2000000000;
    i = 0;
    rem = 0;
    cm_law_integrate(&p, &i, &rem, INT32_MAX);
    FWT_EQ(t, i, 76200000);
    cm_law_integrate(&p, &i, &rem, INT32_MIN);
    FWT_EQ(t, i, -76200000); /* 2e9 * -2^31 * 1e-17 m/s = -42.9 m/s in one step: clamped */
}

/* ---- supervisor ------------------------------------------------------------ */
typedef fw_rig_t rig_t;

/* the paper's parameters, the operator silent (OFF) */
static void rig_init(fwt_t *t, rig_t *r)
{
    cm_params_default(&r->p);
    FWT_EQ(t, fw_rig_start(r, CM_MODE_OFF), CM_OK);
}

static void rig_step(rig_t *r)
{
    fw_rig_step(r);
}

static void rig_cmd(rig_t *r, uint8_t mode)
{
    r->op.op_seq++;
    r->op.mode_request = mode;
    r->op.fault_reset = 0;
}

static void t_sup_startup_and_auto(fwt_t *t)
{
    rig_t r;
    rig_init(t, &r);
    /* no operator yet: off, winch held, vehicle at ship speed */
    rig_step(&r);
    FWT_EQ(t, r.out.mode, CM_MODE_OFF);
    FWT_EQ(t, r.out.payout_rate_cmd_umps, 0);
    FWT_EQ(t, r.out.vehicle_speed_cmd_umps, 1829000);
    FWT_EQ(t, r.out.seq, 0);
    FWT_EQ(t, r.out.status, 0);
    FWT_EQ(t, r.out.scope_goal_mm, 487680);
    FWT_EQ(t, r.out.tension_goal_cn, 31138);
    rig_cmd(&r, CM_MODE_AUTO);
    r.s.tension_cn = 31138 + 1000; /* 10 N over the goal */
    rig_step(&r);
    /* bumpless: the first auto command equals the last one (0) */
    FWT_EQ(t, r.out.mode, CM_MODE_AUTO);
    FWT_EQ(t, r.out.payout_rate_cmd_umps, 0);
    FWT_EQ(t, r.out.status, 0);
    /* a step of the error of +10 N more: the P part, 68521.76 um/s, plus the
     * integral of the first period (10 N for 0.1 s: 342.6088 um/s, of which
     * 342.60 reach I and 0.0088 stay in the remainder) */
    r.s.tension_cn = 31138 + 2000;
    rig_step(&r);
    FWT_EQ(t, r.out.payout_rate_cmd_umps, 68864);
    /* sign: less tension than the goal reels in */
    r.s.tension_cn = 31138 - 1000;
    rig_step(&r);
    FWT_CHECK(t, r.out.payout_rate_cmd_umps < 0);
    /* the scope loop: 10 m of scope missing -> +0.1 m/s */
    r.op.op_seq++;
    r.op.override_scope = 1;
    r.op.scope_goal_mm = 487680 + 10000;
    rig_step(&r);
    FWT_EQ(t, r.out.vehicle_speed_cmd_umps, 1829000 + 100000);
    FWT_EQ(t, cm_status_count(&r.c, CM_STB_RATE_LIMIT), 0);
    FWT_EQ(t, cm_status_count(&r.c, 99), 0);
}

static void t_sup_rate_limit_and_freeze(fwt_t *t)
{
    rig_t r;
    rig_init(t, &r);
    rig_cmd(&r, CM_MODE_AUTO);
    rig_step(&r);
    r.s.tension_cn = 31138 + 20000; /* P = 1.37 m/s > 0.762 */
    rig_step(&r);
    FWT_EQ(t, r.out.payout_rate_cmd_umps, 762000);
    FWT_CHECK(t, r.out.status & CM_ST_RATE_LIMIT);
    FWT_CHECK(t, r.out.status & CM_ST_INT_FROZEN);
    int32_t i0 = r.c.integ;
    for (int k = 0; k < 50; k++)
        rig_step(&r);
    FWT_EQ(t, r.c.integ, i0); /* frozen while held */
    FWT_EQ(t, cm_status_count(&r.c, CM_STB_RATE_LIMIT), 51);
    r.s.tension_cn = 31138 - 20000;
    rig_step(&r);
    FWT_EQ(t, r.out.payout_rate_cmd_umps, -762000);
    r.s.tension_cn = 31138;
    rig_step(&r);
    FWT_EQ(t, r.out.status & (CM_ST_RATE_LIMIT | CM_ST_INT_FROZEN), 0);
}

static void t_sup_render(fwt_t *t)
{
    rig_t r;
    rig_init(t, &r);
    rig_cmd(&r, CM_MODE_AUTO);
    rig_step(&r);
    r.s.tension_cn = 199999; /* just under 2000 N: the law (rate limit) */
    rig_step(&r);
    FWT_EQ(t, r.out.status & CM_ST_RENDER, 0);
    r.s.tension_cn = 200000; /* at the threshold */
    rig_step(&r);
    FWT_CHECK(t, r.out.status & CM_ST_RENDER);
    FWT_EQ(t, r.out.payout_rate_cmd_umps, 762000);
    r.s.tension_cn = 180000; /* inside the hysteresis: still rendering */
    rig_step(&r);
    FWT_CHECK(t, r.out.status & CM_ST_RENDER);
    r.s.tension_cn = 179999;
    rig_step(&r);
    FWT_EQ(t, r.out.status & CM_ST_RENDER, 0);
    /* render overrides the law even when it wants to reel in, and the scope
     * maximum: the cable must not break */
    r.s.scope_mm = 800001;
    r.s.tension_cn = 250000;
    r.c.prev_scope_mm = 800001;
    rig_step(&r);
    FWT_EQ(t, r.out.payout_rate_cmd_umps, 762000);
    FWT_CHECK(t, r.out.status & CM_ST_SCOPE_MAX);
    FWT_CHECK(t, r.out.status & CM_ST_INT_FROZEN);
    FWT_EQ(t, cm_status_count(&r.c, CM_STB_RENDER), 3);
}

static void t_sup_scope_window(fwt_t *t)
{
    rig_t r;
    rig_init(t, &r);
    rig_cmd(&r, CM_MODE_AUTO);
    r.s.scope_mm = 249990;
    rig_step(&r);
    r.s.tension_cn = 31138 - 5000; /* wants reel-in */
    rig_step(&r);
    FWT_EQ(t, r.out.payout_rate_cmd_umps, 0);
    FWT_CHECK(t, r.out.status & CM_ST_SCOPE_MIN);
    FWT_CHECK(t, r.out.status & CM_ST_INT_FROZEN);
    r.s.tension_cn = 31138 + 5000; /* payout allowed below the minimum */
    rig_step(&r);
    FWT_CHECK(t, r.out.payout_rate_cmd_umps > 0);
    FWT_EQ(t, r.out.status & CM_ST_INT_FROZEN, 0);
    r.s.scope_mm = 250000; /* at the minimum: reel-in allowed again */
    r.s.tension_cn = 31138 - 5000;
    rig_step(&r);
    FWT_CHECK(t, r.out.payout_rate_cmd_umps < 0);
    FWT_EQ(t, r.out.status & CM_ST_SCOPE_MIN, 0);
    /* held at the minimum, the integrator may unwind: wind I to -L_s with
     * a long reel-in demand above the minimum, move below it, then let the
     * tension rise a little above the goal (the law still says reel in) */
    rig_init(t, &r);
    rig_cmd(&r, CM_MODE_AUTO);
    r.s.scope_mm = 250500;
    rig_step(&r);
    r.s.tension_cn = 31138 - 1000;
    for (int k = 0; k < 1000; k++)
        rig_step(&r);
    FWT_EQ(t, r.c.integ, -30480000);
    for (int k = 0; k < 60; k++) {
        r.s.scope_mm -= 10;
        rig_step(&r);
    }
    FWT_EQ(t, r.out.payout_rate_cmd_umps, 0);
    FWT_CHECK(t, r.out.status & CM_ST_INT_FROZEN); /* held, and integrating would push deeper */
    FWT_EQ(t, r.c.integ, -30480000);
    r.s.tension_cn = 31138 + 100; /* +1 N */
    rig_step(&r);
    FWT_EQ(t, r.out.payout_rate_cmd_umps, 0);
    FWT_CHECK(t, r.out.status & CM_ST_SCOPE_MIN);
    FWT_EQ(t, r.out.status & CM_ST_INT_FROZEN, 0); /* unwinding */
    FWT_EQ(t, r.c.integ, -30480000 + 3426);        /* 3.426e-4 * 1 N * 0.1 s */
    /* above the maximum: no payout, reel-in allowed */
    rig_init(t, &r);
    rig_cmd(&r, CM_MODE_AUTO);
    r.s.scope_mm = 800010;
    rig_step(&r);
    r.s.tension_cn = 31138 + 5000;
    rig_step(&r);
    FWT_EQ(t, r.out.payout_rate_cmd_umps, 0);
    FWT_CHECK(t, r.out.status & CM_ST_SCOPE_MAX);
    r.s.tension_cn = 31138 - 5000;
    rig_step(&r);
    FWT_CHECK(t, r.out.payout_rate_cmd_umps < 0);
    r.s.scope_mm = 800000; /* at the maximum: payout allowed again */
    r.s.tension_cn = 31138 + 5000;
    rig_step(&r);
    FWT_EQ(t, r.out.status & CM_ST_SCOPE_MAX, 0);
    FWT_CHECK(t, r.out.payout_rate_cmd_umps > 0);
}

static void t_sup_tension_faults(fwt_t *t)
{
    rig_t r;
    rig_init(t, &r);
    rig_cmd(&r, CM_MODE_AUTO);
    rig_step(&r);
    r.op.op_seq++;
    r.op.override_scope = 1;
    r.op.scope_goal_mm = 487680 + 20000; /* the scope loop would ask +0.2 m/s */
    r.s.tension_valid = 2;               /* only 1 means good */
    rig_step(&r);
    FWT_CHECK(t, r.out.status & CM_ST_TENSION_INVALID);
    FWT_CHECK(t, r.out.status & CM_ST_SAFE_HOLD);
    FWT_EQ(t, r.out.payout_rate_cmd_umps, 0);
    FWT_EQ(t, r.out.vehicle_speed_cmd_umps, 1829000);
    FWT_EQ(t, r.out.mode, CM_MODE_AUTO);
    /* clears after clear_periods (5) good samples, not before */
    r.s.tension_valid = 1;
    for (int k = 0; k < 4; k++) {
        rig_step(&r);
        FWT_CHECK(t, r.out.status & CM_ST_TENSION_INVALID);
    }
    rig_step(&r);
    FWT_EQ(t, r.out.status & (CM_ST_TENSION_INVALID | CM_ST_SAFE_HOLD), 0);
    FWT_EQ(t, r.out.payout_rate_cmd_umps, 0); /* bumpless back from the hold */
    FWT_EQ(t, r.out.vehicle_speed_cmd_umps, 1829000 + 200000);
    /* out of the sensor range counts as invalid */
    r.s.tension_cn = -1;
    rig_step(&r);
    FWT_CHECK(t, r.out.status & CM_ST_TENSION_INVALID);
    r.s.tension_cn = 16777216;
    rig_step(&r);
    FWT_CHECK(t, r.out.status & CM_ST_TENSION_INVALID);
    FWT_EQ(t, cm_status_count(&r.c, CM_STB_TENSION_INVALID), 7);
    /* stale: stale_periods (5) periods without a fresh sample */
    rig_init(t, &r);
    rig_cmd(&r, CM_MODE_AUTO);
    rig_step(&r);
    r.s.tension_fresh = 0;
    for (int k = 0; k < 4; k++) {
        rig_step(&r);
        FWT_EQ(t, r.out.status & CM_ST_TENSION_STALE, 0);
    }
    rig_step(&r);
    FWT_CHECK(t, r.out.status & CM_ST_TENSION_STALE);
    FWT_CHECK(t, r.out.status & CM_ST_SAFE_HOLD);
    r.s.tension_fresh = 1;
    rig_step(&r);
    FWT_EQ(t, r.out.status & (CM_ST_TENSION_STALE | CM_ST_SAFE_HOLD), 0);
    /* from reset the tension is stale until the first fresh sample */
    rig_init(t, &r);
    rig_cmd(&r, CM_MODE_AUTO);
    r.s.tension_fresh = 0;
    rig_step(&r);
    FWT_CHECK(t, r.out.status & CM_ST_TENSION_STALE);
    FWT_EQ(t, r.out.payout_rate_cmd_umps, 0);
}

static void t_sup_scope_fault(fwt_t *t)
{
    rig_t r;
    rig_init(t, &r);
    rig_cmd(&r, CM_MODE_AUTO);
    rig_step(&r);
    r.s.scope_mm += 150; /* the largest plausible step */
    rig_step(&r);
    FWT_EQ(t, r.out.status & CM_ST_SCOPE_IMPLAUSIBLE, 0);
    r.s.scope_mm += 151;
    rig_step(&r);
    FWT_CHECK(t, r.out.status & CM_ST_SCOPE_IMPLAUSIBLE);
    FWT_CHECK(t, r.out.status & CM_ST_SAFE_HOLD);
    FWT_EQ(t, r.out.payout_rate_cmd_umps, 0);
    /* latched: plausible samples alone do not clear it */
    for (int k = 0; k < 10; k++)
        rig_step(&r);
    FWT_CHECK(t, r.out.status & CM_ST_SCOPE_IMPLAUSIBLE);
    /* a reset acts once, on a new operator command */
    r.op.op_seq++;
    r.op.fault_reset = 1;
    rig_step(&r);
    FWT_EQ(t, r.out.status & (CM_ST_SCOPE_IMPLAUSIBLE | CM_ST_SAFE_HOLD), 0);
    r.s.scope_mm = -1;
    rig_step(&r);
    FWT_CHECK(t, r.out.status & CM_ST_SCOPE_IMPLAUSIBLE);
    r.s.scope_mm = 487680;
    rig_step(&r); /* the same command (fault_reset still 1) does not clear again */
    FWT_CHECK(t, r.out.status & CM_ST_SCOPE_IMPLAUSIBLE);
    r.op.op_seq++;
    rig_step(&r);
    FWT_EQ(t, r.out.status & CM_ST_SCOPE_IMPLAUSIBLE, 0);
}

static void t_sup_aux_and_goals(fwt_t *t)
{
    rig_t r;
    rig_init(t, &r);
    rig_cmd(&r, CM_MODE_AUTO);
    rig_step(&r);
    r.s.vehicle_depth_cm = -1;
    rig_step(&r);
    FWT_CHECK(t, r.out.status & CM_ST_AUX_INVALID);
    FWT_CHECK(t, r.out.status & CM_ST_SAFE_HOLD);
    FWT_EQ(t, r.out.scope_goal_mm, 487680); /* goals keep their last value */
    r.s.vehicle_depth_cm = 5000;
    r.s.ship_speed_mmps = 40000;
    rig_step(&r);
    FWT_CHECK(t, r.out.status & CM_ST_AUX_INVALID);
    FWT_EQ(t, r.out.vehicle_speed_cmd_umps, 1829000); /* the last good ship speed */
    r.s.ship_speed_mmps = 3000;                       /* beyond the table's 8 ft/s */
    rig_step(&r);
    FWT_EQ(t, r.out.status & (CM_ST_AUX_INVALID | CM_ST_SAFE_HOLD), 0); /* back in range */
    FWT_CHECK(t, r.out.status & CM_ST_GOAL_CLAMPED);
    FWT_EQ(t, r.out.scope_goal_mm, 487680); /* the 8 ft/s, 50 m entry */
    FWT_EQ(t, r.out.tension_goal_cn, 22331);
    /* 6.5 ft/s (1981 mm/s) between 6 and 7 ft/s at 50 m: 31138 + (27072 - 31138) 152/305 cN */
    r.s.ship_speed_mmps = 1981;
    rig_step(&r);
    FWT_EQ(t, r.out.status & CM_ST_GOAL_CLAMPED, 0);
    FWT_EQ(t, r.out.scope_goal_mm, 487680);
    FWT_CHECK(t, r.out.tension_goal_cn >= 29111 && r.out.tension_goal_cn <= 29112);
    /* overrides */
    r.s.ship_speed_mmps = 1829;
    r.op.op_seq++;
    r.op.override_scope = 1;
    r.op.scope_goal_mm = 670560; /* 2200 ft */
    rig_step(&r);
    FWT_EQ(t, r.out.scope_goal_mm, 670560);
    FWT_EQ(t, r.out.tension_goal_cn, 31138);
    FWT_CHECK(t, r.out.status & CM_ST_OVERRIDE);
    FWT_CHECK(t, r.out.status & CM_ST_SPEED_LIMIT);
    FWT_EQ(t, r.out.vehicle_speed_cmd_umps, 1829000 + 457200);
    r.op.op_seq++;
    r.op.override_tension = 1;
    r.op.tension_goal_cn = 40000;
    rig_step(&r);
    FWT_EQ(t, r.out.tension_goal_cn, 40000);
    /* a rejected command leaves the previous one in force */
    r.op.op_seq++;
    r.op.scope_goal_mm = 900000; /* above scope_max */
    rig_step(&r);
    FWT_CHECK(t, r.out.status & CM_ST_OP_REJECTED);
    FWT_EQ(t, r.out.scope_goal_mm, 670560);
    r.op.op_seq++;
    r.op.scope_goal_mm = 500000;
    r.op.tension_goal_cn = 180000; /* not below the render release */
    rig_step(&r);
    FWT_CHECK(t, r.out.status & CM_ST_OP_REJECTED);
    r.op.op_seq++;
    r.op.tension_goal_cn = 35000;
    rig_step(&r);
    FWT_EQ(t, r.out.status & CM_ST_OP_REJECTED, 0);
    FWT_EQ(t, r.out.scope_goal_mm, 500000);
    FWT_EQ(t, r.out.tension_goal_cn, 35000);
    r.op.op_seq++;
    r.op.mode_request = 4;
    rig_step(&r);
    FWT_CHECK(t, r.out.status & CM_ST_OP_REJECTED);
    FWT_EQ(t, r.out.mode, CM_MODE_AUTO);
}

static void t_sup_modes(fwt_t *t)
{
    rig_t r;
    rig_init(t, &r);
    rig_cmd(&r, CM_MODE_MANUAL);
    r.op.manual_payout_umps = 100000;
    r.s.tension_cn = 31138 + 1000;
    rig_step(&r);
    FWT_EQ(t, r.out.mode, CM_MODE_MANUAL);
    FWT_EQ(t, r.out.payout_rate_cmd_umps, 100000);
    /* manual is limited too */
    r.op.op_seq++;
    r.op.manual_payout_umps = -2000000;
    rig_step(&r);
    FWT_EQ(t, r.out.payout_rate_cmd_umps, -762000);
    FWT_CHECK(t, r.out.status & CM_ST_RATE_LIMIT);
    /* manual still runs on a faulted tension sensor (the operator's fallback) */
    r.op.op_seq++;
    r.op.manual_payout_umps = 100000;
    r.s.tension_valid = 0;
    rig_step(&r);
    FWT_EQ(t, r.out.payout_rate_cmd_umps, 100000);
    FWT_CHECK(t, r.out.status & CM_ST_TENSION_INVALID);
    FWT_EQ(t, r.out.status & CM_ST_SAFE_HOLD, 0);
    r.s.tension_valid = 1;
    for (int k = 0; k < 5; k++)
        rig_step(&r);
    /* bumpless into auto: the first auto command is the last manual one */
    rig_cmd(&r, CM_MODE_AUTO);
    rig_step(&r);
    FWT_EQ(t, r.out.mode, CM_MODE_AUTO);
    FWT_EQ(t, r.out.payout_rate_cmd_umps, 100000);
    rig_step(&r); /* then the integral of one period of the 10 N error */
    FWT_EQ(t, r.out.payout_rate_cmd_umps, 100000 + 343);
    /* e-stop: held, latched against other requests until a reset */
    rig_cmd(&r, CM_MODE_ESTOP);
    rig_step(&r);
    FWT_EQ(t, r.out.mode, CM_MODE_ESTOP);
    FWT_EQ(t, r.out.payout_rate_cmd_umps, 0);
    FWT_EQ(t, r.out.vehicle_speed_cmd_umps, 1829000);
    rig_cmd(&r, CM_MODE_AUTO);
    rig_step(&r);
    FWT_EQ(t, r.out.mode, CM_MODE_ESTOP);
    rig_cmd(&r, CM_MODE_AUTO);
    r.op.fault_reset = 1;
    rig_step(&r);
    FWT_EQ(t, r.out.mode, CM_MODE_AUTO);
    FWT_EQ(t, r.out.payout_rate_cmd_umps, 0); /* bumpless from the e-stop's 0 */
    /* off: held */
    rig_cmd(&r, CM_MODE_OFF);
    r.s.tension_cn = 31138 + 9000;
    rig_step(&r);
    FWT_EQ(t, r.out.mode, CM_MODE_OFF);
    FWT_EQ(t, r.out.payout_rate_cmd_umps, 0);
    FWT_EQ(t, r.out.status & CM_ST_SAFE_HOLD, 0);
    /* bumpless needs I within L_s: from manual 0.762 m/s with P = 0.62 m/s
     * the preload I = 0.142 m/s fits, the first auto output is 0.762 */
    rig_cmd(&r, CM_MODE_MANUAL);
    r.op.manual_payout_umps = 762000;
    rig_step(&r);
    rig_cmd(&r, CM_MODE_AUTO);
    rig_step(&r);
    FWT_EQ(t, r.out.payout_rate_cmd_umps, 762000);
    /* NULL operator and NULL output are tolerated */
    cm_step(&r.c, &r.s, (const cm_operator_t *)0, &r.out);
    FWT_EQ(t, r.out.mode, CM_MODE_AUTO);
    cm_step(&r.c, &r.s, &r.op, (cm_command_t *)0);
    cm_step(&r.c, (const cm_sensor_t *)0, &r.op, &r.out);
    FWT_CHECK(t, r.out.status & CM_ST_SAFE_HOLD);
}

/* A trusted over-tension pays out at full rate whatever holds the mode: a
 * payout-counter fault, a bad operating point, in auto and manual. */
static void t_sup_render_beats_faults(fwt_t *t)
{
    rig_t r;
    for (int manual = 0; manual < 2; manual++) {
        rig_init(t, &r);
        rig_cmd(&r, manual ? CM_MODE_MANUAL : CM_MODE_AUTO);
        r.op.manual_payout_umps = -100000; /* the operator reels in */
        rig_step(&r);
        /* the counter jumps: latched fault, the mode holds */
        r.s.scope_mm += 1000;
        rig_step(&r);
        FWT_CHECK(t, r.out.status & CM_ST_SCOPE_IMPLAUSIBLE);
        if (!manual) {
            FWT_CHECK(t, r.out.status & CM_ST_SAFE_HOLD);
            FWT_EQ(t, r.out.payout_rate_cmd_umps, 0);
        }
        r.s.tension_cn = 250000; /* 2500 N >= 2000 N */
        rig_step(&r);
        FWT_EQ(t, r.out.payout_rate_cmd_umps, 762000);
        FWT_CHECK(t, r.out.status & CM_ST_RENDER);
        FWT_EQ(t, r.out.status & CM_ST_SAFE_HOLD, 0);
        FWT_EQ(t, r.out.vehicle_speed_cmd_umps, 1829000); /* no scope loop */
        /* and with the depth out of range as well */
        r.s.vehicle_depth_cm = -1;
        rig_step(&r);
        FWT_EQ(t, r.out.payout_rate_cmd_umps, 762000);
        FWT_CHECK(t, r.out.status & CM_ST_RENDER);
        FWT_CHECK(t, r.out.status & CM_ST_AUX_INVALID);
        FWT_EQ(t, r.out.status & CM_ST_SAFE_HOLD, 0);
        FWT_EQ(t, r.out.vehicle_speed_cmd_umps, 1829000); /* last good ship speed */
        /* the render hysteresis still applies; below it the hold returns */
        r.s.tension_cn = 180000;
        rig_step(&r);
        FWT_EQ(t, r.out.payout_rate_cmd_umps, 762000);
        r.s.tension_cn = 179999;
        rig_step(&r);
        FWT_EQ(t, r.out.payout_rate_cmd_umps, 0);
        FWT_EQ(t, r.out.status & CM_ST_RENDER, 0);
        FWT_CHECK(t, r.out.status & CM_ST_SAFE_HOLD);
        FWT_EQ(t, cm_status_count(&r.c, CM_STB_RENDER), 3);
        /* an untrusted tension does not render: invalid ... */
        r.s.tension_cn = 250000;
        r.s.tension_valid = 0;
        rig_step(&r);
        FWT_EQ(t, r.out.status & CM_ST_RENDER, 0);
        FWT_EQ(t, r.out.payout_rate_cmd_umps, 0);
        /* ... or stale */
        rig_init(t, &r);
        rig_cmd(&r, manual ? CM_MODE_MANUAL : CM_MODE_AUTO);
        r.s.vehicle_depth_cm = -1;
        r.s.tension_cn = 250000;
        r.s.tension_fresh = 0;
        rig_step(&r);
        FWT_EQ(t, r.out.status & CM_ST_RENDER, 0);
        FWT_EQ(t, r.out.payout_rate_cmd_umps, 0);
        FWT_CHECK(t, r.out.status & CM_ST_SAFE_HOLD);
    }
    /* out of the render-held fault into auto again: bumpless from rate_max */
    rig_init(t, &r);
    rig_cmd(&r, CM_MODE_AUTO);
    r.s.vehicle_depth_cm = -1;
    r.s.tension_cn = 250000;
    rig_step(&r);
    FWT_EQ(t, r.out.payout_rate_cmd_umps, 762000);
    r.s.vehicle_depth_cm = 5000;
    r.s.tension_cn = 170000;
    rig_step(&r);
    FWT_EQ(t, r.out.payout_rate_cmd_umps, 762000); /* the law, saturated */
    FWT_EQ(t, r.out.status & CM_ST_SAFE_HOLD, 0);
}

/* A ship speed beyond the vehicle command's range is passed on clamped and
 * flagged, in every mode and in the safe outputs. */
static void t_sup_output_sat_ship(fwt_t *t)
{
    rig_t r;
    rig_init(t, &r);
    r.s.ship_speed_mmps = 9000;
    rig_step(&r); /* off */
    FWT_EQ(t, r.out.vehicle_speed_cmd_umps, 8388607);
    FWT_CHECK(t, r.out.status & CM_ST_OUTPUT_SAT);
    r.s.ship_speed_mmps = -32768;
    rig_step(&r);
    FWT_EQ(t, r.out.vehicle_speed_cmd_umps, -8388608);
    FWT_CHECK(t, r.out.status & CM_ST_OUTPUT_SAT);
    r.s.ship_speed_mmps = 8388; /* fits: no flag */
    rig_step(&r);
    FWT_EQ(t, r.out.vehicle_speed_cmd_umps, 8388000);
    FWT_EQ(t, r.out.status & CM_ST_OUTPUT_SAT, 0);
    rig_cmd(&r, CM_MODE_ESTOP);
    r.s.ship_speed_mmps = 32767;
    rig_step(&r);
    FWT_EQ(t, r.out.mode, CM_MODE_ESTOP);
    FWT_EQ(t, r.out.vehicle_speed_cmd_umps, 8388607);
    FWT_CHECK(t, r.out.status & CM_ST_OUTPUT_SAT);
    /* auto held by a stale tension: vehicle = ship speed, clamped, flagged */
    r.op.fault_reset = 1;
    r.op.op_seq++;
    r.op.mode_request = CM_MODE_AUTO;
    r.s.tension_fresh = 0;
    for (int k = 0; k < 5; k++)
        rig_step(&r);
    FWT_CHECK(t, r.out.status & CM_ST_SAFE_HOLD);
    FWT_EQ(t, r.out.vehicle_speed_cmd_umps, 8388607);
    FWT_CHECK(t, r.out.status & CM_ST_OUTPUT_SAT);
    /* the scope loop's sum */
    r.s.tension_fresh = 1;
    rig_step(&r);
    FWT_EQ(t, r.out.status & CM_ST_SAFE_HOLD, 0);
    FWT_EQ(t, r.out.vehicle_speed_cmd_umps, 8388607);
    FWT_CHECK(t, r.out.status & CM_ST_OUTPUT_SAT);
    /* no sample at all (safe output of cm_step) */
    cm_sensor_t s = r.s;
    cm_step((cm_ctrl_t *)0, &s, &r.op, &r.out);
    FWT_EQ(t, r.out.vehicle_speed_cmd_umps, 8388607);
    FWT_CHECK(t, r.out.status & CM_ST_OUTPUT_SAT);
    FWT_CHECK(t, r.out.status & CM_ST_SAFE_HOLD);
}

/* The integrator at +-L_s is flagged: by integration and by a bumpless
 * preload that needed more than L_s. */
static void t_sup_int_at_limit(fwt_t *t)
{
    rig_t r;
    rig_init(t, &r);
    rig_cmd(&r, CM_MODE_AUTO);
    r.s.tension_cn = 31138 - 3000; /* -30 N: P = -0.206 m/s, I runs down */
    rig_step(&r);
    FWT_EQ(t, r.out.status & CM_ST_INT_AT_LIMIT, 0);
    int k = 0;
    while (!(r.out.status & CM_ST_INT_AT_LIMIT) && k < 2000) {
        rig_step(&r);
        k++;
    }
    /* the preload put I at -P = +0.205 m/s; down to -L_s at K_I e =
     * 3.426e-4 * 30 = 0.01028 m/s^2 takes (0.205 + 0.3048) / 0.01028 = 49.6 s */
    FWT_CHECK(t, k >= 494 && k <= 498);
    FWT_EQ(t, r.c.integ, -30480000);
    /* the output of a period uses I before that period's integration */
    rig_step(&r);
    FWT_CHECK(t, r.out.status & CM_ST_INT_AT_LIMIT);
    int32_t e = (31138 - 3000) * 100 - r.c.tension_goal_100un;
    FWT_EQ(t, r.out.payout_rate_cmd_umps, cm_law_pi_umps(&r.p, -30480000, e));
    FWT_CHECK(t, r.out.payout_rate_cmd_umps < -509000 && r.out.payout_rate_cmd_umps > -511000);
    r.s.tension_cn = 31138 + 100; /* recovery: off the limit at once */
    rig_step(&r);
    FWT_EQ(t, r.out.status & CM_ST_INT_AT_LIMIT, 0);
    FWT_EQ(t, cm_status_count(&r.c, CM_STB_INT_AT_LIMIT), 2);

    /* bumpless preload beyond L_s: manual -0.762 m/s at the goal tension
     * needs I = -0.762 m/s; I is -L_s (flagged) and the excess -0.4572 m/s
     * fades out in CM_BUMP_PERIODS equal steps: no jump */
    rig_init(t, &r);
    /* tension at the goal's 0.01 N (e <= 0: I stays at -L_s) */
    rig_cmd(&r, CM_MODE_MANUAL);
    r.op.manual_payout_umps = -762000;
    rig_step(&r);
    FWT_EQ(t, r.out.payout_rate_cmd_umps, -762000);
    FWT_EQ(t, r.out.status & CM_ST_INT_AT_LIMIT, 0);
    rig_cmd(&r, CM_MODE_AUTO);
    rig_step(&r);
    FWT_EQ(t, r.out.payout_rate_cmd_umps, -762000);
    FWT_CHECK(t, r.out.status & CM_ST_INT_AT_LIMIT);
    int32_t prev = r.out.payout_rate_cmd_umps;
    for (int j = 1; j <= CM_BUMP_PERIODS; j++) {
        rig_step(&r);
        int32_t step = r.out.payout_rate_cmd_umps - prev;
        prev = r.out.payout_rate_cmd_umps;
        FWT_CHECK(t, step >= 45700 && step <= 45740); /* 0.4572 m/s / 10 (plus I's drift) */
        FWT_CHECK(t, r.out.status & CM_ST_INT_AT_LIMIT);
    }
    FWT_CHECK(t, r.out.payout_rate_cmd_umps >= -304800 - 10 && r.out.payout_rate_cmd_umps <= -304800 + 10);
    FWT_EQ(t, r.c.bump_e8, 0);
    rig_step(&r); /* the fade is over: the law alone */
    FWT_CHECK(t, r.out.payout_rate_cmd_umps - prev < 10 && prev - r.out.payout_rate_cmd_umps < 10);
    /* a preload that fits is not flagged */
    rig_cmd(&r, CM_MODE_MANUAL);
    r.op.manual_payout_umps = -300000;
    rig_step(&r);
    rig_cmd(&r, CM_MODE_AUTO);
    rig_step(&r);
    FWT_EQ(t, r.out.payout_rate_cmd_umps, -300000);
    FWT_EQ(t, r.out.status & CM_ST_INT_AT_LIMIT, 0);
}

/* Both tension flags are 0 or 1; 2..255 in either is a corrupt sample. */
static void t_sup_tension_flags(fwt_t *t)
{
    for (int which = 0; which < 2; which++) {
        for (unsigned v = 2; v < 256; v += 253) {
            rig_t r;
            rig_init(t, &r);
            rig_cmd(&r, CM_MODE_AUTO);
            rig_step(&r);
            FWT_EQ(t, r.out.status, 0);
            if (which)
                r.s.tension_fresh = (uint8_t)v;
            else
                r.s.tension_valid = (uint8_t)v;
            r.s.tension_cn = 250000; /* would render if it were trusted */
            rig_step(&r);
            FWT_CHECK(t, r.out.status & CM_ST_TENSION_INVALID);
            FWT_CHECK(t, r.out.status & CM_ST_SAFE_HOLD);
            FWT_EQ(t, r.out.status & CM_ST_RENDER, 0);
            FWT_EQ(t, r.out.payout_rate_cmd_umps, 0);
            FWT_EQ(t, r.c.tension_cn, 31138); /* the sample was not taken */
        }
    }
}

/* ---- the vector run ------------------------------------------------------- */
/* The turn mode (firmware/README.md "Turns"): the same arithmetic on every
 * target as on the host (shifts on magnitudes, no division): the bend's
 * threshold, the winch on the scope and the vehicle on the tension, the
 * term at its margin, and the bumpless way back with the term fading. */
static void t_sup_turn_mode(fwt_t *t)
{
    rig_t r;
    rig_init(t, &r);
    r.p.turn_margin_mmps = 700;
    FWT_EQ(t, cm_init(&r.c, &r.p), CM_OK);
    rig_cmd(&r, CM_MODE_AUTO);
    r.s.tension_cn = 30000;       /* 11.38 N slack */
    r.s.scope_mm = 487680 - 1000; /* 1 m short */
    r.s.vehicle_bend_cdeg = -99;  /* below the threshold: the paper's law */
    rig_step(&r);
    FWT_EQ(t, r.out.vehicle_speed_cmd_umps, 1829000 + 10000);
    r.s.vehicle_bend_cdeg = -100; /* the turn mode */
    rig_step(&r);
    FWT_EQ(t, r.out.payout_rate_cmd_umps, 50000);
    FWT_EQ(t, r.out.vehicle_speed_cmd_umps, 1829000 + 2778 + 14225);
    r.s.tension_cn = 28000; /* 31.38 N slack: the term to its margin */
    for (int k = 0; k < 100; k++)
        rig_step(&r);
    FWT_EQ(t, r.out.vehicle_speed_cmd_umps, 1829000 + 700000);
    FWT_CHECK(t, r.out.status & CM_ST_SPEED_LIMIT);
    r.s.tension_cn = 31138;
    rig_step(&r);
    int32_t last = r.out.payout_rate_cmd_umps;
    FWT_EQ(t, last, 50000);
    r.s.vehicle_bend_cdeg = 0; /* the bend is gone */
    rig_step(&r);
    FWT_EQ(t, r.out.payout_rate_cmd_umps, last);
    FWT_EQ(t, r.out.vehicle_speed_cmd_umps, 1829000 + 10000 + 700000);
    rig_step(&r);
    FWT_EQ(t, r.out.vehicle_speed_cmd_umps, 1829000 + 10000 + 699500);
}

static uint32_t crc32_add(uint32_t crc, uint32_t w)
{
    for (int b = 0; b < 4; b++) {
        crc ^= (w >> (8 * b)) & 0xffu;
        for (int i = 0; i < 8; i++)
            crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
    }
    return crc;
}

static void crc_visit(void *ctx, uint32_t k, const cm_sensor_t *s, const cm_operator_t *op,
                      const cm_command_t *out)
{
    (void)k;
    (void)s;
    (void)op;
    uint32_t crc = *(uint32_t *)ctx;
    crc = crc32_add(crc, out->seq);
    crc = crc32_add(crc, (uint32_t)out->payout_rate_cmd_umps);
    crc = crc32_add(crc, (uint32_t)out->vehicle_speed_cmd_umps);
    crc = crc32_add(crc, out->mode);
    crc = crc32_add(crc, out->status);
    crc = crc32_add(crc, (uint32_t)out->scope_goal_mm);
    crc = crc32_add(crc, (uint32_t)out->tension_goal_cn);
    *(uint32_t *)ctx = crc;
}

uint32_t fwt_vectors_crc(uint32_t *steps)
{
    cm_params_t p;
    fwt_script_params(&p);
    cm_ctrl_t c;
    uint32_t crc = 0xffffffffu;
    if (fwt_script_run(&p, &c, crc_visit, &crc) != CM_OK)
        return 0;
    for (unsigned b = 0; b < CM_STB_COUNT; b++)
        crc = crc32_add(crc, cm_status_count(&c, b));
    *steps = FWT_SCRIPT_STEPS;
    return ~crc;
}

const fwt_case_t fwt_cases[] = {
    {"fixed_edges", t_fixed_edges},
    {"fixed_division", t_fixed_division},
    {"params_default", t_params_default},
    {"params_invalid", t_params_invalid},
    {"goal_interpolation", t_goal_interpolation},
    {"goal_lateral_and_single", t_goal_lateral_and_single},
    {"law_limiters", t_law_limiters},
    {"law_integrator", t_law_integrator},
    {"sup_startup_and_auto", t_sup_startup_and_auto},
    {"sup_rate_limit_and_freeze", t_sup_rate_limit_and_freeze},
    {"sup_render", t_sup_render},
    {"sup_scope_window", t_sup_scope_window},
    {"sup_tension_faults", t_sup_tension_faults},
    {"sup_scope_fault", t_sup_scope_fault},
    {"sup_aux_and_goals", t_sup_aux_and_goals},
    {"sup_modes", t_sup_modes},
    {"sup_render_beats_faults", t_sup_render_beats_faults},
    {"sup_output_sat_ship", t_sup_output_sat_ship},
    {"sup_int_at_limit", t_sup_int_at_limit},
    {"sup_tension_flags", t_sup_tension_flags},
    {"sup_turn_mode", t_sup_turn_mode},
};
const unsigned fwt_n_cases = sizeof fwt_cases / sizeof fwt_cases[0];
