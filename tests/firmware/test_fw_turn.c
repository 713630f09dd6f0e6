/* The turn mode (firmware/README.md "Turns", [controller]
 * turn_speed_margin_mps): while the formation bends by 1 deg or more the
 * winch holds the scope (K_L (L_c - L)) and the vehicle the tension
 * (V + K_TV e + I, within [-|V|, +margin]). Its arithmetic worked out by
 * hand at the ordinary values and at the bounds of its inputs, the bend's
 * threshold and range, the bumpless way back to the paper's law with the
 * vehicle's term fading out, the holds, the key's range, and the mode off
 * (margin 0, or no bend) leaving every output of the paper's law as it
 * was. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "cablemgr/cablemgr.h"
#include "cablemgr/cm_law.h"
#include "cmhost/cm_config.h"
#include "portable/fw_rig.h"

typedef fw_rig_t rig_t;

/* At the table's goal (1829 mm/s, 50 m: 311.38 N, 487.68 m), AUTO. */
static void rig_init(rig_t *r, int margin_mmps)
{
    cm_params_default(&r->p);
    r->p.turn_margin_mmps = (uint16_t)margin_mmps;
    assert_int_equal(fw_rig_start(r, CM_MODE_AUTO), CM_OK);
}

static void rig_step(rig_t *r)
{
    fw_rig_step(r);
}

/* K_L = 0.05 /s: the error in 1e-5 m halved, rounded half away from zero,
 * then the winch's limit. */
static void winch_by_hand(void **state)
{
    (void)state;
    cm_params_t p;
    cm_params_default(&p);
    uint8_t held = 9;
    /* 10 m short: 0.5 m/s out */
    assert_int_equal(cm_law_turn_winch_umps(&p, 48768000, 477680, &held), 500000);
    assert_int_equal(held, 0);
    /* 1e-5 m long and short: +-0.5 LSB rounds away from zero */
    assert_int_equal(cm_law_turn_winch_umps(&p, 48768001, 487680, &held), 1);
    assert_int_equal(cm_law_turn_winch_umps(&p, 48767999, 487680, &held), -1);
    assert_int_equal(cm_law_turn_winch_umps(&p, 48768003, 487680, &held), 2);
    assert_int_equal(cm_law_turn_winch_umps(&p, 48767997, 487680, &held), -2);
    /* the extremes of both signals (2^23 - 1 mm): held at +-rate_max */
    int32_t top = CM_SIG_MAX(CM_SIG_SCOPE_MM);
    assert_int_equal(cm_law_turn_winch_umps(&p, top * 100, 0, &held), p.rate_max_umps);
    assert_int_equal(held, 1);
    assert_int_equal(cm_law_turn_winch_umps(&p, 0, top, &held), -p.rate_max_umps);
    assert_int_equal(held, 1);
}

/* K_TV e = e / 8 and K_TI e T = e T_ms / 4096 (1e-6 m/s, e in 1e-4 N), both
 * rounded half away from zero; I and the term within [-|V|, +margin]; e
 * held to +-2^24. */
static void term_by_hand(void **state)
{
    (void)state;
    cm_params_t p;
    cm_params_default(&p);
    p.turn_margin_mmps = 700;
    int32_t i = 0;
    uint8_t lim = 9;
    /* 10 N slack: I += 1e5 * 100 / 4096 = 2441.4 -> 2441; P = 12500 */
    assert_int_equal(cm_law_turn_term_umps(&p, 1829, 100000, &i, &lim), 2441 + 12500);
    assert_int_equal(i, 2441);
    assert_int_equal(lim, 0);
    /* 10 N over: I back to 0, P = -12500 */
    assert_int_equal(cm_law_turn_term_umps(&p, 1829, -100000, &i, &lim), -12500);
    assert_int_equal(i, 0);
    /* a few 1e-4 N: 7 / 8 rounds to 1, 3 / 8 to 0, 7 * 100 / 4096 to 0 */
    assert_int_equal(cm_law_turn_term_umps(&p, 1829, 7, &i, &lim), 1);
    assert_int_equal(cm_law_turn_term_umps(&p, 1829, -3, &i, &lim), 0);
    assert_int_equal(i, 0);
    /* the largest slack: e held to 2^24, I steps 409600, the term at +margin */
    assert_int_equal(cm_law_turn_term_umps(&p, 1829, INT32_MAX, &i, &lim), 700000);
    assert_int_equal(i, 409600);
    assert_int_equal(lim, 1);
    assert_int_equal(cm_law_turn_term_umps(&p, 1829, INT32_MAX, &i, &lim), 700000);
    assert_int_equal(i, 700000); /* I itself stops at the margin */
    /* the largest excess: I and the term at -|V|: the vehicle is never
     * commanded astern */
    for (int k = 0; k < 20; k++)
        cm_law_turn_term_umps(&p, 1829, INT32_MIN, &i, &lim);
    assert_int_equal(cm_law_turn_term_umps(&p, 1829, INT32_MIN, &i, &lim), -1829000);
    assert_int_equal(i, -1829000);
    assert_int_equal(lim, 1);
    /* a ship going astern: the bound is |V| as well; a ship at rest: 0 */
    assert_int_equal(cm_law_turn_term_umps(&p, -1829, INT32_MIN, &i, &lim), -1829000);
    assert_int_equal(cm_law_turn_term_umps(&p, 0, INT32_MIN, &i, &lim), 0);
    assert_int_equal(i, 0);
    /* the largest ship speed and margin: every sum well inside int32 */
    p.turn_margin_mmps = 8388;
    i = 0;
    assert_int_equal(cm_law_turn_term_umps(&p, CM_SIG_MAX(CM_SIG_SHIP_SPEED_MMPS), INT32_MAX, &i, &lim),
                     409600 + 2097152);
    i = 0;
    assert_int_equal(cm_law_turn_term_umps(&p, CM_SIG_MIN(CM_SIG_SHIP_SPEED_MMPS), INT32_MIN, &i, &lim),
                     -409600 - 2097152);
    assert_int_equal(lim, 0);
    i = 8388000;
    assert_int_equal(cm_law_turn_term_umps(&p, CM_SIG_MIN(CM_SIG_SHIP_SPEED_MMPS), INT32_MAX, &i, &lim),
                     8388000);
}

/* Through cm_step: below 1 deg of bend (or outside the signal's range) the
 * paper's law runs; from 1 deg either way the turn mode. */
static void bend_threshold_and_range(void **state)
{
    (void)state;
    const int32_t off[] = {0, 99, -99, 18001, -18001, INT32_MAX, INT32_MIN};
    const int32_t on[] = {100, -100, 9000, 18000, -18000};
    for (unsigned k = 0; k < sizeof off / sizeof off[0]; k++) {
        rig_t r;
        rig_init(&r, 700);
        r.s.tension_cn = 30000; /* 11.38 N slack */
        r.s.vehicle_bend_cdeg = off[k];
        rig_step(&r); /* entering AUTO: the law starts from the last command, 0 */
        rig_step(&r);
        /* the paper's law: it reels in, the vehicle at the ship's speed */
        assert_true(r.out.payout_rate_cmd_umps < 0);
        assert_int_equal(r.out.vehicle_speed_cmd_umps, 1829000);
        assert_int_equal(r.out.status_ext & CM_STX_TURN_MODE, 0);
    }
    for (unsigned k = 0; k < sizeof on / sizeof on[0]; k++) {
        rig_t r;
        rig_init(&r, 700);
        r.s.tension_cn = 30000;
        r.s.scope_mm = 487680 - 1000; /* 1 m short: 0.05 m/s out */
        r.s.vehicle_bend_cdeg = on[k];
        rig_step(&r);
        assert_int_equal(r.out.payout_rate_cmd_umps, 50000);
        /* e = 11.38 N = 113800: I = 113800 * 100 / 4096 = 2778.3, P = 14225 */
        assert_int_equal(r.out.vehicle_speed_cmd_umps, 1829000 + 2778 + 14225);
        assert_int_equal(r.out.mode, CM_MODE_AUTO);
        assert_true(r.out.status_ext & CM_STX_TURN_MODE);
        assert_int_equal(cm_status_ext_count(&r.c, CM_STXB_TURN_MODE), 1);
    }
}

/* Out of the bend: the paper's law re-enters without a step (its first
 * command is the turn's last), the vehicle's term fades at 500 um/s a
 * period on top of the scope loop, and the status shows the limits. */
static void way_back_is_bumpless(void **state)
{
    (void)state;
    rig_t r;
    rig_init(&r, 700);
    r.s.vehicle_bend_cdeg = 4500;
    r.s.tension_cn = 28000;        /* 31.38 N slack: the term rises to the margin */
    r.s.scope_mm = 487680 - 30000; /* 30 m short: 1.5 m/s asked, the winch's 0.762 */
    for (int k = 0; k < 100; k++)
        rig_step(&r);
    assert_int_equal(r.out.vehicle_speed_cmd_umps, 1829000 + 700000);
    assert_true(r.out.status & CM_ST_SPEED_LIMIT);
    assert_int_equal(r.out.payout_rate_cmd_umps, 762000);
    assert_true(r.out.status & CM_ST_RATE_LIMIT);
    /* 2 m short (a new rig: a 28 m step of the counter is implausible), the
     * term at the margin, then at the tension goal, still bent */
    rig_init(&r, 700);
    r.s.vehicle_bend_cdeg = 4500;
    r.s.tension_cn = 28000;
    r.s.scope_mm = 487680 - 2000;
    for (int k = 0; k < 100; k++)
        rig_step(&r);
    r.s.tension_cn = 31138;
    rig_step(&r);
    int32_t last = r.out.payout_rate_cmd_umps;
    assert_int_equal(last, 100000);
    int32_t term = r.out.vehicle_speed_cmd_umps - 1829000;
    assert_int_equal(term, 700000);
    assert_true(r.out.status_ext & CM_STX_TURN_MODE);
    /* the bend is gone: so is TURN_MODE, while the term still fades */
    r.s.vehicle_bend_cdeg = 0;
    rig_step(&r);
    assert_int_equal(r.out.payout_rate_cmd_umps, last);
    assert_int_equal(r.out.status_ext & CM_STX_TURN_MODE, 0);
    /* scope loop: 1829000 + K_V * 2 m = 1829000 + 20000, plus the term */
    assert_int_equal(r.out.vehicle_speed_cmd_umps, 1849000 + 700000);
    rig_step(&r);
    assert_int_equal(r.out.vehicle_speed_cmd_umps, 1849000 + 699500);
    for (int k = 0; k < 1398; k++)
        rig_step(&r);
    assert_int_equal(r.out.vehicle_speed_cmd_umps, 1849000 + 500);
    rig_step(&r);
    assert_int_equal(r.out.vehicle_speed_cmd_umps, 1849000);
    rig_step(&r);
    assert_int_equal(r.out.vehicle_speed_cmd_umps, 1849000);
    assert_int_equal(r.c.turn.i_umps, 0);
}

/* A hold mid-turn (the tension stale) gives the safe command and drops the
 * vehicle's term: no fade after it; the turn resumes from I = 0. */
static void hold_ends_the_term(void **state)
{
    (void)state;
    rig_t r;
    rig_init(&r, 700);
    r.s.vehicle_bend_cdeg = -4500;
    r.s.tension_cn = 30000;
    for (int k = 0; k < 50; k++)
        rig_step(&r);
    assert_true(r.out.vehicle_speed_cmd_umps > 1829000);
    r.s.tension_fresh = 0;
    for (int k = 0; k < 6; k++)
        rig_step(&r);
    assert_true(r.out.status & CM_ST_SAFE_HOLD);
    assert_int_equal(r.out.status_ext & CM_STX_TURN_MODE, 0); /* a hold is not the turn mode */
    assert_int_equal(r.out.vehicle_speed_cmd_umps, 1829000);
    assert_int_equal(r.out.payout_rate_cmd_umps, 0);
    assert_int_equal(r.c.turn.i_umps, 0);
    r.s.tension_fresh = 1;
    r.s.tension_cn = 31138;
    r.s.vehicle_bend_cdeg = 0;
    rig_step(&r);
    assert_int_equal(r.out.vehicle_speed_cmd_umps, 1829000);
}

/* Off: margin 0 with any bend, and margin > 0 with no bend, give every
 * output of the paper's law (with turn_ff_gain 0), tick by tick, through
 * random tensions and scopes. */
static void off_changes_nothing(void **state)
{
    (void)state;
    rig_t a, b, c;
    rig_init(&a, 0);
    rig_init(&b, 0);
    rig_init(&c, 700);
    uint32_t x = 2024u;
    for (int k = 0; k < 600; k++) {
        x = x * 1103515245u + 12345u;
        int32_t tension = 31138 + (int32_t)((x >> 8) % 8001u) - 4000;
        int32_t scope = 487680 + (int32_t)((x >> 4) % 201u) - 100;
        a.s.tension_cn = b.s.tension_cn = c.s.tension_cn = tension;
        a.s.scope_mm = b.s.scope_mm = c.s.scope_mm = scope;
        b.s.vehicle_bend_cdeg = (int32_t)(x >> 1); /* any value, in range or not */
        c.s.vehicle_bend_cdeg = (int32_t)((x >> 9) % 199u) - 99;
        rig_step(&a);
        rig_step(&b);
        rig_step(&c);
        assert_int_equal(a.out.payout_rate_cmd_umps, b.out.payout_rate_cmd_umps);
        assert_int_equal(a.out.vehicle_speed_cmd_umps, b.out.vehicle_speed_cmd_umps);
        assert_int_equal(a.out.status, b.out.status);
        assert_int_equal(a.out.payout_rate_cmd_umps, c.out.payout_rate_cmd_umps);
        assert_int_equal(a.out.vehicle_speed_cmd_umps, c.out.vehicle_speed_cmd_umps);
        assert_int_equal(a.out.status, c.out.status);
    }
}

/* The key: SI m/s to mm/s, 0..8.388 m/s; non-numbers, non-finite and
 * out-of-range values refused and the parameters left as they were; the
 * check refuses a struct beyond the range. */
static void key_range(void **state)
{
    (void)state;
    cm_params_t p;
    char err[200];
    cm_params_default(&p);
    assert_int_equal(cm_config_set(&p, "controller", "turn_speed_margin_mps", "0.7", err, sizeof err), 0);
    assert_int_equal(p.turn_margin_mmps, 700);
    assert_int_equal(cm_config_set(&p, "controller", "turn_speed_margin_mps", "8.388", err, sizeof err), 0);
    assert_int_equal(p.turn_margin_mmps, 8388);
    const char *bad[] = {"8.389", "-0.001", "nan", "inf", "-inf", "0.7 m/s", "", "1e400", "0.0004"};
    for (unsigned k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        p.turn_margin_mmps = 123;
        assert_int_not_equal(
            cm_config_set(&p, "controller", "turn_speed_margin_mps", bad[k], err, sizeof err), 0);
        assert_int_equal(p.turn_margin_mmps, 123);
        assert_non_null(strstr(err, "turn_speed_margin_mps"));
    }
    cm_params_default(&p);
    p.turn_margin_mmps = 8389;
    assert_int_equal(cm_params_check(&p), CM_E_TURN_MARGIN);
    p.turn_margin_mmps = 0;
    assert_int_equal(cm_params_check(&p), CM_OK);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(winch_by_hand),
        cmocka_unit_test(term_by_hand),
        cmocka_unit_test(bend_threshold_and_range),
        cmocka_unit_test(way_back_is_bumpless),
        cmocka_unit_test(hold_ends_the_term),
        cmocka_unit_test(off_changes_nothing),
        cmocka_unit_test(key_range),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
