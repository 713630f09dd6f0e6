/* The closed loop of one run. Every 100 ms control tick runs four named
 * phases (loop.c): schedule (the [commands] lines due), exchange (the system
 * observed and quantized, the sample out over the link, the command in, back
 * in SI, held), log (the row, the shape, the summary's statistics, the
 * published state), then step (the physics to the next tick under the held
 * command; not after the last tick). */
#ifndef CABLESIM_LOOP_H
#define CABLESIM_LOOP_H

#include <signal.h>

#include "cablemgr/cablemgr.h"
#include "cablesim/link.h"
#include "scenario.h"

/* The control tick: the controller's period (100 ms / 1000.0 is the double
 * 0.1 exactly as the literal was). */
#define CS_TICK_S (CM_PERIOD_MS / 1000.0)
/* The integration step's upper bound (system.h) is this period. */
_Static_assert(CS_HOLD_PERIOD_MS == CM_PERIOD_MS, "the step bound CS_DT_MAX_S must be the control period");

typedef struct {
    const char *scenario_path;
    const cs_scenario_t *scenario;
    cs_link_t *link;
    const char *out_dir;
    int quiet;                          /* no progress line, no summary on stdout */
    volatile sig_atomic_t *stop_signal; /* set by a signal handler: finish the tick and stop */
    int force;                          /* replace a non-empty output folder (an earlier run's) */
    const char *expect;                 /* a verdict name (cs_verdict_name) the run must end with, or NULL */
    const cm_params_t *params;          /* the controller's (the verdict's dwell rule); NULL: the defaults */
} cs_loop_args_t;

/* Exit statuses beyond 0 (done), 1 (error) and 128 + signal. */
#define CS_EXIT_UNEXPECTED 3 /* completed, but not with the verdict --expect named */
#define CS_EXIT_NO_SUMMARY 4 /* the summary files could not be written (the text is on stderr) */

/* Runs to the end (0), until a signal (128 + signal), or until an error (1,
 * message on stderr). The output folder must be empty or new (or, with force,
 * an earlier run's, whose files are removed first). The CSVs hold whole rows
 * in every case; summary.txt and summary.json say how the run ended and are
 * written under temporary names and renamed at the end. */
int cs_run_loop(const cs_loop_args_t *a);

#endif
