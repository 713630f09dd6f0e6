/* The LCM wire mapping of the lockstep loop, shared by cablemgr-node and
 * cablesim's LCM link: channel names, cm_io structs <-> generated LCM types
 * (with the range checks the wider LCM integers need), and opening LCM with
 * one clear message when it cannot work. */
#ifndef CABLEMGR_CM_LCM_H
#define CABLEMGR_CM_LCM_H

#include <stddef.h>
#include <stdint.h>

#include <lcm/lcm.h>

#include "cablemgr/cm_can.h"
#include "cablemgr/cm_io.h"
#include "cablemgr_command_t.h"
#include "cablemgr_sensor_t.h"
#include "cablemgr_state_t.h"

#define CM_LCM_SENSOR_CHANNEL "CABLEMGR_SENSOR"
#define CM_LCM_COMMAND_CHANNEL "CABLEMGR_COMMAND"
#define CM_LCM_STATE_CHANNEL "CABLEMGR_STATE"
/* LCM's own default, used when neither --lcm-url nor LCM_DEFAULT_URL is set. */
#define CM_LCM_FALLBACK_URL "udpm://239.255.76.67:7667?ttl=0"
/* Receive queue capacity per subscription: large enough that the loop's
 * messages are never dropped (udpm drops the newest when a queue is full). */
#define CM_LCM_QUEUE_CAPACITY 4096

/* The URL actually used: url, else $LCM_DEFAULT_URL, else the fallback. */
const char *cm_lcm_resolve_url(const char *url);

/* lcm_create with a check first that a udpm group is routable, so the user
 * gets one message saying what to do instead of LCM's warnings. NULL on error
 * (message in err). */
lcm_t *cm_lcm_open(const char *url, char *err, size_t err_len);

/* Each end's LCM: cm_lcm_open(url), then handler subscribed to channel with
 * the loop's receive queue (CM_LCM_QUEUE_CAPACITY), the subscription in *sub.
 * The one way both ends open the loop (the node its sensor_t, the simulator's
 * link its command_t); one definition (cm_lcm.c), one function per message
 * type. NULL with nothing left open on an error: err says which URL could not
 * be used, or "cannot subscribe to CHANNEL on URL". */
lcm_t *cm_lcm_open_sensor(const char *url, const char *channel, cablemgr_sensor_t_handler_t handler,
                          void *ctx, cablemgr_sensor_t_subscription_t **sub, char *err, size_t err_len);
lcm_t *cm_lcm_open_command(const char *url, const char *channel, cablemgr_command_t_handler_t handler,
                           void *ctx, cablemgr_command_t_subscription_t **sub, char *err, size_t err_len);

/* A datagram that does not decode as its channel's type reaches the handler
 * as msg NULL (tools/gen/bound_lcm_decode.py). Counted by the caller in *count;
 * 1 when this one is to be logged: the first, then every 1000th, so junk on
 * the bus cannot flood the log. */
#define CM_LCM_DECODE_LOG_EVERY 1000
int cm_lcm_decode_error_due(uint64_t *count);

void cm_lcm_sensor_to_msg(uint64_t run_id, uint32_t params_digest, const cm_sensor_t *s,
                          const cm_operator_t *op, cablemgr_sensor_t *m);
/* 0 ok; -1 if a field does not fit its cm_io type (message in err). */
int cm_lcm_sensor_from_msg(const cablemgr_sensor_t *m, uint64_t *run_id, uint32_t *params_digest,
                           cm_sensor_t *s, cm_operator_t *op, char *err, size_t err_len);

void cm_lcm_command_to_msg(uint64_t run_id, int watchdog, const cm_can_ident_t *ident, const cm_command_t *c,
                           cablemgr_command_t *m);
/* 0 ok; -1 (message in err naming the field) if any field is outside the
 * range its CAN signal has (cm_can_command_check: the one definition for
 * every link), or seq, status, watchdog, instance id or digest do not fit. */
int cm_lcm_command_from_msg(const cablemgr_command_t *m, uint64_t *run_id, int *watchdog,
                            cm_can_ident_t *ident, cm_command_t *c, char *err, size_t err_len);

#endif
