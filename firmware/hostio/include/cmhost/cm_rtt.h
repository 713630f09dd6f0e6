/* Round-trip times of a lockstep link, kept in memory during the run and
 * written at close (writing per tick would add file I/O to what is timed). */
#ifndef CABLEMGR_CM_RTT_H
#define CABLEMGR_CM_RTT_H

#include <stddef.h>
#include <stdint.h>

typedef struct {
    uint32_t *us; /* one round trip per exchange, us */
    size_t n, cap;
} cm_rtt_log_t;

/* Appends one round trip (saturated at UINT32_MAX us). Out of memory drops
 * the sample: the times are a diagnostic, the run goes on. */
void cm_rtt_record(cm_rtt_log_t *r, int64_t us);
/* Writes the times to path, one per line in us; 0, or -1 when the file
 * cannot be written. */
int cm_rtt_write(const cm_rtt_log_t *r, const char *path);
/* Frees the samples; *r is empty afterwards. */
void cm_rtt_free(cm_rtt_log_t *r);

#endif
