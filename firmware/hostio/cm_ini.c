/* The host programs' INI line reader around libinih (cm_ini.h). */
#include "cmhost/cm_ini.h"
#include "cmhost/cm_fail.h"

#include <ctype.h>
#include <errno.h>
#include <ini.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <sys/types.h>

typedef struct {
    const cm_ini_reader_t *r;
    FILE *f;
    int line;                    /* of the line last handed to inih */
    int line_indented;           /* it began with whitespace (a continuation) */
    char section[INI_MAX_LINE];  /* of the last header read */
    char prev_key[INI_MAX_LINE]; /* the last key since that header, "" = none */
    int too_long;                /* first line that did not fit inih's buffer, 0 = none */
    size_t too_long_len;
    int nul_line; /* first line holding a NUL byte, 0 = none */
    int read_errno;
    char *buf; /* getline's */
    size_t cap;
    int err_line; /* of the first error found here or by the caller's fn, 0 = none */
    char why[512];
} read_t;

static int in_names(const char *s, const char *const *names)
{
    for (; names && *names; names++)
        if (!strcmp(s, *names))
            return 1;
    return 0;
}

/* Edit distance of two short names, ignoring case (enough to say "did you
 * mean" for a typo or a capital). */
int cm_ini_name_distance(const char *a, const char *b)
{
    size_t la = strlen(a), lb = strlen(b);
    if (la > 31 || lb > 31)
        return 99;
    int d[32][32];
    for (size_t i = 0; i <= la; i++)
        d[i][0] = (int)i;
    for (size_t j = 0; j <= lb; j++)
        d[0][j] = (int)j;
    for (size_t i = 1; i <= la; i++)
        for (size_t j = 1; j <= lb; j++) {
            int c = tolower((unsigned char)a[i - 1]) != tolower((unsigned char)b[j - 1]);
            int v = d[i - 1][j - 1] + c;
            if (d[i - 1][j] + 1 < v)
                v = d[i - 1][j] + 1;
            if (d[i][j - 1] + 1 < v)
                v = d[i][j - 1] + 1;
            d[i][j] = v;
        }
    return d[la][lb];
}

/* The caller's fn saw an item; its refusal is the error at this line. */
static int deliver(read_t *rd, const cm_ini_item_t *item)
{
    rd->why[0] = '\0';
    if (rd->r->fn(rd->r->ctx, item, rd->why, sizeof rd->why) == 0)
        return 0;
    if (!rd->why[0])
        snprintf(rd->why, sizeof rd->why, "refused");
    rd->err_line = rd->line;
    return -1;
}

/* A header line: a known section, or an error naming the likely one.
 * Checked on the header line itself (not in inih's handler), so an empty
 * misspelled section is caught too. */
static void header(read_t *rd, const char *name)
{
    snprintf(rd->section, sizeof rd->section, "%s", name);
    rd->prev_key[0] = '\0'; /* inih starts no continuation after a header */
    const char *const *known = rd->r->sections;
    if (!in_names(name, known)) {
        const char *best = NULL;
        int best_d = 3;
        for (const char *const *c = known; c && *c; c++) {
            int d = cm_ini_name_distance(name, *c);
            if (d < best_d)
                best_d = d, best = *c;
        }
        char hint[96] = "";
        if (best)
            snprintf(hint, sizeof hint, " (did you mean [%s]?%s)", best,
                     strcasecmp(best, name) ? "" : " section names are case-sensitive");
        snprintf(rd->why, sizeof rd->why, "unknown section [%.100s]%s", name, hint);
        rd->err_line = rd->line;
        return;
    }
    const cm_ini_item_t item = {name, NULL, NULL, rd->line, 0};
    deliver(rd, &item);
}

/* inih's reader: one line per call, counted. */
static char *read_line(char *str, int num, void *stream)
{
    read_t *rd = stream;
    if (rd->err_line)
        return NULL;
    errno = 0;
    ssize_t n = getline(&rd->buf, &rd->cap, rd->f);
    if (n < 0) {
        if (ferror(rd->f))
            rd->read_errno = errno ? errno : EIO;
        return NULL;
    }
    rd->line++;
    if (memchr(rd->buf, '\0', (size_t)n)) {
        rd->nul_line = rd->line;
        return NULL;
    }
    size_t len = (size_t)n;
    if (len > 0 && rd->buf[len - 1] == '\n')
        len--;
    if (len > 0 && rd->buf[len - 1] == '\r')
        len--;
    if (len + 1 > (size_t)num) {
        rd->too_long = rd->line;
        rd->too_long_len = len;
        return NULL;
    }
    memcpy(str, rd->buf, len);
    str[len] = '\0';
    rd->line_indented = str[0] == ' ' || str[0] == '\t';
    const char *s = str;
    while (isspace((unsigned char)*s))
        s++;
    if (*s == '[') {
        const char *end = strchr(s + 1, ']');
        char name[INI_MAX_LINE];
        if (end && (size_t)(end - s - 1) < sizeof name) {
            memcpy(name, s + 1, (size_t)(end - s - 1));
            name[end - s - 1] = '\0';
            header(rd, name);
            if (rd->err_line)
                return NULL;
        }
    }
    return str;
}

static int on_key(void *user, const char *section, const char *key, const char *value)
{
    read_t *rd = user;
    if (rd->err_line)
        return 1; /* keep only the first error */
    if (!section[0]) {
        snprintf(rd->why, sizeof rd->why, "%.100s: key outside any section", key);
        rd->err_line = rd->line;
        return 0;
    }
    /* inih's multi-line value: an indented line after a key of this section
     * comes again under that key (an indented first key is a key) */
    const int continuation = rd->line_indented && rd->prev_key[0] && !strcmp(key, rd->prev_key);
    snprintf(rd->prev_key, sizeof rd->prev_key, "%s", key);
    const cm_ini_item_t item = {section, key, value, rd->line, continuation};
    return deliver(rd, &item) == 0;
}

int cm_ini_read(const char *path, const cm_ini_reader_t *r, char *err, size_t err_len)
{
    read_t rd;
    memset(&rd, 0, sizeof rd);
    rd.r = r;
    rd.f = fopen(path, "r");
    if (!rd.f) {
        return cm_fail(err, err_len, "%s: cannot open: %s", path, strerror(errno));
    }
    struct stat st;
    if (fstat(fileno(rd.f), &st) == 0 && S_ISDIR(st.st_mode)) {
        fclose(rd.f);
        return cm_fail(err, err_len, "%s: is a directory, not %s", path, r->what);
    }
    int syntax = ini_parse_stream(read_line, &rd, on_key, &rd);
    fclose(rd.f);
    free(rd.buf);
    if (rd.read_errno) {
        return cm_fail(err, err_len, "%s:%d: cannot read: %s", path, rd.line + 1, strerror(rd.read_errno));
    }
    if (rd.nul_line) {
        return cm_fail(err, err_len, "%s:%d: the line holds a NUL byte (not a text file?)", path,
                       rd.nul_line);
    }
    if (rd.too_long) {
        return cm_fail(err, err_len, "%s:%d: line of %zu characters is longer than %d characters%s", path,
                       rd.too_long, rd.too_long_len, INI_MAX_LINE - 1,
                       in_names(rd.section, r->list_sections) ? " (continue a list on an indented line)"
                                                              : "");
    }
    /* the first error in the file: inih goes on past a syntax error */
    if (rd.err_line && (syntax == 0 || syntax >= rd.err_line)) {
        return cm_fail(err, err_len, "%s:%d: %s", path, rd.err_line, rd.why);
    }
    if (syntax != 0) {
        return cm_fail(err, err_len, "%s:%d: syntax error (expected [section] or key = value)", path, syntax);
    }
    return rd.line;
}
