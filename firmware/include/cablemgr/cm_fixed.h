/* Saturating fixed-point helpers for the firmware core. Every signal is an
 * int32 with a documented LSB; products and sums are formed in int64 and come
 * back to int32 through cm_sat32, so nothing wraps. All helpers are total
 * functions: no input (INT32_MIN, INT64_MIN, a zero divisor) is undefined. */
#ifndef CABLEMGR_CM_FIXED_H
#define CABLEMGR_CM_FIXED_H

#include <stdint.h>

static inline int32_t cm_sat32(int64_t x)
{
    if (x > INT32_MAX)
        return INT32_MAX;
    if (x < INT32_MIN)
        return INT32_MIN;
    return (int32_t)x;
}

static inline int32_t cm_add32(int32_t a, int32_t b)
{
    return cm_sat32((int64_t)a + b);
}

static inline int32_t cm_sub32(int32_t a, int32_t b)
{
    return cm_sat32((int64_t)a - b);
}

static inline int32_t cm_abs32(int32_t a)
{
    return a < 0 ? cm_sat32(-(int64_t)a) : a;
}

static inline int32_t cm_clamp32(int32_t x, int32_t lo, int32_t hi)
{
    return x < lo ? lo : (x > hi ? hi : x);
}

/* a + b saturating at the int64 range (no wrap, no UB). */
static inline int64_t cm_add64(int64_t a, int64_t b)
{
    int64_t r;
    if (__builtin_add_overflow(a, b, &r))
        return a > 0 ? INT64_MAX : INT64_MIN;
    return r;
}

/* a * b saturating at the int64 range. */
static inline int64_t cm_mul64(int64_t a, int64_t b)
{
    int64_t r;
    if (__builtin_mul_overflow(a, b, &r))
        return ((a < 0) != (b < 0)) ? INT64_MIN : INT64_MAX;
    return r;
}

/* n / d rounded to nearest, halves away from zero, saturating. A zero divisor
 * is guarded (it is a programming error the callers exclude by validation):
 * it returns the saturated sign of n, never traps. The division is done on
 * the magnitudes, so that a target without a 64-bit divider (the M0+) links
 * one helper, libgcc's unsigned one: its signed one wraps the unsigned in two
 * more calls, 24 B more stack at the deepest point of the image. Truncating
 * the magnitudes and restoring the sign is C's signed division exactly. */
static inline uint64_t cm_mag64(int64_t x)
{
    return x < 0 ? (uint64_t)0 - (uint64_t)x : (uint64_t)x;
}

/* The magnitude q <= 2^63 with the sign neg, saturating at the int64 range. */
static inline int64_t cm_signed64(uint64_t q, int neg)
{
    if (neg)
        return q > (uint64_t)INT64_MAX ? INT64_MIN : -(int64_t)q;
    return q > (uint64_t)INT64_MAX ? INT64_MAX : (int64_t)q;
}

static inline int64_t cm_div_round64(int64_t n, int64_t d)
{
    if (d == 0)
        return n > 0 ? INT64_MAX : (n < 0 ? INT64_MIN : 0);
    uint64_t an = cm_mag64(n), ad = cm_mag64(d);
    uint64_t q = an / ad, r = an % ad;
    /* r < ad; compare 2r >= ad without overflowing */
    if (r >= ad - r)
        q++;
    return cm_signed64(q, (n < 0) != (d < 0));
}

/* n / d truncated toward zero (C's division) on the magnitudes, as above;
 * d != 0. */
static inline int64_t cm_div_trunc64(int64_t n, int64_t d)
{
    return cm_signed64(cm_mag64(n) / cm_mag64(d), (n < 0) != (d < 0));
}

/* n / d rounded to nearest into int32, saturating. One copy for the core
 * (cm_law.c): as a static inline each file kept its own out-of-line copy,
 * 150-180 B each on the M0+, whose flash is at its budget. */
int32_t cm_div_round32(int64_t n, int64_t d);

#endif
