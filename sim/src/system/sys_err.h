/* The system layer's one error helper (sim/src/system, not a public API).
 *
 * Contract: a function that can fail takes (char *err, size_t err_len),
 * writes one line into it with set_err and returns -1; it returns 0 (or a
 * count) on success and leaves err untouched then. err may be NULL or
 * err_len 0: the caller wants no message, and set_err writes nothing. The
 * message says what was wrong in the caller's terms (the field, the bound,
 * the value) and the time where a run is under way; it is never a format
 * string of its own (pass it as "%s"). CHECK(cond, ...) is the test, the
 * message and the return in one, for functions with err and err_len in
 * scope. */
#ifndef CABLESIM_SYSTEM_SYS_ERR_H
#define CABLESIM_SYSTEM_SYS_ERR_H

#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>

static inline void set_err(char *err, size_t len, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static inline void set_err(char *err, size_t len, const char *fmt, ...)
{
    if (!err || !len)
        return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err, len, fmt, ap);
    va_end(ap);
}

#define CHECK(cond, ...)                                                                                     \
    do {                                                                                                     \
        if (!(cond)) {                                                                                       \
            set_err(err, err_len, __VA_ARGS__);                                                              \
            return -1;                                                                                       \
        }                                                                                                    \
    } while (0)

#endif
