/* The transports cablesim can close its loop over, by --transport name. A
 * transport declares the extra command-line flags it takes (each with one
 * value); main collects them and hands them to the chosen transport's open. */
#ifndef CABLESIM_APP_TRANSPORT_H
#define CABLESIM_APP_TRANSPORT_H

#include <signal.h>
#include <stddef.h>

#include "cablemgr/cablemgr.h"
#include "cablesim/link.h"

#define CS_TRANSPORT_MAX_OPTS 8

typedef struct {
    const cm_params_t *params; /* the scenario's controller parameters */
    const char *params_source; /* the scenario file they came from */
    int n_opts;
    const char *opt_name[CS_TRANSPORT_MAX_OPTS]; /* e.g. "--lcm-url" */
    const char *opt_value[CS_TRANSPORT_MAX_OPTS];
    volatile sig_atomic_t *stop; /* set by a signal handler: links that wait give up at once */
    const char *out_dir;         /* the run's output folder (a link may add its report there) */
} cs_transport_args_t;

/* The value given for flag, or NULL. */
const char *cs_transport_opt(const cs_transport_args_t *a, const char *flag);

typedef struct {
    const char *name;
    const char *help;           /* one line for --help */
    const char *const flags[6]; /* value flags this transport takes, NULL-terminated */
    const char *const flag_help[6];
    cs_link_t *(*open)(const cs_transport_args_t *a, char *err, size_t err_len);
} cs_transport_t;

extern const cs_transport_t CS_TRANSPORTS[];
extern const int CS_N_TRANSPORTS;

const cs_transport_t *cs_transport_find(const char *name);

/* "inproc, lcm, can, pil": the table's names, for messages. */
void cs_transport_names(char *buf, size_t len);

#endif
