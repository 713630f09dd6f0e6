/* The host ends' monotonic clock and round-trip log (cm_clock.h, cm_rtt.h). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include <cmocka.h>

#include "cmhost/cm_clock.h"
#include "cmhost/cm_rtt.h"

static void clock_is_monotonic_and_units_agree(void **state)
{
    (void)state;
    const int64_t us0 = cm_clock_us(), ms0 = cm_clock_ms();
    const struct timespec nap = {0, 20 * 1000 * 1000};
    nanosleep(&nap, NULL);
    const int64_t us1 = cm_clock_us(), ms1 = cm_clock_ms(), us2 = cm_clock_us();
    assert_true(us1 - us0 >= 20000); /* slept at least 20 ms */
    assert_true(ms1 - ms0 >= 19);    /* truncation to ms loses under 1 ms each end */
    /* ms and us read the same clock: ms1, read between us1 and us2, lies
     * between them however long the thread waited for the CPU in between (a
     * different clock would be off by far more) */
    assert_true(ms1 >= us1 / 1000 && ms1 <= us2 / 1000);
}

static void rtt_log_grows_saturates_and_writes(void **state)
{
    (void)state;
    cm_rtt_log_t r = {0};
    for (int64_t i = 0; i < 5000; i++) /* past the first 4096-sample block */
        cm_rtt_record(&r, i);
    cm_rtt_record(&r, (int64_t)UINT32_MAX + 7);
    assert_int_equal(r.n, 5001);
    assert_int_equal(r.us[4999], 4999);
    assert_int_equal(r.us[5000], UINT32_MAX);

    char path[] = "/tmp/cm_rtt_XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    close(fd);
    assert_int_equal(cm_rtt_write(&r, path), 0);
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    unsigned long v = 0, lines = 0, last = 0;
    while (fscanf(f, "%lu", &v) == 1) {
        if (lines == 4999)
            assert_int_equal(v, 4999);
        last = v;
        lines++;
    }
    fclose(f);
    unlink(path);
    assert_int_equal(lines, 5001);
    assert_int_equal(last, UINT32_MAX);

    assert_int_equal(cm_rtt_write(&r, "/nonexistent-dir/rtt.txt"), -1);
    cm_rtt_free(&r);
    assert_null(r.us);
    assert_int_equal(r.n, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(clock_is_monotonic_and_units_agree),
        cmocka_unit_test(rtt_log_grows_saturates_and_writes),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
