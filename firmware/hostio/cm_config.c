/* INI configuration of the controller (host only). */
#include "cmhost/cm_config.h"
#include "cmhost/cm_fail.h"

#include "cmhost/cm_ini.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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

/* A [controller] key: one row of the parameter table (CM_PARAMS), in SI. */
typedef struct {
    const char *key;
    double scale; /* LSBs per SI unit */
    double lo, hi;
    int lo_open;   /* 1: lo excluded */
    int integer;   /* the SI value must be a whole number */
    size_t offset; /* of the int32_t/uint16_t field in cm_params_t */
    int is_u16;
    int err;          /* the row's cm_err code */
    size_t on_offset; /* the field its rule reads (its own under ANY) */
} scalar_key_t;

/* From a row: an LSB of 1/1 without a unit is a count (whole numbers); a
 * minimum of 1 LSB on any other row is "(0, ...": whatever does not round to
 * 0, which set_scalar refuses on its own. */
#define OFF(f) offsetof(cm_params_t, f)
#define IS_COUNT(n, den, u) ((n) == (den) && sizeof(u) == 1)
#define LO_OPEN(n, den, u, lo) (!IS_COUNT(n, den, u) && (lo) == 1)
#define KEY_ROW(f, t, d, key, n, den, u, lo, hi, rule, on, e, doc)                                           \
    {key,                                                                                                    \
     (double)(den) / (n),                                                                                    \
     LO_OPEN(n, den, u, lo) ? 0.0 : (double)(lo) * (n) / (den),                                              \
     (double)(hi) * (n) / (den),                                                                             \
     LO_OPEN(n, den, u, lo),                                                                                 \
     IS_COUNT(n, den, u),                                                                                    \
     OFF(f),                                                                                                 \
     sizeof(((cm_params_t *)0)->f) == sizeof(uint16_t),                                                      \
     e,                                                                                                      \
     OFF(on)},
static const scalar_key_t controller_keys[] = {CM_PARAMS(KEY_ROW)};
#undef KEY_ROW

static int set_scalar(cm_params_t *p, const scalar_key_t *k, const char *value, char *err, size_t err_len)
{
    double x;
    if (!parse_number(value, &x))
        return cm_fail(err, err_len, "[controller] %s: '%s' is not a finite number", k->key, value);
    if ((k->lo_open ? x <= k->lo : x < k->lo) || x > k->hi)
        return cm_fail(err, err_len, "[controller] %s: %g outside %c%g, %g]", k->key, x,
                       k->lo_open ? '(' : '[', k->lo, k->hi);
    if (k->integer && x != floor(x))
        return cm_fail(err, err_len, "[controller] %s: %g is not a whole number", k->key, x);
    long long v = llround(x * k->scale);
    /* a value the user wrote as non-zero must not arrive as 0 */
    if ((k->lo_open || x != 0) && v == 0)
        return cm_fail(err, err_len, "[controller] %s: %g rounds to 0 at the firmware's resolution (%g)",
                       k->key, x, 1.0 / k->scale);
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
        return cm_fail(err, err_len, "[goal_table] %s: value too long", k->key);
    strcpy(buf, value);
    char *save = NULL;
    unsigned items = 0;
    for (char *tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
        while (*tok == ' ' || *tok == '\t')
            tok++;
        for (char *e = tok + strlen(tok); e > tok && (e[-1] == ' ' || e[-1] == '\t');)
            *--e = 0;
        if (!*tok)
            return cm_fail(err, err_len, "[goal_table] %s: empty item in '%s'", k->key, value);
        double x;
        if (!parse_number(tok, &x))
            return cm_fail(err, err_len, "[goal_table] %s: item %u '%s' is not a finite number", k->key,
                           n + 1, tok);
        if (x < k->lo || x > k->hi)
            return cm_fail(err, err_len, "[goal_table] %s: item %u = %g outside [%g, %g]", k->key, n + 1, x,
                           k->lo, k->hi);
        if (n >= k->max_n)
            return cm_fail(err, err_len, "[goal_table] %s: more than %u values", k->key, k->max_n);
        long long v = llround(x * k->scale);
        if (x != 0 && v == 0)
            return cm_fail(err, err_len,
                           "[goal_table] %s: item %u = %g rounds to 0 at the firmware's resolution (%g)",
                           k->key, n + 1, x, 1.0 / k->scale);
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
        return cm_fail(err, err_len, "[goal_table] %s: empty item in '%s'", k->key, value);
    memcpy(vals, tmp, sizeof tmp[0] * n);
    *count = (uint8_t)n;
    return 0;
}

/* "unknown key", with the nearest key of the section (at most 3 edits and
 * fewer than half the name; [controller] also has goal_table). */
static int unknown_key(const char *section, const char *key, char *err, size_t err_len)
{
    const char *best = NULL;
    int best_d = 4;
    const int half = (int)(strlen(key) + 1) / 2;
    const int ctrl = !strcmp(section, "controller");
    const size_t n = ctrl ? sizeof controller_keys / sizeof controller_keys[0] + 1
                          : sizeof table_keys / sizeof table_keys[0];
    for (size_t i = 0; i < n; i++) {
        const char *name = !ctrl                                                    ? table_keys[i].key
                           : i < sizeof controller_keys / sizeof controller_keys[0] ? controller_keys[i].key
                                                                                    : "goal_table";
        const int d = cm_ini_name_distance(key, name);
        if (d < best_d && d < half)
            best_d = d, best = name;
    }
    if (best)
        return cm_fail(err, err_len, "[%s] %s: unknown key (did you mean %s?)", section, key, best);
    return cm_fail(err, err_len, "[%s] %s: unknown key", section, key);
}

static int config_apply(cm_params_t *p, const char *section, const char *key, const char *value, int cont,
                        char *err, size_t err_len)
{
    if (!p || !section || !key || !value)
        return cm_fail(err, err_len, "missing argument");
    if (strcmp(section, "controller") == 0) {
        for (size_t i = 0; i < sizeof controller_keys / sizeof controller_keys[0]; i++) {
            if (strcmp(key, controller_keys[i].key) == 0) {
                if (cont)
                    return cm_fail(err, err_len, "[controller] %s: continuation line on a single value", key);
                return set_scalar(p, &controller_keys[i], value, err, err_len);
            }
        }
        return unknown_key("controller", key, err, err_len);
    }
    if (strcmp(section, "goal_table") == 0) {
        for (unsigned i = 0; i < sizeof table_keys / sizeof table_keys[0]; i++) {
            if (strcmp(key, table_keys[i].key) == 0)
                return set_list(p, i, value, cont, err, err_len);
        }
        return unknown_key("goal_table", key, err, err_len);
    }
    return 1;
}

int cm_config_set(cm_params_t *p, const char *section, const char *key, const char *value, char *err,
                  size_t err_len)
{
    return config_apply(p, section, key, value, 0, err, err_len);
}

/* ---- files: each key at its line, then the cross-key rules -------------- */

/* The simulator's sections of a scenario file (sim/app/scenario.c): read by
 * cablesim, skipped here. Any other section is a mistake in the file. */
static const char *const KNOWN_SECTIONS[] = {"controller", "goal_table", "run",   "cable",
                                             "ship",       "uuv",        "winch", "current",
                                             "constraint", "commands",   "waves", NULL};
#define SCENARIO_SECTIONS (KNOWN_SECTIONS + 2)

const char *const *cm_config_scenario_sections(void)
{
    return SCENARIO_SECTIONS;
}

#define N_CTRL_KEYS (sizeof controller_keys / sizeof controller_keys[0])
#define N_TABLE_KEYS (sizeof table_keys / sizeof table_keys[0])
_Static_assert(N_CTRL_KEYS + N_TABLE_KEYS == CM_CONFIG_MAX_KEYS, "cm_config_file_t.key_line: one per key");

/* The key's index in key_line: the [controller] keys, then the [goal_table] ones; -1 if unknown. */
static int key_index(const char *section, const char *key)
{
    if (!strcmp(section, "controller")) {
        for (size_t i = 0; i < N_CTRL_KEYS; i++)
            if (!strcmp(controller_keys[i].key, key))
                return (int)i;
    } else if (!strcmp(section, "goal_table")) {
        for (size_t i = 0; i < N_TABLE_KEYS; i++)
            if (!strcmp(table_keys[i].key, key))
                return (int)(N_CTRL_KEYS + i);
    }
    return -1;
}

void cm_config_file_begin(cm_config_file_t *f, const cm_params_t *p)
{
    memset(f, 0, sizeof *f);
    f->params = *p;
}

int cm_config_file_item(cm_config_file_t *f, const char *section, const char *key, const char *value,
                        int line, int continuation, char *why, size_t why_len)
{
    const int ours = !strcmp(section, "controller") ? 0 : !strcmp(section, "goal_table") ? 1 : -1;
    if (ours < 0)
        return 1;
    if (line > f->last_line)
        f->last_line = line;
    if (!key) {
        f->header_line[ours] = line;
        return 0;
    }
    if (!ours && !strcmp(key, "goal_table")) { /* the table in a file of its own */
        if (f->table_file_line)
            return cm_fail(why, why_len, "[controller] goal_table: given twice (first at line %d)",
                           f->table_file_line);
        if (continuation || !value || !*value || strlen(value) >= sizeof f->table_file)
            return cm_fail(why, why_len, "[controller] goal_table: '%s' is not a file name",
                           value ? value : "");
        snprintf(f->table_file, sizeof f->table_file, "%s", value);
        f->table_file_line = line;
        return 0;
    }
    /* a key given twice is an error; a list continues on indented lines,
     * which are not a second key */
    const int k = key_index(section, key);
    if (k >= 0 && !continuation) {
        if (f->key_line[k])
            return cm_fail(why, why_len, "[%s] %.100s: given twice (first at line %d)", section, key,
                           f->key_line[k]);
        f->key_line[k] = line;
    }
    return config_apply(&f->params, section, key, value, continuation, why, why_len);
}

/* The keys whose values a cross-key error of the goal table involves (the
 * first names the parameter the error code names): the message names the
 * line of the one given last. A row's error involves its key and its rule's
 * (controller_keys). */
static const struct {
    int e;
    const char *keys[4];
} GOAL_ERR_KEYS[] = {
    {CM_E_GOAL_SPEED, {"speed_mps"}},
    {CM_E_GOAL_DEPTH, {"depth_m"}},
    {CM_E_GOAL_LATERAL, {"lateral_m"}},
    {CM_E_GOAL_SCOPE, {"scope_m", "scope_min_m", "scope_max_m"}},
    {CM_E_GOAL_TENSION, {"tension_n", "render_n", "render_hysteresis_n"}},
    {CM_E_GOAL_DIMS, {"speed_mps", "depth_m", "lateral_m"}},
    {CM_E_GOAL_COUNT, {"scope_m", "tension_n", "speed_mps", "depth_m"}},
};

/* The row whose error e is; NULL for the goal table's errors. */
static const scalar_key_t *row_of_err(int e)
{
    for (size_t i = 0; i < N_CTRL_KEYS; i++)
        if (controller_keys[i].err == e)
            return &controller_keys[i];
    return NULL;
}

/* The [controller] key of the field at offset. */
static const char *key_at(size_t offset)
{
    for (size_t i = 0; i < N_CTRL_KEYS; i++)
        if (controller_keys[i].offset == offset)
            return controller_keys[i].key;
    return NULL;
}

static int key_line(const cm_config_file_t *f, const char *key)
{
    if (!key)
        return 0;
    int k = key_index("controller", key);
    if (k < 0)
        k = key_index("goal_table", key);
    return k >= 0 ? f->key_line[k] : 0;
}

/* The line a cross-key error is reported at: the last given of its keys, or
 * the section's header; 0 if the file set none of them. */
static int err_line_of(const cm_config_file_t *f, int e)
{
    int line = 0;
    const scalar_key_t *row = row_of_err(e);
    if (row) {
        line = key_line(f, row->key);
        int l = key_line(f, key_at(row->on_offset));
        if (l > line)
            line = l;
    }
    for (size_t i = 0; i < sizeof GOAL_ERR_KEYS / sizeof GOAL_ERR_KEYS[0]; i++) {
        if (GOAL_ERR_KEYS[i].e != e)
            continue;
        for (int k = 0; k < 4 && GOAL_ERR_KEYS[i].keys[k]; k++) {
            int l = key_line(f, GOAL_ERR_KEYS[i].keys[k]);
            if (l > line)
                line = l;
        }
    }
    if (!line)
        line = f->header_line[row ? 0 : 1];
    return line;
}

/* "[section] key" of the parameter an error code names: a row's key, or the
 * first of a goal table error's keys; a rule of the whole table
 * ([goal_table] dimensions, counts) names the section alone. */
static void err_key(int e, char *buf, size_t len)
{
    const scalar_key_t *row = row_of_err(e);
    if (row) {
        snprintf(buf, len, "[controller] %s", row->key);
        return;
    }
    snprintf(buf, len, "[goal_table]");
    if (e == CM_E_GOAL_DIMS || e == CM_E_GOAL_COUNT)
        return;
    for (size_t i = 0; i < sizeof GOAL_ERR_KEYS / sizeof GOAL_ERR_KEYS[0]; i++)
        if (GOAL_ERR_KEYS[i].e == e) {
            snprintf(buf, len, "[goal_table] %s", GOAL_ERR_KEYS[i].keys[0]);
            return;
        }
}

static int load_item(void *ctx, const cm_ini_item_t *item, char *why, size_t why_len);

/* [controller] goal_table = FILE: the file's [goal_table] over f's parameters,
 * checked as a file of its own (its errors name its lines). */
static int load_table_file(cm_config_file_t *f, const char *path, char *err, size_t err_len)
{
    for (size_t i = N_CTRL_KEYS; i < N_CTRL_KEYS + N_TABLE_KEYS; i++)
        if (f->key_line[i])
            return cm_fail(err, err_len,
                           "%s:%d: [controller] goal_table: the file also has a [goal_table] (line %d): "
                           "give the table once",
                           path, f->table_file_line, f->key_line[i]);
    char table[768];
    const char *slash = strrchr(path, '/');
    if (f->table_file[0] == '/' || !slash)
        snprintf(table, sizeof table, "%s", f->table_file);
    else
        snprintf(table, sizeof table, "%.*s/%s", (int)(slash - path), path, f->table_file);
    static const char *const SECTIONS[] = {"goal_table", NULL};
    cm_config_file_t t;
    cm_config_file_begin(&t, &f->params);
    const cm_ini_reader_t r = {SECTIONS, SECTIONS, "a goal table file", load_item, &t};
    char why[512];
    const int lines = cm_ini_read(table, &r, why, sizeof why);
    if (lines >= 0 && !t.key_line[N_CTRL_KEYS])
        snprintf(why, sizeof why, "%.400s: no [goal_table] speed_mps in it", table);
    if (lines < 0 || !t.key_line[N_CTRL_KEYS] ||
        cm_config_file_end(&t, table, lines, &t.params, why, sizeof why))
        return cm_fail(err, err_len, "%s:%d: [controller] goal_table: %s", path, f->table_file_line, why);
    f->params.goal = t.params.goal;
    return 0;
}

int cm_config_file_end(cm_config_file_t *f, const char *path, int last_line, cm_params_t *p, char *err,
                       size_t err_len)
{
    if (f->table_file_line && load_table_file(f, path, err, err_len) != 0)
        return -1;
    int e = cm_params_check(&f->params);
    if (e != CM_OK) {
        /* none of its keys nor a section header on record (a continuation
         * line inih joined to a header's trailing text): the last line read,
         * so the message still starts FILE:LINE: */
        int line = err_line_of(f, e);
        if (!line)
            line = last_line > f->last_line ? last_line : f->last_line;
        char key[64];
        err_key(e, key, sizeof key);
        return cm_fail(err, err_len, "%s:%d: %s: %s", path, line > 0 ? line : 1, key, cm_strerror(e));
    }
    *p = f->params;
    return 0;
}

/* cm_config_load's reader: the controller's items to the file, the
 * simulator's skipped. */
static int load_item(void *ctx, const cm_ini_item_t *item, char *why, size_t why_len)
{
    return cm_config_file_item(ctx, item->section, item->key, item->value, item->line, item->continuation,
                               why, why_len) < 0
               ? -1
               : 0;
}

int cm_config_load(const char *path, cm_params_t *p, char *err, size_t err_len)
{
    if (!path || !p)
        return cm_fail(err, err_len, "missing argument");
    static const char *const LISTS[] = {"goal_table", NULL};
    cm_config_file_t f;
    cm_config_file_begin(&f, p);
    const cm_ini_reader_t r = {KNOWN_SECTIONS, LISTS, "a scenario file", load_item, &f};
    const int lines = cm_ini_read(path, &r, err, err_len);
    if (lines < 0)
        return -1;
    return cm_config_file_end(&f, path, lines, p, err, err_len);
}
