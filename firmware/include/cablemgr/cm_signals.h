/* The I/O contract in one table: every field of cm_sensor_t, cm_operator_t
 * and cm_command_t that crosses a link, with the CAN signal that carries it,
 * its LSB, unit and range. Everything that needs a range reads it here: the
 * firmware's validation (cm_ctrl.c), the CAN codec (generated from the DBC,
 * firmware/src/can/), the LCM mapping, the simulator's quantization and the
 * scenario and configuration bounds; tools/cmcan.py reads the field <-> signal
 * map from this file. tests/can/test_cm_can_dbc.c fails when a row and its
 * DBC signal disagree (scale = LSB, offset 0, [min|max] = the raw range, the
 * length and signedness hold it, unit).
 *
 * Changing a signal's range takes its row here and its signal in
 * firmware/can/cablemgr.dbc (the raw range, and the length when it grows).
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
 * Row names: CM_SIG_<FIELD>, with OP_ / CMD_ where two structs share a field. */
#ifndef CABLEMGR_CM_SIGNALS_H
#define CABLEMGR_CM_SIGNALS_H

/* clang-format off */
/*      row                           struct    field                   message             signal                    lsb         unit    min        max */
#define CM_SIG_SEQ                    sensor,   seq,                    sync,               sync_seq,                 1, 1,       "",     0,         4294967295
#define CM_SIG_TENSION_CN             sensor,   tension_cn,             sensor_tension,     tension_cn,               1, 100,     "N",    0,         16777215
#define CM_SIG_TENSION_VALID          sensor,   tension_valid,          sensor_tension,     tension_valid,            1, 1,       "",     0,         1
#define CM_SIG_TENSION_FRESH          sensor,   tension_fresh,          sensor_tension,     tension_fresh,            1, 1,       "",     0,         1
#define CM_SIG_SCOPE_MM               sensor,   scope_mm,               sensor_winch,       scope_mm,                 1, 1000,    "m",    0,         8388607
#define CM_SIG_SHIP_SPEED_MMPS        sensor,   ship_speed_mmps,        sensor_winch,       ship_speed_mmps,          1, 1000,    "m/s",  -32768,    32767
#define CM_SIG_VEHICLE_DEPTH_CM       sensor,   vehicle_depth_cm,       sensor_vehicle,     vehicle_depth_cm,         1, 100,     "m",    0,         65535
#define CM_SIG_LATERAL_OFFSET_DM      sensor,   lateral_offset_dm,      sensor_vehicle,     lateral_offset_dm,        1, 10,      "m",    -32768,    32767
#define CM_SIG_SHEAVE_TENSION_DN      sensor,   sheave_tension_dn,      sensor_tension,     sheave_tension_dn,        1, 10,      "N",    0,         1048575
#define CM_SIG_SHEAVE_TENSION_VALID   sensor,   sheave_tension_valid,   sensor_tension,     sheave_tension_valid,     1, 1,       "",     0,         1
#define CM_SIG_SHEAVE_TENSION_FRESH   sensor,   sheave_tension_fresh,   sensor_tension,     sheave_tension_fresh,     1, 1,       "",     0,         1
#define CM_SIG_DRIVE_RATE_UMPS        sensor,   drive_rate_umps,        sensor_drive,       drive_rate_umps,          1, 1000000, "m/s",  -8388608,  8388607
#define CM_SIG_DRIVE_POWER_W          sensor,   drive_power_w,          sensor_drive,       drive_power_w,            1, 1,       "W",    -8388608,  8388607
#define CM_SIG_VEHICLE_BEND_CDEG      sensor,   vehicle_bend_cdeg,      sensor_vehicle,     vehicle_bend_cdeg,        1, 100,     "deg",  -18000,    18000
#define CM_SIG_OP_SEQ                 operator, op_seq,                 operator_mode,      op_seq,                   1, 1,       "",     0,         4294967295
#define CM_SIG_MODE_REQUEST           operator, mode_request,           operator_mode,      mode_request,             1, 1,       "",     0,         3
#define CM_SIG_OVERRIDE_SCOPE         operator, override_scope,         operator_mode,      override_scope,           1, 1,       "",     0,         1
#define CM_SIG_OVERRIDE_TENSION       operator, override_tension,       operator_mode,      override_tension,         1, 1,       "",     0,         1
#define CM_SIG_FAULT_RESET            operator, fault_reset,            operator_mode,      fault_reset,              1, 1,       "",     0,         1
#define CM_SIG_OP_SCOPE_GOAL_MM       operator, scope_goal_mm,          operator_goals,     op_scope_goal_mm,         1, 1000,    "m",    0,         8388607
#define CM_SIG_OP_TENSION_GOAL_CN     operator, tension_goal_cn,        operator_goals,     op_tension_goal_cn,       1, 100,     "N",    0,         16777215
#define CM_SIG_MANUAL_PAYOUT_UMPS     operator, manual_payout_umps,     operator_manual,    manual_payout_umps,       1, 1000000, "m/s",  -8388608,  8388607
#define CM_SIG_CMD_SEQ                command,  seq,                    status,             status_seq,               1, 1,       "",     0,         4294967295
#define CM_SIG_PAYOUT_RATE_CMD_UMPS   command,  payout_rate_cmd_umps,   winch_vehicle_cmd,  payout_rate_cmd_umps,     1, 1000000, "m/s",  -8388608,  8388607
#define CM_SIG_VEHICLE_SPEED_CMD_UMPS command,  vehicle_speed_cmd_umps, winch_vehicle_cmd,  vehicle_speed_cmd_umps,   1, 1000000, "m/s",  -8388608,  8388607
#define CM_SIG_MODE                   command,  mode,                   status,             mode,                     1, 1,       "",     0,         3
#define CM_SIG_STATUS                 command,  status,                 status,             status_word,              1, 1,       "",     0,         65535
#define CM_SIG_CMD_SCOPE_GOAL_MM      command,  scope_goal_mm,          goals_in_force,     scope_goal_mm,            1, 1000,    "m",    0,         8388607
#define CM_SIG_CMD_TENSION_GOAL_CN    command,  tension_goal_cn,        goals_in_force,     tension_goal_cn,          1, 100,     "N",    0,         16777215
#define CM_SIG_SHEAVE_TENSION_CMD_DN  command,  sheave_tension_cmd_dn,  drive_cmd,          sheave_tension_cmd_dn,    1, 10,      "N",    0,         1048575
#define CM_SIG_DRIVE_TENSION_MODE     command,  drive_tension_mode,     drive_cmd,          drive_tension_mode,       1, 1,       "",     0,         1
#define CM_SIG_STATUS_EXT             command,  status_ext,             drive_cmd,          status_ext,               1, 1,       "",     0,         65535

/* The rows of each struct, in cm_io.h order: X(struct, field, message,
 * signal, lsb_num, lsb_den, unit, min, max) once per row. */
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

#define CM_SIG_COL_MIN_(k, f, m, s, n, d, u, lo, hi) (lo)
#define CM_SIG_COL_MAX_(k, f, m, s, n, d, u, lo, hi) (hi)
#define CM_SIG_COL_NUM_(k, f, m, s, n, d, u, lo, hi) (n)
#define CM_SIG_COL_DEN_(k, f, m, s, n, d, u, lo, hi) (d)
#define CM_SIG_COL_UNIT_(k, f, m, s, n, d, u, lo, hi) u
#define CM_SIG_COL_RANGE_STR_(k, f, m, s, n, d, u, lo, hi) #lo ".." #hi
#define CM_SIG_COL_MIN_STR_(k, f, m, s, n, d, u, lo, hi) #lo
#define CM_SIG_COL_MAX_STR_(k, f, m, s, n, d, u, lo, hi) #hi
#define CM_SIG_COL_MIN_LIT_(k, f, m, s, n, d, u, lo, hi) lo
#define CM_SIG_COL_MAX_LIT_(k, f, m, s, n, d, u, lo, hi) hi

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
