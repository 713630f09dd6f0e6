/* Goal-state table lookup: bilinear (trilinear with a lateral axis) linear
 * interpolation, clamped at the table's edges. */
#ifndef CABLEMGR_CM_GOAL_H
#define CABLEMGR_CM_GOAL_H

#include <stdint.h>
#include "cablemgr/cm_params.h"

/* The goals come with two extra decimal digits: the law uses those, so that
 * the rounding of an interpolated goal to its LSB is not integrated. */
typedef struct {
    int32_t scope_mm;      /* L_c, LSB 1 mm (scope_10um rounded) */
    int32_t tension_cn;    /* T_c, LSB 0.01 N (tension_100un rounded) */
    int32_t scope_10um;    /* L_c, LSB 1e-5 m, 0..838860700 */
    int32_t tension_100un; /* T_c, LSB 1e-4 N, 0..1677721500 */
    uint8_t clamped;       /* 1 if the operating point was outside the table on any axis */
} cm_goal_t;

/* Checks the table alone (dims, counts, axes); value ranges need the limits:
 * scope values in [scope_min, scope_max], tensions in [1, tension_max]. */
int cm_goal_check(const cm_goal_table_t *t, int32_t scope_min_mm, int32_t scope_max_mm,
                  int32_t tension_max_cn);

/* Interpolated goals at (speed, depth, lateral). The table must have passed
 * cm_goal_check. The fine values are within 0.005 LSB of the exact
 * interpolation without a lateral axis (0.01 with one); the rounded ones
 * within 0.505 (0.51). */
cm_goal_t cm_goal_lookup(const cm_goal_table_t *t, int32_t speed_mmps, int32_t depth_cm, int32_t lateral_dm);

#endif
