/* The transport-independent heart of cablemgr-node: the firmware core plus the
 * host-side lockstep rules around it.
 *  - Seq cache: a repeated (run, seq) gets the cached reply and the core is not
 *    stepped again, so retransmission never changes a run.
 *  - A sample of a new run (new run id) re-initializes the core. With
 *    exclusive_runs (set by a transport whose run ids come from the
 *    simulator, e.g. LCM), only once the current run has gone quiet for
 *    stale_ms: a second simulator on the same bus is ignored (and fails with
 *    its own timeout) instead of both runs being silently mixed.
 *  - Samples older than the last one of the run are dropped and counted, and
 *    so are samples more than NODE_SEQ_WINDOW ticks ahead of it while the
 *    run is live (a confused or foreign sender's seq k+1000 must not lock
 *    the real peer out until its seq catches up); once the run has been
 *    silent for stale_ms, any seq is taken (the ship side moved on).
 *  - Identity: a random instance id per node run (never 0), sent in every
 *    reply, and the digest of the parameters it runs (cm_digest.h); a
 *    sample whose parameter digest differs from its own is still answered
 *    (the simulator is the one that stops the run), but logged once with the
 *    node's parameters, key by key.
 *  - Stale-sensor watchdog on the wall clock: when no sample has arrived for
 *    stale_ms, the core is stepped every CM_PERIOD_MS with the last sample
 *    marked tension_fresh = 0, so the firmware's own supervision takes it to
 *    its safe state (winch hold); the node says so in its log. When samples
 *    resume in the same run, the controller state of the last sample before
 *    the silence is restored: simulated time did not advance meanwhile, so a
 *    paused simulator does not change the run.
 * A transport (node_lcm.c, node_can.c, ...) decodes and validates its wire
 * format, calls node_core_on_sensor() and sends what it returns, and calls
 * node_core_poll() whenever node_core_next_deadline_ms() passes. */
#ifndef CABLEMGR_NODE_CORE_H
#define CABLEMGR_NODE_CORE_H

#include <stdint.h>
#include <stdio.h>

#include "cablemgr/cablemgr.h"
#include "cablemgr/cm_io.h"

/* Acceptance window ahead of the run's last seq (64 ticks = 6.4 s of
 * simulated time, above the longest gap a paced link skips). */
#define NODE_SEQ_WINDOW 64u

enum node_verdict {
    NODE_REPLY_NEW = 0,    /* the core was stepped; send *out */
    NODE_REPLY_CACHED = 1, /* a retransmission; send *out (the cached reply) */
    NODE_DROP_OLD = 2,     /* older than the run's last sample: send nothing */
    NODE_DROP_FOREIGN = 3, /* exclusive_runs: another run while this one is live; send nothing */
    NODE_DROP_FUTURE = 4,  /* beyond NODE_SEQ_WINDOW ahead of a live run; send nothing */
};

typedef struct {
    uint64_t steps;             /* core steps on received samples */
    uint64_t cached_replies;    /* retransmissions answered from the cache */
    uint64_t dropped_old;       /* out-of-order samples dropped */
    uint64_t skipped_seqs;      /* gaps in seq (a sample never seen) */
    uint64_t runs;              /* run ids seen */
    uint64_t foreign;           /* samples of another run ignored while one was live */
    uint64_t watchdog_steps;    /* core steps with tension_fresh = 0 */
    uint64_t stale_episodes;    /* times the sensor stream went stale */
    uint64_t dropped_future;    /* samples beyond NODE_SEQ_WINDOW of a live run */
    uint64_t digest_mismatches; /* samples whose parameter digest differed from ours */
} node_counters_t;

typedef struct {
    cm_params_t params;
    cm_ctrl_t ctrl;
    int64_t stale_ms;
    FILE *log;                 /* may be NULL */
    int exclusive_runs;        /* see above; 0 after node_core_init */
    uint32_t instance_id;      /* random per node run, never 0 */
    uint32_t params_digest;    /* cm_params_digest(&params) */
    const char *params_source; /* where the parameters came from, for the log */

    int have_run;
    uint64_t run_id;
    cm_sensor_t last_sensor;
    cm_operator_t last_op;
    cm_command_t last_reply; /* the cached reply to last_sensor.seq */
    int64_t last_sample_ms;  /* wall clock of the last accepted sample */
    int stale;               /* watchdog active */
    int64_t next_watchdog_ms;
    uint64_t stale_periods; /* watchdog steps in the current episode */
    cm_command_t last_watchdog_cmd;
    uint64_t last_foreign_run; /* to log each intruding run once */
    cm_ctrl_t saved_ctrl;      /* the controller before the watchdog's first step */
    node_counters_t n;
} node_core_t;

/* 0 ok; < 0 if cm_init rejects the parameters (message in err). */
int node_core_init(node_core_t *nc, const cm_params_t *p, int64_t stale_ms, FILE *log, char *err,
                   size_t err_len);

/* A decoded sensor sample of run run_id arrived at wall time now_ms;
 * sim_digest is the simulator's parameter digest that came with it. */
enum node_verdict node_core_on_sensor(node_core_t *nc, uint64_t run_id, const cm_sensor_t *s,
                                      const cm_operator_t *op, uint32_t sim_digest, int64_t now_ms,
                                      cm_command_t *out);

/* Writes the node's parameters, one "key = value" per canonical item. */
void node_core_log_params(const node_core_t *nc, FILE *f);

/* Wall time at which node_core_poll() has work; INT64_MAX if none. */
int64_t node_core_next_deadline_ms(const node_core_t *nc);

/* Runs the watchdog. Returns 1 and fills *out (to be published as a watchdog
 * command, not a reply) when it stepped the core, else 0. */
int node_core_poll(node_core_t *nc, int64_t now_ms, cm_command_t *out);

/* One line of counters for the log at exit. */
void node_core_report(const node_core_t *nc, FILE *f);

#endif
