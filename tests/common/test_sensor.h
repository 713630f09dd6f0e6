/* A good sensor sample at the paper's operating point (1600 ft, 6 ft/s), shared
 * by the tests that drive a controller through one of its front doors. */
#ifndef CABLEMGR_TEST_SENSOR_H
#define CABLEMGR_TEST_SENSOR_H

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

#endif
