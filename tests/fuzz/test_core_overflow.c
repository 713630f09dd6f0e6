/* Integer overflow in the firmware core and the CAN codec's bit helpers:
 * each case is the reproducer of a finding (issue 11, the core audit, the
 * fuzz campaign), run plain and under ASan/UBSan. Before its fix each failed
 * the sanitized build (a signed overflow or an invalid shift aborts it), and
 * where the wrapped value changed the behaviour, the plain build too. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "cablemgr/cablemgr.h"
#include "cablemgr/cm_can.h"
#include "cmhost/cm_config.h"

#include "../common/test_io.h"

/* The default goal at 6 ft/s, any depth in the table: 70 lbf. */
#define GOAL_CN 31138
#define RATE_MAX_UMPS 762000

static void set_key(cm_params_t *p, const char *key, const char *value)
{
    char err[256];
    int r = cm_config_set(p, "controller", key, value, err, sizeof err);
    if (r != 0)
        fail_msg("%s = %s: %s", key, value, err);
}

static cm_sensor_t sample(uint32_t seq, int32_t tension_cn)
{
    cm_sensor_t s = test_sensor_sample(seq, tension_cn);
    s.vehicle_depth_cm = 5000;
    return s;
}

static cm_operator_t command(uint32_t op_seq, uint8_t mode, int32_t manual_umps)
{
    cm_operator_t op;
    memset(&op, 0, sizeof op);
    op.op_seq = op_seq;
    op.mode_request = mode;
    op.manual_payout_umps = manual_umps;
    return op;
}

/* Manual at full reel-in, then AUTO with the tension 3.08 kN above its goal:
 * P = K_T e = 21.1 m/s, and the preload wants I = -0.762 - 21.1 m/s, below
 * what an int32 in 1e-8 m/s holds; with L_s = 0 all of it is the bump. It
 * saturated to INT32_MIN (the first AUTO command lost 0.39 m/s of the
 * bumpless transfer) and the fade then negated it. */
#define ABOVE_GOAL_CN 308000
static void run_reproducer(cm_params_t *p, cm_ctrl_t *c, cm_command_t *out)
{
    assert_int_equal(cm_init(c, p), CM_OK);
    cm_operator_t manual = command(1, CM_MODE_MANUAL, -RATE_MAX_UMPS);
    cm_sensor_t s = sample(0, GOAL_CN);
    cm_step(c, &s, &manual, out);
    assert_int_equal(out->mode, CM_MODE_MANUAL);
    assert_int_equal(out->payout_rate_cmd_umps, -RATE_MAX_UMPS);
    cm_operator_t autom = command(2, CM_MODE_AUTO, 0);
    s = sample(1, GOAL_CN + ABOVE_GOAL_CN);
    cm_step(c, &s, &autom, out);
    assert_int_equal(out->mode, CM_MODE_AUTO);
    assert_int_equal(out->tension_goal_cn, GOAL_CN);
}

/* The setting: integrator_limit_mps = 0 and the defaults otherwise
 * (the tension is above render, which pays out at full rate). */
static void bump_beyond_int32_with_zero_integrator_limit(void **state)
{
    (void)state;
    cm_params_t p;
    cm_params_default(&p);
    set_key(&p, "integrator_limit_mps", "0");
    assert_int_equal(cm_params_check(&p), CM_OK);
    cm_ctrl_t c;
    cm_command_t out;
    run_reproducer(&p, &c, &out);
    assert_true(out.status & CM_ST_RENDER);
    assert_int_equal(out.payout_rate_cmd_umps, RATE_MAX_UMPS);
    for (uint32_t k = 2; k < 2 + 2 * CM_BUMP_PERIODS; k++) {
        cm_sensor_t s = sample(k, GOAL_CN + ABOVE_GOAL_CN);
        cm_step(&c, &s, NULL, &out);
        assert_int_equal(out.mode, CM_MODE_AUTO);
        assert_int_equal(out.payout_rate_cmd_umps, RATE_MAX_UMPS);
    }
    assert_true(c.bump_e8 == 0);
}

/* The same with render out of reach, so the law's own output shows: the
 * first AUTO command equals the last manual one exactly (bumpless), then the
 * excess fades monotonically and is gone after exactly CM_BUMP_PERIODS. */
static void bump_beyond_int32_is_bumpless_and_fades(void **state)
{
    (void)state;
    cm_params_t p;
    cm_params_default(&p);
    set_key(&p, "integrator_limit_mps", "0");
    set_key(&p, "render_n", "167772.15");
    assert_int_equal(cm_params_check(&p), CM_OK);
    cm_ctrl_t c;
    cm_command_t out;
    run_reproducer(&p, &c, &out);
    assert_false(out.status & CM_ST_RENDER);
    assert_int_equal(out.payout_rate_cmd_umps, -RATE_MAX_UMPS);
    assert_true(out.status & CM_ST_INT_AT_LIMIT);
    assert_true(c.bump_e8 < 0);
    int64_t prev_bump = c.bump_e8;
    int32_t prev_out = out.payout_rate_cmd_umps;
    for (uint32_t k = 1; k < CM_BUMP_PERIODS; k++) { /* the entry period faded once */
        cm_sensor_t s = sample(1 + k, GOAL_CN + ABOVE_GOAL_CN);
        cm_step(&c, &s, NULL, &out);
        assert_int_equal(out.mode, CM_MODE_AUTO);
        assert_true(c.bump_e8 > prev_bump);
        assert_true(out.payout_rate_cmd_umps >= prev_out);
        assert_true(out.payout_rate_cmd_umps <= RATE_MAX_UMPS);
        if (k < CM_BUMP_PERIODS - 1)
            assert_true(c.bump_e8 < 0);
        prev_bump = c.bump_e8;
        prev_out = out.payout_rate_cmd_umps;
    }
    assert_true(c.bump_e8 == 0);
    assert_int_equal(out.payout_rate_cmd_umps, RATE_MAX_UMPS); /* P alone: 21 m/s, held at the limit */
}

/* ---- the CAN codec's bit helpers (public: tests and tools call them) ---- */

/* A 32-bit signed field holding INT32_MIN: the sign extension negated
 * (int32_t)0x80000000. */
static void sbits_32_int32_min(void **state)
{
    (void)state;
    uint8_t d[8] = {0};
    cm_can_put_bits(d, 16, 32, 0x80000000u);
    assert_int_equal(cm_can_get_sbits(d, 16, 32), INT32_MIN);
    cm_can_put_bits(d, 16, 32, 0xFFFFFFFFu);
    assert_int_equal(cm_can_get_sbits(d, 16, 32), -1);
    cm_can_put_bits(d, 16, 32, 0x7FFFFFFFu);
    assert_int_equal(cm_can_get_sbits(d, 16, 32), INT32_MAX);
    cm_can_put_bits(d, 16, 24, 0x800000u);
    assert_int_equal(cm_can_get_sbits(d, 16, 24), -8388608);
}

/* len 0 shifted 1 by UINT_MAX; len > 32 shifted past the word; fields past
 * bit 63 read and wrote outside the 8 data bytes. */
static void bits_total_on_any_field(void **state)
{
    (void)state;
    uint8_t d[9] = {0x5A, 0x5A, 0x5A, 0x5A, 0x5A, 0x5A, 0x5A, 0x5A, 0xC3};
    assert_int_equal(cm_can_get_sbits(d, 8, 0), 0);
    assert_int_equal(cm_can_get_bits(d, 8, 0), 0);
    /* a uint32 holds 32 bits: a longer field is its low 32 bits */
    assert_int_equal(cm_can_get_bits(d, 0, 40), 0x5A5A5A5Au);
    /* bits past the frame read as 0, and are not written */
    assert_int_equal(cm_can_get_bits(d, 60, 8), 0x5u);
    assert_int_equal(cm_can_get_bits(d, 64, 8), 0u);
    cm_can_put_bits(d, 56, 16, 0xFFFFu);
    assert_int_equal(d[7], 0xFF);
    assert_int_equal(d[8], 0xC3);
    cm_can_put_bits(d, 0, 40, 0u);
    assert_int_equal(d[4], 0x5A); /* bits 32..39 of a 40-bit field are past the uint32 value: 0 */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(bump_beyond_int32_with_zero_integrator_limit),
        cmocka_unit_test(bump_beyond_int32_is_bumpless_and_fades),
        cmocka_unit_test(sbits_32_int32_min),
        cmocka_unit_test(bits_total_on_any_field),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
