/* The CAN codec: round trips at the signals' edges, every reject kind, and
 * that a rejected frame never reaches the controller. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "cablemgr/cm_can.h"
#include "cablemgr/cm_digest.h"
#include "cablemgr/cablemgr.h"

#include "../common/test_io.h"

static const uint32_t SIM_DIGEST = 0xA5A5F00Du;
static const cm_can_ident_t ID = {0x89ABCDEFu, 0x01234567u};

static cm_sensor_t sensor_max(uint32_t seq)
{
    cm_sensor_t s = {seq,
                     CM_SIG_MAX(CM_SIG_TENSION_CN),
                     1,
                     1,
                     CM_SIG_MAX(CM_SIG_SCOPE_MM),
                     CM_SIG_MAX(CM_SIG_SHIP_SPEED_MMPS),
                     CM_SIG_MAX(CM_SIG_VEHICLE_DEPTH_CM),
                     CM_SIG_MIN(CM_SIG_LATERAL_OFFSET_DM),
                     CM_SIG_MAX(CM_SIG_SHEAVE_TENSION_DN),
                     1,
                     1,
                     CM_SIG_MIN(CM_SIG_DRIVE_RATE_UMPS),
                     CM_SIG_MAX(CM_SIG_DRIVE_POWER_W)};
    return s;
}

static cm_operator_t op_edge(void)
{
    cm_operator_t op = {0xFFFFFFFFu,
                        CM_MODE_ESTOP,
                        1,
                        0,
                        1,
                        CM_SIG_MAX(CM_SIG_OP_SCOPE_GOAL_MM),
                        CM_SIG_MAX(CM_SIG_OP_TENSION_GOAL_CN),
                        CM_SIG_MIN(CM_SIG_MANUAL_PAYOUT_UMPS)};
    return op;
}

/* Feeds frames; returns the result of the last one. */
static int feed_ctrl(cm_can_ctrl_rx_t *rx, const cm_can_frame_t *f, unsigned n, cm_sensor_t *s,
                     cm_operator_t *op)
{
    int r = CM_CAN_RX_REJECTED;
    unsigned i;
    for (i = 0; i < n; i++) {
        r = cm_can_ctrl_rx(rx, &f[i], s, op, NULL);
    }
    return r;
}

static void reseal(cm_can_frame_t *f)
{
    f->data[0] = cm_can_frame_crc(f);
}

static void test_crc8_check_value(void **state)
{
    (void)state;
    /* The catalogue check value of CRC-8/SAE-J1850. */
    assert_int_equal(cm_can_crc8((const uint8_t *)"123456789", 9), 0x4B);
}

static void test_bits_sign_extension(void **state)
{
    uint8_t d[8] = {0};
    (void)state;
    cm_can_put_bits(d, 40, 24, (uint32_t) - (INT32_C(1) << 23));
    assert_int_equal(cm_can_get_sbits(d, 40, 24), -(INT32_C(1) << 23));
    cm_can_put_bits(d, 40, 24, (uint32_t)-1);
    assert_int_equal(cm_can_get_sbits(d, 40, 24), -1);
    cm_can_put_bits(d, 40, 24, (uint32_t)((INT32_C(1) << 23) - 1));
    assert_int_equal(cm_can_get_sbits(d, 40, 24), (INT32_C(1) << 23) - 1);
    assert_int_equal(d[0], 0);
    assert_int_equal(d[4], 0);
}

static void test_sim_round_trip_edges(void **state)
{
    cm_can_tx_t tx;
    cm_can_ctrl_rx_t rx;
    cm_can_frame_t f[CM_CAN_SIM_FRAMES];
    cm_sensor_t s_in = sensor_max(0xFFFFFFFFu), s_out;
    cm_operator_t op_in = op_edge(), op_out;
    cm_sensor_t s_min = {0,
                         0,
                         0,
                         0,
                         0,
                         CM_SIG_MIN(CM_SIG_SHIP_SPEED_MMPS),
                         0,
                         CM_SIG_MAX(CM_SIG_LATERAL_OFFSET_DM),
                         0,
                         0,
                         0,
                         CM_SIG_MAX(CM_SIG_DRIVE_RATE_UMPS),
                         CM_SIG_MIN(CM_SIG_DRIVE_POWER_W)};
    cm_operator_t op_min = {0, 0, 0, 0, 0, 0, 0, CM_SIG_MAX(CM_SIG_MANUAL_PAYOUT_UMPS)};
    (void)state;
    cm_can_tx_init(&tx);
    cm_can_ctrl_rx_init(&rx);
    assert_int_equal(cm_can_encode_sim(&tx, &s_in, &op_in, SIM_DIGEST, f), 0);
    assert_int_equal(f[CM_CAN_SIM_FRAMES - 1].id, CM_CAN_ID_SYNC);
    assert_int_equal(feed_ctrl(&rx, f, CM_CAN_SIM_FRAMES, &s_out, &op_out), CM_CAN_RX_TICK);
    test_assert_sensor_equal(&s_in, &s_out);
    test_assert_op_equal(&op_in, &op_out);
    assert_int_equal(rx.params_digest, SIM_DIGEST);

    assert_int_equal(cm_can_encode_sim(&tx, &s_min, &op_min, SIM_DIGEST, f), 0);
    assert_int_equal(feed_ctrl(&rx, f, CM_CAN_SIM_FRAMES, &s_out, &op_out), CM_CAN_RX_TICK);
    test_assert_sensor_equal(&s_min, &s_out);
    test_assert_op_equal(&op_min, &op_out);
    for (unsigned k = 0; k < CM_CAN_REJ_KINDS; k++) {
        assert_int_equal(rx.rejects[k], 0);
    }
}

static void test_ctrl_round_trip_and_heartbeat(void **state)
{
    cm_can_tx_t tx;
    cm_can_sim_rx_t rx;
    cm_can_frame_t f[CM_CAN_CTRL_FRAMES];
    cm_command_t in = {70000u,
                       CM_SIG_MIN(CM_SIG_PAYOUT_RATE_CMD_UMPS),
                       CM_SIG_MAX(CM_SIG_VEHICLE_SPEED_CMD_UMPS),
                       CM_MODE_MANUAL,
                       0xFFFF,
                       CM_SIG_MAX(CM_SIG_CMD_SCOPE_GOAL_MM),
                       0,
                       CM_SIG_MAX(CM_SIG_SHEAVE_TENSION_CMD_DN),
                       1,
                       0xFFFF};
    cm_command_t out;
    uint32_t rej[CM_CAN_REJ_KINDS] = {0, 1, 254, 255, 256, 100000};
    (void)state;
    cm_can_tx_init(&tx);
    cm_can_sim_rx_init(&rx);
    assert_int_equal(cm_can_encode_ctrl(&tx, &in, 0, &ID, rej, f), 0);
    for (unsigned i = 0; i < CM_CAN_CTRL_FRAMES - 2; i++) {
        assert_int_equal(cm_can_sim_rx(&rx, &f[i], &out, NULL), CM_CAN_RX_ACCEPTED);
    }
    assert_int_equal(cm_can_sim_rx(&rx, &f[CM_CAN_CTRL_FRAMES - 2], &out, NULL), CM_CAN_RX_TICK);
    assert_int_equal(rx.ident.instance_id, ID.instance_id);
    assert_int_equal(rx.ident.params_digest, ID.params_digest);
    assert_int_equal(cm_can_sim_rx(&rx, &f[CM_CAN_CTRL_FRAMES - 1], &out, NULL), CM_CAN_RX_ACCEPTED);
    test_assert_cmd_equal(&out, &in);
    assert_int_equal(rx.heartbeats, 1);
    assert_int_equal(rx.peer_rejects[0], 0);
    assert_int_equal(rx.peer_rejects[1], 1);
    assert_int_equal(rx.peer_rejects[2], 254);
    assert_int_equal(rx.peer_rejects[3], 255);
    assert_int_equal(rx.peer_rejects[4], 255); /* saturated, not wrapped */
    assert_int_equal(rx.peer_rejects[5], 255);
}

static void test_encode_rejects_out_of_range(void **state)
{
    cm_can_tx_t tx;
    cm_can_frame_t f[CM_CAN_SIM_FRAMES];
    cm_can_frame_t c[CM_CAN_CTRL_FRAMES];
    cm_sensor_t s = sensor_max(1);
    cm_operator_t op = op_edge();
    cm_command_t cmd = {1, 0, CM_SIG_MAX(CM_SIG_VEHICLE_SPEED_CMD_UMPS) + 1, 0, 0, 0, 0, 0, 0, 0};
    uint32_t rej[CM_CAN_REJ_KINDS] = {0};
    (void)state;
    cm_can_tx_init(&tx);
    s.scope_mm = CM_SIG_MAX(CM_SIG_SCOPE_MM) + 1;
    assert_int_equal(cm_can_encode_sim(&tx, &s, &op, SIM_DIGEST, f), -1);
    s = sensor_max(1);
    s.tension_cn = -1;
    assert_int_equal(cm_can_encode_sim(&tx, &s, &op, SIM_DIGEST, f), -1);
    s = sensor_max(1);
    s.tension_valid = 2;
    assert_int_equal(cm_can_encode_sim(&tx, &s, &op, SIM_DIGEST, f), -1);
    s = sensor_max(1);
    op.mode_request = 4;
    assert_int_equal(cm_can_encode_sim(&tx, &s, &op, SIM_DIGEST, f), -1);
    assert_int_equal(cm_can_encode_ctrl(&tx, &cmd, 0, &ID, rej, c), -1);
    for (unsigned i = 0; i < sizeof tx.counter; i++) {
        assert_int_equal(tx.counter[i], 0); /* nothing sent, nothing counted */
    }
}

/* A receiver that took a good tick, and the frames of tick 1 (sensor s1)
 * for a test to tamper with. */
typedef struct {
    cm_can_ctrl_rx_t rx;
    cm_can_tx_t tx;
    cm_can_frame_t f[CM_CAN_SIM_FRAMES];
    cm_sensor_t s1, out;
    cm_operator_t op, opo;
} tick1_t;

static void tick1(tick1_t *t)
{
    cm_sensor_t s0 = sensor_max(0);
    memset(t, 0, sizeof *t);
    t->op = op_edge();
    cm_can_tx_init(&t->tx);
    cm_can_ctrl_rx_init(&t->rx);
    assert_int_equal(cm_can_encode_sim(&t->tx, &s0, &t->op, SIM_DIGEST, t->f), 0);
    assert_int_equal(feed_ctrl(&t->rx, t->f, CM_CAN_SIM_FRAMES, &t->out, &t->opo), CM_CAN_RX_TICK);
    t->s1 = s0;
    t->s1.seq = 1;
    t->s1.tension_cn = 12345;
    t->s1.scope_mm = 487680;
    assert_int_equal(cm_can_encode_sim(&t->tx, &t->s1, &t->op, SIM_DIGEST, t->f), 0);
    t->out = (cm_sensor_t){0};
}

static void expect_reject(cm_can_ctrl_rx_t *rx, const cm_can_frame_t *f, enum cm_can_reject why)
{
    cm_sensor_t s;
    cm_operator_t op;
    enum cm_can_reject got = CM_CAN_REJ_KINDS;
    uint32_t before = rx->rejects[why];
    assert_int_equal(cm_can_ctrl_rx(rx, f, &s, &op, &got), CM_CAN_RX_REJECTED);
    assert_int_equal(got, why);
    assert_int_equal(rx->rejects[why], before + 1);
}

static void test_reject_dlc(void **state)
{
    tick1_t t;
    (void)state;
    tick1(&t);
    t.f[0].dlc = 7;
    expect_reject(&t.rx, &t.f[0], CM_CAN_REJ_DLC);
    /* The tick cannot complete without the tension frame: Sync is stale. */
    assert_int_equal(feed_ctrl(&t.rx, &t.f[1], CM_CAN_SIM_FRAMES - 2, &t.out, &t.op), CM_CAN_RX_ACCEPTED);
    expect_reject(&t.rx, &t.f[CM_CAN_SIM_FRAMES - 1], CM_CAN_REJ_STALE);
}

static void test_reject_crc_and_value_not_used(void **state)
{
    tick1_t t;
    (void)state;
    tick1(&t);
    t.f[0].data[3] ^= 0x10; /* corrupt the tension */
    expect_reject(&t.rx, &t.f[0], CM_CAN_REJ_CRC);
    assert_int_equal(t.rx.sensor.tension_cn, CM_SIG_MAX(CM_SIG_TENSION_CN)); /* still the last good value */
    /* A frame moved to another ID fails the CRC too (the ID is protected). */
    t.f[1].id = CM_CAN_ID_SENSOR_VEHICLE;
    expect_reject(&t.rx, &t.f[1], CM_CAN_REJ_CRC);
}

static void test_reject_counter_repeat_and_skip(void **state)
{
    tick1_t t;
    cm_can_frame_t g[CM_CAN_SIM_FRAMES];
    (void)state;
    tick1(&t);
    assert_int_equal(cm_can_ctrl_rx(&t.rx, &t.f[0], &t.out, &t.op, NULL), CM_CAN_RX_ACCEPTED);
    expect_reject(&t.rx, &t.f[0], CM_CAN_REJ_COUNTER); /* repeated */
    /* Skip: tick 2's winch frame without tick 1's. */
    t.s1.seq = 2;
    assert_int_equal(cm_can_encode_sim(&t.tx, &t.s1, &t.op, SIM_DIGEST, g), 0);
    expect_reject(&t.rx, &g[1], CM_CAN_REJ_COUNTER);
    /* Resynchronised: the next one of that ID is good again. */
    t.s1.seq = 3;
    assert_int_equal(cm_can_encode_sim(&t.tx, &t.s1, &t.op, SIM_DIGEST, g), 0);
    assert_int_equal(cm_can_ctrl_rx(&t.rx, &g[1], &t.out, &t.op, NULL), CM_CAN_RX_ACCEPTED);
}

static void test_reject_range_and_reserved(void **state)
{
    tick1_t t;
    cm_can_frame_t g;
    (void)state;
    tick1(&t);
    g = t.f[1];
    cm_can_put_bits(g.data, 16, 24, (uint32_t)CM_SIG_MAX(CM_SIG_SCOPE_MM) + 1u); /* scope beyond its range */
    reseal(&g);
    expect_reject(&t.rx, &g, CM_CAN_REJ_RANGE);
    assert_int_equal(t.rx.sensor.scope_mm, CM_SIG_MAX(CM_SIG_SCOPE_MM));
    g = t.f[4]; /* OperatorMode */
    assert_int_equal(g.id, CM_CAN_ID_OPERATOR_MODE);
    cm_can_put_bits(g.data, 48, 4, 4); /* mode 4 does not exist */
    reseal(&g);
    expect_reject(&t.rx, &g, CM_CAN_REJ_RANGE);
    g = t.f[2];
    g.data[7] |= 0x80; /* reserved bit */
    reseal(&g);
    expect_reject(&t.rx, &g, CM_CAN_REJ_RANGE);
}

static void test_reject_stale_seqlo(void **state)
{
    tick1_t t;
    (void)state;
    tick1(&t);
    cm_can_put_bits(t.f[2].data, 12, 4, 0); /* vehicle frame claims tick 0 */
    reseal(&t.f[2]);
    assert_int_equal(feed_ctrl(&t.rx, t.f, CM_CAN_SIM_FRAMES - 1, &t.out, &t.op), CM_CAN_RX_ACCEPTED);
    expect_reject(&t.rx, &t.f[CM_CAN_SIM_FRAMES - 1], CM_CAN_REJ_STALE);
    assert_int_equal(t.out.seq, 0); /* nothing delivered */
}

static void test_retransmission_delivers_same_tick(void **state)
{
    tick1_t t;
    (void)state;
    tick1(&t);
    assert_int_equal(feed_ctrl(&t.rx, t.f, CM_CAN_SIM_FRAMES, &t.out, &t.opo), CM_CAN_RX_TICK);
    test_assert_sensor_equal(&t.s1, &t.out);
    /* The answer was lost; the ship sends tick 1 again with fresh counters. */
    assert_int_equal(cm_can_encode_sim(&t.tx, &t.s1, &t.op, SIM_DIGEST, t.f), 0);
    assert_int_equal(feed_ctrl(&t.rx, t.f, CM_CAN_SIM_FRAMES, &t.out, &t.opo), CM_CAN_RX_TICK);
    test_assert_sensor_equal(&t.s1, &t.out);
    /* A lone repeated Sync (no data frames) is not a tick. */
    t.f[CM_CAN_SIM_FRAMES - 1].data[1] = (uint8_t)((t.f[CM_CAN_SIM_FRAMES - 1].data[1] & 0xF0u) |
                                                   ((t.f[CM_CAN_SIM_FRAMES - 1].data[1] + 1u) & 0x0Fu));
    reseal(&t.f[CM_CAN_SIM_FRAMES - 1]);
    expect_reject(&t.rx, &t.f[CM_CAN_SIM_FRAMES - 1], CM_CAN_REJ_STALE);
}

static void test_reject_unknown_id(void **state)
{
    cm_can_ctrl_rx_t rx;
    cm_can_sim_rx_t srx;
    cm_can_frame_t f = {CM_CAN_ID_STATUS, 8, {0}};
    cm_command_t cmd;
    (void)state;
    cm_can_ctrl_rx_init(&rx);
    expect_reject(&rx, &f, CM_CAN_REJ_UNKNOWN); /* another controller's frame */
    f.id = 0x1FF;
    expect_reject(&rx, &f, CM_CAN_REJ_UNKNOWN); /* the top of the project's range */
    cm_can_sim_rx_init(&srx);
    f.id = CM_CAN_ID_SYNC;
    assert_int_equal(cm_can_sim_rx(&srx, &f, &cmd, NULL), CM_CAN_RX_REJECTED);
    assert_int_equal(srx.rejects[CM_CAN_REJ_UNKNOWN], 1);
}

static void test_sim_rx_stale_status(void **state)
{
    cm_can_tx_t tx;
    cm_can_sim_rx_t rx;
    cm_can_frame_t f[CM_CAN_CTRL_FRAMES];
    cm_command_t in = {5, 100, -100, CM_MODE_AUTO, 3, 487680, 31138, 3112, 1, 0x21}, out = {0};
    uint32_t rej[CM_CAN_REJ_KINDS] = {0};
    (void)state;
    cm_can_tx_init(&tx);
    cm_can_sim_rx_init(&rx);
    assert_int_equal(cm_can_encode_ctrl(&tx, &in, 0, &ID, rej, f), 0);
    assert_int_equal(cm_can_sim_rx(&rx, &f[0], &out, NULL), CM_CAN_RX_ACCEPTED);
    /* GoalsInForce lost: Status alone does not complete the command. */
    assert_int_equal(cm_can_sim_rx(&rx, &f[CM_CAN_CTRL_FRAMES - 2], &out, NULL), CM_CAN_RX_REJECTED);
    assert_int_equal(rx.rejects[CM_CAN_REJ_STALE], 1);
    assert_int_equal(out.seq, 0);
    /* Every data frame but Identity: no answer either (every answer names who gives it). */
    assert_int_equal(cm_can_encode_ctrl(&tx, &in, 0, &ID, rej, f), 0);
    for (unsigned i = 0; i < CM_CAN_CTRL_FRAMES - 2; i++) {
        if (f[i].id != CM_CAN_ID_IDENTITY) {
            assert_int_equal(cm_can_sim_rx(&rx, &f[i], &out, NULL), CM_CAN_RX_ACCEPTED);
        }
    }
    assert_int_equal(cm_can_sim_rx(&rx, &f[CM_CAN_CTRL_FRAMES - 2], &out, NULL), CM_CAN_RX_REJECTED);
    assert_int_equal(rx.rejects[CM_CAN_REJ_STALE], 2);
    assert_int_equal(out.seq, 0);
}

/* An instance id of 0 is never sent (0 means "none yet" on the ship side). */
static void test_instance_id_zero_refused(void **state)
{
    cm_can_tx_t tx;
    cm_can_frame_t f[CM_CAN_CTRL_FRAMES];
    cm_command_t in = {5, 100, -100, CM_MODE_AUTO, 3, 487680, 31138, 3112, 1, 0x21};
    cm_can_ident_t zero = {0u, 1u};
    uint32_t rej[CM_CAN_REJ_KINDS] = {0};
    (void)state;
    cm_can_tx_init(&tx);
    assert_int_equal(cm_can_encode_ctrl(&tx, &in, 0, &zero, rej, f), -1);
}

/* The command ranges every link checks: the CAN signals' (issue: LCM took
 * +-2^31 um/s, mode 200 and negative goals). */
static void test_command_check(void **state)
{
    const cm_command_t good = {1,
                               CM_SIG_MIN(CM_SIG_PAYOUT_RATE_CMD_UMPS),
                               CM_SIG_MAX(CM_SIG_VEHICLE_SPEED_CMD_UMPS),
                               CM_MODE_ESTOP,
                               0xFFFF,
                               CM_SIG_MAX(CM_SIG_CMD_SCOPE_GOAL_MM),
                               CM_SIG_MAX(CM_SIG_CMD_TENSION_GOAL_CN),
                               CM_SIG_MAX(CM_SIG_SHEAVE_TENSION_CMD_DN),
                               1,
                               0xFFFF};
    cm_command_t c;
    const char *field = "x";
    (void)state;
    assert_int_equal(cm_can_command_check(&good, &field), 0);
    assert_null(field);
    c = good;
    c.payout_rate_cmd_umps = INT32_MIN;
    assert_int_equal(cm_can_command_check(&c, &field), -1);
    assert_string_equal(field, "payout_rate_cmd_umps");
    c = good;
    c.vehicle_speed_cmd_umps = INT32_MAX;
    assert_int_equal(cm_can_command_check(&c, &field), -1);
    assert_string_equal(field, "vehicle_speed_cmd_umps");
    c = good;
    c.mode = 200;
    assert_int_equal(cm_can_command_check(&c, &field), -1);
    assert_string_equal(field, "mode");
    c = good;
    c.scope_goal_mm = -1;
    assert_int_equal(cm_can_command_check(&c, &field), -1);
    assert_string_equal(field, "scope_goal_mm");
    c = good;
    c.tension_goal_cn = -31138;
    assert_int_equal(cm_can_command_check(&c, &field), -1);
    assert_string_equal(field, "tension_goal_cn");
}

/* The parameter digest: CRC-32's catalogue check value, a canonical form that
 * ignores unused table slots, and every canonical item moves it. */
static void count_items(void *ctx, const char *name, unsigned index, int32_t value)
{
    (void)name;
    (void)index;
    (void)value;
    (*(unsigned *)ctx)++;
}

static void test_params_digest(void **state)
{
    cm_params_t a, b;
    unsigned n = 0;
    (void)state;
    assert_int_equal(cm_crc32(0, (const uint8_t *)"123456789", 9), 0xCBF43926u);
    cm_params_default(&a);
    b = a;
    assert_int_equal(cm_params_digest(&a), cm_params_digest(&b));
    b.goal.scope_mm[CM_GOAL_MAX_POINTS - 1] = 12345; /* an unused slot */
    b.goal.speed_mmps[CM_GOAL_MAX_AXIS - 1] = 777;
    assert_int_equal(cm_params_digest(&a), cm_params_digest(&b));
    {
        unsigned items = cm_params_visit(&a, count_items, &n);
        assert_int_equal(items, n);
    }
    /* the table's rows and the five counts, then each array's used entries only */
    assert_int_equal(n, CM_PARAMS_COUNT + 5u + a.goal.n_speed + a.goal.n_depth + a.goal.n_lateral +
                            a.goal.n_scope + a.goal.n_tension);
    b = a;
    b.kt_nmps_per_n++;
    assert_int_not_equal(cm_params_digest(&a), cm_params_digest(&b));
    b = a;
    b.clear_periods++;
    assert_int_not_equal(cm_params_digest(&a), cm_params_digest(&b));
    b = a;
    b.goal.tension_cn[5]--;
    assert_int_not_equal(cm_params_digest(&a), cm_params_digest(&b));
}

static void test_watchdog_command_is_not_an_answer(void **state)
{
    cm_can_tx_t tx;
    cm_can_sim_rx_t rx;
    cm_can_frame_t f[CM_CAN_CTRL_FRAMES];
    cm_command_t in = {9, 0, 2057000, CM_MODE_AUTO, 0x40, 487680, 31138, 0, 0, 0}, out = {0};
    uint32_t rej[CM_CAN_REJ_KINDS] = {0};
    (void)state;
    cm_can_tx_init(&tx);
    cm_can_sim_rx_init(&rx);
    assert_int_equal(cm_can_encode_ctrl(&tx, &in, 1, &ID, rej, f), 0);
    for (unsigned i = 0; i < CM_CAN_CTRL_FRAMES; i++) {
        assert_int_equal(cm_can_sim_rx(&rx, &f[i], &out, NULL), CM_CAN_RX_ACCEPTED);
    }
    assert_int_equal(out.seq, 0);
    assert_int_equal(rx.watchdog_cmds, 1);
    assert_int_equal(rx.watchdog.seq, 9);
    assert_int_equal(rx.watchdog.vehicle_speed_cmd_umps, 2057000);
    assert_int_equal(cm_can_encode_ctrl(&tx, &in, 2, &ID, rej, f), -1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_crc8_check_value),
        cmocka_unit_test(test_bits_sign_extension),
        cmocka_unit_test(test_sim_round_trip_edges),
        cmocka_unit_test(test_ctrl_round_trip_and_heartbeat),
        cmocka_unit_test(test_encode_rejects_out_of_range),
        cmocka_unit_test(test_reject_dlc),
        cmocka_unit_test(test_reject_crc_and_value_not_used),
        cmocka_unit_test(test_reject_counter_repeat_and_skip),
        cmocka_unit_test(test_reject_range_and_reserved),
        cmocka_unit_test(test_reject_stale_seqlo),
        cmocka_unit_test(test_retransmission_delivers_same_tick),
        cmocka_unit_test(test_reject_unknown_id),
        cmocka_unit_test(test_sim_rx_stale_status),
        cmocka_unit_test(test_watchdog_command_is_not_an_answer),
        cmocka_unit_test(test_instance_id_zero_refused),
        cmocka_unit_test(test_command_check),
        cmocka_unit_test(test_params_digest),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
