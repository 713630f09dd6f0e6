/* The I/O contract in one table: every field of cm_sensor_t, cm_operator_t
 * and cm_command_t that crosses a link, with the CAN signal that carries it,
 * its LSB, unit, range and C type. Everything else expands from it: the
 * structs' fields (cm_io.h), the LCM types sensor_t, operator_t and command_t
 * (generated at build time from lcmtypes/NAME.lcm.in, tools/gen/gen_lcm_types.py),
 * the firmware's validation (cm_ctrl.c), the CAN codec (generated from the
 * DBC, firmware/src/can/), the LCM mapping, the simulator's quantization and
 * the scenario and configuration bounds; tools/can/cmcan.py reads the field <->
 * signal map from this file. tests/can/test_cm_can_dbc.c fails when a row and
 * its DBC signal disagree (scale = LSB, offset 0, [min|max] = the raw range,
 * the length and signedness hold it, unit).
 *
 * Adding a signal takes its row here (appended to its struct's rows, and to
 * CM_<STRUCT>_SIGNALS: the order is the structs' and the LCM messages' field
 * order, so the wire's), its signal in firmware/can/cablemgr.dbc, its producer
 * and its consumer (README.md, "Recipes"). Changing a signal's range takes its
 * row here and its signal in the DBC (the raw range, and the length when it
 * grows).
 *
 * Columns of a row (one #define per row, all on one line so it reads as a
 * table):
 *   struct   sensor / operator / command: which cm_io.h struct holds the field
 *   field    the cm_io.h field (its name carries the LSB)
 *   message  the DBC message carrying it, as cantools names it in C (snake case)
 *   signal   the DBC signal, likewise
 *   lsb      the LSB as a rational num, den (in unit): integer-only for the core
 *   unit     the SI unit of lsb (the DBC's unit)
 *   min max  the raw range (integers in LSB)
 *   type     the field's C type in cm_io.h (uint8_t, uint16_t, int32_t or
 *            uint32_t: one that holds min..max, which the LCM generator checks;
 *            the LCM type is the narrowest that holds it: byte, int32_t,
 *            int32_t, int64_t)
 *   doc      one line saying what the field is (the struct's and the LCM
 *            message's comment; no '"')
 * Row names: CM_SIG_<FIELD>, with OP_ / CMD_ where two structs share a field. */
#ifndef CABLEMGR_CM_SIGNALS_H
#define CABLEMGR_CM_SIGNALS_H

/* clang-format off */
/*      row                           struct    field                   message             signal                    lsb         unit    min        max        type      doc */
#define CM_SIG_SEQ                    sensor,   seq,                    sync,               sync_seq,                 1, 1,       "",     0,         4294967295, uint32_t, "lockstep tick number, 0, 1, 2, ..."
#define CM_SIG_TENSION_CN             sensor,   tension_cn,             sensor_tension,     tension_cn,               1, 100,     "N",    0,         16777215,   int32_t,  "tension at the vehicle end"
#define CM_SIG_TENSION_VALID          sensor,   tension_valid,          sensor_tension,     tension_valid,            1, 1,       "",     0,         1,          uint8_t,  "1 if the sensor flags the sample good"
#define CM_SIG_TENSION_FRESH          sensor,   tension_fresh,          sensor_tension,     tension_fresh,            1, 1,       "",     0,         1,          uint8_t,  "1 if a new tension sample arrived since the last step"
#define CM_SIG_SCOPE_MM               sensor,   scope_mm,               sensor_winch,       scope_mm,                 1, 1000,    "m",    0,         8388607,    int32_t,  "payout counter: deployed scope"
#define CM_SIG_SHIP_SPEED_MMPS        sensor,   ship_speed_mmps,        sensor_winch,       ship_speed_mmps,          1, 1000,    "m/s",  -32768,    32767,      int32_t,  "ship speed through the water"
#define CM_SIG_VEHICLE_DEPTH_CM       sensor,   vehicle_depth_cm,       sensor_vehicle,     vehicle_depth_cm,         1, 100,     "m",    0,         65535,      int32_t,  "vehicle depth"
#define CM_SIG_LATERAL_OFFSET_DM      sensor,   lateral_offset_dm,      sensor_vehicle,     lateral_offset_dm,        1, 10,      "m",    -32768,    32767,      int32_t,  "vehicle lateral offset from the ship's track"
#define CM_SIG_SHEAVE_TENSION_DN      sensor,   sheave_tension_dn,      sensor_tension,     sheave_tension_dn,        1, 10,      "N",    0,         1048575,    int32_t,  "the sheave's load cell: tension at the ship end"
#define CM_SIG_SHEAVE_TENSION_VALID   sensor,   sheave_tension_valid,   sensor_tension,     sheave_tension_valid,     1, 1,       "",     0,         1,          uint8_t,  "1 if the load cell flags the sample good"
#define CM_SIG_SHEAVE_TENSION_FRESH   sensor,   sheave_tension_fresh,   sensor_tension,     sheave_tension_fresh,     1, 1,       "",     0,         1,          uint8_t,  "1 if a new sheave sample arrived since the last step"
#define CM_SIG_DRIVE_RATE_UMPS        sensor,   drive_rate_umps,        sensor_drive,       drive_rate_umps,          1, 1000000, "m/s",  -8388608,  8388607,    int32_t,  "the winch drive's measured payout rate"
#define CM_SIG_DRIVE_POWER_W          sensor,   drive_power_w,          sensor_drive,       drive_power_w,            1, 1,       "W",    -8388608,  8388607,    int32_t,  "power the drive puts into the cable (> 0 hauling in)"
#define CM_SIG_VEHICLE_BEND_CDEG      sensor,   vehicle_bend_cdeg,      sensor_vehicle,     vehicle_bend_cdeg,        1, 100,     "deg",  -18000,    18000,      int32_t,  "the formation's bend in a turn: the vehicle's heading less the ship's, wrapped, > 0 to port"
#define CM_SIG_OP_SEQ                 operator, op_seq,                 operator_mode,      op_seq,                   1, 1,       "",     0,         4294967295, uint32_t, "0 = no operator command yet"
#define CM_SIG_MODE_REQUEST           operator, mode_request,           operator_mode,      mode_request,             1, 1,       "",     0,         3,          uint8_t,  "enum cm_mode"
#define CM_SIG_OVERRIDE_SCOPE         operator, override_scope,         operator_mode,      override_scope,           1, 1,       "",     0,         1,          uint8_t,  "1: scope_goal_mm replaces the table's L_c"
#define CM_SIG_OVERRIDE_TENSION       operator, override_tension,       operator_mode,      override_tension,         1, 1,       "",     0,         1,          uint8_t,  "1: tension_goal_cn replaces the table's T_c"
#define CM_SIG_FAULT_RESET            operator, fault_reset,            operator_mode,      fault_reset,              1, 1,       "",     0,         1,          uint8_t,  "1: operator acknowledges latched faults"
#define CM_SIG_OP_SCOPE_GOAL_MM       operator, scope_goal_mm,          operator_goals,     op_scope_goal_mm,         1, 1000,    "m",    0,         8388607,    int32_t,  "scope goal (with override_scope)"
#define CM_SIG_OP_TENSION_GOAL_CN     operator, tension_goal_cn,        operator_goals,     op_tension_goal_cn,       1, 100,     "N",    0,         16777215,   int32_t,  "tension goal (with override_tension)"
#define CM_SIG_MANUAL_PAYOUT_UMPS     operator, manual_payout_umps,     operator_manual,    manual_payout_umps,       1, 1000000, "m/s",  -8388608,  8388607,    int32_t,  "manual mode payout rate"
#define CM_SIG_CMD_SEQ                command,  seq,                    status,             status_seq,               1, 1,       "",     0,         4294967295, uint32_t, "echoes cm_sensor_t.seq"
#define CM_SIG_PAYOUT_RATE_CMD_UMPS   command,  payout_rate_cmd_umps,   winch_vehicle_cmd,  payout_rate_cmd_umps,     1, 1000000, "m/s",  -8388608,  8388607,    int32_t,  "winch payout rate command"
#define CM_SIG_VEHICLE_SPEED_CMD_UMPS command,  vehicle_speed_cmd_umps, winch_vehicle_cmd,  vehicle_speed_cmd_umps,   1, 1000000, "m/s",  -8388608,  8388607,    int32_t,  "vehicle speed command"
#define CM_SIG_MODE                   command,  mode,                   status,             mode,                     1, 1,       "",     0,         3,          uint8_t,  "enum cm_mode actually in force"
#define CM_SIG_STATUS                 command,  status,                 status,             status_word,              1, 1,       "",     0,         65535,      uint16_t, "fault/limit bits, see cm_status.h"
#define CM_SIG_CMD_SCOPE_GOAL_MM      command,  scope_goal_mm,          goals_in_force,     scope_goal_mm,            1, 1000,    "m",    0,         8388607,    int32_t,  "L_c in force"
#define CM_SIG_CMD_TENSION_GOAL_CN    command,  tension_goal_cn,        goals_in_force,     tension_goal_cn,          1, 100,     "N",    0,         16777215,   int32_t,  "T_c in force"
#define CM_SIG_SHEAVE_TENSION_CMD_DN  command,  sheave_tension_cmd_dn,  drive_cmd,          sheave_tension_cmd_dn,    1, 10,      "N",    0,         1048575,    int32_t,  "sheave tension set-point of the drive's tension mode (0 in rate mode)"
#define CM_SIG_DRIVE_TENSION_MODE     command,  drive_tension_mode,     drive_cmd,          drive_tension_mode,       1, 1,       "",     0,         1,          uint8_t,  "1: the drive holds the sheave tension, 0: it follows the payout rate"
#define CM_SIG_STATUS_EXT             command,  status_ext,             drive_cmd,          status_ext,               1, 1,       "",     0,         65535,      uint16_t, "the second status word, see cm_status.h"

/* The rows of each struct, in cm_io.h order: X(struct, field, message,
 * signal, lsb_num, lsb_den, unit, min, max, type, doc) once per row. */
#define CM_SENSOR_SIGNALS(X)                                                                                 \
    CM_SIG_ROW(X, CM_SIG_SEQ) CM_SIG_ROW(X, CM_SIG_TENSION_CN) CM_SIG_ROW(X, CM_SIG_TENSION_VALID)            \
    CM_SIG_ROW(X, CM_SIG_TENSION_FRESH) CM_SIG_ROW(X, CM_SIG_SCOPE_MM) CM_SIG_ROW(X, CM_SIG_SHIP_SPEED_MMPS)  \
    CM_SIG_ROW(X, CM_SIG_VEHICLE_DEPTH_CM) CM_SIG_ROW(X, CM_SIG_LATERAL_OFFSET_DM)                            \
    CM_SIG_ROW(X, CM_SIG_SHEAVE_TENSION_DN) CM_SIG_ROW(X, CM_SIG_SHEAVE_TENSION_VALID)                        \
    CM_SIG_ROW(X, CM_SIG_SHEAVE_TENSION_FRESH) CM_SIG_ROW(X, CM_SIG_DRIVE_RATE_UMPS)                          \
    CM_SIG_ROW(X, CM_SIG_DRIVE_POWER_W) CM_SIG_ROW(X, CM_SIG_VEHICLE_BEND_CDEG)
#define CM_OPERATOR_SIGNALS(X)                                                                               \
    CM_SIG_ROW(X, CM_SIG_OP_SEQ) CM_SIG_ROW(X, CM_SIG_MODE_REQUEST) CM_SIG_ROW(X, CM_SIG_OVERRIDE_SCOPE)      \
    CM_SIG_ROW(X, CM_SIG_OVERRIDE_TENSION) CM_SIG_ROW(X, CM_SIG_FAULT_RESET)                                  \
    CM_SIG_ROW(X, CM_SIG_OP_SCOPE_GOAL_MM) CM_SIG_ROW(X, CM_SIG_OP_TENSION_GOAL_CN)                           \
    CM_SIG_ROW(X, CM_SIG_MANUAL_PAYOUT_UMPS)
#define CM_COMMAND_SIGNALS(X)                                                                                \
    CM_SIG_ROW(X, CM_SIG_CMD_SEQ) CM_SIG_ROW(X, CM_SIG_PAYOUT_RATE_CMD_UMPS)                                  \
    CM_SIG_ROW(X, CM_SIG_VEHICLE_SPEED_CMD_UMPS) CM_SIG_ROW(X, CM_SIG_MODE) CM_SIG_ROW(X, CM_SIG_STATUS)      \
    CM_SIG_ROW(X, CM_SIG_CMD_SCOPE_GOAL_MM) CM_SIG_ROW(X, CM_SIG_CMD_TENSION_GOAL_CN)                         \
    CM_SIG_ROW(X, CM_SIG_SHEAVE_TENSION_CMD_DN) CM_SIG_ROW(X, CM_SIG_DRIVE_TENSION_MODE)                      \
    CM_SIG_ROW(X, CM_SIG_STATUS_EXT)
#define CM_SIGNALS(X) CM_SENSOR_SIGNALS(X) CM_OPERATOR_SIGNALS(X) CM_COMMAND_SIGNALS(X)
/* clang-format on */

/* X applied to the columns of one row (the row name expands to its columns
 * first, then they become X's arguments). */
#define CM_SIG_ROW(X, ...) CM_SIG_ROW_(X, __VA_ARGS__)
#define CM_SIG_ROW_(X, ...) X(__VA_ARGS__)

/* One column of a row: CM_SIG_MAX(CM_SIG_SCOPE_MM) is 8388607. (Variadic so
 * that a row already expanded to its columns, as a macro passes it on, works
 * as well as its name.) */
#define CM_SIG_MIN(...) CM_SIG_ROW(CM_SIG_COL_MIN_, __VA_ARGS__)
#define CM_SIG_MAX(...) CM_SIG_ROW(CM_SIG_COL_MAX_, __VA_ARGS__)
#define CM_SIG_LSB_NUM(...) CM_SIG_ROW(CM_SIG_COL_NUM_, __VA_ARGS__)
#define CM_SIG_LSB_DEN(...) CM_SIG_ROW(CM_SIG_COL_DEN_, __VA_ARGS__)
#define CM_SIG_UNIT(...) CM_SIG_ROW(CM_SIG_COL_UNIT_, __VA_ARGS__)
/* As string literals for messages: "0..8388607", "0", "8388607". */
#define CM_SIG_RANGE_STR(...) CM_SIG_ROW(CM_SIG_COL_RANGE_STR_, __VA_ARGS__)
#define CM_SIG_MIN_STR(...) CM_SIG_ROW(CM_SIG_COL_MIN_STR_, __VA_ARGS__)
#define CM_SIG_MAX_STR(...) CM_SIG_ROW(CM_SIG_COL_MAX_STR_, __VA_ARGS__)

/* The bare literal (no parentheses), for a table that both computes with a
 * bound and writes it into a message (cm_params.h): CM_SIG_MAX_LIT(row) is
 * the token 8388607. */
#define CM_SIG_MIN_LIT(...) CM_SIG_ROW(CM_SIG_COL_MIN_LIT_, __VA_ARGS__)
#define CM_SIG_MAX_LIT(...) CM_SIG_ROW(CM_SIG_COL_MAX_LIT_, __VA_ARGS__)

#define CM_SIG_COL_MIN_(k, f, m, s, n, d, u, lo, hi, t, doc) (lo)
#define CM_SIG_COL_MAX_(k, f, m, s, n, d, u, lo, hi, t, doc) (hi)
#define CM_SIG_COL_NUM_(k, f, m, s, n, d, u, lo, hi, t, doc) (n)
#define CM_SIG_COL_DEN_(k, f, m, s, n, d, u, lo, hi, t, doc) (d)
#define CM_SIG_COL_UNIT_(k, f, m, s, n, d, u, lo, hi, t, doc) u
#define CM_SIG_COL_RANGE_STR_(k, f, m, s, n, d, u, lo, hi, t, doc) #lo ".." #hi
#define CM_SIG_COL_MIN_STR_(k, f, m, s, n, d, u, lo, hi, t, doc) #lo
#define CM_SIG_COL_MAX_STR_(k, f, m, s, n, d, u, lo, hi, t, doc) #hi
#define CM_SIG_COL_MIN_LIT_(k, f, m, s, n, d, u, lo, hi, t, doc) lo
#define CM_SIG_COL_MAX_LIT_(k, f, m, s, n, d, u, lo, hi, t, doc) hi

/* Host side only (double; the core is integer-only and never expands these):
 * the LSB in its unit, and the range in that unit. Each is one correctly
 * rounded division of exact integers, so 1/1000 is the double 0.001 and
 * 8388607 * 1/1000 is the double 8388.607, as the literals were. */
#define CM_SIG_LSB_SI(...) ((double)CM_SIG_LSB_NUM(__VA_ARGS__) / CM_SIG_LSB_DEN(__VA_ARGS__))
#define CM_SIG_MIN_SI(...)                                                                                   \
    ((double)CM_SIG_MIN(__VA_ARGS__) * CM_SIG_LSB_NUM(__VA_ARGS__) / CM_SIG_LSB_DEN(__VA_ARGS__))
#define CM_SIG_MAX_SI(...)                                                                                   \
    ((double)CM_SIG_MAX(__VA_ARGS__) * CM_SIG_LSB_NUM(__VA_ARGS__) / CM_SIG_LSB_DEN(__VA_ARGS__))

#endif
