/* The receive mailbox between a transport's interrupt (the writer) and the
 * control task (the reader): a sequence lock.
 *
 * Protocol (one writer, readers that the writer may preempt):
 *  - The writer (an ISR, never preempted by the reader) makes seq odd, writes
 *    the payload word by word, then makes seq even again: seq/2 is the number
 *    of samples published.
 *  - The reader reads seq, copies the payload word by word, reads seq again.
 *    The copy is used only when both reads agree and are even; otherwise the
 *    writer ran in between (the copy may be torn) and the reader retries.
 *  - Freshness is not a flag the reader clears (a sample written between the
 *    copy and the clear would lose its freshness): a sample is fresh when the
 *    seq it was read under differs from the one of the previous read.
 * Every shared word is volatile, so the compiler keeps each access and their
 * order; the barriers keep the non-volatile local copy from being moved across
 * the seq reads. One core (M0+/M4F, ISR against thread) needs no DMB: a core
 * sees its own accesses in program order. The payload words are aligned 32-bit
 * accesses, each a single LDR/STR, so a word itself is never torn.
 *
 * The other direction (the task publishes the command, an ISR sends it) cannot
 * use this lock (an ISR reader cannot wait for the thread it preempted): the
 * image masks interrupts (PRIMASK) around that short copy instead (cm_target.h).
 *
 * Portable C99 (no target code), so the host tests include it as is; a test
 * may define CM_MBOX_READ_HOOK(i) to run code between the reader's accesses. */
#ifndef CM_MAILBOX_H
#define CM_MAILBOX_H

#include <stdint.h>

#include "cablemgr/cm_io.h"

#ifndef CM_MBOX_READ_HOOK
#define CM_MBOX_READ_HOOK(i) ((void)0)
#endif

#define CM_MBOX_BARRIER() __asm__ volatile("" ::: "memory")

/* What a transport hands to the control task: the sample of a tick and the
 * operator command in force. */
typedef struct {
    cm_sensor_t sensor;
    cm_operator_t op;
} cm_mbox_sample_t;

#define CM_MBOX_WORDS ((sizeof(cm_mbox_sample_t) + 3u) / 4u)

/* The payload as words (C99 type punning through a union). */
typedef union {
    cm_mbox_sample_t s;
    uint32_t w[CM_MBOX_WORDS];
} cm_mbox_buf_t;

typedef struct {
    volatile uint32_t seq; /* odd while the writer is inside */
    volatile uint32_t w[CM_MBOX_WORDS];
} cm_mbox_t;

/* Writer side (the ISR): publishes *s. */
static inline void cm_mbox_write(cm_mbox_t *m, const cm_mbox_sample_t *s)
{
    cm_mbox_buf_t b;
    uint32_t seq = m->seq;
    unsigned i;
    b.s = *s;
    m->seq = seq + 1u;
    CM_MBOX_BARRIER();
    for (i = 0; i < CM_MBOX_WORDS; i++) {
        m->w[i] = b.w[i];
    }
    CM_MBOX_BARRIER();
    m->seq = seq + 2u;
}

/* Reader side (the task): a consistent copy of the latest sample into *out and
 * the seq it was published under into *seq_out; 0, or -1 when the writer
 * preempted every one of max_tries attempts (*out untouched then). */
static inline int cm_mbox_read(const cm_mbox_t *m, cm_mbox_sample_t *out, uint32_t *seq_out,
                               unsigned max_tries)
{
    unsigned t, i;
    for (t = 0; t < max_tries; t++) {
        cm_mbox_buf_t b;
        uint32_t s0 = m->seq;
        CM_MBOX_BARRIER();
        CM_MBOX_READ_HOOK(0u);
        if (s0 & 1u) {
            continue;
        }
        for (i = 0; i < CM_MBOX_WORDS; i++) {
            b.w[i] = m->w[i];
            CM_MBOX_READ_HOOK(i + 1u);
        }
        CM_MBOX_BARRIER();
        if (m->seq == s0) {
            *out = b.s;
            *seq_out = s0;
            return 0;
        }
    }
    return -1;
}

#endif
