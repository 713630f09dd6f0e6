/* Who the simulator's controller is, shared by the LCM and CAN links.
 *
 * Every reply carries the controller's instance id (random per controller
 * run) and the digest of the parameters it runs (cablemgr/cm_digest.h).
 *  - The link binds to the first instance id it sees.
 *  - A reply whose digest differs from the simulator's stops the run with an
 *    error naming both sources (the simulator lists its parameters on stderr,
 *    the node its own in its log).
 *  - A reply from another instance while the bound one is live, or from an
 *    instance bound before, is a second controller: the run stops with an
 *    error naming both ids. Live, in lockstep (by_resends): the simulator has
 *    not had to send a tick again since the bound one's last reply, its own
 *    judgement of a silence, which a stall of the simulator between two
 *    controllers' replies to one tick does not change; in real time (no
 *    resends): it replied within live_ms.
 *  - A reply from a new instance after the bound one fell silent is a
 *    restarted controller: reported on stderr with its time; the link then
 *    applies the one safe command (cm_safe_command) instead of its commands
 *    until the operator re-arms it with a fresh AUTO command (a new op_seq
 *    with mode_request AUTO). The new controller still steps on every sample,
 *    so it starts from the plant as it is.
 * A run is always driven by one controller and one parameter set. */
#ifndef CABLESIM_LINK_IDENT_H
#define CABLESIM_LINK_IDENT_H

#include <stddef.h>
#include <stdint.h>

#include "cablemgr/cm_can.h"
#include "cablemgr/cm_io.h"
#include "cablemgr/cm_params.h"

#define CS_IDENT_RETIRED_MAX 8

typedef struct {
    uint32_t digest;  /* the simulator's cm_params_digest */
    int check_digest; /* 0: no parameters known (a test peer): digests not compared */
    char source[160]; /* where the simulator's parameters came from */
    const cm_params_t *params;
    uint32_t bound; /* instance id in force, 0 before the first reply */
    int64_t bound_last_ms;
    int by_resends;         /* lockstep: live until a resend (set by the link after init) */
    unsigned resends_since; /* ticks sent again since the bound instance's last reply */
    uint32_t retired[CS_IDENT_RETIRED_MAX];
    unsigned n_retired;
    int hold; /* restarted: safe command until a fresh AUTO */
    uint32_t hold_op_seq;
    uint64_t restarts, held_ticks;
} cs_ident_t;

/* params NULL: no digest check (digest 0 is sent). */
void cs_ident_init(cs_ident_t *id, const cm_params_t *params, const char *source);

/* A reply (answer or watchdog command) from ident for the tick of sensor s,
 * heard at now_ms; live_ms is how long the bound controller counts as live
 * after its last reply. 0: it is the bound controller's (or it just became
 * so); -1: stop the run (message in err). */
int cs_ident_on_reply(cs_ident_t *id, const cm_can_ident_t *ident, const cm_sensor_t *s, int64_t now_ms,
                      int64_t live_ms, char *err, size_t err_len);

/* The link sent a tick again (its timeout passed without the answer). */
void cs_ident_on_resend(cs_ident_t *id);

/* The instance check alone, for a transport that sees the instance id apart
 * from a complete answer (a CAN Identity frame with a good CRC). */
int cs_ident_on_instance(cs_ident_t *id, uint32_t instance_id, const cm_sensor_t *s, int64_t now_ms,
                         int64_t live_ms, char *err, size_t err_len);

/* The CAN frames of tick s (cm_can_encode_sim with the simulator's
 * parameter digest), for the links that carry the DBC's frames. -1 with a
 * message naming the values when one is outside its signal's range. */
int cs_ident_encode_tick(const cs_ident_t *id, cm_can_tx_t *tx, const cm_sensor_t *s, const cm_operator_t *op,
                         cm_can_frame_t f[CM_CAN_SIM_FRAMES], char *err, size_t err_len);

/* The command to apply at tick s: *cmd, or the safe command while a
 * restarted controller is held (released by a fresh AUTO in op). */
void cs_ident_apply(cs_ident_t *id, const cm_sensor_t *s, const cm_operator_t *op, cm_command_t *cmd);

#endif
