/* Shared by the libFuzzer harnesses: a reader over the fuzzer's bytes that
 * yields 0 once they run out (so every input is a complete run), and the
 * oracle's failure, which aborts so libFuzzer keeps the input. */
#ifndef CABLEMGR_FUZZ_UTIL_H
#define CABLEMGR_FUZZ_UTIL_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

typedef struct {
    const uint8_t *p;
    size_t n;
} fuzz_in_t;

static inline size_t fuzz_left(const fuzz_in_t *in)
{
    return in->n;
}

static inline uint8_t fuzz_u8(fuzz_in_t *in)
{
    if (!in->n)
        return 0;
    in->n--;
    return *in->p++;
}

static inline uint16_t fuzz_u16(fuzz_in_t *in)
{
    uint16_t lo = fuzz_u8(in);
    return (uint16_t)(lo | (uint16_t)fuzz_u8(in) << 8);
}

static inline uint32_t fuzz_u32(fuzz_in_t *in)
{
    uint32_t lo = fuzz_u16(in);
    return lo | (uint32_t)fuzz_u16(in) << 16;
}

static inline int32_t fuzz_i32(fuzz_in_t *in)
{
    uint32_t u = fuzz_u32(in);
    /* two's complement without an implementation-defined conversion */
    return u <= INT32_MAX ? (int32_t)u : -(int32_t)(~u) - 1;
}

/* The oracle failed: say why, then abort (libFuzzer saves the input; the
 * replay driver names it). */
#define FUZZ_CHECK(cond, ...)                                                                                \
    do {                                                                                                     \
        if (!(cond)) {                                                                                       \
            fprintf(stderr, "%s:%d: oracle failed: %s: ", __FILE__, __LINE__, #cond);                        \
            fprintf(stderr, __VA_ARGS__);                                                                    \
            fputc('\n', stderr);                                                                             \
            abort();                                                                                         \
        }                                                                                                    \
    } while (0)

#endif
