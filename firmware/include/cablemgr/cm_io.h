/* The controller's inputs and outputs: the contract between the firmware core
 * and every HAL/transport (in-process, LCM, CAN). All fields are integers whose
 * LSB is in the name; each field's LSB, unit, range and CAN signal are in the
 * signal table (cm_signals.h), so that each fits its CAN signal exactly: a run
 * is then bit-identical whatever carries it.
 *
 * Sign conventions: payout rate > 0 pays cable out; depth > 0 is below the
 * surface; speeds are along the ship's track, > 0 forward. */
#ifndef CABLEMGR_CM_IO_H
#define CABLEMGR_CM_IO_H

#include <stdint.h>

/* Operating modes (cm_operator_t.mode_request, cm_command_t.mode). */
enum cm_mode {
    CM_MODE_OFF = 0,    /* winch held, vehicle speed = ship speed, law idle */
    CM_MODE_AUTO = 1,   /* the cable management law */
    CM_MODE_MANUAL = 2, /* operator payout rate, still limited and supervised */
    CM_MODE_ESTOP = 3,  /* winch held, vehicle speed = ship speed; latched */
};

/* Sensor sample of one control period. */
typedef struct {
    uint32_t seq;              /* lockstep tick number, 0, 1, 2, ... */
    int32_t tension_cn;        /* tension at the vehicle end, LSB 0.01 N */
    uint8_t tension_valid;     /* 1 if the sensor flags the sample good */
    uint8_t tension_fresh;     /* 1 if a new tension sample arrived since the last step */
    int32_t scope_mm;          /* payout counter: deployed scope, LSB 1 mm */
    int32_t ship_speed_mmps;   /* ship speed through the water, LSB 1 mm/s */
    int32_t vehicle_depth_cm;  /* vehicle depth, LSB 0.01 m */
    int32_t lateral_offset_dm; /* vehicle lateral offset from the ship's track, LSB 0.1 m */
    /* The sheave's load cell: the tension at the ship end, where the winch
     * can act on it at wave frequencies (the vehicle's end lags the cable). */
    int32_t sheave_tension_dn;    /* LSB 0.1 N */
    uint8_t sheave_tension_valid; /* 1 if the load cell flags the sample good */
    uint8_t sheave_tension_fresh; /* 1 if a new sheave sample arrived since the last step */
    /* The winch drive's state: its measured payout rate (> 0 pays out) and
     * the mechanical power it puts into the cable (> 0 hauling in against
     * the tension, < 0 paying out under it). */
    int32_t drive_rate_umps; /* LSB 1 um/s */
    int32_t drive_power_w;   /* LSB 1 W */
    /* The formation's bend in a turn: the vehicle's heading less the ship's,
     * wrapped to -180..180 deg, > 0 to port (firmware/README.md "Turns"). */
    int32_t vehicle_bend_cdeg; /* LSB 0.01 deg */
} cm_sensor_t;

/* Latest operator command; op_seq increments on every change. */
typedef struct {
    uint32_t op_seq;            /* 0 = no operator command yet */
    uint8_t mode_request;       /* enum cm_mode */
    uint8_t override_scope;     /* 1: scope_goal_mm replaces the table's L_c */
    uint8_t override_tension;   /* 1: tension_goal_cn replaces the table's T_c */
    uint8_t fault_reset;        /* 1: operator acknowledges latched faults */
    int32_t scope_goal_mm;      /* LSB 1 mm */
    int32_t tension_goal_cn;    /* LSB 0.01 N */
    int32_t manual_payout_umps; /* manual mode payout rate, LSB 1 um/s */
} cm_operator_t;

/* Controller output of one period. */
typedef struct {
    uint32_t seq;                   /* echoes cm_sensor_t.seq */
    int32_t payout_rate_cmd_umps;   /* winch payout rate command, LSB 1 um/s */
    int32_t vehicle_speed_cmd_umps; /* vehicle speed command, LSB 1 um/s */
    uint8_t mode;                   /* enum cm_mode actually in force */
    uint16_t status;                /* fault/limit bits, see cm_status.h */
    int32_t scope_goal_mm;          /* L_c in force, LSB 1 mm */
    int32_t tension_goal_cn;        /* T_c in force, LSB 0.01 N */
    /* The tension-regulating mode ([controller] tension_mode, firmware/README.md
     * "At sea"): with drive_tension_mode = 1 the drive holds the sheave tension
     * at sheave_tension_cmd_dn with its own fast loop; with 0 it follows
     * payout_rate_cmd_umps (the paper's winch). */
    int32_t sheave_tension_cmd_dn; /* sheave tension set-point, LSB 0.1 N (0 in rate mode) */
    uint8_t drive_tension_mode;    /* 1: tension mode, 0: rate mode */
    uint16_t status_ext;           /* the second status word, see cm_status.h */
} cm_command_t;

#endif
