/* The CAN codec of the lockstep loop: the frames of firmware/can/cablemgr.dbc
 * packed from and unpacked into the cm_io.h structs, with an E2E layer
 * (rolling counter and CRC-8 SAE-J1850 over the frame ID and payload).
 *
 * Frame layout (every frame classic CAN, DLC 8, signals little-endian):
 *   byte 0      CRC-8 SAE-J1850 of ID low, ID high, bytes 1..7
 *   bits 8..11  rolling counter, +1 per transmission of that ID
 *   bits 12..15 tick number mod 16 (SeqLo) in the data frames of a tick;
 *               Mode and Watchdog in Status; 0 in Sync and Heartbeat
 *   bits 16..63 the signals
 * Raw signal values are the integer fields of cm_io.h unchanged, so a run over
 * CAN is bit-identical to one in process; which field rides in which signal,
 * and its range, is the signal table (cm_signals.h).
 *
 * Tick k: the ship side sends the seven data frames (the last one, SimParams,
 * carries the digest of its controller parameters, cm_digest.h) then Sync(k);
 * the controller steps once and answers WinchVehicleCmd, GoalsInForce,
 * Identity (its instance id), NodeParams (its own parameter digest),
 * Status(k), Heartbeat.
 * A rejected frame is counted and dropped: nothing it carries reaches the
 * caller. C99, freestanding, no heap, no float. */
#ifndef CABLEMGR_CM_CAN_H
#define CABLEMGR_CM_CAN_H

#include <stdint.h>

#include "cablemgr/cm_io.h"
#include "cablemgr/cm_signals.h"

enum cm_can_id {
    CM_CAN_ID_SYNC = 0x100,
    CM_CAN_ID_SENSOR_TENSION = 0x110,
    CM_CAN_ID_SENSOR_WINCH = 0x111,
    CM_CAN_ID_SENSOR_VEHICLE = 0x112,
    CM_CAN_ID_SENSOR_DRIVE = 0x113,
    CM_CAN_ID_OPERATOR_MODE = 0x120,
    CM_CAN_ID_OPERATOR_GOALS = 0x121,
    CM_CAN_ID_OPERATOR_MANUAL = 0x122,
    CM_CAN_ID_SIM_PARAMS = 0x130,
    CM_CAN_ID_WINCH_VEHICLE_CMD = 0x180,
    CM_CAN_ID_GOALS_IN_FORCE = 0x181,
    CM_CAN_ID_IDENTITY = 0x182,
    CM_CAN_ID_NODE_PARAMS = 0x183,
    CM_CAN_ID_DRIVE_CMD = 0x184,
    CM_CAN_ID_STATUS = 0x190,
    CM_CAN_ID_HEARTBEAT = 0x1F0,
};

#define CM_CAN_DLC 8u
#define CM_CAN_SIM_FRAMES 9u  /* frames the ship side sends per tick */
#define CM_CAN_CTRL_FRAMES 7u /* frames the controller sends per tick */
/* The project's identifier range: both receive filters admit all of it, so a
 * frame of this range that a side does not receive (e.g. a second
 * controller's answers heard by a controller) is counted as unknown. */
#define CM_CAN_ID_RANGE_BASE 0x100u
#define CM_CAN_ID_RANGE_MASK 0x700u /* 0x100..0x1FF */

/* The signals' ranges: the signal table, cm_signals.h. */

typedef struct {
    uint16_t id; /* 11-bit identifier */
    uint8_t dlc; /* data length code as received */
    uint8_t data[8];
} cm_can_frame_t;

/* Why a received frame was rejected. */
enum cm_can_reject {
    CM_CAN_REJ_DLC = 0, /* DLC other than 8 */
    CM_CAN_REJ_CRC,     /* CRC mismatch */
    CM_CAN_REJ_COUNTER, /* rolling counter repeated or skipped */
    CM_CAN_REJ_RANGE,   /* raw value outside the signal's range */
    CM_CAN_REJ_STALE,   /* Sync/Status with a data frame of the tick missing or from another tick */
    CM_CAN_REJ_UNKNOWN, /* identifier of the project's range this side does not receive */
    CM_CAN_REJ_KINDS
};

/* Return values of the receive functions. */
#define CM_CAN_RX_TICK 1     /* a complete tick was assembled and written out */
#define CM_CAN_RX_ACCEPTED 0 /* a valid data frame, held for its tick */
#define CM_CAN_RX_REJECTED (-1)

/* E2E state of one received identifier. */
typedef struct {
    uint8_t seen;         /* 0 until the first valid frame */
    uint8_t last_counter; /* counter of the last frame with a valid CRC */
} cm_can_e2e_rx_t;

/* Per-identifier transmit counters of one side. */
typedef struct {
    uint8_t counter[CM_CAN_SIM_FRAMES > CM_CAN_CTRL_FRAMES ? CM_CAN_SIM_FRAMES : CM_CAN_CTRL_FRAMES];
} cm_can_tx_t;

/* Who answers and with which parameters: carried by Identity and NodeParams
 * in every answer of the controller. */
typedef struct {
    uint32_t instance_id;   /* random per controller run, never 0 */
    uint32_t params_digest; /* cm_params_digest of the parameters it runs */
} cm_can_ident_t;

/* Controller side: assembles a tick from the ship's frames. */
typedef struct {
    cm_can_e2e_rx_t e2e[CM_CAN_SIM_FRAMES];
    uint8_t have_seqlo[CM_CAN_SIM_FRAMES - 1]; /* SeqLo of the held frame, 0xFF = none */
    cm_sensor_t sensor;                        /* fields held from valid data frames */
    cm_operator_t op;
    uint32_t held_params_digest; /* from the held SimParams */
    uint32_t params_digest;      /* the ship side's digest of the last complete tick */
    uint32_t rejects[CM_CAN_REJ_KINDS];
} cm_can_ctrl_rx_t;

/* Ship side: assembles the controller's answer. */
typedef struct {
    cm_can_e2e_rx_t e2e[CM_CAN_CTRL_FRAMES];
    uint8_t have_seqlo[5]; /* WinchVehicleCmd, GoalsInForce, Identity, NodeParams, DriveCmd; 0xFF = none */
    cm_command_t cmd;
    cm_can_ident_t held_ident; /* from the held Identity and NodeParams */
    cm_can_ident_t ident;      /* of the last complete answer (or watchdog command) */
    uint32_t rejects[CM_CAN_REJ_KINDS];
    /* Latest heartbeat: the controller's own reject counts (saturated at 255). */
    uint8_t peer_rejects[CM_CAN_REJ_KINDS];
    uint32_t heartbeats;
    uint32_t watchdog_cmds; /* valid commands flagged Watchdog: never an answer */
    cm_command_t watchdog;  /* the latest of them */
} cm_can_sim_rx_t;

/* CRC-8 SAE-J1850 (poly 0x1D, init 0xFF, xor-out 0xFF). */
uint8_t cm_can_crc8(const uint8_t *bytes, uint32_t len);
/* The frame's E2E CRC: over ID low, ID high, data[1..7]. */
uint8_t cm_can_frame_crc(const cm_can_frame_t *f);

void cm_can_tx_init(cm_can_tx_t *tx);
void cm_can_ctrl_rx_init(cm_can_ctrl_rx_t *rx);
void cm_can_sim_rx_init(cm_can_sim_rx_t *rx);

/* Ship side, tick s->seq: writes CM_CAN_SIM_FRAMES frames in sending order;
 * params_digest is the ship side's cm_params_digest. 0 ok; -1 if a field is
 * outside its signal's range (nothing written then, counters unchanged). */
int cm_can_encode_sim(cm_can_tx_t *tx, const cm_sensor_t *s, const cm_operator_t *op, uint32_t params_digest,
                      cm_can_frame_t out[CM_CAN_SIM_FRAMES]);

/* Controller side: writes CM_CAN_CTRL_FRAMES frames (the answer plus the
 * heartbeat with rejects[] saturated at 255). watchdog = 1 marks a command of
 * the stale-sensor watchdog, not an answer. 0 ok; -1 on a field out of range. */
int cm_can_encode_ctrl(cm_can_tx_t *tx, const cm_command_t *cmd, int watchdog, const cm_can_ident_t *ident,
                       const uint32_t rejects[CM_CAN_REJ_KINDS], cm_can_frame_t out[CM_CAN_CTRL_FRAMES]);

/* The command's ranges (the signal table, cm_signals.h), for every link that
 * carries a cm_command_t (LCM checks received commands with it): 0 if every
 * field is in its signal's range, else -1 with the first offending field's
 * name in *field (when non-NULL). */
int cm_can_command_check(const cm_command_t *c, const char **field);

/* Controller side: one received frame. CM_CAN_RX_TICK when a valid Sync closes
 * a tick whose seven data frames are held (then *s and *op are written, and
 * rx->params_digest is the tick's);
 * CM_CAN_RX_ACCEPTED for a valid data frame; CM_CAN_RX_REJECTED otherwise
 * (the reason counted in rx->rejects, and *reason set when non-NULL). */
int cm_can_ctrl_rx(cm_can_ctrl_rx_t *rx, const cm_can_frame_t *f, cm_sensor_t *s, cm_operator_t *op,
                   enum cm_can_reject *reason);

/* Ship side: one received frame; CM_CAN_RX_TICK when a valid Status closes the
 * answer (then *cmd is written, and rx->ident is the answer's). Heartbeats and watchdog commands return
 * CM_CAN_RX_ACCEPTED (the latter kept in rx->watchdog). */
int cm_can_sim_rx(cm_can_sim_rx_t *rx, const cm_can_frame_t *f, cm_command_t *cmd,
                  enum cm_can_reject *reason);

/* Low level, for tests and tools: sign-extended little-endian bit fields. */
uint32_t cm_can_get_bits(const uint8_t data[8], unsigned start, unsigned len);
int32_t cm_can_get_sbits(const uint8_t data[8], unsigned start, unsigned len);
void cm_can_put_bits(uint8_t data[8], unsigned start, unsigned len, uint32_t value);

#endif
