/* The closed loop of one run: every 100 ms control tick, observe the system,
 * quantize the sample, exchange it with the controller over a link, convert
 * the command back to SI, hold it while the system steps, log the tick. */
#ifndef CABLESIM_LOOP_H
#define CABLESIM_LOOP_H

#include <signal.h>

#include "cablesim/link.h"
#include "cablesim/scenario.h"

#define CS_TICK_S 0.1 /* CM_PERIOD_MS of the controller */

typedef struct {
    const char *scenario_path;
    const cs_scenario_t *scenario;
    cs_link_t *link;
    const char *out_dir;
    int quiet;                          /* no progress line, no summary on stdout */
    volatile sig_atomic_t *stop_signal; /* set by a signal handler: finish the tick and stop */
} cs_loop_args_t;

/* Runs to the end (0), until a signal (128 + signal), or until an error (1,
 * message on stderr). The output files are complete and closed in every case;
 * summary.txt says how the run ended. */
int cs_run_loop(const cs_loop_args_t *a);

#endif
