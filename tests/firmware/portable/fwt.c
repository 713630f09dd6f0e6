/* The portable harness: checks, formatting, the runner. */
#include "fwt.h"

char *fwt_fmt_i64(char *buf, int64_t v)
{
    char tmp[24];
    int n = 0;
    uint64_t u = v < 0 ? (uint64_t)0 - (uint64_t)v : (uint64_t)v;
    do {
        tmp[n++] = (char)('0' + (int)(u % 10u));
        u /= 10u;
    } while (u);
    char *p = buf;
    if (v < 0)
        *p++ = '-';
    while (n)
        *p++ = tmp[--n];
    *p = 0;
    return buf;
}

char *fwt_fmt_hex32(char *buf, uint32_t v)
{
    const char *hex = "0123456789abcdef";
    buf[0] = '0';
    buf[1] = 'x';
    for (int i = 0; i < 8; i++)
        buf[2 + i] = hex[(v >> (28 - 4 * i)) & 15u];
    buf[10] = 0;
    return buf;
}

static void report(fwt_t *t, const char *file, int line, const char *expr)
{
    char num[24];
    t->print("  FAIL ");
    t->print(t->case_name);
    t->print(" ");
    t->print(file);
    t->print(":");
    t->print(fwt_fmt_i64(num, line));
    t->print(": ");
    t->print(expr);
}

void fwt_check(fwt_t *t, int ok, const char *expr, const char *file, int line)
{
    t->checks++;
    if (ok)
        return;
    t->failures++;
    report(t, file, line, expr);
    t->print("\n");
}

void fwt_check_eq(fwt_t *t, int64_t got, int64_t want, const char *expr, const char *file, int line)
{
    t->checks++;
    if (got == want)
        return;
    char num[24];
    t->failures++;
    report(t, file, line, expr);
    t->print(" (got ");
    t->print(fwt_fmt_i64(num, got));
    t->print(", want ");
    t->print(fwt_fmt_i64(num, want));
    t->print(")\n");
}

unsigned fwt_run_all(void (*print)(const char *s))
{
    unsigned passed = 0, failed = 0;
    char num[24];
    for (unsigned i = 0; i < fwt_n_cases; i++) {
        fwt_t t = {fwt_cases[i].name, 0, 0, print};
        fwt_cases[i].fn(&t);
        print(t.failures ? "FAIL " : "ok   ");
        print(fwt_cases[i].name);
        print(" (");
        print(fwt_fmt_i64(num, t.checks));
        print(" checks)\n");
        if (t.failures)
            failed++;
        else
            passed++;
    }
    uint32_t steps = 0;
    uint32_t crc = fwt_vectors_crc(&steps);
    print("vectors: ");
    print(fwt_fmt_i64(num, steps));
    print(" steps, crc32 ");
    print(fwt_fmt_hex32(num, crc));
    print("\n");
    print(fwt_fmt_i64(num, passed));
    print(" passed, ");
    print(fwt_fmt_i64(num, failed));
    print(" failed\n");
    return failed;
}
