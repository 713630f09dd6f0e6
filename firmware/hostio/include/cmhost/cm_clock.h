/* The monotonic clock of the host ends (node, links, tests): deadlines and
 * round trips must not jump with the wall clock. */
#ifndef CABLEMGR_CM_CLOCK_H
#define CABLEMGR_CM_CLOCK_H

#include <stdint.h>

/* CLOCK_MONOTONIC in milliseconds (truncated). */
int64_t cm_clock_ms(void);
/* CLOCK_MONOTONIC in microseconds (truncated). */
int64_t cm_clock_us(void);
/* CLOCK_MONOTONIC in seconds: wall durations of runs and phases. */
double cm_clock_s(void);
/* CLOCK_PROCESS_CPUTIME_ID in seconds: the CPU a run spent (a real-time
 * factor on a loaded machine). */
double cm_clock_cpu_s(void);

#endif
