/* Scenario files (INI), read once by the host programs' line reader
 * (cm_ini.h, around libinih), which gives each key its line. Table-driven:
 * every simulator key has a type, a range and a place in cs_scenario_t, so
 * validation and "missing required key" checks are uniform. */
#include "scenario.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "cablemgr/cablemgr.h"
#include "cablemgr/cm_io.h"
#include "cablemgr/cm_signals.h"
#include "cmhost/cm_ini.h"

#include "cablesim/sys_part.h"

/* The controller's period, and the ship speed commands' bound (the ship speed
 * sensor's, cm_signals.h). */
#define PERIOD_S (CM_PERIOD_MS / 1000.0)
#define SHIP_SPEED_MAX_MPS CM_SIG_MAX_SI(CM_SIG_SHIP_SPEED_MMPS)

/* K_DEG: given in degrees (or degrees per second), bounds in degrees, stored in radians */
/* K_PART: the name of a registered part of a role (sys_part.h), the role in min */
enum key_type { K_DOUBLE, K_INT, K_VEC3, K_INITIAL, K_SOLVER, K_INTEGRATOR, K_DEG, K_PART };

typedef struct {
    const char *section;
    const char *key;
    enum key_type type;
    size_t offset;
    double min, max;
    int min_open; /* the minimum itself is not allowed */
    int required;
} key_spec_t;

#define SC(f) offsetof(cs_scenario_t, f)
#define REQ 1
#define OPT 0
#define OPEN 1
#define CLOSED 0

static const key_spec_t KEYS[] = {
    {"run", "n", K_INT, SC(model.cable.n), 1, 1000, CLOSED, REQ},
    /* range and divisibility: cs_system_dt_check in check_whole */
    {"run", "dt_s", K_DOUBLE, SC(model.dt_s), 0, 1e6, OPEN, OPT},
    {"run", "integrator", K_INTEGRATOR, SC(model.integrator), 0, 0, CLOSED, OPT},
    {"run", "duration_s", K_DOUBLE, SC(duration_s), 0, 1e6, OPEN, REQ},
    {"run", "snapshot_interval_s", K_DOUBLE, SC(snapshot_interval_s), PERIOD_S, 1e6, CLOSED, OPT},
    {"run", "transient_s", K_DOUBLE, SC(transient_s), 0, 1e6, CLOSED, OPT},
    {"run", "diverged_constraint_m", K_DOUBLE, SC(diverged_constraint_m), 0, 1e6, OPEN, OPT},
    {"run", "initial", K_INITIAL, SC(initial), 0, 0, CLOSED, REQ},
    /* the payout counter's range (cm_signals.h) */
    {"run", "initial_scope_m", K_DOUBLE, SC(initial_scope_m), 0, CM_SIG_MAX_SI(CM_SIG_SCOPE_MM), OPEN, REQ},
    {"run", "initial_dir", K_VEC3, SC(initial_dir), -1e3, 1e3, CLOSED, OPT},
    {"run", "initial_tension_n", K_DOUBLE, SC(initial_tension_n), 0, CM_SIG_MAX_SI(CM_SIG_TENSION_CN), CLOSED,
     OPT},

    {"cable", "diameter_m", K_DOUBLE, SC(model.cable.diameter_m), 0, 0.5, OPEN, OPT},
    {"cable", "density_kgpm3", K_DOUBLE, SC(model.cable.cable_density_kgpm3), 0, 2e4, OPEN, OPT},
    {"cable", "water_density_kgpm3", K_DOUBLE, SC(model.cable.water_density_kgpm3), 0, 2000, OPEN, OPT},
    {"cable", "gravity_mps2", K_DOUBLE, SC(model.cable.gravity_mps2), 0, 20, CLOSED, OPT},
    {"cable", "axial_friction_coeff", K_DOUBLE, SC(model.cable.axial_friction_coeff), 0, 1, CLOSED, OPT},
    {"cable", "normal_drag_coeff", K_DOUBLE, SC(model.cable.normal_drag_coeff), 0, 10, CLOSED, OPT},
    {"cable", "added_mass_coeff", K_DOUBLE, SC(model.cable.added_mass_coeff), 0, 10, CLOSED, OPT},
    {"cable", "hinge_stiffness_nm_per_rad", K_DOUBLE, SC(model.cable.hinge_stiffness_nm_per_rad), 0, 1e6,
     CLOSED, OPT},
    {"cable", "hinge_damping_nms_per_rad", K_DOUBLE, SC(model.cable.hinge_damping_nms_per_rad), 0, 1e6,
     CLOSED, OPT},
    /* "inf" (the default): the inextensible cable */
    {"cable", "ea_n", K_DOUBLE, SC(model.cable.ea_n), 0, INFINITY, OPEN, OPT},
    {"cable", "axial_damping_ns", K_DOUBLE, SC(model.cable.axial_damping_ns), 0, 1e9, CLOSED, OPT},

    /* the parts' own keys ([ship], [uuv], [winch], ...: their rows in
     * sim/src/system/part_*.c) follow this table (part_key) */
    /* symmetric inside the ship speed sensor's range (cm_signals.h) */
    {"ship", "speed_cmd_mps", K_DOUBLE, SC(ship_speed_cmd_mps), -SHIP_SPEED_MAX_MPS, SHIP_SPEED_MAX_MPS,
     CLOSED, REQ},
    /* the depth sensor's range (cm_signals.h) */
    {"uuv", "depth_cmd_m", K_DOUBLE, SC(vehicle_depth_cmd_m), CM_SIG_MIN_SI(CM_SIG_VEHICLE_DEPTH_CM),
     CM_SIG_MAX_SI(CM_SIG_VEHICLE_DEPTH_CM), CLOSED, REQ},
    {"winch", "min_scope_m", K_DOUBLE, SC(model.min_scope_m), 0, CM_SIG_MAX_SI(CM_SIG_SCOPE_MM), CLOSED, OPT},

    {"constraint", "k1", K_DOUBLE, SC(model.constraint.k1), 0, 1e6, CLOSED, OPT},
    {"constraint", "k2", K_DOUBLE, SC(model.constraint.k2), 0, 1e6, CLOSED, OPT},
    {"constraint", "k3", K_DOUBLE, SC(model.constraint.k3), 0, 1e6, CLOSED, OPT},
    {"constraint", "solver", K_SOLVER, SC(model.constraint.solver), 0, 0, CLOSED, OPT},
    {"constraint", "tol_n", K_DOUBLE, SC(model.constraint.tol_n), 0, 1e3, OPEN, OPT},
    {"constraint", "max_iter", K_INT, SC(model.constraint.max_iter), 1, 1000, CLOSED, OPT},

    /* the sea state (cablesim/waves.h; cross-checks in cs_waves_model_check) */
    {"waves", "hs_m", K_DOUBLE, SC(model.waves.hs_m), 0, 20, CLOSED, OPT},
    {"waves", "tp_s", K_DOUBLE, SC(model.waves.tp_s), 1, 30, CLOSED, OPT},
    {"waves", "gamma", K_DOUBLE, SC(model.waves.gamma), 1, 7, CLOSED, OPT},
    {"waves", "heading_deg", K_DOUBLE, SC(waves_heading_deg), -720, 720, CLOSED, OPT},
    {"waves", "seed", K_INT, SC(waves_seed), 0, 2147483647, CLOSED, OPT},
    {"waves", "components", K_INT, SC(model.waves.n_components), 1, CS_WAVES_MAX_COMPONENTS, CLOSED, OPT},
    {"waves", "ship_length_m", K_DOUBLE, SC(model.waves.ship_length_m), 0, 500, OPEN, OPT},
    {"waves", "ship_beam_m", K_DOUBLE, SC(model.waves.ship_beam_m), 0, 100, OPEN, OPT},
    {"waves", "ramp_s", K_DOUBLE, SC(model.waves.ramp_s), 0, 1e4, CLOSED, OPT},
    {"waves", "regular", K_INT, SC(model.waves.regular), 0, 1, CLOSED, OPT},
};
#define N_KEYS (sizeof KEYS / sizeof KEYS[0])
#define MAX_PART_KEYS 256 /* the parts' rows together (part_key refuses more) */

/* Sections handled here beyond the table: repeated keys. The parts' rows
 * (sys_part.h) are in [ship], [uuv] and [winch], their roles' sections (the
 * controller's loader skips exactly these: cm_config_scenario_sections). */
#define OWN_SECTION_NAMES "run", "cable", "ship", "uuv", "winch", "current", "constraint", "commands", "waves"
static const char *const OWN_SECTIONS[] = {OWN_SECTION_NAMES};
const char *const *cs_scenario_sections(void)
{
    static const char *const list[] = {OWN_SECTION_NAMES, NULL};
    return list;
}

/* Every section a scenario file may have, for the line reader: the
 * simulator's, and the controller's config (handed to the hook). */
static const char *const ALL_SECTIONS[] = {OWN_SECTION_NAMES, "controller", "goal_table", NULL};
static const char *const LIST_SECTIONS[] = {"goal_table", NULL};

typedef struct {
    const char *path;
    cs_scenario_t *sc;
    cs_foreign_key_fn foreign;
    void *foreign_ctx;
    int line; /* of the item being read; then of the key a whole-file rule names */
    int seen[N_KEYS +
             MAX_PART_KEYS]; /* line where each key was given (the parts' after the table's), 0 = not */
    int section_line[sizeof OWN_SECTIONS / sizeof OWN_SECTIONS[0]]; /* last line seen in each section */
    int failed;
    char msg[512]; /* the first error, without FILE:LINE: */
} parse_t;

static int parse_error(parse_t *p, const char *section, const char *key, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
static int in_list(const char *s, const char *const *list, size_t n);

/* The scenario parser's one error convention: the first error of the file,
 * "[section] key: reason" (or the reason alone when key is ""), kept with the
 * line p->line for the FILE:LINE: prefix; returns -1, the value every parse
 * function here returns on an error (0 = taken), as the line reader's
 * cm_ini_fn and the host code do. Later errors are dropped. */
static int parse_error(parse_t *p, const char *section, const char *key, const char *fmt, ...)
{
    if (p->failed)
        return -1;
    p->failed = 1;
    int k = key[0] ? snprintf(p->msg, sizeof p->msg, "[%s] %s: ", section, key) : 0;
    if (k >= 0 && (size_t)k < sizeof p->msg) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(p->msg + k, sizeof p->msg - (size_t)k, fmt, ap);
        va_end(ap);
    }
    return -1;
}

/* strtod that rejects empty input, trailing garbage, NaN and infinities:
 * -1; a number too small (subnormal, or below even those) or too large for a
 * double: -2 (number_problem says which). */
static int parse_number(const char *s, double *out, const char **end)
{
    errno = 0;
    char *e;
    double v = strtod(s, &e);
    if (e != s && errno == ERANGE)
        return -2;
    if (e == s || !isfinite(v))
        return -1;
    *out = v;
    if (end)
        *end = e;
    else {
        while (isspace((unsigned char)*e))
            e++;
        if (*e)
            return -1;
    }
    return 0;
}

/* What is wrong with a value parse_number refused, as "'VALUE' is ...". */
static const char *number_problem(const char *s)
{
    errno = 0;
    double v = strtod(s, NULL);
    if (errno != ERANGE)
        return "is not a number";
    if (fabs(v) > 1.0)
        return "is too large for a double (beyond 1.8e308)";
    return "is too small to be a normal double (below 2.2e-308, a subnormal or less): write 0 or a normal "
           "number";
}

static int check_range(parse_t *p, const key_spec_t *k, double v)
{
    if ((k->min_open ? v <= k->min : v < k->min) || v > k->max)
        return parse_error(p, k->section, k->key, "%.9g is out of range %s%.9g, %.9g]", v,
                           k->min_open ? "(" : "[", k->min, k->max);
    return 0;
}

static void set_int(unsigned char *base, int v)
{
    memcpy(base, &v, sizeof v);
}

/* The words a named key takes, and their values. */
typedef struct {
    const char *name;
    int value;
} named_t;
static const named_t INITIAL_NAMES[] = {
    {"straight", CS_INITIAL_STRAIGHT}, {"steady", CS_INITIAL_STEADY}, {NULL, 0}};
static const named_t SOLVER_NAMES[] = {{"newton", CS_LAMBDA_NEWTON}, {"eq33", CS_LAMBDA_EQ33}, {NULL, 0}};
static const named_t INTEGRATOR_NAMES[] = {{"semi-implicit", CS_INTEGRATOR_SEMI_IMPLICIT},
                                           {"extrapolated", CS_INTEGRATOR_EXTRAPOLATED},
                                           {"rk4", CS_INTEGRATOR_RK4},
                                           {NULL, 0}};
static const named_t *const NAMES_OF_TYPE[K_PART + 1] = {
    [K_INITIAL] = INITIAL_NAMES, [K_SOLVER] = SOLVER_NAMES, [K_INTEGRATOR] = INTEGRATOR_NAMES};

static int set_named(parse_t *p, const key_spec_t *k, unsigned char *base, const named_t *names,
                     const char *value)
{
    char list[128] = "";
    size_t len = 0;
    for (const named_t *n = names; n->name; n++) {
        if (!strcmp(value, n->name)) {
            set_int(base, n->value);
            return 0;
        }
        int w = snprintf(list + len, sizeof list - len, "%s%s", len ? ", " : "", n->name);
        if (w > 0 && (size_t)w < sizeof list - len)
            len += (size_t)w;
    }
    return parse_error(p, k->section, k->key, "'%s' is not one of %s", value, list);
}

static int set_key(parse_t *p, const key_spec_t *k, const char *value)
{
    unsigned char *base = (unsigned char *)p->sc + k->offset;
    double v;
    switch (k->type) {
    case K_DOUBLE:
    case K_DEG:
        if (isinf(k->max) && strcmp(value, "inf") == 0) {
            v = INFINITY;
            memcpy(base, &v, sizeof v);
            return 0;
        }
        if (parse_number(value, &v, NULL))
            return parse_error(p, k->section, k->key, "'%s' %s", value, number_problem(value));
        if (check_range(p, k, v) < 0)
            return -1;
        if (k->type == K_DEG)
            v *= 3.14159265358979323846 / 180.0;
        memcpy(base, &v, sizeof v);
        return 0;
    case K_INT:
        if (parse_number(value, &v, NULL) || v != floor(v))
            return parse_error(p, k->section, k->key, "'%s' is not an integer", value);
        if (check_range(p, k, v) < 0)
            return -1;
        int iv = (int)v;
        memcpy(base, &iv, sizeof iv);
        return 0;
    case K_VEC3: {
        const char *s = value;
        double out[3];
        for (int i = 0; i < 3; i++) {
            const char *e;
            if (parse_number(s, &v, &e))
                return parse_error(p, k->section, k->key, "'%s' is not three numbers", value);
            if (check_range(p, k, v) < 0)
                return -1;
            out[i] = v;
            s = e;
        }
        while (isspace((unsigned char)*s))
            s++;
        if (*s)
            return parse_error(p, k->section, k->key, "'%s' is not three numbers", value);
        memcpy(base, out, sizeof out);
        return 0;
    }
    case K_INITIAL:
    case K_SOLVER:
    case K_INTEGRATOR:
        return set_named(p, k, base, NAMES_OF_TYPE[k->type], value);
    case K_PART: {
        /* the registered parts of the role, by name */
        named_t names[16];
        int n = 0;
        for (const cs_part_t *pt; n < 15 && (pt = cs_part_of_role((int)k->min, n)) != NULL; n++)
            names[n] = (named_t){pt->name, n};
        names[n] = (named_t){NULL, 0};
        return set_named(p, k, base, names, value);
    }
    }
    return -1;
}

/* [current] point = <depth_m> <vx_mps> <vy_mps> <vz_mps>, depths increasing. */
static int add_current_point(parse_t *p, const char *value)
{
    cs_current_model_t *c = &p->sc->model.current;
    if (c->n_points >= 16)
        return parse_error(p, "current", "point", "more than 16 points");
    double v[4];
    const char *s = value;
    for (int i = 0; i < 4; i++) {
        const char *e;
        if (parse_number(s, &v[i], &e))
            return parse_error(p, "current", "point", "'%s' is not <depth_m> <vx_mps> <vy_mps> <vz_mps>",
                               value);
        s = e;
    }
    while (isspace((unsigned char)*s))
        s++;
    if (*s)
        return parse_error(p, "current", "point", "'%s' is not <depth_m> <vx_mps> <vy_mps> <vz_mps>", value);
    if (v[0] < 0 || v[0] > 1e4)
        return parse_error(p, "current", "point", "depth %.9g is out of range [0, 10000]", v[0]);
    if (c->n_points > 0 && v[0] <= c->depth_m[c->n_points - 1])
        return parse_error(p, "current", "point", "depth %.9g is not greater than the previous point's",
                           v[0]);
    for (int i = 1; i < 4; i++)
        if (fabs(v[i]) > 10)
            return parse_error(p, "current", "point", "velocity %.9g is out of range [-10, 10]", v[i]);
    c->depth_m[c->n_points] = v[0];
    for (int i = 0; i < 3; i++)
        c->vel_mps[c->n_points][i] = v[i + 1];
    c->n_points++;
    return 0;
}

/* [commands]: one row per command an "at" line can give. Adding a command is
 * one row here (and, if it is new state, a have_ bit and a field in
 * cs_op_event_t). */
enum cmd_kind {
    CMD_WORD,   /* one of words[], stored as its index (int) */
    CMD_NUMBER, /* a number in [lo, hi] (double) */
    CMD_GOAL,   /* a number in [lo, hi], or "table": back to the goal table (override flag, int) */
    CMD_ONCE,   /* only "1" is meaningful: a one-shot request (int) */
};

typedef struct {
    const char *name;
    enum cmd_kind kind;
    double lo, hi;
    unsigned have;            /* the CS_OP_ bit it sets */
    size_t field;             /* of its value in cs_op_event_t */
    size_t override_field;    /* CMD_GOAL: of the override flag */
    const char *const *words; /* CMD_WORD: NULL-terminated */
} cmd_spec_t;

static const char *const MODE_WORDS[] = {"off", "auto", "manual", "estop", NULL}; /* enum cm_mode */
static const char *const SENSOR_WORDS[] = {"ok", "fail", NULL};

#define EV(f) offsetof(cs_op_event_t, f)
static const cmd_spec_t COMMANDS[] = {
    {"mode", CMD_WORD, 0, 0, CS_OP_MODE, EV(mode), 0, MODE_WORDS},
/* the signals' ranges (cm_signals.h) */
#define SIG_LO_HI(row) CM_SIG_MIN_SI(row), CM_SIG_MAX_SI(row)
    {"scope_goal_m", CMD_GOAL, SIG_LO_HI(CM_SIG_OP_SCOPE_GOAL_MM), CS_OP_SCOPE_GOAL, EV(scope_goal_m),
     EV(scope_override), NULL},
    {"tension_goal_n", CMD_GOAL, SIG_LO_HI(CM_SIG_OP_TENSION_GOAL_CN), CS_OP_TENSION_GOAL, EV(tension_goal_n),
     EV(tension_override), NULL},
    {"manual_payout_mps", CMD_NUMBER, SIG_LO_HI(CM_SIG_MANUAL_PAYOUT_UMPS), CS_OP_MANUAL_RATE,
     EV(manual_payout_mps), 0, NULL},
    {"fault_reset", CMD_ONCE, 0, 0, CS_OP_FAULT_RESET, EV(fault_reset), 0, NULL},
    {"ship_speed_mps", CMD_NUMBER, -SHIP_SPEED_MAX_MPS, SHIP_SPEED_MAX_MPS, CS_OP_SHIP_SPEED,
     EV(ship_speed_mps), 0, NULL},
    {"vehicle_depth_m", CMD_NUMBER, SIG_LO_HI(CM_SIG_VEHICLE_DEPTH_CM), CS_OP_VEHICLE_DEPTH,
     EV(vehicle_depth_m), 0, NULL},
    /* the formation's heading (not wrapped: the sign of the change is the
     * side of the turn), the ship's turn-rate limit for it (checked against
     * [ship] max_turn_rate_dps once the file is read), the vehicle's track
     * offset to port (the lateral offset sensor's range, cm_signals.h) */
    {"ship_heading_deg", CMD_NUMBER, -720, 720, CS_OP_SHIP_HEADING, EV(ship_heading_deg), 0, NULL},
    {"ship_turn_rate_dps", CMD_NUMBER, 0, 30, CS_OP_SHIP_TURN_RATE, EV(ship_turn_rate_dps), 0, NULL},
    {"vehicle_offset_m", CMD_NUMBER, SIG_LO_HI(CM_SIG_LATERAL_OFFSET_DM), CS_OP_VEHICLE_OFFSET,
     EV(vehicle_offset_m), 0, NULL},
    /* a fault of the plant's sheave load cell (the tension mode's fallback) */
    {"sheave_sensor", CMD_WORD, 0, 0, CS_OP_SHEAVE_SENSOR, EV(sheave_sensor), 0, SENSOR_WORDS},
#undef SIG_LO_HI
};
#define N_COMMANDS (sizeof COMMANDS / sizeof COMMANDS[0])

/* "a, b, c": the names of a NULL-terminated list, or of the command table. */
static void join_names(const char *const *words, char *buf, size_t len)
{
    size_t n = 0;
    buf[0] = '\0';
    for (size_t i = 0; words ? words[i] != NULL : i < N_COMMANDS; i++) {
        int w = snprintf(buf + n, len - n, "%s%s", n ? ", " : "", words ? words[i] : COMMANDS[i].name);
        if (w < 0 || (size_t)w >= len - n)
            return;
        n += (size_t)w;
    }
}

static void set_field_int(cs_op_event_t *ev, size_t offset, int v)
{
    memcpy((unsigned char *)ev + offset, &v, sizeof v);
}

static int cmd_number(parse_t *p, const cmd_spec_t *c, cs_op_event_t *ev, const char *val)
{
    double v;
    if (parse_number(val, &v, NULL))
        return parse_error(p, "commands", "at", "%s='%s' %s", c->name, val, number_problem(val));
    if (v < c->lo || v > c->hi)
        return parse_error(p, "commands", "at", "%s=%.9g is out of range [%.9g, %.9g]", c->name, v, c->lo,
                           c->hi);
    memcpy((unsigned char *)ev + c->field, &v, sizeof v);
    return 0;
}

/* One assignment of a [commands] line. */
static int cmd_assign(parse_t *p, cs_op_event_t *ev, const char *name, const char *val)
{
    const cmd_spec_t *c = NULL;
    for (size_t i = 0; i < N_COMMANDS && !c; i++)
        if (!strcmp(name, COMMANDS[i].name))
            c = &COMMANDS[i];
    if (!c) {
        char names[256];
        join_names(NULL, names, sizeof names);
        return parse_error(p, "commands", "at", "unknown command '%s' (%s)", name, names);
    }
    switch (c->kind) {
    case CMD_WORD:
        for (int i = 0; c->words[i]; i++)
            if (!strcmp(val, c->words[i])) {
                ev->have |= c->have;
                set_field_int(ev, c->field, i);
                return 0;
            }
        char words[128];
        join_names(c->words, words, sizeof words);
        return parse_error(p, "commands", "at", "%s='%s' is not one of %s", c->name, val, words);
    case CMD_GOAL:
        ev->have |= c->have;
        set_field_int(ev, c->override_field, strcmp(val, "table") != 0);
        return strcmp(val, "table") ? cmd_number(p, c, ev, val) : 0;
    case CMD_NUMBER:
        ev->have |= c->have;
        return cmd_number(p, c, ev, val);
    case CMD_ONCE:
        if (strcmp(val, "1"))
            return parse_error(p, "commands", "at", "%s='%s': only 1 is meaningful", c->name, val);
        ev->have |= c->have;
        set_field_int(ev, c->field, 1);
        return 0;
    }
    return -1;
}

size_t cs_op_event_format(const cs_op_event_t *ev, unsigned mask, char *buf, size_t len)
{
    size_t n = 0;
    if (len == 0)
        return 0;
    buf[0] = '\0';
    for (size_t i = 0; i < N_COMMANDS; i++) {
        const cmd_spec_t *c = &COMMANDS[i];
        if (!(ev->have & mask & c->have))
            continue;
        const unsigned char *base = (const unsigned char *)ev;
        int iv = 0, w = 0;
        double dv = 0;
        switch (c->kind) {
        case CMD_WORD: {
            int words = 0;
            while (c->words[words])
                words++;
            memcpy(&iv, base + c->field, sizeof iv);
            w = snprintf(buf + n, len - n, " %s=%s", c->name, iv >= 0 && iv < words ? c->words[iv] : "?");
            break;
        }
        case CMD_GOAL:
            memcpy(&iv, base + c->override_field, sizeof iv);
            if (!iv) {
                w = snprintf(buf + n, len - n, " %s=table", c->name);
                break;
            }
            /* fall through */
        case CMD_NUMBER:
            memcpy(&dv, base + c->field, sizeof dv);
            w = snprintf(buf + n, len - n, " %s=%.9g", c->name, dv);
            break;
        case CMD_ONCE:
            w = snprintf(buf + n, len - n, " %s=1", c->name);
            break;
        }
        if (w < 0 || (size_t)w >= len - n) {
            buf[n] = '\0'; /* the assignment did not fit: none of it */
            break;
        }
        n += (size_t)w;
    }
    return n;
}

/* [commands] at = <t_s> name=value ... */
static int add_command(parse_t *p, const char *key, const char *value)
{
    if (strcmp(key, "at"))
        return parse_error(p, "commands", key, "unknown key (each line is 'at = <t_s> name=value ...')");
    cs_scenario_t *sc = p->sc;
    if (sc->n_events >= CS_SCENARIO_MAX_EVENTS)
        return parse_error(p, "commands", "at", "more than %d command lines", CS_SCENARIO_MAX_EVENTS);
    cs_op_event_t *ev = &sc->events[sc->n_events];
    memset(ev, 0, sizeof *ev);
    ev->line = p->line;
    char buf[256];
    if (strlen(value) >= sizeof buf)
        return parse_error(p, "commands", "at", "line too long");
    strcpy(buf, value);
    char *save = NULL;
    char *tok = strtok_r(buf, " \t", &save);
    if (!tok || parse_number(tok, &ev->t_s, NULL) || ev->t_s < 0 || ev->t_s > 1e6)
        return parse_error(p, "commands", "at", "'%s' does not start with a time in s in [0, 1e6]", value);
    if (sc->n_events > 0 && ev->t_s < sc->events[sc->n_events - 1].t_s)
        return parse_error(p, "commands", "at", "time %.9g s is before the previous line's", ev->t_s);
    int n = 0;
    while ((tok = strtok_r(NULL, " \t", &save))) {
        char *eq = strchr(tok, '=');
        if (!eq || eq == tok || !eq[1])
            return parse_error(p, "commands", "at", "'%s' is not name=value", tok);
        *eq = '\0';
        if (cmd_assign(p, ev, tok, eq + 1) < 0)
            return -1;
        n++;
    }
    if (n == 0)
        return parse_error(p, "commands", "at", "'%s' changes nothing", value);
    sc->n_events++;
    return 0;
}

static int in_list(const char *s, const char *const *list, size_t n)
{
    for (size_t i = 0; i < n; i++)
        if (!strcmp(s, list[i]))
            return (int)i;
    return -1;
}

/* The controller's sections: to the hook, with the line (and the header
 * lines, where a cross-key error of an empty section is named). */
static int foreign_item(parse_t *p, const cm_ini_item_t *it)
{
    if (!p->foreign)
        return it->key
                   ? parse_error(p, it->section, it->key, "controller sections are not read by this program")
                   : 0;
    char why[512] = "";
    int r = p->foreign(p->foreign_ctx, it->section, it->key, it->value, it->line, it->continuation, why,
                       sizeof why);
    if (r == 0)
        return 0;
    if (!it->key)
        return parse_error(p, it->section, "", "%s", why[0] ? why : "refused");
    if (r == 1)
        return parse_error(p, it->section, it->key, "unknown key");
    /* the hook's message may already start with "[section] key: " */
    const char *reason = why[0] ? why : "bad value";
    char prefix[160];
    snprintf(prefix, sizeof prefix, "[%s] %s: ", it->section, it->key);
    if (!strncmp(reason, prefix, strlen(prefix)))
        reason += strlen(prefix);
    return parse_error(p, it->section, it->key, "%s", reason);
}

/* A part's row (sys_part.h) as a row of this table: its value in
 * cs_scenario_t's model; a winch's rate limit (its key ending in
 * max_rate_mps) within the payout rate command's range (the controller's
 * signal, which the system library does not see). */
static key_spec_t part_spec(const cs_key_row_t *r, int role)
{
    static const enum key_type TYPE[] = {[CS_KEY_DOUBLE] = K_DOUBLE,
                                         [CS_KEY_INT] = K_INT,
                                         [CS_KEY_VEC3] = K_VEC3,
                                         [CS_KEY_DEG] = K_DEG,
                                         [CS_KEY_PART] = K_PART};
    /* K_PART: the role in min (a name has no range) */
    key_spec_t k = {r->section,
                    r->key,
                    TYPE[r->kind],
                    SC(model) + r->offset,
                    r->kind == CS_KEY_PART ? r->role : r->min,
                    r->max,
                    r->min_open,
                    OPT};
    const double rate_max = CM_SIG_MAX_SI(CM_SIG_PAYOUT_RATE_CMD_UMPS);
    const size_t len = strlen(r->key), sfx = strlen("max_rate_mps");
    if (role == CS_PART_WINCH && len >= sfx && !strcmp(r->key + len - sfx, "max_rate_mps") &&
        k.max > rate_max)
        k.max = rate_max;
    return k;
}

/* The parts' rows in one numbering after the table's: the registry's
 * [section] model rows, then each part's own; 0 past the last. */
static int part_key(size_t j, key_spec_t *k)
{
    const cs_key_row_t *rows;
    const size_t n_model = cs_parts_model_rows(&rows);
    if (j < n_model) {
        *k = part_spec(&rows[j], -1);
        return 1;
    }
    j -= n_model;
    for (size_t i = 0; i < cs_parts_count(); i++) {
        const cs_part_t *pt = cs_parts_at(i);
        if (j < pt->n_keys) {
            *k = part_spec(&pt->keys[j], pt->role);
            return 1;
        }
        j -= pt->n_keys;
    }
    return 0;
}

/* Every key in one numbering: the table's, then the parts' (part_key); 0
 * past the last. */
static int key_at(size_t i, key_spec_t *k)
{
    if (i < N_KEYS) {
        *k = KEYS[i];
        return 1;
    }
    return i - N_KEYS < MAX_PART_KEYS && part_key(i - N_KEYS, k);
}

/* "unknown key", with the key probably meant: the same name in another
 * section, or the nearest name of this section (at most 3 edits, and fewer
 * than half the name, so short typos do not suggest unrelated keys). */
static int unknown_key(parse_t *p, const char *section, const char *key)
{
    key_spec_t k;
    for (size_t i = 0; key_at(i, &k); i++)
        if (!strcmp(k.key, key))
            return parse_error(p, section, key, "unknown key (did you mean [%s] %s? it belongs in [%s])",
                               k.section, key, k.section);
    const char *best = NULL;
    int best_d = 4;
    const int half = (int)(strlen(key) + 1) / 2;
    for (size_t i = 0; key_at(i, &k); i++) {
        if (strcmp(k.section, section))
            continue;
        const int d = cm_ini_name_distance(key, k.key);
        if (d < best_d && d < half)
            best_d = d, best = k.key;
    }
    if (best)
        return parse_error(p, section, key, "unknown key (did you mean %s?)", best);
    return parse_error(p, section, key, "unknown key");
}

/* A key of the simulator's tables (its own, then the parts'). */
static int own_key(parse_t *p, const char *section, const char *key, const char *value)
{
    key_spec_t k;
    for (size_t i = 0; key_at(i, &k); i++) {
        if (strcmp(k.section, section) || strcmp(k.key, key))
            continue;
        if (p->seen[i])
            return parse_error(p, section, key, "given twice (first at line %d)", p->seen[i]);
        p->seen[i] = p->line;
        return set_key(p, &k, value);
    }
    return unknown_key(p, section, key);
}

/* One item from the line reader (cm_ini_fn): 0 taken, -1 with the error. */
static int handler(void *user, const cm_ini_item_t *it, char *why, size_t why_len)
{
    parse_t *p = user;
    p->line = it->line;
    const char *section = it->section, *key = it->key;
    int own = in_list(section, OWN_SECTIONS, sizeof OWN_SECTIONS / sizeof OWN_SECTIONS[0]);
    int rc = 0;
    if (own < 0)
        rc = foreign_item(p, it); /* the reader passes only the sections it was given */
    else if ((p->section_line[own] = it->line), !key)
        rc = 0;
    else if (it->continuation)
        rc = parse_error(p, section, key,
                         "an indented line continues this key's value, and only [goal_table] lists continue "
                         "(remove the indentation)");
    else if (!strcmp(section, "current"))
        rc = strcmp(key, "point")
                 ? parse_error(p, section, key,
                               "unknown key (each line is 'point = <depth_m> <vx> <vy> <vz>')")
                 : add_current_point(p, it->value);
    else if (!strcmp(section, "commands"))
        rc = add_command(p, key, it->value);
    else
        rc = own_key(p, section, key, it->value);
    if (rc == 0)
        return 0;
    snprintf(why, why_len, "%s", p->msg);
    return -1;
}

/* The physical parameters default to sim/PARAMETERS.md; a scenario overrides
 * what it needs. */
static void defaults(cs_scenario_t *sc)
{
    memset(sc, 0, sizeof *sc);
    cs_system_model_default(&sc->model, 1);
    sc->snapshot_interval_s = 10.0;
    sc->transient_s = 0.0;
    sc->diverged_constraint_m = 1.0;
    sc->waves_heading_deg = sc->model.waves.heading_rad * (180.0 / 3.14159265358979323846);
    sc->waves_seed = (int)sc->model.waves.seed;
}

static size_t key_index(const char *key)
{
    size_t i;
    for (i = 0; i < N_KEYS - 1 && strcmp(KEYS[i].key, key); i++)
        ;
    return i;
}

int cs_duration_check(double duration_s, char *err, size_t err_len)
{
    /* a run is whole control ticks: 0.05 s would silently be one 0.1 s tick */
    const double ticks = duration_s / PERIOD_S, whole = floor(ticks + 0.5);
    if (fabs(ticks - whole) <= 1e-9 * ticks)
        return 0;
    const double below = floor(ticks) * PERIOD_S, above = ceil(ticks) * PERIOD_S;
    if (below > 0)
        snprintf(err, err_len, "%.9g s is not a whole number of %g s control ticks (%.9g s or %.9g s are)",
                 duration_s, PERIOD_S, below, above);
    else
        snprintf(err, err_len, "%.9g s is less than one %g s control tick (%.9g s is one)", duration_s,
                 PERIOD_S, above);
    return -1;
}

/* Cross-key rules, checked once the whole file is read. */
static int check_whole(parse_t *p)
{
    cs_scenario_t *sc = p->sc;
    for (size_t i = 0; i < N_KEYS; i++) {
        if (KEYS[i].required && !p->seen[i]) {
            int own = in_list(KEYS[i].section, OWN_SECTIONS, sizeof OWN_SECTIONS / sizeof OWN_SECTIONS[0]);
            if (p->section_line[own]) {
                p->line = p->section_line[own];
                return parse_error(p, KEYS[i].section, KEYS[i].key, "missing required key");
            }
            /* no such section: named at the end of the file, where it would go */
            return parse_error(p, KEYS[i].section, KEYS[i].key,
                               "missing required key (the file has no [%s] section)", KEYS[i].section);
        }
    }
    /* within its bounds, and the control period a whole number of steps */
    p->line = p->seen[key_index("dt_s")];
    char dterr[200];
    if (cs_system_dt_check(sc->model.dt_s, &sc->model.dt_s, dterr, sizeof dterr) != 0)
        return parse_error(p, "run", "dt_s", "%s", dterr);
    char durerr[200];
    if (cs_duration_check(sc->duration_s, durerr, sizeof durerr) != 0) {
        p->line = p->seen[key_index("duration_s")];
        return parse_error(p, "run", "duration_s", "%s", durerr);
    }
    double snaps = sc->snapshot_interval_s / PERIOD_S;
    if (p->seen[key_index("snapshot_interval_s")])
        p->line = p->seen[key_index("snapshot_interval_s")];
    if (fabs(snaps - floor(snaps + 0.5)) > 1e-9 * snaps)
        return parse_error(p, "run", "snapshot_interval_s",
                           "%.9g s is not a multiple of the %g s control period", sc->snapshot_interval_s,
                           PERIOD_S);
    int run = 0;
    const int initial_line = p->seen[key_index("initial")];
    if (sc->initial == CS_INITIAL_STRAIGHT) {
        size_t i = key_index("initial_dir");
        double *d = sc->initial_dir;
        if (!p->seen[i] || d[0] * d[0] + d[1] * d[1] + d[2] * d[2] < 1e-12) {
            p->line = p->seen[i] ? p->seen[i] : initial_line;
            return parse_error(p, "run", "initial_dir",
                               "a straight start (initial = straight, line %d) needs a nonzero direction",
                               initial_line);
        }
    } else {
        size_t i = key_index("initial_tension_n");
        if (!p->seen[i]) {
            p->line = p->section_line[run] ? p->section_line[run] : p->line;
            return parse_error(
                p, "run", "initial_tension_n",
                "a steady start (initial = steady, line %d) needs the tension it is relaxed for",
                initial_line);
        }
        /* a cable without tension at the vehicle has no steady tow shape: it hangs slack */
        if (!(sc->initial_tension_n > 0.0)) {
            p->line = p->seen[i];
            return parse_error(
                p, "run", "initial_tension_n",
                "%.9g N: a steady start (initial = steady, line %d) needs a tension > 0 at the "
                "vehicle: a cable without tension has no steady shape, it hangs slack",
                sc->initial_tension_n, initial_line);
        }
        /* the steady solver's own bound, here with the keys' lines */
        const double below_m = sc->vehicle_depth_cmd_m + sc->model.ship.tow_point_m[2];
        if (sc->initial_scope_m <= below_m) {
            p->line = p->seen[key_index("initial_scope_m")];
            return parse_error(
                p, "run", "initial_scope_m",
                "%.9g m cannot reach the vehicle %.9g m below the tow point ([uuv] depth_cmd_m, "
                "[ship] tow_point_m) for a steady start (initial = steady, line %d)",
                sc->initial_scope_m, below_m, initial_line);
        }
    }
    /* The rods are slender (drag and inertia of a thin rod): none may be
     * shorter than the cable is thick. 1e-9 m over 50 rods passed the range
     * and stopped the run at its start naming no key. */
    const double rod_m = sc->initial_scope_m / sc->model.cable.n;
    if (rod_m < sc->model.cable.diameter_m) {
        p->line = p->seen[key_index("initial_scope_m")];
        return parse_error(p, "run", "initial_scope_m",
                           "%.9g m over n = %d rods makes rods of %.3g m, shorter than the cable's diameter "
                           "%.9g m ([cable] diameter_m): the rods must be longer than the cable is thick, so "
                           "the scope at least %.9g m",
                           sc->initial_scope_m, sc->model.cable.n, rod_m, sc->model.cable.diameter_m,
                           sc->model.cable.diameter_m * sc->model.cable.n);
    }
    /* the sea state as a whole (its steepness: Hs against Tp) */
    sc->model.waves.heading_rad = sc->waves_heading_deg * (3.14159265358979323846 / 180.0);
    sc->model.waves.seed = (uint64_t)sc->waves_seed;
    char werr[240];
    if (cs_waves_model_check(&sc->model.waves, werr, sizeof werr) != 0) {
        const size_t hs = key_index("hs_m");
        p->line = p->seen[hs] ? p->seen[hs] : p->line;
        return parse_error(p, "waves", "hs_m", "%s", werr);
    }
    /* a turn rate the ship cannot give, or none at all */
    for (int i = 0; i < sc->n_events; i++) {
        const cs_op_event_t *ev = &sc->events[i];
        const double max_dps = sc->model.ship.max_turn_rate_rps * 180.0 / 3.14159265358979323846;
        if ((ev->have & CS_OP_SHIP_TURN_RATE) &&
            !(ev->ship_turn_rate_dps > 0.0 && ev->ship_turn_rate_dps <= max_dps * (1.0 + 1e-12))) {
            p->line = ev->line;
            return parse_error(p, "commands", "at",
                               "ship_turn_rate_dps=%.9g must be > 0 and at most the ship's limit ([ship] "
                               "max_turn_rate_dps = %.9g)",
                               ev->ship_turn_rate_dps, max_dps);
        }
    }
    /* statistics and the verdict start at transient_s: at or after the end nothing is ever judged */
    if (sc->transient_s >= sc->duration_s) {
        const size_t i = key_index("transient_s");
        p->line = p->seen[i] ? p->seen[i] : p->seen[key_index("duration_s")];
        return parse_error(p, "run", "transient_s",
                           "%.9g s is not before the end of the run ([run] duration_s = %.9g s, line %d): no "
                           "tick would be judged; make it shorter than the run",
                           sc->transient_s, sc->duration_s, p->seen[key_index("duration_s")]);
    }
    /* a command after the end of the run would silently never act */
    for (int i = 0; i < sc->n_events; i++)
        if (sc->events[i].t_s > sc->duration_s + 1e-9) {
            p->line = sc->events[i].line;
            return parse_error(
                p, "commands", "at",
                "time %.9g s is after the end of the run ([run] duration_s = %.9g s, line %d): the command "
                "would never be given",
                sc->events[i].t_s, sc->duration_s, p->seen[key_index("duration_s")]);
        }
    return 0;
}

int cs_scenario_key(size_t i, cs_scenario_key_t *k)
{
    key_spec_t spec;
    if (!key_at(i, &spec))
        return -1;
    static cs_scenario_t def; /* the defaults, as the parser starts from them */
    defaults(&def);
    const key_spec_t *s = &spec;
    memset(k, 0, sizeof *k);
    k->section = s->section;
    k->key = s->key;
    k->min = s->min;
    k->max = s->max;
    k->min_open = s->min_open;
    k->required = s->required;
    k->is_number = s->type == K_DOUBLE || s->type == K_DEG || s->type == K_INT || s->type == K_VEC3;
    const unsigned char *base = (const unsigned char *)&def + s->offset;
    double v[3];
    int iv;
    static char words[4][96];
    switch (s->type) {
    case K_DOUBLE:
    case K_DEG:
        memcpy(v, base, sizeof v[0]);
        if (s->type == K_DEG)
            v[0] *= 180.0 / 3.14159265358979323846;
        k->takes = "a number";
        snprintf(k->default_text, sizeof k->default_text, "%.9g", v[0]);
        break;
    case K_INT:
        memcpy(&iv, base, sizeof iv);
        k->takes = "an integer";
        snprintf(k->default_text, sizeof k->default_text, "%d", iv);
        break;
    case K_VEC3:
        memcpy(v, base, sizeof v);
        k->takes = "three numbers";
        snprintf(k->default_text, sizeof k->default_text, "%.9g %.9g %.9g", v[0], v[1], v[2]);
        break;
    case K_INITIAL:
    case K_SOLVER:
    case K_INTEGRATOR: {
        memcpy(&iv, base, sizeof iv);
        char *w = words[s->type - K_INITIAL];
        size_t n = (size_t)snprintf(w, sizeof words[0], "one of ");
        for (const named_t *nm = NAMES_OF_TYPE[s->type]; nm->name; nm++) {
            n += (size_t)snprintf(w + n, sizeof words[0] - n, "%s%s",
                                  nm == NAMES_OF_TYPE[s->type] ? "" : ", ", nm->name);
            if (nm->value == iv)
                snprintf(k->default_text, sizeof k->default_text, "%s", nm->name);
        }
        k->takes = w;
        break;
    }
    case K_PART: {
        /* the registered parts of the role (min), by name; the value their index */
        memcpy(&iv, base, sizeof iv);
        char *w = words[3];
        size_t n = (size_t)snprintf(w, sizeof words[0], "one of ");
        const cs_part_t *pt;
        for (int j = 0; (pt = cs_part_of_role((int)s->min, j)) != NULL; j++) {
            n += (size_t)snprintf(w + n, sizeof words[0] - n, "%s%s", j ? ", " : "", pt->name);
            if (j == iv)
                snprintf(k->default_text, sizeof k->default_text, "%s", pt->name);
        }
        k->takes = w;
        k->min = k->max = 0; /* a name has no range (min held the role) */
        break;
    }
    }
    if (s->required)
        k->default_text[0] = '\0';
    return 0;
}

int cs_scenario_load(const char *path, cs_scenario_t *sc, cs_foreign_key_fn foreign, void *foreign_ctx,
                     char *err, size_t err_len)
{
    parse_t p;
    memset(&p, 0, sizeof p);
    p.path = path;
    p.sc = sc;
    p.foreign = foreign;
    p.foreign_ctx = foreign_ctx;
    defaults(sc);
    const cm_ini_reader_t reader = {ALL_SECTIONS, LIST_SECTIONS, "a scenario file", handler, &p};
    const int lines = cm_ini_read(path, &reader, err, err_len);
    if (lines < 0)
        return -1;
    if (lines == 0) {
        snprintf(err, err_len, "%s: the file is empty (a scenario needs at least [run], [ship] and [uuv])",
                 path);
        return -1;
    }
    p.line = lines; /* a rule that names no key is reported at the end of the file */
    if (check_whole(&p) < 0) {
        snprintf(err, err_len, "%s:%d: %s", path, p.line, p.msg);
        return -1;
    }
    return 0;
}
