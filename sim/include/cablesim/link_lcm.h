/* The simulator's link to a controller process over LCM (udpm): sensor_t out
 * on CABLEMGR_SENSOR, command_t in on CABLEMGR_COMMAND, state_t out on
 * CABLEMGR_STATE each tick. Lockstep: send seq k, wait for the command with
 * seq k of this run, retransmit after timeout_ms, give up after max_retries
 * retransmissions with an error naming the seq and the peer. Replies of other
 * seqs or other runs, and watchdog commands, are counted and ignored.
 * Replies with a field outside its CAN signal's range (cm_can_command_check)
 * are rejected, counted and never applied. Every reply of this run goes
 * through cablesim/link_ident.h: one controller, one parameter set. */
#ifndef CABLESIM_LINK_LCM_H
#define CABLESIM_LINK_LCM_H

#include <signal.h>
#include <stddef.h>

#include "cablemgr/cm_params.h"
#include "cablesim/link.h"

#define CS_LINK_LCM_TIMEOUT_MS 250
/* Controller silence the lockstep link tolerates before giving up: 6 s
 * (24 sends 250 ms apart by default). */
#define CS_LINK_LCM_SILENCE_MS 6000
#define CS_LINK_LCM_RETRIES (CS_LINK_LCM_SILENCE_MS / CS_LINK_LCM_TIMEOUT_MS - 1)

typedef struct {
    const char *url;     /* NULL: $LCM_DEFAULT_URL or LCM's default */
    int timeout_ms;      /* 1..60000 */
    int max_retries;     /* 0..60000 */
    int quiet;           /* 1: no counters on stderr at close */
    const char *rtt_out; /* NULL, or a file to get each tick's round trip in us, one per line */
    /* NULL, or a flag a signal handler sets: a wait for the controller then
     * ends at once with an error (the caller sees the flag and stops cleanly) */
    volatile sig_atomic_t *stop;
    /* NULL (digest 0 sent, none checked), or the parameters the controller
     * must run; params_source names them in errors (cablesim/link_ident.h) */
    const cm_params_t *params;
    const char *params_source;
} cs_link_lcm_opts_t;

/* NULL on error (message in err). */
cs_link_t *cs_link_lcm_open(const cs_link_lcm_opts_t *o, char *err, size_t err_len);

#endif
