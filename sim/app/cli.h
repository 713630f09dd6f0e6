/* cablesim's command lines (main.c: run, envelope.c: envelope), parsed with
 * getopt_long: the one error convention of the program's argument parsing
 * and the number syntax of its flags. */
#ifndef CABLESIM_APP_CLI_H
#define CABLESIM_APP_CLI_H

#include <getopt.h>
#include <stdio.h>

/* The command line's one error convention: "PROG: message" and "(PROG --help
 * for usage)" on stderr, and 2, the exit status of a bad command line, which
 * the caller returns from main. */
int cs_cli_bad(const char *prog, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* What getopt_long's '?' or ':' (optstring starting "-:" or ":") at argv[optind - 1]
 * means: an unknown option, an abbreviation of several, a missing value, or a
 * value given to a flag that takes none; said with cs_cli_bad (returns 2). */
int cs_cli_option_error(const char *prog, int c, char *const argv[], const struct option *longopts);

/* One command line being read: getopt_long over argv from first, the one
 * operand (SCENARIO) and --out DIR (longopts' val 'o'), both required (--out
 * unless no_out),
 * collected, --help/-h (val 'h') and every bad option answered; an option
 * given twice (--n 20 --n 30) and an empty --out are refused. */
#define CS_CLI_MAX_CODE 512 /* option codes (getopt's val) are below it */
typedef struct {
    const char *prog;
    const struct option *longopts;
    void (*usage)(FILE *f);
    const char *operand; /* the scenario */
    const char *out;     /* --out DIR */
    int no_out;          /* 1: the command takes no --out */
    int status;          /* with CS_CLI_EXIT: the exit status (0 after --help, 2 after an error) */
    unsigned char seen[CS_CLI_MAX_CODE]; /* each option's code given once: a repeat is an error */
} cs_cli_t;

enum { CS_CLI_END = -1, CS_CLI_EXIT = -2 };

/* Starts reading argv at argv[first] (optind, opterr and getopt's state). */
void cs_cli_begin(cs_cli_t *cli, int first);

/* The next option's code (its value in optarg) for the caller's switch;
 * CS_CLI_END when all are read and the scenario and --out were given;
 * CS_CLI_EXIT (cli->status to return from main) after --help or a bad
 * command line, which it has answered itself. */
int cs_cli_next(cs_cli_t *cli, int argc, char **argv);

/* A whole-string finite number: 0, or -1 (out unchanged). */
int cs_cli_number(const char *s, double *out);

#endif
