/* The firmware core: parameters and goal table from the fuzzer's bytes
 * through cm_params_check (which runs cm_goal_check), then cm_init and up to
 * 256 cm_step periods of fuzzed sensor samples and operator commands.
 * Each parameter is the default, a raw int32, or a value folded into its
 * documented range (so most inputs get past the check and drive the law).
 * Oracles, every period: the payout command within +-rate_max_umps and the
 * vehicle speed within the scope limiter around the ship's speed (or exactly
 * the ship's speed when the mode's output is not in force), both inside the
 * cm_io.h range; the status word consistent with the outputs and inputs
 * (render pays out at full rate, the scope window blocks its direction, OFF
 * and e-stop hold the winch, a hold holds it, bad samples and aux values are
 * flagged, a bad mode request is rejected); the goals in force inside the
 * scope window and below the render release. Refused parameters: cm_init
 * returns the same error and cm_step gives the safe output. */
#include <string.h>

#include "cablemgr/cablemgr.h"
#include "fuzz_util.h"

/* Default, raw, or lo + (raw mod span). */
static int32_t pick(fuzz_in_t *in, int32_t def, int32_t lo, int32_t hi)
{
    uint8_t how = fuzz_u8(in) % 3;
    if (how == 0)
        return def;
    int32_t raw = fuzz_i32(in);
    if (how == 1 || hi < lo)
        return raw;
    uint64_t span = (uint64_t)((int64_t)hi - lo) + 1;
    return (int32_t)((int64_t)lo + (int64_t)((uint64_t)(uint32_t)raw % span));
}

static void fuzz_axis(fuzz_in_t *in, int32_t *ax, unsigned n, int32_t lo, int32_t hi, int raw)
{
    int64_t x = lo + (int64_t)(fuzz_u16(in) % 4096);
    for (unsigned i = 0; i < n; i++) {
        ax[i] = raw ? fuzz_i32(in) : (int32_t)(x > hi ? hi : x);
        x += 1 + fuzz_u16(in) % 8192;
    }
}

static void fuzz_params(fuzz_in_t *in, cm_params_t *p)
{
    cm_params_default(p);
    p->kt_nmps_per_n = pick(in, p->kt_nmps_per_n, 1, 1000000000);
    p->ki_pmps_per_ns = pick(in, p->ki_pmps_per_ns, 0, 2000000000);
    p->rate_max_umps = pick(in, p->rate_max_umps, 1, CM_PAYOUT_RATE_MAX_UMPS);
    int32_t rmax = p->rate_max_umps >= 0 ? p->rate_max_umps : 0;
    p->int_limit_umps = pick(in, p->int_limit_umps, 0, rmax);
    p->kv_uhz = pick(in, p->kv_uhz, 1, 1000000);
    p->speed_limit_umps = pick(in, p->speed_limit_umps, 1, CM_VEHICLE_SPEED_MAX_UMPS);
    p->render_cn = pick(in, p->render_cn, 1, CM_TENSION_MAX_CN);
    p->render_hyst_cn = pick(in, p->render_hyst_cn, 0, p->render_cn > 1 ? p->render_cn - 1 : 0);
    p->scope_max_mm = pick(in, p->scope_max_mm, 1, CM_SCOPE_MAX_MM);
    p->scope_min_mm = pick(in, p->scope_min_mm, 0, p->scope_max_mm > 1 ? p->scope_max_mm - 1 : 0);
    p->scope_jump_max_mm = pick(in, p->scope_jump_max_mm, 1, CM_SCOPE_MAX_MM);
    p->stale_periods = (uint16_t)pick(in, p->stale_periods, 1, 1000);
    p->clear_periods = (uint16_t)pick(in, p->clear_periods, 1, 1000);
    uint8_t table = fuzz_u8(in) % 3;
    if (table == 0)
        return;
    int raw = table == 1;
    cm_goal_table_t *g = &p->goal;
    g->n_speed = raw ? fuzz_u8(in) : (uint8_t)(1 + fuzz_u8(in) % CM_GOAL_MAX_AXIS);
    g->n_depth = raw ? fuzz_u8(in) : (uint8_t)(1 + fuzz_u8(in) % CM_GOAL_MAX_AXIS);
    g->n_lateral = raw ? fuzz_u8(in) : (uint8_t)(1 + fuzz_u8(in) % CM_GOAL_MAX_LATERAL);
    unsigned n = (unsigned)g->n_speed * g->n_depth * g->n_lateral;
    g->n_scope = g->n_tension = (uint8_t)(n <= CM_GOAL_MAX_POINTS ? n : CM_GOAL_MAX_POINTS);
    if (raw) {
        g->n_scope = fuzz_u8(in);
        g->n_tension = fuzz_u8(in);
    }
    fuzz_axis(in, g->speed_mmps, g->n_speed < CM_GOAL_MAX_AXIS ? g->n_speed : CM_GOAL_MAX_AXIS,
              CM_SHIP_SPEED_MIN_MMPS, CM_SHIP_SPEED_MAX_MMPS, raw);
    fuzz_axis(in, g->depth_cm, g->n_depth < CM_GOAL_MAX_AXIS ? g->n_depth : CM_GOAL_MAX_AXIS, 0,
              CM_DEPTH_MAX_CM, raw);
    fuzz_axis(in, g->lateral_dm, g->n_lateral < CM_GOAL_MAX_LATERAL ? g->n_lateral : CM_GOAL_MAX_LATERAL,
              CM_LATERAL_MIN_DM, CM_LATERAL_MAX_DM, raw);
    int64_t tmax64 = (int64_t)p->render_cn - p->render_hyst_cn - 1;
    int32_t tmax = tmax64 > CM_TENSION_MAX_CN ? CM_TENSION_MAX_CN : (tmax64 < 1 ? 1 : (int32_t)tmax64);
    for (unsigned i = 0; i < CM_GOAL_MAX_POINTS && i < n; i++) {
        g->scope_mm[i] = pick(in, g->scope_mm[i % 6], p->scope_min_mm, p->scope_max_mm);
        g->tension_cn[i] = pick(in, g->tension_cn[i % 6], 1, tmax);
    }
}

static int32_t add_sat(int32_t a, int32_t d)
{
    int64_t x = (int64_t)a + d;
    return x > INT32_MAX ? INT32_MAX : (x < INT32_MIN ? INT32_MIN : (int32_t)x);
}

static int32_t clamp_vehicle_speed(int64_t v)
{
    return v < CM_VEHICLE_SPEED_MIN_UMPS
               ? CM_VEHICLE_SPEED_MIN_UMPS
               : (v > CM_VEHICLE_SPEED_MAX_UMPS ? CM_VEHICLE_SPEED_MAX_UMPS : (int32_t)v);
}

static void check_refused(const cm_params_t *p, int err)
{
    cm_ctrl_t c;
    FUZZ_CHECK(cm_init(&c, p) == err, "cm_init and cm_params_check disagree");
    cm_sensor_t s = {
        .seq = 7, .tension_cn = 1000, .tension_valid = 1, .tension_fresh = 1, .ship_speed_mmps = 1000};
    cm_operator_t op = {.op_seq = 1, .mode_request = CM_MODE_AUTO};
    cm_command_t out;
    cm_step(&c, &s, &op, &out);
    FUZZ_CHECK(out.payout_rate_cmd_umps == 0 && (out.status & CM_ST_SAFE_HOLD) && out.mode == CM_MODE_OFF &&
                   out.vehicle_speed_cmd_umps == 1000000 && out.seq == 7,
               "refused parameters: not the safe output");
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_in_t in = {data, size};
    cm_params_t p;
    fuzz_params(&in, &p);
    int err = cm_params_check(&p);
    if (err != CM_OK) {
        FUZZ_CHECK(err < 0, "cm_params_check %d", err);
        check_refused(&p, err);
        return 0;
    }
    cm_ctrl_t c;
    FUZZ_CHECK(cm_init(&c, &p) == CM_OK, "cm_init refused checked parameters");
    cm_sensor_t s = {.tension_cn = p.goal.tension_cn[0],
                     .tension_valid = 1,
                     .tension_fresh = 1,
                     .scope_mm = p.goal.scope_mm[0],
                     .ship_speed_mmps = p.goal.speed_mmps[0],
                     .vehicle_depth_cm = p.goal.depth_cm[0],
                     .lateral_offset_dm = p.goal.lateral_dm[0]};
    cm_operator_t op = {0};
    int32_t ship_mmps = 0; /* the last in-range ship speed, as the core keeps it */
    uint8_t prev_mode = CM_MODE_OFF;
    uint32_t last_op_seq = 0;
    for (uint32_t k = 0; k < 256 && fuzz_left(&in) > 0; k++) {
        uint8_t m = fuzz_u8(&in);
        s.seq = k;
        s.tension_cn = (m & 1) ? fuzz_i32(&in) : add_sat(s.tension_cn, (int16_t)fuzz_u16(&in) * 16);
        s.scope_mm = (m & 2) ? fuzz_i32(&in) : add_sat(s.scope_mm, (int8_t)fuzz_u8(&in));
        s.ship_speed_mmps = (m & 4) ? fuzz_i32(&in) : add_sat(s.ship_speed_mmps, (int8_t)fuzz_u8(&in));
        if (m & 8) {
            s.vehicle_depth_cm = fuzz_i32(&in);
            s.lateral_offset_dm = fuzz_i32(&in);
        }
        uint8_t flags = fuzz_u8(&in);
        s.tension_valid = (m & 32) ? fuzz_u8(&in) : (flags & 1);
        s.tension_fresh = (m & 32) ? fuzz_u8(&in) : ((flags >> 1) & 1);
        if (m & 16) {
            op.op_seq = (flags & 4) ? fuzz_u32(&in) : op.op_seq + 1;
            op.mode_request = (flags & 8) ? fuzz_u8(&in) : fuzz_u8(&in) % 4;
            uint8_t b = fuzz_u8(&in);
            op.override_scope = (b & 0x80) ? (b & 3) : (b & 1);
            op.override_tension = (b & 0x80) ? ((b >> 2) & 3) : ((b >> 1) & 1);
            op.fault_reset = (b & 0x80) ? ((b >> 4) & 3) : ((b >> 2) & 1);
            op.scope_goal_mm = fuzz_i32(&in);
            op.tension_goal_cn = fuzz_i32(&in);
            op.manual_payout_umps = (flags & 16) ? fuzz_i32(&in) : (int16_t)fuzz_u16(&in) * 64;
        }
        int pass_op = !(m & 64);
        cm_command_t out;
        cm_step(&c, &s, pass_op ? &op : NULL, &out);
        int seen_op = pass_op && op.op_seq != last_op_seq;
        if (pass_op)
            last_op_seq = op.op_seq;

        int aux_ok = s.ship_speed_mmps >= CM_SHIP_SPEED_MIN_MMPS &&
                     s.ship_speed_mmps <= CM_SHIP_SPEED_MAX_MMPS && s.vehicle_depth_cm >= 0 &&
                     s.vehicle_depth_cm <= CM_DEPTH_MAX_CM && s.lateral_offset_dm >= CM_LATERAL_MIN_DM &&
                     s.lateral_offset_dm <= CM_LATERAL_MAX_DM;
        if (aux_ok)
            ship_mmps = s.ship_speed_mmps;
        uint16_t st = out.status;
        int32_t u = out.payout_rate_cmd_umps, v = out.vehicle_speed_cmd_umps;
        int64_t ship_umps = (int64_t)ship_mmps * 1000;

        FUZZ_CHECK(out.seq == s.seq, "seq %u for sample %u", out.seq, s.seq);
        FUZZ_CHECK(out.mode <= CM_MODE_ESTOP, "mode %u", out.mode);
        FUZZ_CHECK(u >= -p.rate_max_umps && u <= p.rate_max_umps, "payout %d beyond rate_max %d", u,
                   p.rate_max_umps);
        FUZZ_CHECK(v >= CM_VEHICLE_SPEED_MIN_UMPS && v <= CM_VEHICLE_SPEED_MAX_UMPS, "vehicle %d", v);
        int held = out.mode == CM_MODE_OFF || out.mode == CM_MODE_ESTOP || (st & CM_ST_SAFE_HOLD);
        if (held && !(st & CM_ST_RENDER)) {
            FUZZ_CHECK(u == 0, "payout %d in mode %u status 0x%04x", u, out.mode, st);
            FUZZ_CHECK(v == clamp_vehicle_speed(ship_umps), "vehicle %d, ship %lld um/s, held", v,
                       (long long)ship_umps);
            FUZZ_CHECK(((st & CM_ST_OUTPUT_SAT) != 0) == (v != ship_umps), "OUTPUT_SAT 0x%04x, held", st);
        } else if (!(st & CM_ST_OUTPUT_SAT)) {
            int64_t corr = (int64_t)v - ship_umps;
            FUZZ_CHECK(corr >= -p.speed_limit_umps && corr <= p.speed_limit_umps,
                       "vehicle %d is %lld from the ship's speed, limiter %d", v, (long long)corr,
                       p.speed_limit_umps);
            if (st & CM_ST_SPEED_LIMIT)
                FUZZ_CHECK(corr == p.speed_limit_umps || corr == -p.speed_limit_umps ||
                               (st & CM_ST_SAFE_HOLD),
                           "SPEED_LIMIT with correction %lld", (long long)corr);
        }
        if (out.mode == CM_MODE_OFF || out.mode == CM_MODE_ESTOP)
            FUZZ_CHECK(!(st & (CM_ST_RENDER | CM_ST_INT_AT_LIMIT | CM_ST_RATE_LIMIT)) && u == 0,
                       "mode %u status 0x%04x payout %d", out.mode, st, u);
        if (st & CM_ST_RENDER)
            FUZZ_CHECK(u == p.rate_max_umps, "render with payout %d", u);
        if ((st & CM_ST_SCOPE_MAX) && !(st & CM_ST_RENDER))
            FUZZ_CHECK(u <= 0, "payout %d above scope_max", u);
        if (st & CM_ST_SCOPE_MIN)
            FUZZ_CHECK(u >= 0, "reel-in %d below scope_min", u);
        if ((st & CM_ST_RATE_LIMIT) && !(st & (CM_ST_SCOPE_MIN | CM_ST_SCOPE_MAX | CM_ST_RENDER)))
            FUZZ_CHECK(u == p.rate_max_umps || u == -p.rate_max_umps, "RATE_LIMIT with payout %d", u);
        if (st & CM_ST_INT_AT_LIMIT)
            FUZZ_CHECK(out.mode == CM_MODE_AUTO, "INT_AT_LIMIT in mode %u", out.mode);
        FUZZ_CHECK(((st & CM_ST_AUX_INVALID) != 0) == !aux_ok, "AUX_INVALID 0x%04x", st);
        if (s.tension_fresh && (s.tension_valid != 1 || s.tension_fresh != 1 || s.tension_cn < 0 ||
                                s.tension_cn > CM_TENSION_MAX_CN))
            FUZZ_CHECK(st & CM_ST_TENSION_INVALID, "a bad tension sample not flagged");
        if (seen_op && op.mode_request > CM_MODE_ESTOP)
            FUZZ_CHECK(st & CM_ST_OP_REJECTED, "mode request %u not rejected", op.mode_request);
        if (prev_mode == CM_MODE_ESTOP && !seen_op)
            FUZZ_CHECK(out.mode == CM_MODE_ESTOP, "e-stop left without a command");
        FUZZ_CHECK(out.scope_goal_mm >= p.scope_min_mm && out.scope_goal_mm <= p.scope_max_mm,
                   "scope goal %d outside %d..%d", out.scope_goal_mm, p.scope_min_mm, p.scope_max_mm);
        FUZZ_CHECK(out.tension_goal_cn >= 1 && out.tension_goal_cn < p.render_cn - p.render_hyst_cn,
                   "tension goal %d, render release %d", out.tension_goal_cn, p.render_cn - p.render_hyst_cn);
        prev_mode = out.mode;
    }
    return 0;
}
