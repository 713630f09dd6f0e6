/* The real-time schedule and command hold shared by the CAN and PIL links
 * (cablesim/link_realtime.h), driven with a hand-made clock and answers. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "cablemgr/cablemgr.h"
#include "cablesim/link_realtime.h"

#include "../common/test_io.h"

#define PERIOD_US ((int64_t)CM_PERIOD_MS * 1000)

static cm_command_t answer(uint32_t seq, int32_t payout_umps)
{
    cm_command_t c;
    memset(&c, 0, sizeof c);
    c.seq = seq;
    c.payout_rate_cmd_umps = payout_umps;
    c.mode = CM_MODE_AUTO;
    return c;
}

/* The first tick fixes t0 whatever its seq; tick k is due k periods later,
 * and only a start more than 1 ms past that is an overrun. */
static void test_schedule_and_overruns(void **state)
{
    cs_realtime_t rt;
    cs_realtime_stats_t st;
    (void)state;
    memset(&st, 0, sizeof st);
    cs_realtime_init(&rt, 5);
    const int64_t t_first = 5000000;
    assert_int_equal(cs_realtime_begin(&rt, 7, t_first, &st), t_first);
    assert_int_equal(cs_realtime_begin(&rt, 8, t_first + 10, &st), t_first + PERIOD_US);
    assert_int_equal(st.overruns, 0);
    /* exactly 1 ms late: on schedule still */
    assert_int_equal(cs_realtime_begin(&rt, 9, t_first + 2 * PERIOD_US + 1000, &st), t_first + 2 * PERIOD_US);
    assert_int_equal(st.overruns, 0);
    cs_realtime_begin(&rt, 10, t_first + 3 * PERIOD_US + 2500, &st);
    cs_realtime_begin(&rt, 11, t_first + 4 * PERIOD_US + 1500, &st);
    assert_int_equal(st.overruns, 2);
    assert_true(st.max_overrun_ms > 2.49 && st.max_overrun_ms < 2.51);
}

/* Before the tick goes out its own seq is a future answer; after, it is on
 * time; earlier ticks are late and held only while the newest. */
static void test_answers_classified_against_the_tick(void **state)
{
    cs_realtime_t rt;
    cs_realtime_stats_t st;
    (void)state;
    memset(&st, 0, sizeof st);
    cs_realtime_init(&rt, 5);
    cs_realtime_begin(&rt, 20, 0, &st);
    cm_command_t early = answer(20, 1);
    cs_realtime_note(&rt, &early, &st);
    assert_int_equal(st.future, 1);
    assert_false(cs_realtime_answered(&rt));
    cm_command_t old = answer(18, 2), older = answer(17, 3);
    cs_realtime_note(&rt, &old, &st);
    cs_realtime_note(&rt, &older, &st);
    assert_int_equal(st.late, 2);
    assert_int_equal(rt.latest.seq, 18); /* the older one does not replace it */
    cs_realtime_sent(&rt);
    cm_command_t ahead = answer(21, 4);
    cs_realtime_note(&rt, &ahead, &st);
    assert_int_equal(st.future, 2);
    assert_false(cs_realtime_answered(&rt));
    cm_command_t own = answer(20, 5);
    cs_realtime_note(&rt, &own, &st);
    assert_true(cs_realtime_answered(&rt));

    cm_sensor_t s = test_sensor_sample(20, 31138);
    cm_command_t cmd;
    cs_realtime_end(&rt, &s, &cmd, &st);
    assert_int_equal(st.on_time, 1);
    assert_int_equal(st.missing, 0);
    test_assert_cmd_equal(&cmd, &own);
}

/* Without its own answer a tick gets the newest held command, stamped with
 * the tick's seq, while it is at most max_age ticks old; then the one safe
 * command, counted as expired (and not before any answer was held). */
static void test_hold_then_safe_command(void **state)
{
    cs_realtime_t rt;
    cs_realtime_stats_t st;
    cm_command_t cmd, safe;
    (void)state;
    memset(&st, 0, sizeof st);
    cs_realtime_init(&rt, 5);

    cm_sensor_t s = test_sensor_sample(1, 31138);
    cs_realtime_begin(&rt, 1, 0, &st);
    cs_realtime_sent(&rt);
    cs_realtime_end(&rt, &s, &cmd, &st);
    cm_safe_command(&s, &safe);
    test_assert_cmd_equal(&cmd, &safe);
    assert_int_equal(st.missing, 1);
    assert_int_equal(st.expired, 0);

    cs_realtime_begin(&rt, 2, PERIOD_US, &st);
    cs_realtime_sent(&rt);
    cm_command_t a = answer(2, 777);
    cs_realtime_note(&rt, &a, &st);
    s = test_sensor_sample(2, 31138);
    cs_realtime_end(&rt, &s, &cmd, &st);
    for (uint32_t k = 3; k <= 7; k++) { /* 1..5 ticks old: held */
        cs_realtime_begin(&rt, k, (int64_t)(k - 1) * PERIOD_US, &st);
        cs_realtime_sent(&rt);
        s = test_sensor_sample(k, 31138);
        cs_realtime_end(&rt, &s, &cmd, &st);
        assert_int_equal(cmd.seq, k);
        assert_int_equal(cmd.payout_rate_cmd_umps, 777);
    }
    cs_realtime_begin(&rt, 8, 7 * PERIOD_US, &st);
    cs_realtime_sent(&rt);
    s = test_sensor_sample(8, 31138);
    cs_realtime_end(&rt, &s, &cmd, &st);
    cm_safe_command(&s, &safe);
    test_assert_cmd_equal(&cmd, &safe);
    assert_int_equal(st.expired, 1);
    assert_int_equal(st.on_time, 1);
    assert_int_equal(st.missing, 7);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_schedule_and_overruns),
        cmocka_unit_test(test_answers_classified_against_the_tick),
        cmocka_unit_test(test_hold_then_safe_command),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
