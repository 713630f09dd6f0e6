/* A tiny test harness the firmware's portable tests share between the host
 * (CMocka wrapper, host runner) and the emulated MCU (semihosting runner):
 * integer only, no libc beyond what a freestanding target has. */
#ifndef FWT_H
#define FWT_H

#include <stdint.h>

typedef struct {
    const char *case_name;
    unsigned checks;
    unsigned failures;
    void (*print)(const char *s); /* where failure messages go */
} fwt_t;

void fwt_check(fwt_t *t, int ok, const char *expr, const char *file, int line);
void fwt_check_eq(fwt_t *t, int64_t got, int64_t want, const char *expr, const char *file, int line);
#define FWT_CHECK(t, cond) fwt_check((t), (cond) != 0, #cond, __FILE__, __LINE__)
#define FWT_EQ(t, got, want)                                                                                 \
    fwt_check_eq((t), (int64_t)(got), (int64_t)(want), #got " == " #want, __FILE__, __LINE__)

typedef struct {
    const char *name;
    void (*fn)(fwt_t *t);
} fwt_case_t;

extern const fwt_case_t fwt_cases[];
extern const unsigned fwt_n_cases;

/* Decimal/hex formatting without printf (for the target). */
char *fwt_fmt_i64(char *buf, int64_t v);
char *fwt_fmt_hex32(char *buf, uint32_t v);

/* The scripted vector run: every output field of every step folded into a
 * CRC-32. Same inputs -> same number on every machine that runs the core. */
uint32_t fwt_vectors_crc(uint32_t *steps);

/* Runs every case and the vectors, printing one line per case, the vector
 * CRC and "N passed, N failed". Returns the number of failed cases. */
unsigned fwt_run_all(void (*print)(const char *s));

#endif
