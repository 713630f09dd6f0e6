/* The controller's inputs and outputs: the contract between the firmware core
 * and every HAL/transport (in-process, LCM, CAN). All fields are integers whose
 * LSB is in the name. The fields are the signal table's rows (cm_signals.h),
 * expanded here in its order with its C type: each field's meaning, LSB, unit,
 * range and CAN signal are in its row, so that each fits its CAN signal
 * exactly (a run is then bit-identical whatever carries it) and a new signal
 * is one row there, not a field here too.
 *
 * Sign conventions: payout rate > 0 pays cable out; depth > 0 is below the
 * surface; speeds are along the ship's track, > 0 forward. */
#ifndef CABLEMGR_CM_IO_H
#define CABLEMGR_CM_IO_H

#include <stdint.h>

#include "cablemgr/cm_signals.h"

/* Operating modes (cm_operator_t.mode_request, cm_command_t.mode). */
enum cm_mode {
    CM_MODE_OFF = 0,    /* winch held, vehicle speed = ship speed, law idle */
    CM_MODE_AUTO = 1,   /* the cable management law */
    CM_MODE_MANUAL = 2, /* operator payout rate, still limited and supervised */
    CM_MODE_ESTOP = 3,  /* winch held, vehicle speed = ship speed; latched */
};

/* One struct field per row: its C type and name (the row's doc says what it
 * is; the structs' layout is the rows' order). */
#define CM_IO_FIELD_(k, f, m, s, n, d, u, lo, hi, t, doc) t f;

/* Sensor sample of one control period: the tension at the vehicle end, the
 * payout counter, the ship's speed, the vehicle's depth and offset, the
 * sheave's load cell (the tension at the ship end, where the winch can act on
 * it at wave frequencies: the vehicle's end lags the cable) and the winch
 * drive's state (its measured payout rate, > 0 pays out, and the mechanical
 * power it puts into the cable, > 0 hauling in against the tension, < 0
 * paying out under it). */
typedef struct {
    CM_SENSOR_SIGNALS(CM_IO_FIELD_)
} cm_sensor_t;

/* Latest operator command; op_seq increments on every change. */
typedef struct {
    CM_OPERATOR_SIGNALS(CM_IO_FIELD_)
} cm_operator_t;

/* Controller output of one period. The tension-regulating mode ([controller]
 * tension_mode, firmware/README.md "At sea"): with drive_tension_mode = 1 the
 * drive holds the sheave tension at sheave_tension_cmd_dn with its own fast
 * loop; with 0 it follows payout_rate_cmd_umps (the paper's winch). */
typedef struct {
    CM_COMMAND_SIGNALS(CM_IO_FIELD_)
} cm_command_t;

#endif
