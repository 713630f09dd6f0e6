/* Host-only controller configuration from INI scenario files (libinih; link
 * with -linih). Values are SI with the unit in the key name and are converted
 * to the firmware's integer LSBs (rounded to nearest) after validation. The
 * signals' ranges below, and the goal table axes', are the signal table's
 * (cablemgr/cm_signals.h), in SI.
 *
 * [controller]
 *   one key per row of the parameter table (CM_PARAMS in cablemgr/cm_params.h:
 *   its key, LSB and range; tools/docs/doc_tables.py params prints it). A key takes [min, max] of its row
 * in SI ((0, max] where min is 1 LSB); the rows' rules between parameters are cross-key rules. [goal_table]
 * (comma-separated lists; a long list may continue on indented lines) speed_mps             ship speed axis,
 * strictly increasing depth_m               vehicle depth axis, strictly increasing lateral_m lateral offset
 * axis (optional, default one point 0) scope_m               L_c, row-major: speed slowest, then depth, then
 * lateral tension_n             T_c, same order Cross-key rules (axis order, counts, ranges against the
 * limits) are checked by cm_params_check once the whole file is read (cm_config_file_end).
 *
 * A file is read once, by the host programs' one line reader (cm_ini.h):
 * cm_config_load for the node's config, cablesim's scenario reader (whose
 * hook hands these sections to cm_config_file_item) for a scenario. */
#ifndef CABLEMGR_CM_CONFIG_H
#define CABLEMGR_CM_CONFIG_H

#include <stddef.h>
#include "cablemgr/cablemgr.h"

/* Applies one key. Returns 0 if applied, 1 if section is neither
 * "controller" nor "goal_table" (not ours, ignored), -1 on an unknown key in
 * our sections or a bad value, with "[section] key: reason" in err. A list
 * key replaces the whole list (cm_config_load joins continuation lines). */
int cm_config_set(cm_params_t *p, const char *section, const char *key, const char *value, char *err,
                  size_t err_len);

/* A file being read item by item: each key's line, for "given twice" and for
 * naming the line of a cross-key error. */
#define CM_CONFIG_GOAL_KEYS 5 /* speed_mps, depth_m, lateral_m, scope_m, tension_n */
#define CM_CONFIG_MAX_KEYS (CM_PARAMS_COUNT + CM_CONFIG_GOAL_KEYS)
typedef struct {
    cm_params_t params;               /* the keys so far, over the caller's defaults */
    int key_line[CM_CONFIG_MAX_KEYS]; /* where each key was given, 0 = not */
    int header_line[2];               /* the last [controller], [goal_table] header */
    int last_line;                    /* the last line handed over */
    char table_file[256];             /* [controller] goal_table = FILE: the table read at the end */
    int table_file_line;
} cm_config_file_t;

/* Starts a file over p (cm_params_default, or what the caller has). */
void cm_config_file_begin(cm_config_file_t *f, const cm_params_t *p);

/* One item of the file at its line: a section header (key NULL) or a key
 * (continuation: an indented line continuing the key's list). Returns 0 if
 * taken, 1 if section is not ours, -1 with "[section] key: reason" in why: a
 * key given twice, a continuation of a single value, or what cm_config_set
 * refuses. */
int cm_config_file_item(cm_config_file_t *f, const char *section, const char *key, const char *value,
                        int line, int continuation, char *why, size_t why_len);

/* [controller] goal_table = FILE names a file holding the [goal_table] (as
 * `cablesim envelope` writes it), its path relative to the file's folder; it
 * is read when the file ends, and a [goal_table] section beside it is an
 * error. */

/* The file is read (last_line: its line count): 0 with the parameters in p if
 * they pass cm_params_check, else -1 with "path:line: [section] key: reason"
 * in err (the line of the key involved given last, else its section's
 * header), p unchanged. */
int cm_config_file_end(cm_config_file_t *f, const char *path, int last_line, cm_params_t *p, char *err,
                       size_t err_len);

/* Reads [controller] and [goal_table] of the INI file at path into p (which
 * should hold defaults first, cm_params_default), skipping the simulator's
 * sections of a scenario file (cm_config_scenario_sections). Any other
 * section (a misspelled [Controller], say), a key outside any section, a key
 * given twice, a NUL byte, a line longer than INI_MAX_LINE - 1 characters
 * and a directory are errors. Returns 0 if every key was valid and the result
 * passes cm_params_check, else -1 with "path:line: [section] key: reason" in
 * err (a cross-key rule names the line of the key involved given last). */
int cm_config_load(const char *path, cm_params_t *p, char *err, size_t err_len);

/* The simulator's sections of a scenario file, NULL-terminated. */
const char *const *cm_config_scenario_sections(void);

#endif
