/* The monotonic clock of the host ends (node, links, tests): deadlines and
 * round trips must not jump with the wall clock. */
#ifndef CABLEMGR_CM_CLOCK_H
#define CABLEMGR_CM_CLOCK_H

#include <stdint.h>

/* CLOCK_MONOTONIC in milliseconds (truncated). */
int64_t cm_clock_ms(void);
/* CLOCK_MONOTONIC in microseconds (truncated). */
int64_t cm_clock_us(void);

#endif
