/* The scripted input history (see fwt_script.h). */
#include "fwt_script.h"

void fwt_script_params(cm_params_t *p)
{
    cm_params_default(p);
    p->kv_uhz = 50000;
    p->scope_min_mm = 470000;
    p->scope_max_mm = 500000;
    cm_goal_table_t *g = &p->goal;
    /* its own 3 x 2 grid (ship speed 4, 6, 8 ft/s; depth 10, 100 m), not the default table's */
    const cm_goal_table_t grid = {.n_speed = 3,
                                  .n_depth = 2,
                                  .n_lateral = 1,
                                  .n_scope = 6,
                                  .n_tension = 6,
                                  .speed_mmps = {1219, 1829, 2438},
                                  .depth_cm = {1000, 10000},
                                  .lateral_dm = {0}};
    *g = grid;
    const int32_t scope_mm[6] = {480000, 483000, 487680, 490680, 495000, 498000};
    const int32_t tension_cn[6] = {22241, 23241, 31138, 32138, 40034, 41034};
    for (int i = 0; i < 6; i++) {
        g->scope_mm[i] = scope_mm[i];
        g->tension_cn[i] = tension_cn[i];
    }
}

void fwt_script_init(fwt_script_t *sc)
{
    cm_operator_t z = {0};
    sc->k = 0;
    sc->scope_mm = 487680;
    sc->op = z;
}

/* Deterministic noise in -50..50 (0.01 N): a hash of the period number. */
static int32_t noise(uint32_t k)
{
    uint32_t h = k * 2654435761u;
    h ^= h >> 15;
    h *= 2246822519u;
    h ^= h >> 13;
    return (int32_t)(h % 101u) - 50;
}

/* Triangle wave of period 400 periods, amplitude a. */
static int32_t tri(uint32_t k, int32_t a)
{
    int32_t ph = (int32_t)(k % 400u);
    int32_t x = ph < 200 ? ph - 100 : 300 - ph; /* -100..100 */
    return a * x / 100;
}

static void set_op(fwt_script_t *sc, uint8_t mode, uint8_t reset)
{
    sc->op.op_seq++;
    sc->op.mode_request = mode;
    sc->op.fault_reset = reset;
}

void fwt_script_next(fwt_script_t *sc, cm_sensor_t *s, cm_operator_t *op)
{
    uint32_t k = sc->k++;
    int32_t ship = 1829, depth = 5000, lateral = 0;
    int32_t rate_mmps = 0; /* payout counter drift */
    int32_t d = noise(k);  /* tension minus the operating point's T_c */
    int32_t tension = -1;  /* absolute override when >= 0 */
    uint8_t valid = 1, fresh = 1;

    /* operator commands */
    switch (k) {
    case 100:
        set_op(sc, CM_MODE_AUTO, 0);
        break;
    case 2900: /* acknowledges the payout-counter fault */
        set_op(sc, CM_MODE_AUTO, 1);
        break;
    case 3000:
        set_op(sc, CM_MODE_AUTO, 0);
        sc->op.override_scope = 1;
        sc->op.scope_goal_mm = 499000;
        break;
    case 3600:
        set_op(sc, CM_MODE_MANUAL, 0);
        sc->op.manual_payout_umps = 500000;
        break;
    case 3800: /* beyond the winch: limited */
        set_op(sc, CM_MODE_MANUAL, 0);
        sc->op.manual_payout_umps = 1000000;
        break;
    case 4000: /* back to auto, override dropped */
        set_op(sc, CM_MODE_AUTO, 0);
        sc->op.override_scope = 0;
        sc->op.manual_payout_umps = 0;
        break;
    case 5200:
        set_op(sc, CM_MODE_ESTOP, 0);
        break;
    case 5300: /* no reset: e-stop stays */
        set_op(sc, CM_MODE_AUTO, 0);
        break;
    case 5400:
        set_op(sc, CM_MODE_AUTO, 1);
        break;
    case 5450: /* an invalid mode is rejected, auto continues */
        set_op(sc, 9, 0);
        break;
    case 5460:
        set_op(sc, CM_MODE_AUTO, 0);
        break;
    default:
        break;
    }

    /* tension, payout counter, operating point */
    if (k >= 100 && k < 1000) {
        d += tri(k, 3000);
        rate_mmps = -100;
    } else if (k >= 1000 && k < 1500) {
        d += 15000; /* P = 1.03 m/s: rate limit */
    } else if (k >= 1500 && k < 2000) {
        d -= 6000; /* long reel-in demand: integrator reaches -L_s */
    } else if (k >= 2300 && k < 2350) {
        tension = 210000; /* above render */
    } else if (k >= 2350 && k < 2400) {
        tension = 190000; /* inside the hysteresis: render holds */
    } else if (k >= 2500 && k < 2503) {
        valid = 0;
    } else if (k == 2550) {
        tension = 16777216; /* beyond the sensor range */
    } else if (k == 2560) {
        fresh = 2; /* a corrupt flag */
    } else if (k >= 2600 && k < 2608) {
        fresh = 0;
    } else if (k >= 3000 && k < 3600) {
        d += tri(k, 1000);
        rate_mmps = 250;
    } else if (k >= 4000 && k < 4600) {
        d -= 3000;
        rate_mmps = -500;
    } else if (k >= 4600 && k < 5200) {
        d += 3000;
        rate_mmps = 800;
    } else if (k >= 5200 && k < 5600) {
        d += tri(k, 2000);
        rate_mmps = -500;
    } else if (k >= 5600) {
        /* ship speed sweep 0.8 .. 3.2 m/s beyond the table, depth 5 .. 125 m */
        int32_t j = (int32_t)(k - 5600);
        ship = j < 200 ? 1829 + 7 * j : 3229 - 6 * (j - 200);
        depth = 500 + 30 * j;
        if (k >= 5700 && k < 5703)
            depth = -1;
        lateral = (int32_t)(k % 7u) - 3;
        d += tri(k, 500);
    }
    if (k >= 2820 && k < 2830)
        tension = 210000; /* render while the counter fault holds auto */
    if (k >= 5250 && k < 5255)
        ship = 9000; /* beyond the vehicle command's +-8.388607 m/s */
    if (k == 2800)
        sc->scope_mm += 500; /* implausible jump */
    sc->scope_mm += rate_mmps / 10;

    /* the table's T_c at the operating point, approximately (the script
     * only needs to stay near it) */
    int32_t tc = 31138 + (ship - 1829) * 146 / 10;
    const cm_sensor_t zero = {0}; /* a field the script does not drive stays 0 */
    *s = zero;
    s->seq = k;
    s->tension_cn = tension >= 0 ? tension : tc + d;
    s->tension_valid = valid;
    s->tension_fresh = fresh;
    s->scope_mm = sc->scope_mm;
    s->ship_speed_mmps = ship;
    s->vehicle_depth_cm = depth;
    s->lateral_offset_dm = lateral;
    /* the sheave a little below the vehicle's tension, moving every period
     * (0.1 N), with the vehicle's flags; the drive at the script's rate */
    s->sheave_tension_dn = s->tension_cn / 10 - 150 + (int32_t)(k % 3u);
    s->sheave_tension_valid = valid;
    s->sheave_tension_fresh = fresh;
    s->drive_rate_umps = rate_mmps * 1000;
    s->drive_power_w = -(s->tension_cn / 100) * rate_mmps / 1000;
    *op = sc->op;
}

int fwt_script_run(const cm_params_t *p, cm_ctrl_t *c, fwt_visit_fn visit, void *ctx)
{
    int err = cm_init(c, p);
    if (err != CM_OK)
        return err;
    fwt_script_t sc;
    fwt_script_init(&sc);
    for (uint32_t k = 0; k < FWT_SCRIPT_STEPS; k++) {
        cm_sensor_t s;
        cm_operator_t op;
        cm_command_t out;
        fwt_script_next(&sc, &s, &op);
        cm_step(c, &s, &op, &out);
        visit(ctx, k, &s, &op, &out);
    }
    return CM_OK;
}
