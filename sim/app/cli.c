#include "cli.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int cs_cli_bad(const char *prog, const char *fmt, ...)
{
    fprintf(stderr, "%s: ", prog);
    va_list ap;
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fprintf(stderr, "\n(%s --help for usage)\n", prog);
    return 2;
}

int cs_cli_option_error(const char *prog, int c, char *const argv[], const struct option *longopts)
{
    const char *arg = argv[optind - 1];
    if (strncmp(arg, "--", 2) != 0) /* a short option: optopt, arg may be its cluster */
        return cs_cli_bad(prog, "unknown option '-%c'", optopt > 0 && optopt < 256 ? optopt : '?');
    const char *name = arg + 2;
    const size_t len = strcspn(name, "=");
    /* the long options this one names exactly or abbreviates */
    char names[256] = "";
    size_t used = 0;
    int n = 0;
    const struct option *match = NULL;
    for (const struct option *o = longopts; o->name; o++)
        if (!strncmp(o->name, name, len)) {
            if (strlen(o->name) == len) {
                match = o, n = 1;
                break;
            }
            match = o;
            n++;
            int w = snprintf(names + used, sizeof names - used, "%s--%s", used ? ", " : "", o->name);
            if (w > 0 && (size_t)w < sizeof names - used)
                used += (size_t)w;
        }
    if (n > 1)
        return cs_cli_bad(prog, "option '--%.*s' is ambiguous (%s)", (int)len, name, names);
    if (n == 0)
        return cs_cli_bad(prog, "unknown option '%s'", arg);
    if (c == ':' || match->has_arg == required_argument)
        return cs_cli_bad(prog, "option '--%s' needs a value", match->name);
    return cs_cli_bad(prog, "option '--%s' takes no value ('%s')", match->name, arg);
}

void cs_cli_begin(cs_cli_t *cli, int first)
{
    cli->operand = cli->out = NULL;
    cli->status = 0;
    memset(cli->seen, 0, sizeof cli->seen);
    opterr = 0;
    optind = first;
}

int cs_cli_next(cs_cli_t *cli, int argc, char **argv)
{
    /* "-": operands in place (code 1), so "more than one scenario" names the
     * second; ":": a missing value is told from an unknown option */
    for (;;) {
        const int c = getopt_long(argc, argv, "-:h", cli->longopts, NULL);
        /* the later of two values would silently win */
        if (c > 1 && c != '?' && c != ':' && c != 'h' && c < CS_CLI_MAX_CODE && cli->seen[c]++) {
            const char *name = "?";
            for (const struct option *o = cli->longopts; o->name; o++)
                if (o->val == c)
                    name = o->name;
            cli->status = cs_cli_bad(cli->prog, "option '--%s' given twice (give each once)", name);
            return CS_CLI_EXIT;
        }
        if (c == -1 && !cli->operand)
            cli->status = cs_cli_bad(cli->prog, "no scenario file given");
        else if (c == -1 && !cli->out && !cli->no_out)
            cli->status = cs_cli_bad(cli->prog, "no output directory given (--out DIR)");
        else if (c == -1)
            return CS_CLI_END;
        else if (c == 1 && !cli->operand && !*optarg)
            cli->status = cs_cli_bad(cli->prog, "the scenario file name is empty");
        else if (c == 1 && !cli->operand) {
            cli->operand = optarg;
            continue;
        } else if (c == 'o' && !*optarg)
            cli->status = cs_cli_bad(cli->prog, "--out needs a folder name (it is empty)");
        else if (c == 'o') {
            cli->out = optarg;
            continue;
        } else if (c == 1)
            cli->status = cs_cli_bad(cli->prog, "more than one scenario given ('%s')", optarg);
        else if (c == 'h') {
            cli->usage(stdout);
            cli->status = 0;
        } else if (c == '?' || c == ':')
            cli->status = cs_cli_option_error(cli->prog, c, argv, cli->longopts);
        else
            return c;
        return CS_CLI_EXIT;
    }
}

int cs_cli_number(const char *s, double *out)
{
    char *e;
    errno = 0;
    double v = strtod(s, &e);
    if (e == s || *e || errno == ERANGE || !isfinite(v))
        return -1;
    *out = v;
    return 0;
}
