/* INI configuration of the controller (host only). */
#include "cmhost/cm_config.h"

#include <ctype.h>
#include <errno.h>
#include <ini.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <sys/types.h>

static int fail(char *err, size_t err_len, const char *fmt, ...)
{
    if (err && err_len) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err, err_len, fmt, ap);
        va_end(ap);
    }
    return -1;
}

/* A whole-string finite decimal number. */
static int parse_number(const char *s, double *out)
{
    while (*s == ' ' || *s == '\t')
        s++;
    if (!*s)
        return 0;
    char *end;
    double x = strtod(s, &end);
    if (end == s)
        return 0;
    while (*end == ' ' || *end == '\t')
        end++;
    if (*end || !isfinite(x))
        return 0;
    *out = x;
    return 1;
}

typedef struct {
    const char *key;
    double scale; /* LSBs per SI unit */
    double lo, hi;
    int lo_open, hi_open; /* 1: bound excluded */
    int integer;          /* the SI value must be a whole number */
    size_t offset;        /* of the int32_t/uint16_t field in cm_params_t */
    int is_u16;
} scalar_key_t;

#define OFF(f) offsetof(cm_params_t, f)
static const scalar_key_t controller_keys[] = {
    {"kt_mps_per_n", 1e9, 0, 1, 1, 0, 0, OFF(kt_nmps_per_n), 0},
    {"ki_mps_per_ns", 1e12, 0, 2e-3, 0, 0, 0, OFF(ki_pmps_per_ns), 0},
    {"integrator_limit_mps", 1e6, 0, CM_SIG_MAX_SI(CM_SIG_PAYOUT_RATE_CMD_UMPS), 0, 0, 0, OFF(int_limit_umps),
     0},
    {"rate_max_mps", 1e6, 0, CM_SIG_MAX_SI(CM_SIG_PAYOUT_RATE_CMD_UMPS), 1, 0, 0, OFF(rate_max_umps), 0},
    {"kv_per_s", 1e6, 0, 1, 1, 0, 0, OFF(kv_uhz), 0},
    {"speed_limit_mps", 1e6, 0, CM_SIG_MAX_SI(CM_SIG_VEHICLE_SPEED_CMD_UMPS), 1, 0, 0, OFF(speed_limit_umps),
     0},
    {"render_n", 100, 0, CM_SIG_MAX_SI(CM_SIG_TENSION_CN), 1, 0, 0, OFF(render_cn), 0},
    {"render_hysteresis_n", 100, 0, CM_SIG_MAX_SI(CM_SIG_TENSION_CN), 0, 0, 0, OFF(render_hyst_cn), 0},
    {"scope_min_m", 1000, 0, CM_SIG_MAX_SI(CM_SIG_SCOPE_MM), 0, 0, 0, OFF(scope_min_mm), 0},
    {"scope_max_m", 1000, 0, CM_SIG_MAX_SI(CM_SIG_SCOPE_MM), 1, 0, 0, OFF(scope_max_mm), 0},
    {"scope_jump_max_m", 1000, 0, CM_SIG_MAX_SI(CM_SIG_SCOPE_MM), 1, 0, 0, OFF(scope_jump_max_mm), 0},
    {"stale_periods", 1, 1, 1000, 0, 0, 1, OFF(stale_periods), 1},
    {"clear_periods", 1, 1, 1000, 0, 0, 1, OFF(clear_periods), 1},
};

static int set_scalar(cm_params_t *p, const scalar_key_t *k, const char *value, char *err, size_t err_len)
{
    double x;
    if (!parse_number(value, &x))
        return fail(err, err_len, "[controller] %s: '%s' is not a finite number", k->key, value);
    if ((k->lo_open ? x <= k->lo : x < k->lo) || (k->hi_open ? x >= k->hi : x > k->hi))
        return fail(err, err_len, "[controller] %s: %g outside %c%g, %g%c", k->key, x, k->lo_open ? '(' : '[',
                    k->lo, k->hi, k->hi_open ? ')' : ']');
    if (k->integer && x != floor(x))
        return fail(err, err_len, "[controller] %s: %g is not a whole number", k->key, x);
    long long v = llround(x * k->scale);
    /* a value the user wrote as non-zero must not arrive as 0 */
    if ((k->lo_open || x != 0) && v == 0)
        return fail(err, err_len, "[controller] %s: %g rounds to 0 at the firmware's resolution (%g)", k->key,
                    x, 1.0 / k->scale);
    char *base = (char *)p;
    if (k->is_u16) {
        uint16_t u = (uint16_t)v;
        memcpy(base + k->offset, &u, sizeof u);
    } else {
        int32_t i = (int32_t)v;
        memcpy(base + k->offset, &i, sizeof i);
    }
    return 0;
}

typedef struct {
    const char *key;
    double scale, lo, hi;
    unsigned max_n;
} list_key_t;

/* scale, lo, hi of a list in the SI unit of its signal's row (cm_signals.h) */
#define SIG_SCALE_LO_HI(row)                                                                                 \
    (double)CM_SIG_LSB_DEN(row) / CM_SIG_LSB_NUM(row), CM_SIG_MIN_SI(row), CM_SIG_MAX_SI(row)
static const list_key_t table_keys[] = {
    {"speed_mps", SIG_SCALE_LO_HI(CM_SIG_SHIP_SPEED_MMPS), CM_GOAL_MAX_AXIS},
    {"depth_m", SIG_SCALE_LO_HI(CM_SIG_VEHICLE_DEPTH_CM), CM_GOAL_MAX_AXIS},
    {"lateral_m", SIG_SCALE_LO_HI(CM_SIG_LATERAL_OFFSET_DM), CM_GOAL_MAX_LATERAL},
    {"scope_m", SIG_SCALE_LO_HI(CM_SIG_SCOPE_MM), CM_GOAL_MAX_POINTS},
    {"tension_n", SIG_SCALE_LO_HI(CM_SIG_TENSION_CN), CM_GOAL_MAX_POINTS},
};

static void list_target(cm_goal_table_t *g, unsigned which, int32_t **vals, uint8_t **count)
{
    switch (which) {
    case 0:
        *vals = g->speed_mmps, *count = &g->n_speed;
        break;
    case 1:
        *vals = g->depth_cm, *count = &g->n_depth;
        break;
    case 2:
        *vals = g->lateral_dm, *count = &g->n_lateral;
        break;
    case 3:
        *vals = g->scope_mm, *count = &g->n_scope;
        break;
    default:
        *vals = g->tension_cn, *count = &g->n_tension;
        break;
    }
}

/* Parses a comma-separated list into the table; append = continue a list. */
static int set_list(cm_params_t *p, unsigned which, const char *value, int append, char *err, size_t err_len)
{
    const list_key_t *k = &table_keys[which];
    int32_t *vals;
    uint8_t *count;
    list_target(&p->goal, which, &vals, &count);
    unsigned n = append ? *count : 0;
    int32_t tmp[CM_GOAL_MAX_POINTS]; /* p changes only if the whole value is good */
    memcpy(tmp, vals, sizeof tmp[0] * (n < k->max_n ? n : k->max_n));
    char buf[1024];
    if (strlen(value) >= sizeof buf)
        return fail(err, err_len, "[goal_table] %s: value too long", k->key);
    strcpy(buf, value);
    char *save = NULL;
    unsigned items = 0;
    for (char *tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
        while (*tok == ' ' || *tok == '\t')
            tok++;
        for (char *e = tok + strlen(tok); e > tok && (e[-1] == ' ' || e[-1] == '\t');)
            *--e = 0;
        if (!*tok)
            return fail(err, err_len, "[goal_table] %s: empty item in '%s'", k->key, value);
        double x;
        if (!parse_number(tok, &x))
            return fail(err, err_len, "[goal_table] %s: item %u '%s' is not a finite number", k->key, n + 1,
                        tok);
        if (x < k->lo || x > k->hi)
            return fail(err, err_len, "[goal_table] %s: item %u = %g outside [%g, %g]", k->key, n + 1, x,
                        k->lo, k->hi);
        if (n >= k->max_n)
            return fail(err, err_len, "[goal_table] %s: more than %u values", k->key, k->max_n);
        long long v = llround(x * k->scale);
        if (x != 0 && v == 0)
            return fail(err, err_len,
                        "[goal_table] %s: item %u = %g rounds to 0 at the firmware's resolution (%g)", k->key,
                        n + 1, x, 1.0 / k->scale);
        tmp[n++] = (int32_t)v;
        items++;
    }
    /* an empty item ("1,,2") is a typo, not a value; one trailing comma is
     * allowed where a list continues on the next line */
    size_t commas = 0;
    for (const char *c = value; *c; c++)
        commas += *c == ',';
    const char *e = value + strlen(value);
    while (e > value && (e[-1] == ' ' || e[-1] == '\t'))
        e--;
    size_t trailing = (e > value && e[-1] == ',') ? 1 : 0;
    if (items == 0 || commas + 1 - trailing != items)
        return fail(err, err_len, "[goal_table] %s: empty item in '%s'", k->key, value);
    memcpy(vals, tmp, sizeof tmp[0] * n);
    *count = (uint8_t)n;
    return 0;
}

static int config_apply(cm_params_t *p, const char *section, const char *key, const char *value, int cont,
                        char *err, size_t err_len)
{
    if (!p || !section || !key || !value)
        return fail(err, err_len, "missing argument");
    if (strcmp(section, "controller") == 0) {
        for (size_t i = 0; i < sizeof controller_keys / sizeof controller_keys[0]; i++) {
            if (strcmp(key, controller_keys[i].key) == 0) {
                if (cont)
                    return fail(err, err_len, "[controller] %s: continuation line on a single value", key);
                return set_scalar(p, &controller_keys[i], value, err, err_len);
            }
        }
        return fail(err, err_len, "[controller] %s: unknown key", key);
    }
    if (strcmp(section, "goal_table") == 0) {
        for (unsigned i = 0; i < sizeof table_keys / sizeof table_keys[0]; i++) {
            if (strcmp(key, table_keys[i].key) == 0)
                return set_list(p, i, value, cont, err, err_len);
        }
        return fail(err, err_len, "[goal_table] %s: unknown key", key);
    }
    return 1;
}

int cm_config_set(cm_params_t *p, const char *section, const char *key, const char *value, char *err,
                  size_t err_len)
{
    return config_apply(p, section, key, value, 0, err, err_len);
}

/* ---- file loading: a line-counting reader around inih ------------------- */

/* The simulator's sections of a scenario file (sim/app/scenario.c): read by
 * cablesim, skipped here. Any other section is a mistake in the file. */
static const char *const SCENARIO_SECTIONS[] = {"run",     "cable",      "ship",     "uuv", "winch",
                                                "current", "constraint", "commands", NULL};

const char *const *cm_config_scenario_sections(void)
{
    return SCENARIO_SECTIONS;
}

#define N_CTRL_KEYS (sizeof controller_keys / sizeof controller_keys[0])
#define N_TABLE_KEYS (sizeof table_keys / sizeof table_keys[0])

typedef struct {
    FILE *f;
    int line;          /* number of the line last handed to inih */
    int line_indented; /* it began with whitespace (a continuation) */
    int too_long;
    size_t too_long_len;
    int nul_line;
    int read_errno;
    char *buf; /* getline's */
    size_t cap;
    cm_params_t *p;
    char msg[256];
    int err_line;
    int ctrl_line[N_CTRL_KEYS]; /* where each key was given, 0 = not */
    int table_line[N_TABLE_KEYS];
    int ctrl_header, table_header; /* last [controller] / [goal_table] header line */
} load_t;

static int in_names(const char *s, const char *const *names)
{
    for (; *names; names++)
        if (!strcmp(s, *names))
            return 1;
    return 0;
}

/* Edit distance ignoring case, for "did you mean". */
static int name_distance(const char *a, const char *b)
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

/* A header line: ours, the simulator's, or an error naming the likely one.
 * Checked here, not in the handler, so an empty misspelled section is caught. */
static void check_section(load_t *ld, const char *name)
{
    static const char *const OURS[] = {"controller", "goal_table", NULL};
    if (!strcmp(name, "controller"))
        ld->ctrl_header = ld->line;
    if (!strcmp(name, "goal_table"))
        ld->table_header = ld->line;
    if (in_names(name, OURS) || in_names(name, SCENARIO_SECTIONS))
        return;
    const char *best = NULL;
    int best_d = 3;
    for (int k = 0; k < 2; k++)
        for (const char *const *c = k ? SCENARIO_SECTIONS : OURS; *c; c++) {
            int d = name_distance(name, *c);
            if (d < best_d)
                best_d = d, best = *c;
        }
    char hint[96] = "";
    if (best)
        snprintf(hint, sizeof hint, " (did you mean [%s]?%s)", best,
                 strcasecmp(best, name) ? "" : " section names are case-sensitive");
    snprintf(ld->msg, sizeof ld->msg, "unknown section [%.100s]%s", name, hint);
    ld->err_line = ld->line;
}

static char *reader(char *str, int num, void *stream)
{
    load_t *ld = stream;
    if (ld->err_line)
        return NULL;
    errno = 0;
    ssize_t n = getline(&ld->buf, &ld->cap, ld->f);
    if (n < 0) {
        if (ferror(ld->f))
            ld->read_errno = errno ? errno : EIO;
        return NULL;
    }
    ld->line++;
    if (memchr(ld->buf, '\0', (size_t)n)) {
        ld->nul_line = ld->line;
        return NULL;
    }
    size_t len = (size_t)n;
    if (len > 0 && ld->buf[len - 1] == '\n')
        len--;
    if (len > 0 && ld->buf[len - 1] == '\r')
        len--;
    if (len + 1 > (size_t)num) {
        ld->too_long = ld->line;
        ld->too_long_len = len;
        return NULL;
    }
    memcpy(str, ld->buf, len);
    str[len] = '\0';
    ld->line_indented = str[0] == ' ' || str[0] == '\t';
    const char *s = str;
    while (*s == ' ' || *s == '\t')
        s++;
    if (*s == '[') {
        const char *end = strchr(s + 1, ']');
        char name[INI_MAX_LINE];
        if (end && (size_t)(end - s - 1) < sizeof name) {
            memcpy(name, s + 1, (size_t)(end - s - 1));
            name[end - s - 1] = '\0';
            check_section(ld, name);
            if (ld->err_line)
                return NULL;
        }
    }
    return str;
}

/* A key given twice in our sections is an error (a list continues on
 * indented lines, which are not a second key). */
static int duplicate(load_t *ld, const char *section, const char *name, int cont)
{
    int *lines = NULL;
    size_t n = 0;
    const char *key_of = NULL;
    if (!strcmp(section, "controller"))
        lines = ld->ctrl_line, n = N_CTRL_KEYS;
    else if (!strcmp(section, "goal_table"))
        lines = ld->table_line, n = N_TABLE_KEYS;
    for (size_t i = 0; lines && i < n; i++) {
        key_of = lines == ld->ctrl_line ? controller_keys[i].key : table_keys[i].key;
        if (strcmp(key_of, name))
            continue;
        if (cont)
            return 0;
        if (lines[i]) {
            snprintf(ld->msg, sizeof ld->msg, "[%s] %.100s: given twice (first at line %d)", section, name,
                     lines[i]);
            return 1;
        }
        lines[i] = ld->line;
        return 0;
    }
    return 0;
}

static int handler(void *user, const char *section, const char *name, const char *value)
{
    load_t *ld = user;
    if (ld->err_line)
        return 1; /* keep only the first error */
    int cont = ld->line_indented;
    if (!section[0]) {
        snprintf(ld->msg, sizeof ld->msg, "%s: key outside any section", name);
        ld->err_line = ld->line;
        return 0;
    }
    if (duplicate(ld, section, name, cont)) {
        ld->err_line = ld->line;
        return 0;
    }
    int r = config_apply(ld->p, section, name, value, cont, ld->msg, sizeof ld->msg);
    if (r < 0) {
        ld->err_line = ld->line;
        return 0;
    }
    return 1;
}

/* The keys whose values a cross-key error involves (the first names the
 * parameter the error code names): the message names the line of the one
 * given last. */
static const struct {
    int e;
    const char *keys[4];
} ERR_KEYS[] = {
    {CM_E_KT, {"kt_mps_per_n"}},
    {CM_E_KI, {"ki_mps_per_ns"}},
    {CM_E_INT_LIMIT, {"integrator_limit_mps", "rate_max_mps"}},
    {CM_E_RATE_MAX, {"rate_max_mps"}},
    {CM_E_KV, {"kv_per_s"}},
    {CM_E_SPEED_LIMIT, {"speed_limit_mps"}},
    {CM_E_RENDER, {"render_n"}},
    {CM_E_RENDER_HYST, {"render_hysteresis_n", "render_n"}},
    {CM_E_SCOPE_MIN, {"scope_min_m", "scope_max_m"}},
    {CM_E_SCOPE_MAX, {"scope_max_m"}},
    {CM_E_SCOPE_JUMP, {"scope_jump_max_m", "rate_max_mps"}},
    {CM_E_STALE, {"stale_periods"}},
    {CM_E_CLEAR, {"clear_periods"}},
    {CM_E_GOAL_SPEED, {"speed_mps"}},
    {CM_E_GOAL_DEPTH, {"depth_m"}},
    {CM_E_GOAL_LATERAL, {"lateral_m"}},
    {CM_E_GOAL_SCOPE, {"scope_m", "scope_min_m", "scope_max_m"}},
    {CM_E_GOAL_TENSION, {"tension_n", "render_n", "render_hysteresis_n"}},
    {CM_E_GOAL_DIMS, {"speed_mps", "depth_m", "lateral_m"}},
    {CM_E_GOAL_COUNT, {"scope_m", "tension_n", "speed_mps", "depth_m"}},
};

static int key_line(const load_t *ld, const char *key)
{
    for (size_t i = 0; i < N_CTRL_KEYS; i++)
        if (!strcmp(controller_keys[i].key, key))
            return ld->ctrl_line[i];
    for (size_t i = 0; i < N_TABLE_KEYS; i++)
        if (!strcmp(table_keys[i].key, key))
            return ld->table_line[i];
    return 0;
}

/* The line a cross-key error is reported at: the last given of its keys, or
 * the section's header; 0 if the file set none of them. */
static int err_line_of(const load_t *ld, int e)
{
    int line = 0;
    for (size_t i = 0; i < sizeof ERR_KEYS / sizeof ERR_KEYS[0]; i++) {
        if (ERR_KEYS[i].e != e)
            continue;
        for (int k = 0; k < 4 && ERR_KEYS[i].keys[k]; k++) {
            int l = key_line(ld, ERR_KEYS[i].keys[k]);
            if (l > line)
                line = l;
        }
    }
    if (!line)
        line = e <= CM_E_GOAL_DIMS ? ld->table_header : ld->ctrl_header;
    return line;
}

/* The INI key that sets the parameter an error code names. */
static const char *err_key(int e)
{
    switch (e) {
    case CM_E_KT:
        return "[controller] kt_mps_per_n";
    case CM_E_KI:
        return "[controller] ki_mps_per_ns";
    case CM_E_INT_LIMIT:
        return "[controller] integrator_limit_mps";
    case CM_E_RATE_MAX:
        return "[controller] rate_max_mps";
    case CM_E_KV:
        return "[controller] kv_per_s";
    case CM_E_SPEED_LIMIT:
        return "[controller] speed_limit_mps";
    case CM_E_RENDER:
        return "[controller] render_n";
    case CM_E_RENDER_HYST:
        return "[controller] render_hysteresis_n";
    case CM_E_SCOPE_MIN:
        return "[controller] scope_min_m";
    case CM_E_SCOPE_MAX:
        return "[controller] scope_max_m";
    case CM_E_SCOPE_JUMP:
        return "[controller] scope_jump_max_m";
    case CM_E_STALE:
        return "[controller] stale_periods";
    case CM_E_CLEAR:
        return "[controller] clear_periods";
    case CM_E_GOAL_SPEED:
        return "[goal_table] speed_mps";
    case CM_E_GOAL_DEPTH:
        return "[goal_table] depth_m";
    case CM_E_GOAL_LATERAL:
        return "[goal_table] lateral_m";
    case CM_E_GOAL_SCOPE:
        return "[goal_table] scope_m";
    case CM_E_GOAL_TENSION:
        return "[goal_table] tension_n";
    default:
        return "[goal_table]";
    }
}

int cm_config_load(const char *path, cm_params_t *p, char *err, size_t err_len)
{
    if (!path || !p)
        return fail(err, err_len, "missing argument");
    load_t ld;
    memset(&ld, 0, sizeof ld);
    ld.f = fopen(path, "r");
    if (!ld.f)
        return fail(err, err_len, "%s: cannot open: %s", path, strerror(errno));
    struct stat st;
    if (fstat(fileno(ld.f), &st) == 0 && S_ISDIR(st.st_mode)) {
        fclose(ld.f);
        return fail(err, err_len, "%s: is a directory, not a scenario file", path);
    }
    cm_params_t work = *p;
    ld.p = &work;
    int r = ini_parse_stream(reader, &ld, handler, &ld);
    fclose(ld.f);
    free(ld.buf);
    ld.buf = NULL;
    if (ld.read_errno)
        return fail(err, err_len, "%s:%d: cannot read: %s", path, ld.line + 1, strerror(ld.read_errno));
    if (ld.nul_line)
        return fail(err, err_len, "%s:%d: the line holds a NUL byte (not a text file?)", path, ld.nul_line);
    if (ld.too_long)
        return fail(err, err_len,
                    "%s:%d: line of %zu characters is longer than %d characters (continue a list on an "
                    "indented line)",
                    path, ld.too_long, ld.too_long_len, INI_MAX_LINE - 1);
    /* the first error in the file: inih goes on past a syntax error */
    if (ld.err_line && (r == 0 || r >= ld.err_line))
        return fail(err, err_len, "%s:%d: %s", path, ld.err_line, ld.msg);
    if (r != 0)
        return fail(err, err_len, "%s:%d: INI syntax error", path, r);
    int e = cm_params_check(&work);
    if (e != CM_OK) {
        /* none of its keys nor a section header on record (a continuation
         * line inih joined to a header's trailing text): the last line read,
         * so the message still starts FILE:LINE: */
        int line = err_line_of(&ld, e);
        return fail(err, err_len, "%s:%d: %s: %s", path, line ? line : ld.line, err_key(e), cm_strerror(e));
    }
    *p = work;
    return 0;
}
