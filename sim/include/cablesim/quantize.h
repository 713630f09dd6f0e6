/* The simulator's side of cm_io.h: its measurements quantized into the
 * controller's integer sensor fields (round to nearest, in the LSB each field
 * names, range-checked against the sensor's range), and the controller's
 * integer commands converted back to SI. Every transport uses these, so a run
 * is bit-identical whatever carries it. */
#ifndef CABLESIM_QUANTIZE_H
#define CABLESIM_QUANTIZE_H

#include <stddef.h>
#include <stdint.h>

#include "cablemgr/cm_io.h"
#include "cablemgr/cm_signals.h"
#include "cablesim/system.h"

/* Round x / lsb to the nearest integer (half away from zero) and check it is
 * in [lo, hi]; 0 ok, -1 if x is not finite or out of range. */
int cs_quantize(double x, double lsb, long lo, long hi, int32_t *out);
/* cs_quantize with the LSB and range of a row of the signal table
 * (cm_signals.h), e.g. CS_QUANTIZE(x_m, CM_SIG_SCOPE_MM, &mm). */
#define CS_QUANTIZE(x, row, out) cs_quantize(x, CM_SIG_LSB_SI(row), CM_SIG_MIN(row), CM_SIG_MAX(row), out)

/* Sensor sample of tick seq from an observation. A tension outside the load
 * cell's range is flagged invalid (tension_valid = 0, the value at the range
 * end), as a real load cell reports it; any other field out of its range is
 * an error naming the field (-1, message in err). */
int cs_quantize_sensor(const cs_system_obs_t *obs, uint32_t seq, cm_sensor_t *s, char *err, size_t err_len);

typedef struct {
    double payout_rate_cmd_mps;
    double vehicle_speed_cmd_mps;
    double scope_goal_m;
    double tension_goal_n;
    double sheave_tension_cmd_n; /* the drive's tension mode (drive_tension_mode = 1) */
    int drive_tension_mode;
} cs_command_si_t;

void cs_command_to_si(const cm_command_t *c, cs_command_si_t *si);

#endif
