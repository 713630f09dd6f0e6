/* The controller rig the firmware tests share: the paper's parameters (the
 * caller's changes to r->p before fw_rig_start), the sensors at the goal
 * table's operating point (1829 mm/s, 50 m deep: 311.38 N, 487.68 m), fresh
 * and valid, and the operator asking for one mode. C99 freestanding, so that
 * the portable cases on target use it as the host's CMocka tests do; the
 * sensors are set by name, so that a new signal (a field more) leaves the
 * rig as it is. */
#ifndef FW_RIG_H
#define FW_RIG_H

#include "cablemgr/cablemgr.h"

typedef struct {
    cm_params_t p;
    cm_ctrl_t c;
    cm_sensor_t s;
    cm_operator_t op;
    cm_command_t out;
} fw_rig_t;

/* cm_init on r->p (its result), the sensors at the operating point and the
 * operator asking for mode: CM_MODE_OFF is no command yet (op_seq 0). */
static inline int fw_rig_start(fw_rig_t *r, uint8_t mode)
{
    const cm_sensor_t s = {.tension_cn = 31138,
                           .tension_valid = 1,
                           .tension_fresh = 1,
                           .scope_mm = 487680,
                           .ship_speed_mmps = 1829,
                           .vehicle_depth_cm = 5000};
    const cm_operator_t op = {.op_seq = mode != CM_MODE_OFF, .mode_request = mode};
    r->s = s;
    r->op = op;
    return cm_init(&r->c, &r->p);
}

/* One period: cm_step, then the next sample's sequence number. */
static inline void fw_rig_step(fw_rig_t *r)
{
    cm_step(&r->c, &r->s, &r->op, &r->out);
    r->s.seq++;
}

#endif
