/* INI configuration of the controller (host only). */
#include "cm_config.h"

#include <ini.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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
    {"integrator_limit_mps", 1e6, 0, 8.388607, 0, 0, 0, OFF(int_limit_umps), 0},
    {"rate_max_mps", 1e6, 0, 8.388607, 1, 0, 0, OFF(rate_max_umps), 0},
    {"kv_per_s", 1e6, 0, 1, 1, 0, 0, OFF(kv_uhz), 0},
    {"speed_limit_mps", 1e6, 0, 8.388607, 1, 0, 0, OFF(speed_limit_umps), 0},
    {"render_n", 100, 0, 167772.15, 1, 0, 0, OFF(render_cn), 0},
    {"render_hysteresis_n", 100, 0, 167772.15, 0, 0, 0, OFF(render_hyst_cn), 0},
    {"scope_min_m", 1000, 0, 8388.607, 0, 0, 0, OFF(scope_min_mm), 0},
    {"scope_max_m", 1000, 0, 8388.607, 1, 0, 0, OFF(scope_max_mm), 0},
    {"scope_jump_max_m", 1000, 0, 8388.607, 1, 0, 0, OFF(scope_jump_max_mm), 0},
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

static const list_key_t table_keys[] = {
    {"speed_mps", 1000, -32.768, 32.767, CM_GOAL_MAX_AXIS},
    {"depth_m", 100, 0, 655.35, CM_GOAL_MAX_AXIS},
    {"lateral_m", 10, -3276.8, 3276.7, CM_GOAL_MAX_LATERAL},
    {"scope_m", 1000, 0, 8388.607, CM_GOAL_MAX_POINTS},
    {"tension_n", 100, 0, 167772.15, CM_GOAL_MAX_POINTS},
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
typedef struct {
    FILE *f;
    int line;          /* number of the line last handed to inih */
    int line_indented; /* it began with whitespace (a continuation) */
    int too_long;
    int nul_line; /* first line holding a NUL byte, 0 = none */
    cm_params_t *p;
    char msg[256];
    int err_line;
    int key_line[-CM_E_GOAL_TENSION + 1]; /* line that set the key err_key(-i) names */
    int last_key_line;                    /* line of the last key of our sections */
} load_t;

/* A NUL byte ends the line for inih while fgets reads on: the rest vanished,
 * or came back as a line the file does not have. With the buffer prefilled
 * with '\n' the last NUL in it is fgets' terminator; one before is data. */
static int has_nul(const char *str, int num)
{
    const char *end = str + num;
    while (end > str && end[-1] != '\0')
        end--;
    return end > str && memchr(str, '\0', (size_t)(end - 1 - str)) != NULL;
}

static char *reader(char *str, int num, void *stream)
{
    load_t *ld = stream;
    memset(str, '\n', (size_t)num);
    if (!fgets(str, num, ld->f))
        return NULL;
    ld->line++;
    if (has_nul(str, num)) {
        ld->nul_line = ld->line;
        return NULL;
    }
    size_t n = strlen(str);
    if (n == (size_t)num - 1 && str[n - 1] != '\n' && !feof(ld->f)) {
        ld->too_long = 1;
        return NULL;
    }
    ld->line_indented = str[0] == ' ' || str[0] == '\t';
    return str;
}

static void note_key_line(load_t *ld, const char *section, const char *name);

static int handler(void *user, const char *section, const char *name, const char *value)
{
    load_t *ld = user;
    if (ld->err_line)
        return 1; /* keep only the first error */
    int cont = ld->line_indented;
    int r = config_apply(ld->p, section, name, value, cont, ld->msg, sizeof ld->msg);
    if (r < 0) {
        ld->err_line = ld->line;
        return 0;
    }
    if (r == 0)
        note_key_line(ld, section, name);
    return 1;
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

/* For the cross-key checks' message: where each key was set (a continuation
 * line counts for its key). */
static void note_key_line(load_t *ld, const char *section, const char *name)
{
    char key[96];
    snprintf(key, sizeof key, "[%s] %s", section, name);
    ld->last_key_line = ld->line;
    for (int e = CM_E_KT; e >= CM_E_GOAL_TENSION; e--)
        if (strcmp(err_key(e), key) == 0)
            ld->key_line[-e] = ld->line;
}

int cm_config_load(const char *path, cm_params_t *p, char *err, size_t err_len)
{
    if (!path || !p)
        return fail(err, err_len, "missing argument");
    load_t ld;
    memset(&ld, 0, sizeof ld);
    ld.f = fopen(path, "r");
    if (!ld.f)
        return fail(err, err_len, "%s: cannot open", path);
    cm_params_t work = *p;
    ld.p = &work;
    int r = ini_parse_stream(reader, &ld, handler, &ld);
    fclose(ld.f);
    if (ld.nul_line)
        return fail(err, err_len, "%s:%d: NUL byte in the line (not a text file?)", path, ld.nul_line);
    if (ld.too_long)
        return fail(err, err_len,
                    "%s:%d: line longer than %d characters (continue a list on an indented line)", path,
                    ld.line, INI_MAX_LINE - 1);
    if (ld.err_line)
        return fail(err, err_len, "%s:%d: %s", path, ld.err_line, ld.msg);
    if (r != 0)
        return fail(err, err_len, "%s:%d: INI syntax error", path, r);
    int e = cm_params_check(&work);
    if (e != CM_OK) {
        /* the line of the key named, else of the last key that changed the
         * defaults (they pass the check, so one did) */
        int line =
            e <= CM_E_KT && e >= CM_E_GOAL_TENSION && ld.key_line[-e] ? ld.key_line[-e] : ld.last_key_line;
        return fail(err, err_len, "%s:%d: %s: %s", path, line, err_key(e), cm_strerror(e));
    }
    *p = work;
    return 0;
}
