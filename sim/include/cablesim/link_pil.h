/* cs_link_t to the controller image on an emulated MCU (processor in the
 * loop): qemu-system-arm runs the PIL image (make arm-pil) with its UART on a
 * unix-socket chardev; the frames of firmware/can/cablemgr.dbc (E2E counter
 * and CRC) travel as SLCAN lines (firmware/port/cortex-m/include/cmpil/cm_pil_proto.h).
 * Lockstep: tick k's seven frames out, the answer (WinchVehicleCmd,
 * GoalsInForce, Status(k), Heartbeat, PilDiag) back; the image steps once.
 * Before the first tick the image must name itself (SLCAN "N" -> "NCMPL")
 * and the scenario's controller parameters must be the ones the image holds
 * in flash (the firmware defaults); otherwise open fails with one message.
 * Every answer's instance id and parameter digest (Identity, NodeParams) go
 * through the same checks as over CAN (cablesim/link_ident.h).
 * QEMU runs with -icount shift=0, so the image's SysTick counts instructions
 * and the cm_step cost it reports is reproducible. */
#ifndef CABLESIM_LINK_PIL_H
#define CABLESIM_LINK_PIL_H

#include <signal.h>
#include <stdint.h>

#include "cablemgr/cablemgr.h"
#include "cablesim/link.h"
#include "cablesim/link_realtime.h"

typedef struct {
    const char *image;         /* ELF; NULL: build/arm/pil-<board>/cablemgr.elf beside the program's build */
    const char *machine;       /* QEMU -M: microbit (NULL, the M0+ objects) or mps2-an386 (the M4F objects) */
    int timeout_ms;            /* send a tick again after this long without its answer */
    int retries;               /* sends after the first before giving up */
    const char *rtt_out;       /* write each tick's round trip in us here at close (or NULL) */
    const char *report_dir;    /* write pil.txt / pil.json here at close and add to summary.txt (or NULL) */
    const cm_params_t *params; /* the scenario's; must equal the image's */
    const char *params_source; /* where they came from, for errors */
    int realtime;              /* 1: the image steps on its own SysTick; ticks sent on the wall clock */
    int answer_ms;             /* realtime: answer deadline after sending a tick */
    volatile sig_atomic_t *stop;
} cs_link_pil_opts_t;

#define CS_LINK_PIL_TIMEOUT_MS_DEFAULT 500
#define CS_LINK_PIL_RETRIES_DEFAULT 9 /* 10 sends: 5 s of silence */
#define CS_LINK_PIL_ANSWER_MS_DEFAULT 80
#define CS_LINK_PIL_MAX_AGE_TICKS 5 /* realtime: a held command expires after this many periods */
#define CS_LINK_PIL_BOOT_MS 3000    /* QEMU up and the image answering */

typedef struct {
    uint64_t ticks, frames_sent, frames_received, retransmissions;
    uint64_t rejects[6];        /* received frames the codec rejected, by enum cm_can_reject */
    uint64_t bad_lines;         /* lines from the image that are not SLCAN frames */
    uint64_t bels;              /* "\a": lines the image could not use */
    uint64_t watchdog_cmds;     /* commands flagged Watchdog (never an answer) */
    uint8_t peer_rejects[6];    /* the image's codec rejects, from its heartbeat */
    uint32_t peer_line_rejects; /* the image's own count of unusable lines (PilDiag) */
    uint32_t peer_watchdog_episodes;
    uint64_t restarts, held_ticks; /* link_ident: a new instance id mid-run, and the ticks it was held */
    uint64_t steps_timed;          /* PilDiag frames with a cm_step cost */
    uint64_t step_ticks_sum;       /* SysTick counts at the board's clock (16 MHz microbit, 25 MHz mps2) */
    uint32_t step_ticks_max;
    double boot_ms;         /* QEMU start to the image's first answer */
    cs_realtime_stats_t rt; /* realtime */
} cs_link_pil_stats_t;

cs_link_t *cs_link_pil_open(const cs_link_pil_opts_t *opts, char *err, size_t err_len);
void cs_link_pil_stats(const cs_link_t *link, cs_link_pil_stats_t *out);

/* 0 if a and b are the same controller parameters (the goal table's used
 * entries only); else -1 and the first differing field's name in *field. */
int cs_link_pil_params_equal(const cm_params_t *a, const cm_params_t *b, const char **field);

#endif
