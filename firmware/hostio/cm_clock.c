#include "cmhost/cm_clock.h"

#include <time.h>

int64_t cm_clock_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (int64_t)ts.tv_sec * 1000 + ts.tv_nsec / 1000000;
}

int64_t cm_clock_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
}

static double clock_seconds(clockid_t id)
{
    struct timespec ts;
    clock_gettime(id, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

double cm_clock_s(void)
{
    return clock_seconds(CLOCK_MONOTONIC);
}

double cm_clock_cpu_s(void)
{
    return clock_seconds(CLOCK_PROCESS_CPUTIME_ID);
}
