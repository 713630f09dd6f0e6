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
 * it returns the saturated sign of n, never traps. */
static inline int64_t cm_div_round64(int64_t n, int64_t d)
{
    if (d == 0)
        return n > 0 ? INT64_MAX : (n < 0 ? INT64_MIN : 0);
    if (d == -1)
        return n == INT64_MIN ? INT64_MAX : -n;
    int64_t q = n / d;
    int64_t r = n % d;
    /* |r| < |d|; compare 2|r| >= |d| without overflowing */
    uint64_t ar = r < 0 ? (uint64_t)0 - (uint64_t)r : (uint64_t)r;
    uint64_t ad = d < 0 ? (uint64_t)0 - (uint64_t)d : (uint64_t)d;
    if (ar >= ad - ar)
        q += ((n < 0) != (d < 0)) ? -1 : 1;
    return q;
}

/* n / d rounded to nearest into int32, saturating. */
static inline int32_t cm_div_round32(int64_t n, int64_t d)
{
    return cm_sat32(cm_div_round64(n, d));
}

#endif
