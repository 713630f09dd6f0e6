/* The firmware codec and the signal table (cm_signals.h) against the DBC's
 * layout, generated at build time into build/gen/c/cm_can_dbc.h by
 * tools/gen/gen_can_layout.py (cantools): every frame ID and DLC, every signal's
 * start bit, length and signedness as the codec writes it, and every table
 * row's LSB, offset, range, unit, length and signedness as the DBC has them.
 * A DBC edit the table does not follow (or the other way round) fails here. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "cablemgr/cm_can.h"
#include "cablemgr/cm_signals.h"
#include "cm_can_dbc.h"

static const cm_sensor_t S = {.seq = 0x89ABCDEFu,
                              .tension_cn = 12345678,
                              .tension_valid = 1,
                              .tension_fresh = 0,
                              .scope_mm = 7654321,
                              .ship_speed_mmps = -12345,
                              .vehicle_depth_cm = 54321,
                              .lateral_offset_dm = -4321};
static const cm_operator_t OP = {.op_seq = 0xDEADBEEFu,
                                 .mode_request = 2,
                                 .override_scope = 1,
                                 .override_tension = 0,
                                 .fault_reset = 1,
                                 .scope_goal_mm = 3456789,
                                 .tension_goal_cn = 15000001,
                                 .manual_payout_umps = -7654321};
static const cm_command_t C = {.seq = 0x89ABCDEFu,
                               .payout_rate_cmd_umps = -2345678,
                               .vehicle_speed_cmd_umps = 6543210,
                               .mode = 3,
                               .status = 0xA5C3,
                               .scope_goal_mm = 2345678,
                               .tension_goal_cn = 16000000};
static const uint32_t REJ[CM_CAN_REJ_KINDS] = {1, 22, 133, 254, 7, 99};
static const uint32_t SIM_DIGEST = 0xDEADBEEFu;
static const cm_can_ident_t ID = {0x89ABCDEFu, 0x12345678u};

static void ids_and_dlcs_match_the_dbc(void **state)
{
    (void)state;
    assert_int_equal(CM_CAN_ID_SYNC, CM_DBC_ID_SYNC);
    assert_int_equal(CM_CAN_ID_SENSOR_TENSION, CM_DBC_ID_SENSOR_TENSION);
    assert_int_equal(CM_CAN_ID_SENSOR_WINCH, CM_DBC_ID_SENSOR_WINCH);
    assert_int_equal(CM_CAN_ID_SENSOR_VEHICLE, CM_DBC_ID_SENSOR_VEHICLE);
    assert_int_equal(CM_CAN_ID_OPERATOR_MODE, CM_DBC_ID_OPERATOR_MODE);
    assert_int_equal(CM_CAN_ID_OPERATOR_GOALS, CM_DBC_ID_OPERATOR_GOALS);
    assert_int_equal(CM_CAN_ID_OPERATOR_MANUAL, CM_DBC_ID_OPERATOR_MANUAL);
    assert_int_equal(CM_CAN_ID_WINCH_VEHICLE_CMD, CM_DBC_ID_WINCH_VEHICLE_CMD);
    assert_int_equal(CM_CAN_ID_GOALS_IN_FORCE, CM_DBC_ID_GOALS_IN_FORCE);
    assert_int_equal(CM_CAN_ID_STATUS, CM_DBC_ID_STATUS);
    assert_int_equal(CM_CAN_ID_HEARTBEAT, CM_DBC_ID_HEARTBEAT);
    assert_int_equal(CM_CAN_ID_SIM_PARAMS, CM_DBC_ID_SIM_PARAMS);
    assert_int_equal(CM_CAN_ID_IDENTITY, CM_DBC_ID_IDENTITY);
    assert_int_equal(CM_CAN_ID_NODE_PARAMS, CM_DBC_ID_NODE_PARAMS);
    assert_int_equal(CM_CAN_SIM_FRAMES + CM_CAN_CTRL_FRAMES, CM_DBC_N_MESSAGES);
}

/* The frame the codec writes for id (sim frames of S/OP, ctrl frames of C),
 * from a transmitter that already sent `sent` frames of each ID. */
static const cm_can_frame_t *frame_of(uint16_t id, unsigned sent, int watchdog)
{
    static cm_can_frame_t sim[CM_CAN_SIM_FRAMES], ctrl[CM_CAN_CTRL_FRAMES];
    cm_can_tx_t tx_s, tx_c;
    cm_can_tx_init(&tx_s);
    cm_can_tx_init(&tx_c);
    for (unsigned k = 0; k <= sent; k++) {
        assert_int_equal(cm_can_encode_sim(&tx_s, &S, &OP, SIM_DIGEST, sim), 0);
        assert_int_equal(cm_can_encode_ctrl(&tx_c, &C, watchdog, &ID, REJ, ctrl), 0);
    }
    for (unsigned i = 0; i < CM_CAN_SIM_FRAMES; i++) {
        if (sim[i].id == id) {
            return &sim[i];
        }
    }
    for (unsigned i = 0; i < CM_CAN_CTRL_FRAMES; i++) {
        if (ctrl[i].id == id) {
            return &ctrl[i];
        }
    }
    return NULL;
}

static int ends_with(const char *s, const char *tail)
{
    size_t n = strlen(s), m = strlen(tail);
    return n >= m && strcmp(s + n - m, tail) == 0;
}

static void every_signal_where_the_dbc_puts_it(void **state)
{
    static const char *hb[CM_CAN_REJ_KINDS] = {".RejDlc",   ".RejCrc",   ".RejCounter",
                                               ".RejRange", ".RejStale", ".RejUnknown"};
    unsigned checked = 0;
    (void)state;
    for (unsigned i = 0; i < CM_DBC_N_SIGNALS; i++) {
        const cm_dbc_signal_t *g = &cm_dbc_signals[i];
        const cm_can_frame_t *f = frame_of(g->id, 5, 0);
        int64_t got, want = -1;
        print_message("%s: %u|%u\n", g->name, g->start, g->length);
        assert_non_null(f);
        assert_int_equal(f->dlc, CM_CAN_DLC);
        got = g->is_signed ? cm_can_get_sbits(f->data, g->start, g->length)
                           : (int64_t)cm_can_get_bits(f->data, g->start, g->length);
        if (g->field >= 0) {
            want = cm_dbc_field(g->field, &S, &OP, &C, &ID, SIM_DIGEST);
        } else if (ends_with(g->name, "_CRC")) {
            want = cm_can_frame_crc(f);
        } else if (ends_with(g->name, "_Counter")) {
            want = 5; /* the sixth frame of this ID */
        } else if (ends_with(g->name, "_SeqLo")) {
            want = S.seq & 0x0Fu;
        } else if (ends_with(g->name, ".Watchdog")) {
            assert_int_equal(got, 0);
            f = frame_of(g->id, 0, 1);
            got = (int64_t)cm_can_get_bits(f->data, g->start, g->length);
            want = 1;
        } else {
            for (unsigned k = 0; k < CM_CAN_REJ_KINDS; k++) {
                if (ends_with(g->name, hb[k])) {
                    want = REJ[k];
                }
            }
        }
        assert_true(want >= g->raw_min && want <= g->raw_max);
        assert_int_equal(got, want);
        checked++;
    }
    assert_true(checked >= 52);
}

/* The signal table's rows as data. */
typedef struct {
    const char *row, *snake, *unit;
    int64_t num, den, lo, hi;
} table_row_t;
#define TABLE_ROW(k, f, m, s, n, d, u, lo, hi, t, doc) {#k "." #f, #m "." #s, u, n, d, lo, hi},
static const table_row_t table[] = {CM_SIGNALS(TABLE_ROW)};
#define N_TABLE (sizeof table / sizeof table[0])

/* The DBC's signals that carry no cm_io.h field: the E2E layer's, the
 * digests and identity, the watchdog flag, the heartbeat's reject counts. */
static int outside_the_table(const char *name)
{
    static const char *const other[] = {"SimParams.SimParamsDigest", "Identity.InstanceId",
                                        "NodeParams.NodeParamsDigest", "Status.Watchdog", "Heartbeat.Rej"};
    if (ends_with(name, "_CRC") || ends_with(name, "_Counter") || ends_with(name, "_SeqLo")) {
        return 1;
    }
    for (unsigned i = 0; i < sizeof other / sizeof other[0]; i++) {
        if (strncmp(name, other[i], strlen(other[i])) == 0) {
            return 1;
        }
    }
    return 0;
}

static void the_table_and_the_dbc_agree(void **state)
{
    (void)state;
    for (unsigned r = 0; r < N_TABLE; r++) {
        const table_row_t *t = &table[r];
        const cm_dbc_signal_t *g = NULL;
        for (unsigned i = 0; i < CM_DBC_N_SIGNALS; i++) {
            if (strcmp(cm_dbc_signals[i].snake, t->snake) == 0) {
                g = &cm_dbc_signals[i];
            }
        }
        print_message("%s -> %s\n", t->row, t->snake);
        assert_non_null(g); /* the row's message.signal is in the DBC */
        /* scale = LSB (exact fractions: num/den == scale_num/scale_den), offset 0 */
        assert_int_equal(t->num * g->scale_den, g->scale_num * t->den);
        assert_int_equal(g->offset_num, 0);
        assert_string_equal(t->unit, g->unit);
        /* the DBC's [min|max] is the row's raw range */
        assert_int_equal(g->raw_min, t->lo);
        assert_int_equal(g->raw_max, t->hi);
        /* signed exactly when the range is, and the length holds the range */
        assert_int_equal(g->is_signed, t->lo < 0);
        assert_true(g->length >= 1 && g->length <= 32);
        if (g->is_signed) {
            assert_true(t->lo >= -((int64_t)1 << (g->length - 1)));
            assert_true(t->hi <= ((int64_t)1 << (g->length - 1)) - 1);
        } else {
            assert_true(t->lo >= 0);
            assert_true(t->hi <= ((int64_t)1 << g->length) - 1);
        }
    }
    /* and every DBC signal that carries a field has its row */
    for (unsigned i = 0; i < CM_DBC_N_SIGNALS; i++) {
        unsigned rows = 0;
        for (unsigned r = 0; r < N_TABLE; r++) {
            rows += strcmp(cm_dbc_signals[i].snake, table[r].snake) == 0;
        }
        print_message("%s: %u row(s)\n", cm_dbc_signals[i].name, rows);
        assert_int_equal(rows, outside_the_table(cm_dbc_signals[i].name) ? 0u : 1u);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(ids_and_dlcs_match_the_dbc),
                                       cmocka_unit_test(every_signal_where_the_dbc_puts_it),
                                       cmocka_unit_test(the_table_and_the_dbc_agree)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
