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
    if (optopt > 0 && optopt < 256) /* a short option */
        return c == ':' ? cs_cli_bad(prog, "option '-%c' needs a value", optopt)
                        : cs_cli_bad(prog, "unknown option '-%c'", optopt);
    const char *arg = argv[optind - 1];
    if (strncmp(arg, "--", 2) != 0)
        return cs_cli_bad(prog, "unknown option '%s'", arg);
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
