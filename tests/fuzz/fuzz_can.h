/* The CAN harnesses' common part: frames from the fuzzer's bytes and an
 * E2E model written from the DBC's description, independent of the codec. */
#ifndef CABLEMGR_FUZZ_CAN_H
#define CABLEMGR_FUZZ_CAN_H

#include <string.h>

#include "cablemgr/cm_can.h"
#include "fuzz_util.h"

/* CRC-8 SAE-J1850 (poly 0x1D, init 0xFF, xor-out 0xFF) by its table, built
 * once and checked against the standard's check value. */
static uint8_t ref_crc_table[256];
static int ref_crc_ready;

static uint8_t ref_crc8(const uint8_t *b, size_t n)
{
    if (!ref_crc_ready) {
        for (unsigned i = 0; i < 256; i++) {
            unsigned c = i;
            for (int k = 0; k < 8; k++)
                c = (c & 0x80u) ? ((c << 1) ^ 0x1Du) & 0xFFu : (c << 1) & 0xFFu;
            ref_crc_table[i] = (uint8_t)c;
        }
        ref_crc_ready = 1;
        static const uint8_t check[] = "123456789";
        FUZZ_CHECK(ref_crc8(check, 9) == 0x4B, "reference CRC-8 SAE-J1850 check value");
    }
    uint8_t c = 0xFF;
    for (size_t i = 0; i < n; i++)
        c = ref_crc_table[c ^ b[i]];
    return (uint8_t)(c ^ 0xFF);
}

/* Every field of a struct in its signal's raw range (the signal table,
 * cm_signals.h): X over CM_SENSOR_SIGNALS / CM_OPERATOR_SIGNALS /
 * CM_COMMAND_SIGNALS, the struct named <struct column>_p. The value goes
 * through int64 so one check serves every field width. */
static inline int64_t fuzz_i64(int64_t v)
{
    return v;
}
#define FUZZ_IN_SIGNAL_RANGE(k, f, m, s, n, d, u, lo, hi, t, doc)                                            \
    FUZZ_CHECK(fuzz_i64(k##_p->f) >= (lo) && fuzz_i64(k##_p->f) <= (hi),                                     \
               #k "." #f " %lld outside " #lo ".." #hi, (long long)k##_p->f);

static int ref_crc_ok(const cm_can_frame_t *f)
{
    uint8_t b[9] = {(uint8_t)(f->id & 0xFF), (uint8_t)(f->id >> 8)};
    memcpy(b + 2, f->data + 1, 7);
    return ref_crc8(b, 9) == f->data[0];
}

/* One frame = 11 bytes: ID (11 bits of a little-endian u16), a control byte
 * (bits 0..6 the DLC as received; bit 7: the harness seals the frame with
 * the right CRC, so deeper checks are reached) and 8 data bytes. */
#define FUZZ_CAN_RECORD 11u

static int fuzz_can_frame(fuzz_in_t *in, cm_can_frame_t *f)
{
    if (fuzz_left(in) < FUZZ_CAN_RECORD)
        return 0;
    f->id = (uint16_t)(fuzz_u16(in) & 0x7FFu);
    uint8_t ctl = fuzz_u8(in);
    f->dlc = (uint8_t)(ctl & 0x7Fu);
    for (int i = 0; i < 8; i++)
        f->data[i] = fuzz_u8(in);
    if (ctl & 0x80u) {
        uint8_t b[9] = {(uint8_t)(f->id & 0xFF), (uint8_t)(f->id >> 8)};
        memcpy(b + 2, f->data + 1, 7);
        f->data[0] = ref_crc8(b, 9);
    }
    return 1;
}

/* The receiver's E2E state as the DBC describes it: per ID, the counter of
 * the last frame with a good DLC and CRC (it resynchronises on each). */
typedef struct {
    int seen;
    unsigned last;
} ref_e2e_t;

/* The reason a frame of a known ID must be rejected for before its values
 * are looked at, or -1 if the E2E layer must pass it. Updates the model. */
static int ref_e2e(ref_e2e_t *st, const cm_can_frame_t *f)
{
    if (f->dlc != CM_CAN_DLC)
        return CM_CAN_REJ_DLC;
    if (!ref_crc_ok(f))
        return CM_CAN_REJ_CRC;
    unsigned counter = f->data[1] & 0x0Fu;
    int was = st->seen;
    unsigned last = st->last;
    st->seen = 1;
    st->last = counter;
    if (was && counter != ((last + 1u) & 0x0Fu))
        return CM_CAN_REJ_COUNTER;
    return -1;
}

/* Bytes 1..7 less the counter nibble: what the sender's packing decides. */
static int same_payload(const uint8_t *a, const uint8_t *b)
{
    return (a[1] & 0xF0u) == (b[1] & 0xF0u) && memcmp(a + 2, b + 2, 6) == 0;
}

static void check_reject(int r, enum cm_can_reject why, int want, const uint32_t *before,
                         const uint32_t *after, const cm_can_frame_t *f)
{
    if (want >= 0) {
        FUZZ_CHECK(r == CM_CAN_RX_REJECTED && (int)why == want,
                   "id 0x%03x dlc %u: result %d reason %d, want reason %d", f->id, f->dlc, r, (int)why, want);
    }
    for (int k = 0; k < CM_CAN_REJ_KINDS; k++) {
        uint32_t d = after[k] - before[k];
        int counted = r == CM_CAN_RX_REJECTED && k == (int)why;
        FUZZ_CHECK(d == (counted && before[k] != UINT32_MAX ? 1u : 0u), "reject count %d moved by %u", k, d);
    }
}

#endif
