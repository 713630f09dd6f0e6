/* The one INI line reader of the host programs (libinih; link with -linih):
 * the node's config files (cm_config_load) and cablesim's scenario files
 * (cs_scenario_load) are read by it, so both refuse the same things with the
 * same FILE:LINE: messages.
 *
 * Around inih's parse it counts lines (Debian's libinih is built without
 * INI_HANDLER_LINENO), says which lines are indented continuations of the
 * key before (inih's multi-line values), refuses NUL bytes and lines longer
 * than inih's buffer (inih would end the line at a NUL and read the rest of
 * a long line as a new one), and checks every section header against the
 * caller's list, naming the likely section of a misspelled one. */
#ifndef CABLEMGR_CM_INI_H
#define CABLEMGR_CM_INI_H

#include <stddef.h>

/* One key = value line, or (key NULL) a section header line. */
typedef struct {
    const char *section; /* "" before the first header */
    const char *key;     /* NULL: the header of section */
    const char *value;
    int line;         /* 1-based */
    int continuation; /* an indented line continuing key's value */
} cm_ini_item_t;

/* Called for each item in file order. Returns 0 to go on, or -1 to stop with
 * the reason in why (without FILE:LINE:, which the reader adds). */
typedef int (*cm_ini_fn)(void *ctx, const cm_ini_item_t *item, char *why, size_t why_len);

typedef struct {
    const char *const *sections;      /* known section names, NULL-terminated */
    const char *const *list_sections; /* those whose values may continue on indented lines (the
                                         hint of a too-long line), NULL-terminated, or NULL */
    const char *what;                 /* "a scenario file": the directory message */
    cm_ini_fn fn;
    void *ctx;
} cm_ini_reader_t;

/* Reads the file at path. Returns the number of lines read (0: an empty
 * file, not an error here) when fn accepted every item, or -1 at the first
 * error in the file with "path:line: reason" in err ("path: reason" where
 * there is no line: cannot open, a directory). A key before any section
 * header is an error ("key: key outside any section"), as is a header not in
 * r->sections. */
int cm_ini_read(const char *path, const cm_ini_reader_t *r, char *err, size_t err_len);

/* Edit distance (insert, delete, substitute) of two names, ignoring case; 99
 * past 31 characters. The readers' "did you mean" for sections and keys. */
int cm_ini_name_distance(const char *a, const char *b);

#endif
