/* The sheave's load cell, the drive's state and the tension mode
 * (firmware/README.md "At sea"): supervision like the tension's, the
 * set-point T_set = mean(T_sheave) - u / k worked out by hand, the fallback
 * to the paper's rate command with its status bit and no step in the drive's
 * command, the protections in rate mode, the drive's limits as the law's,
 * and the mode off leaving every paper output as it was. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "cablemgr/cablemgr.h"
#include "portable/fw_rig.h"

typedef fw_rig_t rig_t;

/* At the table's goal (1829 mm/s, 50 m: 311.38 N, 487.68 m), AUTO, the
 * sheave at 300.0 N, the drive at rest. */
static void rig_init(rig_t *r, int tension_mode)
{
    cm_params_default(&r->p);
    r->p.tension_mode = (uint16_t)tension_mode;
    assert_int_equal(fw_rig_start(r, CM_MODE_AUTO), CM_OK);
    r->s.sheave_tension_dn = 3000;
    r->s.sheave_tension_valid = 1;
    r->s.sheave_tension_fresh = 1;
}

static void rig_step(rig_t *r)
{
    fw_rig_step(r);
    /* a load cell at sea moves: +-0.1 N about the set value */
    r->s.sheave_tension_dn += (r->s.seq & 1u) ? 1 : -1;
}

static void sheave_invalid_stale_and_clear(void **state)
{
    rig_t r;
    (void)state;
    rig_init(&r, 0);
    rig_step(&r);
    assert_int_equal(r.out.status_ext & (CM_STX_SHEAVE_INVALID | CM_STX_SHEAVE_STALE), 0);
    /* out of its range, then flagged bad: invalid until clear_periods good */
    r.s.sheave_tension_dn = CM_SIG_MAX(CM_SIG_SHEAVE_TENSION_DN) + 1;
    rig_step(&r);
    assert_true(r.out.status_ext & CM_STX_SHEAVE_INVALID);
    r.s.sheave_tension_dn = 3000;
    r.s.sheave_tension_valid = 0;
    rig_step(&r);
    assert_true(r.out.status_ext & CM_STX_SHEAVE_INVALID);
    r.s.sheave_tension_valid = 1;
    for (unsigned k = 0; k + 1 < r.p.clear_periods; k++) {
        rig_step(&r);
        assert_true(r.out.status_ext & CM_STX_SHEAVE_INVALID);
    }
    rig_step(&r);
    assert_int_equal(r.out.status_ext & CM_STX_SHEAVE_INVALID, 0);
    /* no fresh sample for stale_periods: stale; the next good one clears it */
    r.s.sheave_tension_fresh = 0;
    for (unsigned k = 0; k + 1 < r.p.stale_periods; k++) {
        rig_step(&r);
        assert_int_equal(r.out.status_ext & CM_STX_SHEAVE_STALE, 0);
    }
    rig_step(&r);
    assert_true(r.out.status_ext & CM_STX_SHEAVE_STALE);
    r.s.sheave_tension_fresh = 1;
    rig_step(&r);
    assert_int_equal(r.out.status_ext & CM_STX_SHEAVE_STALE, 0);
    /* a corrupt flag (fresh = 2) is invalid, as for the tension */
    r.s.sheave_tension_fresh = 2;
    rig_step(&r);
    assert_true(r.out.status_ext & CM_STX_SHEAVE_INVALID);
    assert_true(cm_status_ext_count(&r.c, CM_STXB_SHEAVE_INVALID) >= 7);
    assert_int_equal(cm_status_ext_count(&r.c, 99), 0);
}

/* Stuck is judged in tension mode only: a steady tow in calm water may hold
 * one reading. */
static void sheave_stuck(void **state)
{
    rig_t r;
    (void)state;
    for (int mode = 0; mode <= 1; mode++) {
        rig_init(&r, mode);
        for (unsigned k = 0; k <= r.p.sheave_stuck_periods + 2u; k++) {
            cm_step(&r.c, &r.s, &r.op, &r.out); /* the same reading every period */
            r.s.seq++;
        }
        assert_int_equal(!!(r.out.status_ext & CM_STX_SHEAVE_STUCK), mode);
        r.s.sheave_tension_dn++; /* it moves: cleared */
        rig_step(&r);
        assert_int_equal(r.out.status_ext & CM_STX_SHEAVE_STUCK, 0);
    }
}

static void drive_out_of_range(void **state)
{
    rig_t r;
    (void)state;
    rig_init(&r, 1);
    rig_step(&r);
    r.s.drive_power_w = CM_SIG_MIN(CM_SIG_DRIVE_POWER_W) - 1;
    rig_step(&r);
    assert_true(r.out.status_ext & CM_STX_DRIVE_INVALID);
    assert_true(r.out.status_ext & CM_STX_FALLBACK);
    assert_int_equal(r.out.drive_tension_mode, 0);
    r.s.drive_power_w = 0;
    r.s.drive_rate_umps = CM_SIG_MAX(CM_SIG_DRIVE_RATE_UMPS) + 1;
    rig_step(&r);
    assert_true(r.out.status_ext & CM_STX_DRIVE_INVALID);
    r.s.drive_rate_umps = 0;
    rig_step(&r);
    assert_int_equal(r.out.status_ext & (CM_STX_DRIVE_INVALID | CM_STX_FALLBACK), 0);
    assert_int_equal(r.out.drive_tension_mode, 1);
}

/* The set-point by hand. The vehicle 10 N over its goal: P = K_T e =
 * 0.006852176 * 10 = 68521.76 um/s, I after the bumpless entry and one
 * period ~ 0: u = 68522 um/s (the law's own test pins it). The sheave's mean
 * starts at its first sample, 300.0 N. T_set = 3000 dN - u / k with
 * k = 0.03 (m/s)/N: 0.068522 / 0.03 = 2.2841 N = 22.841 dN -> 2977. */
static void set_point_by_hand(void **state)
{
    rig_t r;
    (void)state;
    rig_init(&r, 1);
    cm_step(&r.c, &r.s, &r.op, &r.out); /* bumpless entry: u = 0 */
    assert_int_equal(r.out.mode, CM_MODE_AUTO);
    assert_int_equal(r.out.payout_rate_cmd_umps, 0);
    assert_int_equal(r.out.drive_tension_mode, 1);
    assert_true(r.out.status_ext & CM_STX_TENSION_MODE);
    assert_int_equal(r.out.sheave_tension_cmd_dn, 3000);
    r.s.seq++;
    r.s.tension_cn = 31138 + 1000;
    cm_step(&r.c, &r.s, &r.op, &r.out);
    int32_t u = r.out.payout_rate_cmd_umps;
    assert_true(u > 68000 && u < 69000);
    int32_t want =
        3000 - (int32_t)((u * 10000LL + r.p.drive_gain_nmps_per_n / 2) / r.p.drive_gain_nmps_per_n);
    assert_int_equal(want, 2977);
    assert_int_equal(r.out.sheave_tension_cmd_dn, want);
    /* in steady state the drive pays out k (T_sheave - T_set) = u: the
     * cascade hands the law's rate through at low frequency */
    int64_t drive_umps = (int64_t)r.p.drive_gain_nmps_per_n * (3000 - r.out.sheave_tension_cmd_dn) / 10000;
    assert_true(drive_umps > u - 2000 && drive_umps < u + 2000);
}

/* The running mean follows the sheave with its time constant: after a step
 * of the sheave by +100 N, N = sheave_filter_periods periods later the mean
 * has moved 1 - 1/e of it (63 %, +-2 %), so the set-point has too. */
static void mean_time_constant(void **state)
{
    rig_t r;
    (void)state;
    rig_init(&r, 1);
    rig_step(&r);
    int32_t sp0 = r.out.sheave_tension_cmd_dn;
    r.s.sheave_tension_dn += 1000;
    for (unsigned k = 0; k < r.p.sheave_filter_periods; k++)
        rig_step(&r);
    int32_t moved = r.out.sheave_tension_cmd_dn - sp0;
    assert_true(moved > 610 && moved < 650);
}

/* A sheave fault in tension mode: rate mode, FALLBACK, and the rate command
 * starts at the drive's measured rate and moves by at most accel_max * T per
 * period, so the drive sees no step. The paper's law keeps running: its
 * integrator is the same as it would be without the tension mode. */
static void fallback_without_step(void **state)
{
    rig_t r;
    (void)state;
    rig_init(&r, 1);
    for (int k = 0; k < 20; k++)
        rig_step(&r);
    assert_int_equal(r.out.drive_tension_mode, 1);
    /* the drive pays out through a wave at 0.6 m/s; the law's own u is ~0 */
    r.s.drive_rate_umps = 600000;
    rig_step(&r);
    r.s.sheave_tension_valid = 0;
    int32_t dv = r.p.accel_max_umps2 / 10; /* one period */
    int32_t prev = r.s.drive_rate_umps;
    for (int k = 0; k < 40; k++) {
        rig_step(&r);
        assert_int_equal(r.out.drive_tension_mode, 0);
        assert_int_equal(r.out.sheave_tension_cmd_dn, 0);
        assert_true(r.out.status_ext & CM_STX_FALLBACK);
        assert_true(r.out.status_ext & CM_STX_SHEAVE_INVALID);
        int32_t step = r.out.payout_rate_cmd_umps - prev;
        assert_true(step <= dv && step >= -dv);
        prev = r.out.payout_rate_cmd_umps;
        r.s.drive_rate_umps = prev; /* the drive follows */
    }
    /* 0.6 m/s at 0.05 m/s per period: back at the law's command within 12 */
    assert_true(r.out.payout_rate_cmd_umps < 1000 && r.out.payout_rate_cmd_umps > -1000);
    assert_true(cm_status_ext_count(&r.c, CM_STXB_FALLBACK) >= 40);
    /* the sheave good again: back in tension mode after clear_periods */
    r.s.sheave_tension_valid = 1;
    for (unsigned k = 0; k < r.p.clear_periods; k++)
        rig_step(&r);
    assert_int_equal(r.out.drive_tension_mode, 1);
    assert_int_equal(r.out.status_ext & CM_STX_FALLBACK, 0);
}

/* Render, the scope window and e-stop put the drive in rate mode, where the
 * protections act on the rate command as in the paper's winch. */
static void protections_in_rate_mode(void **state)
{
    rig_t r;
    (void)state;
    rig_init(&r, 1);
    rig_step(&r);
    assert_int_equal(r.out.drive_tension_mode, 1);
    r.s.tension_cn = r.p.render_cn;
    rig_step(&r);
    assert_true(r.out.status & CM_ST_RENDER);
    assert_int_equal(r.out.drive_tension_mode, 0);
    assert_int_equal(r.out.status_ext & CM_STX_FALLBACK, 0); /* not a fault: a protection */
    for (int k = 0; k < 30; k++)
        rig_step(&r);
    assert_int_equal(r.out.payout_rate_cmd_umps, r.p.rate_max_umps); /* reached at accel_max */
    r.s.tension_cn = 31138;
    while (r.s.scope_mm <= r.p.scope_max_mm) { /* in plausible steps */
        r.s.scope_mm += 140;
        rig_step(&r);
    }
    rig_step(&r);
    assert_true(r.out.status & CM_ST_SCOPE_MAX);
    assert_int_equal(r.out.drive_tension_mode, 0);
    r.s.scope_mm = 487680;
    r.op.op_seq++;
    r.op.mode_request = CM_MODE_ESTOP;
    rig_step(&r);
    assert_int_equal(r.out.mode, CM_MODE_ESTOP);
    assert_int_equal(r.out.drive_tension_mode, 0);
    assert_int_equal(r.out.payout_rate_cmd_umps, 0); /* e-stop is not slewed */
}

/* One period in tension mode with the sheave at d (0.1 N) from the
 * set-point in force; returns the drive's rate command k (T_sheave - T_set)
 * in m/s, as the drive computes it. */
static double step_at(rig_t *r, int32_t d)
{
    int32_t t_set = r->out.sheave_tension_cmd_dn;
    assert_true(t_set > 0);
    r->s.sheave_tension_dn = t_set + d;
    cm_step(&r->c, &r->s, &r->op, &r->out);
    r->s.seq++;
    assert_true(r->out.status_ext & CM_STX_TENSION_MODE);
    return r->p.drive_gain_nmps_per_n * 1e-9 * d * 0.1;
}

/* DRIVE_SAT is set when, and only when, the drive's rate or power limit
 * clips its rate command k (T_sheave - T_set) (the drive's own rule,
 * cablesim/winch_fast.h: |command| > min(rate_max, P_max / T_sheave)), in
 * the command's direction: swept across both limits, with the measured rate
 * at the limit when the command is not clipped and below it when it is (a
 * lagging drive); the law's integrator frozen into the limit, free again
 * once it clears. */
static void drive_limit_freezes_the_law(void **state)
{
    rig_t r;
    (void)state;
    rig_init(&r, 1);
    r.p.rate_max_umps = 2000000; /* the fast winch's 2 m/s */
    r.p.drive_power_max_w = 500; /* below 2 m/s x 300 N: the power limit acts first here */
    r.p.scope_jump_max_mm = 300; /* above 2 m/s x 0.1 s, as cm_params_check wants */
    assert_int_equal(cm_init(&r.c, &r.p), CM_OK);
    rig_step(&r);
    rig_step(&r);
    unsigned sat = 0, free = 0;
    for (int32_t d = -1200; d <= 1200; d += 3) {
        r.s.drive_rate_umps = 0;
        double want = step_at(&r, d);
        double t = 0.1 * r.s.sheave_tension_dn;
        double lim = 2.0 < 500.0 / t ? 2.0 : 500.0 / t;
        /* within the command's 1 um/s rounding of the limit either answer is right */
        if (want > lim + 1e-6 || want < -lim - 1e-6) {
            assert_true(r.out.status_ext & CM_STX_DRIVE_SAT);
            sat++;
        } else if (want < lim - 1e-6 && want > -lim + 1e-6) {
            assert_int_equal(r.out.status_ext & CM_STX_DRIVE_SAT, 0);
            free++;
        }
    }
    assert_true(sat > 100 && free > 100);
    /* the rate limit alone: 3 kW, 2 m/s at 300 N is 600 W */
    r.p.drive_power_max_w = 3000;
    step_at(&r, 0);
    step_at(&r, 666); /* 1.998 m/s */
    assert_int_equal(r.out.status_ext & CM_STX_DRIVE_SAT, 0);
    step_at(&r, 667); /* 2.001 m/s */
    assert_true(r.out.status_ext & CM_STX_DRIVE_SAT);
    step_at(&r, -667);
    assert_true(r.out.status_ext & CM_STX_DRIVE_SAT);
    /* the measured rate is not the criterion: at the limit, the command free */
    r.s.drive_rate_umps = r.p.rate_max_umps;
    step_at(&r, 300);
    assert_int_equal(r.out.status_ext & CM_STX_DRIVE_SAT, 0);
    /* 30 N over at the vehicle: the law wants to pay out, and a paying-out
     * command clipped freezes its integrator */
    r.s.tension_cn = 31138 + 3000;
    step_at(&r, 0);
    step_at(&r, 700);
    assert_true(r.out.status_ext & CM_STX_DRIVE_SAT);
    assert_true(r.out.status & CM_ST_INT_FROZEN);
    int32_t i0 = r.c.integ;
    for (int k = 0; k < 20; k++)
        step_at(&r, 700);
    assert_int_equal(r.c.integ, i0);
    /* hauling in at the limit does not hold the law back from paying out */
    step_at(&r, -700);
    assert_true(r.out.status_ext & CM_STX_DRIVE_SAT);
    assert_true(r.c.integ > i0);
    /* free: it integrates again */
    i0 = r.c.integ;
    step_at(&r, 0);
    assert_int_equal(r.out.status_ext & CM_STX_DRIVE_SAT, 0);
    assert_true(r.c.integ > i0);
}

/* The mode off: every output but status_ext is the same whatever the sheave
 * and the drive report (the paper's cases cannot change), and the drive is
 * in rate mode. */
static void mode_off_changes_nothing(void **state)
{
    rig_t a, b;
    (void)state;
    rig_init(&a, 0);
    rig_init(&b, 0);
    uint32_t x = 12345u;
    for (int k = 0; k < 400; k++) {
        x = x * 1103515245u + 12345u;
        int32_t tension = 31138 + (int32_t)((x >> 8) % 4001u) - 2000;
        a.s.tension_cn = b.s.tension_cn = tension;
        b.s.sheave_tension_dn = (int32_t)((x >> 4) % 1100000u); /* now and then out of range */
        b.s.sheave_tension_valid = (uint8_t)((x >> 20) & 1u);
        b.s.sheave_tension_fresh = (uint8_t)((x >> 21) % 3u);
        b.s.drive_rate_umps = (int32_t)(x >> 7) - (1 << 24);
        b.s.drive_power_w = (int32_t)(x >> 6) - (1 << 25);
        rig_step(&a);
        rig_step(&b);
        assert_int_equal(a.out.payout_rate_cmd_umps, b.out.payout_rate_cmd_umps);
        assert_int_equal(a.out.vehicle_speed_cmd_umps, b.out.vehicle_speed_cmd_umps);
        assert_int_equal(a.out.status, b.out.status);
        assert_int_equal(a.out.mode, b.out.mode);
        assert_int_equal(b.out.drive_tension_mode, 0);
        assert_int_equal(b.out.sheave_tension_cmd_dn, 0);
        assert_int_equal(b.out.status_ext & (CM_STX_FALLBACK | CM_STX_TENSION_MODE | CM_STX_DRIVE_SAT), 0);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(sheave_invalid_stale_and_clear),
        cmocka_unit_test(sheave_stuck),
        cmocka_unit_test(drive_out_of_range),
        cmocka_unit_test(set_point_by_hand),
        cmocka_unit_test(mean_time_constant),
        cmocka_unit_test(fallback_without_step),
        cmocka_unit_test(protections_in_rate_mode),
        cmocka_unit_test(drive_limit_freezes_the_law),
        cmocka_unit_test(mode_off_changes_nothing),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
