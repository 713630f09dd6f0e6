/* The PIL wire (firmware/port/cortex-m/include/cmpil/cm_pil_proto.h): SLCAN lines both
 * ways and the PilDiag frame, compared with lines written by hand from the
 * SLCAN format (not with the formatter's own output). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "cmpil/cm_pil_proto.h"

static unsigned parse(const char *line, cm_can_frame_t *f)
{
    return (unsigned)cm_slcan_parse(line, (unsigned)strlen(line), f);
}

static void test_format_is_slcan(void **state)
{
    (void)state;
    cm_can_frame_t f = {0x1F0, 8, {0x00, 0x1A, 0xFF, 0x10, 0x09, 0xA0, 0x0B, 0xC7}};
    char out[CM_SLCAN_FRAME_LEN];
    assert_int_equal(cm_slcan_format(&f, out), 22);
    assert_memory_equal(out, "t1F08001AFF1009A00BC7\r", 22);
    cm_can_frame_t g = {0x005, 2, {0xAB, 0x01}};
    assert_int_equal(cm_slcan_format(&g, out), 10);
    assert_memory_equal(out, "t0052AB01\r", 10);
}

static void test_parse_accepts_both_cases_and_any_dlc(void **state)
{
    (void)state;
    cm_can_frame_t f;
    assert_int_equal(parse("t1108001aff1009a00bc7", &f), 0);
    assert_int_equal(f.id, 0x110);
    assert_int_equal(f.dlc, 8);
    const uint8_t want[8] = {0x00, 0x1A, 0xFF, 0x10, 0x09, 0xA0, 0x0B, 0xC7};
    assert_memory_equal(f.data, want, 8);
    assert_int_equal(parse("t7FF0", &f), 0); /* DLC 0: the codec rejects it, not the line */
    assert_int_equal(f.id, 0x7FF);
    assert_int_equal(f.dlc, 0);
    assert_int_equal(parse("t1107AABBCCDDEEFF00", &f), 0);
    assert_int_equal(f.dlc, 7);
    assert_int_equal(f.data[7], 0); /* bytes beyond the DLC are cleared */
}

static void test_parse_refuses_malformed_lines(void **state)
{
    (void)state;
    static const char *const bad[] = {
        "",                           /* empty */
        "t110",                       /* no DLC */
        "T000001108001AFF1009A00BC7", /* extended frames are not the loop's */
        "t8008001AFF1009A00BC7",      /* ID above 11 bits */
        "t1109001AFF1009A00BC700",    /* DLC 9 */
        "t1108001AFF1009A00BC",       /* one digit short */
        "t1108001AFF1009A00BC7F",     /* one digit long */
        "t11G8001AFF1009A00BC7",      /* not hex in the ID */
        "t1108001AFF10 9A00BC7",      /* not hex in the data */
        "r1108",                      /* remote frame */
        "hello",
    };
    for (unsigned i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        cm_can_frame_t f;
        memset(&f, 0x5A, sizeof f);
        assert_int_not_equal(parse(bad[i], &f), 0);
        assert_int_equal(f.id, 0x5A5A); /* untouched */
    }
}

static void test_round_trip_every_id_and_dlc(void **state)
{
    (void)state;
    for (unsigned id = 0; id <= 0x7FF; id += 0x7F) {
        for (uint8_t dlc = 0; dlc <= 8; dlc++) {
            cm_can_frame_t f = {(uint16_t)id, dlc, {0}}, g;
            for (unsigned i = 0; i < dlc; i++)
                f.data[i] = (uint8_t)(id * 7u + i * 31u);
            char out[CM_SLCAN_FRAME_LEN];
            unsigned n = cm_slcan_format(&f, out);
            assert_int_equal(out[n - 1], '\r');
            assert_int_equal(cm_slcan_parse(out, n - 1, &g), 0);
            assert_int_equal(g.id, f.id);
            assert_int_equal(g.dlc, f.dlc);
            assert_memory_equal(g.data, f.data, 8);
        }
    }
}

static void test_diag_round_trip_saturates_and_checks_crc(void **state)
{
    (void)state;
    uint8_t counter = 15;
    cm_pil_diag_t d = {0x12345u, 7875u / 62u, 70000u, 300u}, e;
    cm_can_frame_t f;
    cm_pil_diag_encode(&d, &counter, &f);
    assert_int_equal(counter, 0); /* wraps like every E2E counter */
    assert_int_equal(f.id, CM_PIL_ID_DIAG);
    assert_int_equal(f.data[1] & 0x0F, 15);
    assert_int_equal(f.data[0], cm_can_frame_crc(&f));
    assert_int_equal(cm_pil_diag_decode(&f, &e), 0);
    assert_int_equal(e.seq, 0x5); /* SeqLo */
    assert_int_equal(e.step_ticks, 127);
    assert_int_equal(e.line_rejects, 0xFFFF); /* saturated */
    assert_int_equal(e.watchdog_episodes, 0xFF);
    f.data[3] ^= 0x10;
    assert_int_equal(cm_pil_diag_decode(&f, &e), -1);
    f.data[3] ^= 0x10;
    f.dlc = 7;
    assert_int_equal(cm_pil_diag_decode(&f, &e), -1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_format_is_slcan),
        cmocka_unit_test(test_parse_accepts_both_cases_and_any_dlc),
        cmocka_unit_test(test_parse_refuses_malformed_lines),
        cmocka_unit_test(test_round_trip_every_id_and_dlc),
        cmocka_unit_test(test_diag_round_trip_saturates_and_checks_crc),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
