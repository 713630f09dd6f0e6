/* Shared by the CMocka tests that drive a controller through one of its front
 * doors: a good sensor sample at the paper's operating point (1600 ft, 6 ft/s)
 * and a field-by-field command comparison. Include after <cmocka.h>. */
#ifndef CABLEMGR_TEST_IO_H
#define CABLEMGR_TEST_IO_H

#include <string.h>

#include "cablemgr/cm_io.h"

static inline cm_sensor_t test_sensor_sample(uint32_t seq, int32_t tension_cn)
{
    cm_sensor_t s;
    memset(&s, 0, sizeof s);
    s.seq = seq;
    s.tension_cn = tension_cn;
    s.tension_valid = 1;
    s.tension_fresh = 1;
    s.scope_mm = 487680;
    s.ship_speed_mmps = 1829;
    s.vehicle_depth_cm = 10000;
    return s;
}

/* Field by field: padding bytes carry no meaning. */
static inline void test_assert_cmd_equal(const cm_command_t *a, const cm_command_t *b)
{
    assert_int_equal(a->seq, b->seq);
    assert_int_equal(a->payout_rate_cmd_umps, b->payout_rate_cmd_umps);
    assert_int_equal(a->vehicle_speed_cmd_umps, b->vehicle_speed_cmd_umps);
    assert_int_equal(a->mode, b->mode);
    assert_int_equal(a->status, b->status);
    assert_int_equal(a->scope_goal_mm, b->scope_goal_mm);
    assert_int_equal(a->tension_goal_cn, b->tension_goal_cn);
}

#endif
