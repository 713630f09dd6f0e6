/* The SocketCAN transport of the lockstep loop: the frames of
 * firmware/can/cablemgr.dbc on a raw CAN socket (receive filter: the
 * controller's frames and error frames).
 *
 * Lockstep (default): exchange() sends tick k and blocks for the answer to k,
 * sending again after timeout_ms, up to retries times, then fails naming the
 * seq and the interface.
 *
 * Every answer's Identity and NodeParams go through cablesim/link_ident.h:
 * one controller, one parameter set per run; a restarted controller is held
 * on the safe command until a fresh AUTO command.
 *
 * Real time (a winch MCU runs on its own timer and cannot be held in
 * lockstep): exchange() sends tick k at t0 + k * CM_PERIOD_MS on the wall
 * clock, waits up to answer_ms for the answer to k and otherwise keeps the
 * latest valid command it has (zero-order hold; before any command, the safe
 * one: winch held, vehicle at ship speed, mode OFF). It never fails for a
 * missing answer; it counts on-time, late and missing answers, rejected
 * frames and its own overruns (tick k sent after its time).
 * The held command ages: once the newest valid command is more than
 * CS_LINK_CAN_MAX_AGE_TICKS periods older than the tick, the safe command
 * applies instead (counted as expired): a controller that went silent must not
 * keep the winch paying out on its last word. A command whose seq is above the
 * current tick (no such tick was sent: a confused or foreign controller) is
 * rejected and counted as future, never applied. */
#ifndef CABLESIM_LINK_CAN_H
#define CABLESIM_LINK_CAN_H

#include <signal.h>
#include <stddef.h>
#include <stdint.h>

#include "cablemgr/cm_params.h"
#include "cablesim/link.h"
#include "cablesim/link_realtime.h"

typedef struct {
    int timeout_ms;      /* lockstep: wait for an answer before sending again */
    int retries;         /* lockstep: sends after the first before giving up */
    int realtime;        /* 1: paced to the wall clock (see above) */
    int answer_ms;       /* realtime: answer deadline after sending a tick */
    const char *rtt_out; /* lockstep: write each tick's round trip in us here at close (or NULL) */
    /* NULL, or a flag a signal handler sets: a wait for the controller then
     * ends at once with an error (the caller sees the flag and stops cleanly) */
    volatile sig_atomic_t *stop;
    /* NULL (a test peer: digest 0 sent, none checked), or the parameters the
     * controller must run; params_source names them in errors */
    const cm_params_t *params;
    const char *params_source;
} cs_link_can_opts_t;

#define CS_LINK_CAN_TIMEOUT_MS_DEFAULT 500
/* 12 sends 500 ms apart: 6 s of controller silence before giving up */
#define CS_LINK_CAN_RETRIES_DEFAULT 11
#define CS_LINK_CAN_ANSWER_MS_DEFAULT 80
/* realtime: the held command's age limit, in control periods (0.5 s: the
 * firmware's own stale_periods default for its sensors). */
#define CS_LINK_CAN_MAX_AGE_TICKS 5

typedef struct {
    uint64_t ticks, frames_sent, frames_received, retransmissions;
    uint64_t rejects[6];           /* received frames rejected, by enum cm_can_reject */
    uint64_t error_frames;         /* CAN error frames seen */
    uint64_t watchdog_cmds;        /* commands flagged Watchdog (never an answer) */
    uint8_t peer_rejects[6];       /* the controller's own counts, from its heartbeat */
    uint64_t restarts, held_ticks; /* controller restarts; ticks held on the safe command after one */
    cs_realtime_stats_t rt;        /* realtime */
} cs_link_can_stats_t;

/* NULL with a message in err (no such interface, no CAN in the kernel, ...).
 * Free with link->close(link->ctx), which prints the counters on stderr. */
cs_link_t *cs_link_can_open(const char *ifname, const cs_link_can_opts_t *opts, char *err, size_t err_len);
void cs_link_can_stats(const cs_link_t *link, cs_link_can_stats_t *out);

#endif
