/* The host code's one error helper: the host library (cmhost/), the node
 * (firmware/port/host) and the simulator's links report an error through it.
 *
 * Contract: cm_fail(err, err_len, fmt, ...) formats the message as printf
 * does into err, truncated to err_len - 1 characters and always terminated;
 * err may be NULL or err_len 0 when the caller wants no message. It returns
 * -1, the value every function of these layers returns on an error, so a
 * failure reads `return cm_fail(err, err_len, "...", ...);`. A message says
 * what failed and why, with the values involved (a file:line first where
 * there is one); it has no program-name prefix, no trailing period and no
 * newline: the program that prints it adds "cablemgr-node: " or "cablesim: ".
 * Header only (static inline), so every library of these layers has it
 * without another link dependency. */
#ifndef CABLEMGR_CM_FAIL_H
#define CABLEMGR_CM_FAIL_H

#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>

static inline int cm_fail(char *err, size_t err_len, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static inline int cm_fail(char *err, size_t err_len, const char *fmt, ...)
{
    if (err && err_len) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err, err_len, fmt, ap);
        va_end(ap);
    }
    return -1;
}

#endif
