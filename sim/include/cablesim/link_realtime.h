/* The real-time exchange of the links that let the controller run on its own
 * clock (CAN and PIL with realtime set): tick k is due at t0 + k * CM_PERIOD_MS
 * on the monotonic clock, t0 fixed by the first tick. Every answer heard is
 * classified against the tick in progress and the newest one is held; when
 * the tick's wait ends, the held command applies while it is at most
 * max_age_ticks older than the tick, else the one safe command. One
 * implementation, so the two links count and decide alike. */
#ifndef CABLESIM_LINK_REALTIME_H
#define CABLESIM_LINK_REALTIME_H

#include <stdint.h>

#include "cablemgr/cm_io.h"

typedef struct {
    uint64_t on_time; /* ticks whose own answer came before the wait ended */
    uint64_t late;    /* answers to an earlier tick */
    uint64_t missing; /* ticks without their own answer */
    uint64_t future;  /* answers for a tick not sent yet: refused */
    uint64_t expired; /* ticks given the safe command: the newest answer was too old */
    uint64_t overruns;
    double max_overrun_ms; /* a tick begun more than 1 ms after it was due */
} cs_realtime_stats_t;

typedef struct {
    uint32_t max_age_ticks;
    int started;
    int64_t t0_us;
    uint32_t seq; /* the tick in progress */
    int sent;     /* it has gone out */
    int have_latest;
    cm_command_t latest;
} cs_realtime_t;

void cs_realtime_init(cs_realtime_t *rt, uint32_t max_age_ticks);
/* Tick seq begins at now_us (cm_clock_us); returns when it is due, us. The
 * first tick is due at once; a later one begun more than 1 ms after its time
 * counts as an overrun. */
int64_t cs_realtime_begin(cs_realtime_t *rt, uint32_t seq, int64_t now_us, cs_realtime_stats_t *st);
/* The tick in progress has gone out (answers to it are now on time). */
void cs_realtime_sent(cs_realtime_t *rt);
/* An answer heard: refused when for a tick not sent yet, late when for an
 * earlier tick, held when the newest. */
void cs_realtime_note(cs_realtime_t *rt, const cm_command_t *c, cs_realtime_stats_t *st);
/* 1 once the answer to the tick in progress is held. */
int cs_realtime_answered(const cs_realtime_t *rt);
/* The wait for tick s is over: *cmd is the command to apply at it (the held
 * one while fresh, else cm_safe_command), cmd->seq the tick's. */
void cs_realtime_end(cs_realtime_t *rt, const cm_sensor_t *s, cm_command_t *cmd, cs_realtime_stats_t *st);

#endif
