/* Shared by the CMocka tests that drive a controller through one of its front
 * doors: a good sensor sample at the paper's operating point (1600 ft, 6 ft/s)
 * and a field-by-field command comparison. Include after <cmocka.h>. */
#ifndef CABLEMGR_TEST_IO_H
#define CABLEMGR_TEST_IO_H

#include <string.h>

#include "cablemgr/cm_io.h"
#include "cablemgr/cm_signals.h"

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

/* Field by field over the signal table's rows (cm_signals.h): padding bytes
 * carry no meaning, and a field the table gains is compared too. */
#define TEST_IO_FIELD_EQ(k, f, ...) assert_int_equal(a->f, b->f);
static inline void test_assert_cmd_equal(const cm_command_t *a, const cm_command_t *b)
{
    CM_COMMAND_SIGNALS(TEST_IO_FIELD_EQ)
}

static inline void test_assert_sensor_equal(const cm_sensor_t *a, const cm_sensor_t *b)
{
    CM_SENSOR_SIGNALS(TEST_IO_FIELD_EQ)
}

static inline void test_assert_op_equal(const cm_operator_t *a, const cm_operator_t *b)
{
    CM_OPERATOR_SIGNALS(TEST_IO_FIELD_EQ)
}

#endif
