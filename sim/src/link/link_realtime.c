/* The real-time tick schedule and command hold of the CAN and PIL links
 * (cablesim/link_realtime.h). */
#include "cablesim/link_realtime.h"

#include "cablemgr/cablemgr.h"

void cs_realtime_init(cs_realtime_t *rt, uint32_t max_age_ticks)
{
    const cs_realtime_t zero = {0};
    *rt = zero;
    rt->max_age_ticks = max_age_ticks;
}

int64_t cs_realtime_begin(cs_realtime_t *rt, uint32_t seq, int64_t now_us, cs_realtime_stats_t *st)
{
    const int64_t period_us = (int64_t)CM_PERIOD_MS * 1000;
    if (!rt->started) {
        rt->started = 1;
        rt->t0_us = now_us - (int64_t)seq * period_us;
    }
    rt->seq = seq;
    rt->sent = 0;
    const int64_t due_us = rt->t0_us + (int64_t)seq * period_us;
    if (now_us > due_us + 1000) {
        const double late_ms = (double)(now_us - due_us) / 1000.0;
        st->overruns++;
        if (late_ms > st->max_overrun_ms)
            st->max_overrun_ms = late_ms;
    }
    return due_us;
}

void cs_realtime_sent(cs_realtime_t *rt)
{
    rt->sent = 1;
}

void cs_realtime_note(cs_realtime_t *rt, const cm_command_t *c, cs_realtime_stats_t *st)
{
    if (c->seq > rt->seq || (c->seq == rt->seq && !rt->sent)) {
        st->future++;
        return;
    }
    if (c->seq < rt->seq)
        st->late++;
    if (!rt->have_latest || c->seq > rt->latest.seq) {
        rt->latest = *c;
        rt->have_latest = 1;
    }
}

int cs_realtime_answered(const cs_realtime_t *rt)
{
    return rt->have_latest && rt->latest.seq == rt->seq;
}

void cs_realtime_end(cs_realtime_t *rt, const cm_sensor_t *s, cm_command_t *cmd, cs_realtime_stats_t *st)
{
    if (cs_realtime_answered(rt))
        st->on_time++;
    else
        st->missing++;
    if (rt->have_latest && s->seq - rt->latest.seq <= rt->max_age_ticks) {
        *cmd = rt->latest;
    } else {
        if (rt->have_latest)
            st->expired++;
        cm_safe_command(s, cmd);
    }
    cmd->seq = s->seq; /* the tick it is applied at */
}
