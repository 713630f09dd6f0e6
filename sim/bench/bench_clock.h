/* The benchmarks' clock in sim/src/system: process CPU time, so other
 * processes on a shared machine do not count (not a public API). */
#ifndef CABLESIM_SYSTEM_BENCH_CLOCK_H
#define CABLESIM_SYSTEM_BENCH_CLOCK_H

#include <time.h>

/* CPU time of this process, s. */
static inline double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

#endif
