/* cablesim's command lines (main.c: run, envelope.c: envelope), parsed with
 * getopt_long: the one error convention of the program's argument parsing
 * and the number syntax of its flags. */
#ifndef CABLESIM_APP_CLI_H
#define CABLESIM_APP_CLI_H

#include <getopt.h>

/* The command line's one error convention: "PROG: message" and "(PROG --help
 * for usage)" on stderr, and 2, the exit status of a bad command line, which
 * the caller returns from main. */
int cs_cli_bad(const char *prog, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* What getopt_long's '?' or ':' (optstring starting "-:" or ":") at argv[optind - 1]
 * means: an unknown option, an abbreviation of several, a missing value, or a
 * value given to a flag that takes none; said with cs_cli_bad (returns 2). */
int cs_cli_option_error(const char *prog, int c, char *const argv[], const struct option *longopts);

/* A whole-string finite number: 0, or -1 (out unchanged). */
int cs_cli_number(const char *s, double *out);

#endif
