/* A scenario file: the system model, the run settings and the operator's
 * commands over time, read once from an INI file by the host programs' line
 * reader (cm_ini.h, around libinih). Every value is range-checked; the first
 * error in the file stops the parse and names file, line, key and reason.
 * The keys and header lines of the sections the simulator does not own
 * ([controller], [goal_table]) are handed, with their lines, to a
 * caller-supplied hook. cablesim's hook (scenario_ctrl.c) is the controller's
 * config reader, cm_config_file_item: it alone decides what those keys mean,
 * and its refusal is this parse's error at that line; its cross-key rules are
 * checked once the file is read (cs_scenario_load_all). */
#ifndef CABLESIM_SCENARIO_H
#define CABLESIM_SCENARIO_H

#include <stddef.h>
#include <stdint.h>

#include "cablesim/system.h"

enum cs_initial { CS_INITIAL_STRAIGHT = 0, CS_INITIAL_STEADY = 1 };

/* What one [commands] line changes; a field applies only if its have_ bit is set. */
enum {
    CS_OP_MODE = 1u << 0,
    CS_OP_SCOPE_GOAL = 1u << 1,   /* scope_goal_m=<m> or scope_goal_m=table */
    CS_OP_TENSION_GOAL = 1u << 2, /* tension_goal_n=<N> or tension_goal_n=table */
    CS_OP_MANUAL_RATE = 1u << 3,
    CS_OP_FAULT_RESET = 1u << 4,
    CS_OP_SHIP_SPEED = 1u << 5,
    CS_OP_VEHICLE_DEPTH = 1u << 6,
    CS_OP_SHIP_HEADING = 1u << 7,
    CS_OP_SHIP_TURN_RATE = 1u << 8,
    CS_OP_VEHICLE_OFFSET = 1u << 9,
    CS_OP_SHEAVE_SENSOR = 1u << 10, /* the simulated sheave load cell fails or is repaired */
};
/* The commands that go to the controller in the operator message; the others
 * are the ship's and the vehicle's set points. */
#define CS_OP_TO_CONTROLLER                                                                                  \
    (CS_OP_MODE | CS_OP_SCOPE_GOAL | CS_OP_TENSION_GOAL | CS_OP_MANUAL_RATE | CS_OP_FAULT_RESET)

typedef struct {
    double t_s;
    unsigned have;
    int mode;           /* enum cm_mode */
    int scope_override; /* 0 = back to the goal table */
    double scope_goal_m;
    int tension_override;
    double tension_goal_n;
    double manual_payout_mps;
    int fault_reset;
    double ship_speed_mps;
    double vehicle_depth_m;
    double ship_heading_deg;   /* the formation's heading (sim/src/system/README.md, "Turns") */
    double ship_turn_rate_dps; /* > 0, at most [ship] max_turn_rate_dps */
    double vehicle_offset_m;   /* the vehicle's track, to port of the formation's */
    int sheave_sensor;         /* 0 ok, 1 failed: its samples then arrive flagged invalid */
    int line;                  /* where it was written, for messages */
} cs_op_event_t;

#define CS_SCENARIO_MAX_EVENTS 64

typedef struct {
    cs_system_model_t model;
    /* [run] */
    double duration_s;
    double snapshot_interval_s;
    double transient_s;           /* constraint error is judged after this */
    double diverged_constraint_m; /* the run stops as diverged when the tip constraint error exceeds this */
    int initial;                  /* enum cs_initial */
    double initial_scope_m;
    double initial_dir[3];    /* straight start: direction of the rods */
    double initial_tension_n; /* steady start: tension the shape is relaxed for */
    /* initial commands, held until a [commands] line changes them */
    double ship_speed_cmd_mps;  /* [ship] speed_cmd_mps */
    double vehicle_depth_cmd_m; /* [uuv] depth_cmd_m */
    /* [waves] heading_deg and seed as given (model.waves takes them in rad, uint64) */
    double waves_heading_deg;
    int waves_seed;
    int n_events;
    cs_op_event_t events[CS_SCENARIO_MAX_EVENTS];
} cs_scenario_t;

/* An item of a section the simulator does not own, at its line: a key
 * (continuation: an indented line continuing the key's list) or, with key
 * NULL, the section's header line. 0 taken, 1 not mine (an unknown key), -1
 * refused (reason in err). The signature of cm_config_file_item, minus its
 * file. */
typedef int (*cs_foreign_key_fn)(void *ctx, const char *section, const char *key, const char *value, int line,
                                 int continuation, char *err, size_t err_len);

/* 0 ok; -1 with "FILE:LINE: [section] key: reason" in err. foreign may be
 * NULL (then every non-simulator section is an error). */
int cs_scenario_load(const char *path, cs_scenario_t *sc, cs_foreign_key_fn foreign, void *foreign_ctx,
                     char *err, size_t err_len);

/* Appends " name=value" for each command of ev whose bit is in mask, in the
 * [commands] table's order and spelling; returns the characters written
 * (the text stops at the last whole assignment that fits). */
size_t cs_op_event_format(const cs_op_event_t *ev, unsigned mask, char *buf, size_t len);

/* The simulator's own section names, NULL-terminated (the controller's loader
 * skips exactly these; a test keeps the two lists equal). */
const char *const *cs_scenario_sections(void);

/* 0 if duration_s is a whole number of control ticks, else -1 with the
 * nearest that are in err. */
int cs_duration_check(double duration_s, char *err, size_t err_len);

/* One key of the simulator's table, for documents generated from it (the
 * template scenario): its place, what it takes and its default. */
typedef struct {
    const char *section, *key;
    const char *takes; /* "a number", "an integer", "three numbers" or "one of a, b, c" */
    double min, max;
    int min_open, required, is_number; /* is_number: min..max applies (also to each of three numbers) */
    char default_text[96];             /* as a scenario would write it; "" when required */
} cs_scenario_key_t;

/* The i-th key (0..) into k; 0, or -1 past the last. */
int cs_scenario_key(size_t i, cs_scenario_key_t *k);

#endif
