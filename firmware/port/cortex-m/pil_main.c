/* The processor-in-the-loop image: the same controller core objects as a
 * shipped image, driven by the DBC's CAN frames carried as SLCAN lines
 * (cm_pil_proto.h) over a UART: QEMU -M microbit's nRF51 UART0 (the M0+
 * image's core objects), or with CM_PIL_CMSDK the CMSDK UART0 of
 * mps2-an386 (the M4F image's).
 *
 * Receive interrupt: each byte into the line buffer; a complete line is
 * parsed and fed to the CAN codec (E2E counter + CRC), and a complete tick
 * is published into the mailbox (the sequence lock of cm_mailbox.h). Lines it
 * cannot use are counted and answered "\a" by the task; codec rejects are
 * counted by kind in the codec and sent in Heartbeat.
 * Control task: sleeps (WFI) until the mailbox holds a new tick, steps the
 * core once and sends WinchVehicleCmd, GoalsInForce, Identity (its instance
 * id), NodeParams (the digest of the parameters in flash), Status, Heartbeat
 * and PilDiag (the step's cost in SysTick counts). A repeated tick (the
 * simulator's retransmission) gets the cached answer, the core is not
 * stepped again.
 * Real-time mode ("!R" from the ship side, answered "\r"): the task steps on
 * its own SysTick every CM_PERIOD_MS with the newest tick the mailbox holds,
 * as on the winch; a period without a new tick is stepped with the last
 * sample marked not fresh (the core's stale supervision counts it) and sent
 * with Status.Watchdog = 1.
 * Watchdog (lockstep): with no tick for CM_PIL_STALE_MS after the first, the task steps
 * the core every CM_PERIOD_MS with the last sample marked not fresh (the
 * core's own supervision goes TENSION_STALE -> SAFE_HOLD: winch held) and
 * sends those commands with Status.Watchdog = 1. When ticks resume, the
 * controller of the last tick before the silence is restored: the
 * simulator's time did not advance meanwhile. */
#include <stddef.h>

#include "cablemgr/cablemgr.h"
#include "cablemgr/cm_can.h"
#include "cablemgr/cm_digest.h"
#include "cmpil/cm_pil_proto.h"
#include "cm_target.h"
#ifdef CM_PIL_CMSDK
#include "cmsdk_uart.h"
#else
#include "nrf51_uart.h"
#endif

#ifndef CM_CPU_HZ
#define CM_CPU_HZ 16000000u
#endif
/* Above the simulator's resend interval (500 ms) with a margin of 2x. */
#ifndef CM_PIL_STALE_MS
#define CM_PIL_STALE_MS 1000u
#endif

#define SYSTICK_MS 10u
#define SYSTICK_RELOAD (CM_CPU_HZ / (1000u / SYSTICK_MS) - 1u)
#define STALE_TICKS (CM_PIL_STALE_MS / SYSTICK_MS)
#define PERIOD_TICKS (CM_PERIOD_MS / SYSTICK_MS)

#ifdef CM_PIL_TENSION_MODE
/* The tension-mode PIL images (pil-microbit-sea, pil-an386-sea): the
 * defaults with [controller] tension_mode = 1, so that the mode runs in the
 * loop. Filled at boot (a RAM copy: the PIL boards have the room; the
 * constant initializer cannot override one field without -Woverride-init),
 * and announced by its digest in NodeParams like the defaults. */
static cm_params_t params;
static void params_init(void)
{
    cm_params_default(&params);
    params.tension_mode = 1;
}
#else
static const cm_params_t params = CM_PARAMS_DEFAULT;
static void params_init(void) {}
#endif

/* Interrupt side: written only by cm_pil_uart_irq. */
static struct {
    char line[CM_SLCAN_LINE_MAX];
    uint32_t len;
    uint32_t overflow;
    cm_can_ctrl_rx_t rx;
} isr;
static cm_mbox_t mbox;
/* Requests the ISR leaves for the task (monotonic counts: one writer). */
static volatile uint32_t req_ack, req_version, req_ident, req_bel, req_realtime;
static volatile uint32_t systicks;
/* SysTick at the first byte received: the seed of the instance id (when the
 * ship side starts talking is not known to the image; on a part with a TRNG,
 * that would be the source) */
static volatile uint32_t first_rx_time, first_rx_seen;

void SysTick_Handler(void)
{
    systicks++;
}

void cm_target_exit(int code)
{
    (void)code;
    for (;;)
        __asm volatile("wfi");
}

static void on_line(void)
{
    const char *l = isr.line;
    uint32_t n = isr.len;
    cm_can_frame_t f;
    if (isr.overflow) {
        req_bel++;
        return;
    }
    if (n == 0)
        return;
    if (l[0] == 't') {
        cm_mbox_sample_t in;
        if (cm_slcan_parse(l, n, &f) != 0) {
            req_bel++;
            return;
        }
        if (cm_can_ctrl_rx(&isr.rx, &f, &in.sensor, &in.op, NULL) == CM_CAN_RX_TICK)
            cm_mbox_write(&mbox, &in);
        return;
    }
    if (n == 1 && (l[0] == 'O' || l[0] == 'C' || l[0] == 'L'))
        req_ack++;
    else if ((n == 2 && l[0] == 'S' && l[1] >= '0' && l[1] <= '8') || (n == 5 && l[0] == 's'))
        req_ack++;
    else if (n == 2 && l[0] == '!' && l[1] == 'R')
        req_realtime++;
    else if (n == 1 && l[0] == 'V')
        req_version++;
    else if (n == 1 && l[0] == 'N')
        req_ident++;
    else
        req_bel++;
}

static void rx_byte(uint8_t b)
{
    if (!first_rx_seen) {
        first_rx_time = cm_systick_now() ^ (systicks << 24);
        first_rx_seen = 1;
    }
    if (b == '\r') {
        on_line();
        isr.len = 0;
        isr.overflow = 0;
    } else if (isr.len < CM_SLCAN_LINE_MAX) {
        isr.line[isr.len++] = (char)b;
    } else {
        isr.overflow = 1;
    }
}

void cm_pil_uart_irq(void)
{
    CM_PIL_UART_DRAIN(rx_byte);
}

/* SysTick counts since start (mod 2^32); a wrap whose interrupt is still
 * pending is counted. */
static uint32_t now_counts(void)
{
    uint32_t n, c, pend;
    do {
        n = systicks;
        c = cm_systick_now();
        pend = CM_SCB_ICSR & CM_ICSR_PENDSTSET;
    } while (n != systicks);
    if (pend && c > SYSTICK_RELOAD / 2u)
        n++;
    return n * (SYSTICK_RELOAD + 1u) + (SYSTICK_RELOAD - c);
}

static void put_str(const char *s, uint32_t n)
{
    for (uint32_t i = 0; i < n; i++)
        cm_pil_uart_putc((uint8_t)s[i]);
}

/* Task side. */
static cm_ctrl_t ctrl, saved_ctrl;
static cm_can_tx_t tx;
static uint8_t diag_counter;
static struct {
    uint32_t ack, version, ident, bel, realtime;
} done;
static int realtime;
static uint32_t watchdog_episodes;
static cm_can_ident_t ident;

/* A non-zero instance id from the first byte's time, mixed by CRC-32. */
static void make_instance_id(void)
{
    uint32_t seed[2] = {first_rx_time, systicks};
    ident.instance_id = cm_crc32(0, (const uint8_t *)seed, sizeof seed);
    if (ident.instance_id == 0)
        ident.instance_id = 1;
}

static void send_answer(const cm_command_t *cmd, int watchdog, uint32_t step_counts)
{
    uint32_t rej[CM_CAN_REJ_KINDS];
    cm_can_frame_t f[CM_CAN_CTRL_FRAMES + 1];
    char line[CM_SLCAN_FRAME_LEN];
    /* each count is one word that only the ISR writes: read whole */
    for (unsigned k = 0; k < CM_CAN_REJ_KINDS; k++)
        rej[k] = ((volatile const uint32_t *)isr.rx.rejects)[k];
    if (ident.instance_id == 0)
        make_instance_id();
    if (cm_can_encode_ctrl(&tx, cmd, watchdog, &ident, rej, f) != 0)
        return; /* a core output outside its signal: cannot happen (cm_io.h ranges) */
    const cm_pil_diag_t d = {cmd->seq, step_counts, req_bel, watchdog_episodes};
    cm_pil_diag_encode(&d, &diag_counter, &f[CM_CAN_CTRL_FRAMES]);
    for (unsigned i = 0; i <= CM_CAN_CTRL_FRAMES; i++)
        put_str(line, cm_slcan_format(&f[i], line));
}

/* One step, timed in SysTick counts. */
static uint32_t timed_step(const cm_sensor_t *s, const cm_operator_t *op, cm_command_t *out)
{
    uint32_t t0 = now_counts();
    cm_step(&ctrl, s, op, out);
    return now_counts() - t0;
}

/* Real time: one step per period with the newest tick, if any. */
static void realtime_period(uint32_t *last_mseq, cm_mbox_sample_t *last, int *have)
{
    cm_mbox_sample_t in;
    uint32_t mseq;
    cm_command_t out;
    if (cm_mbox_read(&mbox, &in, &mseq, CM_MBOX_TRIES) == 0 && mseq != *last_mseq) {
        *last_mseq = mseq;
        *last = in;
        *have = 1;
        send_answer(&out, 0, timed_step(&in.sensor, &in.op, &out));
        return;
    }
    if (!*have)
        return;
    cm_sensor_t s = last->sensor;
    s.tension_fresh = 0;
    s.sheave_tension_fresh = 0;
    send_answer(&out, 1, timed_step(&s, &last->op, &out));
}

static void answer_requests(void)
{
    for (; done.ack != req_ack; done.ack++)
        put_str("\r", 1);
    for (; done.version != req_version; done.version++)
        put_str("V1501\r", 6);
    for (; done.ident != req_ident; done.ident++)
        put_str(CM_PIL_IDENT "\r", sizeof CM_PIL_IDENT);
    for (; done.bel != req_bel; done.bel++)
        put_str("\a", 1);
    for (; done.realtime != req_realtime; done.realtime++) {
        realtime = 1;
        put_str("\r", 1);
    }
}

static int requests_pending(void)
{
    return done.ack != req_ack || done.version != req_version || done.ident != req_ident ||
           done.bel != req_bel || done.realtime != req_realtime;
}

int main(void)
{
    params_init();
    if (cm_init(&ctrl, &params) != CM_OK)
        return 1;
    cm_can_ctrl_rx_init(&isr.rx);
    cm_can_tx_init(&tx);
    ident.params_digest = cm_params_digest(&params);
    cm_systick_start(SYSTICK_RELOAD, 1);
    cm_pil_uart_init();

    uint32_t last_mseq = 0, last_tick_at = 0, next_watchdog = 0, next_period = 0;
    int have_reply = 0, stale = 0, rt_started = 0;
    cm_mbox_sample_t last = {0};
    cm_command_t reply = {0};
    for (;;) {
        /* WFI with interrupts masked: an interrupt that arrives after the
         * check still ends the WFI (it is pending), and runs at cpsie. */
        __asm volatile("cpsid i" ::: "memory");
        if ((realtime || mbox.seq == last_mseq) && !requests_pending())
            __asm volatile("wfi");
        __asm volatile("cpsie i" ::: "memory");
        answer_requests();
        if (realtime) {
            if (!rt_started) {
                rt_started = 1;
                next_period = systicks + PERIOD_TICKS;
            }
            if ((int32_t)(systicks - next_period) >= 0) {
                next_period += PERIOD_TICKS;
                realtime_period(&last_mseq, &last, &have_reply);
            }
            continue;
        }

        cm_mbox_sample_t in;
        uint32_t mseq;
        if (cm_mbox_read(&mbox, &in, &mseq, CM_MBOX_TRIES) == 0 && mseq != last_mseq) {
            last_mseq = mseq;
            last_tick_at = systicks;
            if (stale) {
                ctrl = saved_ctrl;
                stale = 0;
            }
            if (have_reply && in.sensor.seq == reply.seq) {
                send_answer(&reply, 0, 0); /* a retransmission: the cached answer */
                continue;
            }
            uint32_t dt = timed_step(&in.sensor, &in.op, &reply);
            have_reply = 1;
            last = in;
            send_answer(&reply, 0, dt);
            continue;
        }
        if (!have_reply)
            continue;
        if (!stale && systicks - last_tick_at >= STALE_TICKS) {
            stale = 1;
            saved_ctrl = ctrl;
            watchdog_episodes++;
            next_watchdog = systicks;
        }
        if (stale && (int32_t)(systicks - next_watchdog) >= 0) {
            cm_command_t out;
            cm_sensor_t s = last.sensor;
            next_watchdog += PERIOD_TICKS;
            s.tension_fresh = 0;
            s.sheave_tension_fresh = 0;
            cm_step(&ctrl, &s, &last.op, &out);
            send_answer(&out, 1, 0);
        }
    }
}
