/* The processor-in-the-loop wire: the CAN frames of firmware/can/cablemgr.dbc
 * (E2E counter and CRC unchanged) as SLCAN (LAWICEL) ASCII lines over a UART,
 * plus one port-level diagnostic frame. Shared by the PIL image and the
 * simulator's link (sim/src/link/link_pil.c). Portable C99, no state.
 *
 *   frame    "t" III L DD..DD "\r"   (III: 11-bit ID in hex, L: DLC 0..8, 2 hex digits a byte)
 *   command  "O\r" "C\r" "L\r" "Sn\r" "sXXXX\r" -> "\r";  "V\r" -> "V1501\r";
 *            "N\r" -> "NCMPL\r" (the PIL image's identity); anything else -> "\a"
 * The image answers every line it cannot use with "\a" (BEL) and counts it.
 * Reasons for the choice: firmware/port/cortex-m/README.md. */
#ifndef CM_PIL_PROTO_H
#define CM_PIL_PROTO_H

#include <stdint.h>

#include "cablemgr/cm_can.h"

#define CM_SLCAN_LINE_MAX 32u  /* longest line kept, without "\r"; a frame is 21 */
#define CM_SLCAN_FRAME_LEN 22u /* "t" + 3 + 1 + 16 + "\r" */
#define CM_PIL_IDENT "NCMPL"   /* the reply to "N" that names a cablemgr PIL image */

/* PilDiag (ID 0x1F1, DLC 8, after Heartbeat every tick; not in the DBC: a
 * property of the PIL image, not of the controller):
 *   byte 0 CRC, bits 8..11 counter, 12..15 SeqLo (as the DBC's frames)
 *   bits 16..39 StepTicks: SysTick counts (CM_CPU_HZ) of this tick's cm_step
 *   bits 40..55 LineRejects: lines answered "\a" (saturating)
 *   bits 56..63 WatchdogEpisodes: times the samples stopped (saturating) */
#define CM_PIL_ID_DIAG 0x1F1u

typedef struct {
    uint32_t seq;
    uint32_t step_ticks;
    uint32_t line_rejects;
    uint32_t watchdog_episodes;
} cm_pil_diag_t;

/* "t..." into out (with "\r"); the length, CM_SLCAN_FRAME_LEN for DLC 8. */
unsigned cm_slcan_format(const cm_can_frame_t *f, char out[CM_SLCAN_FRAME_LEN]);

/* A line without its "\r": 0 with *f filled for a well-formed standard frame
 * (any DLC 0..8, the codec judges it), -1 otherwise. */
int cm_slcan_parse(const char *line, unsigned len, cm_can_frame_t *f);

/* PilDiag packed and sealed with *counter (then advanced). */
void cm_pil_diag_encode(const cm_pil_diag_t *d, uint8_t *counter, cm_can_frame_t *f);
/* 0 and *d (seq: SeqLo only) for a frame with a good DLC and CRC, -1 otherwise. */
int cm_pil_diag_decode(const cm_can_frame_t *f, cm_pil_diag_t *d);

#endif
