/* cs_link_t to the PIL image under qemu-system-arm (see cablesim/link_pil.h).
 * The simulator listens on a unix socket in a fresh temporary folder and
 * QEMU connects its UART chardev to it (a unix socket: QEMU writes one byte
 * per write(), which over TCP without nodelay costs ~44 ms per exchange). */
#define _GNU_SOURCE /* pipe2, PR_SET_PDEATHSIG */
#include "cablesim/link_pil.h"
#include "cmhost/cm_fail.h"

#include <errno.h>
#include <fcntl.h>
#include <inttypes.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "cablemgr/cm_can.h"
#include "cablesim/link_ident.h"
#include "cablesim/link_realtime.h"
#include "cmhost/cm_clock.h"
#include "cmpil/cm_pil_proto.h"
#include "cmpil/cm_pil_sea.h"
#include "cmhost/cm_rtt.h"

typedef struct {
    cs_link_t link;
    cs_link_pil_opts_t opts;
    char image[4096];
    char machine[32];
    uint32_t cpu_hz; /* the image's SysTick clock */
    char dir[64];    /* temporary folder: socket and QEMU's log */
    char sock[128];  /* dir/uart.sock */
    char qlog[128];  /* dir/qemu.log */
    char report_dir[4096];
    pid_t qemu;
    int listen_fd, fd;
    cm_can_tx_t tx;
    cm_can_sim_rx_t rx;
    cs_ident_t ident;
    const cm_sensor_t *cur; /* the tick being exchanged (for the identity checks) */
    int ident_err;          /* an identity check failed: message in ident_msg */
    char ident_msg[512];
    cs_link_pil_stats_t st;
    char line[64];
    size_t line_len;
    int line_overflow;
    int diag_seen; /* PilDiag since the last Status closed a tick */
    cs_realtime_t rt;
    char *rtt_out;
    cm_rtt_log_t rtt;
} link_pil_t;

int cs_link_pil_params_equal(const cm_params_t *a, const cm_params_t *b, const char **field)
{
#define SAME(f)                                                                                              \
    do {                                                                                                     \
        if (a->f != b->f) {                                                                                  \
            *field = #f;                                                                                     \
            return -1;                                                                                       \
        }                                                                                                    \
    } while (0)
#define ROW(f, t, d, k, n, den, u, lo, hi, r, on, e, doc) SAME(f);
    CM_PARAMS(ROW) /* the parameter table's rows, then the goal table */
#undef ROW
    SAME(goal.n_speed);
    SAME(goal.n_depth);
    SAME(goal.n_lateral);
    SAME(goal.n_scope);
    SAME(goal.n_tension);
    for (unsigned i = 0; i < a->goal.n_speed && i < CM_GOAL_MAX_AXIS; i++)
        SAME(goal.speed_mmps[i]);
    for (unsigned i = 0; i < a->goal.n_depth && i < CM_GOAL_MAX_AXIS; i++)
        SAME(goal.depth_cm[i]);
    for (unsigned i = 0; i < a->goal.n_lateral && i < CM_GOAL_MAX_LATERAL; i++)
        SAME(goal.lateral_dm[i]);
    for (unsigned i = 0; i < a->goal.n_scope && i < CM_GOAL_MAX_POINTS; i++)
        SAME(goal.scope_mm[i]);
    for (unsigned i = 0; i < a->goal.n_tension && i < CM_GOAL_MAX_POINTS; i++)
        SAME(goal.tension_cn[i]);
#undef SAME
    return 0;
}

/* QEMU's exit as words, for messages; "running" if it has not exited. */
static const char *qemu_state(link_pil_t *l, char *buf, size_t len)
{
    int status;
    if (l->qemu <= 0) {
        return "not running";
    }
    pid_t r = waitpid(l->qemu, &status, WNOHANG);
    if (r == 0) {
        return "still running";
    }
    if (r == l->qemu) {
        l->qemu = -1;
        if (WIFSIGNALED(status))
            snprintf(buf, len, "killed by signal %d", WTERMSIG(status));
        else
            snprintf(buf, len, "exited with status %d", WEXITSTATUS(status));
        return buf;
    }
    return "gone";
}

/* The first line of QEMU's log (its own error message), or "". */
static void qemu_log_line(const link_pil_t *l, char *buf, size_t len)
{
    buf[0] = 0;
    FILE *f = fopen(l->qlog, "r");
    if (!f)
        return;
    if (fgets(buf, (int)len, f)) {
        buf[strcspn(buf, "\n")] = 0;
    }
    fclose(f);
}

static void stop_qemu(link_pil_t *l)
{
    if (l->fd >= 0) {
        close(l->fd);
        l->fd = -1;
    }
    if (l->qemu > 0) {
        kill(l->qemu, SIGTERM);
        for (int i = 0; i < 200; i++) {
            if (waitpid(l->qemu, NULL, WNOHANG) == l->qemu) {
                l->qemu = -1;
                break;
            }
            struct timespec ts = {0, 10 * 1000 * 1000};
            nanosleep(&ts, NULL);
        }
        if (l->qemu > 0) {
            kill(l->qemu, SIGKILL);
            waitpid(l->qemu, NULL, 0);
            l->qemu = -1;
        }
    }
    if (l->listen_fd >= 0) {
        close(l->listen_fd);
        l->listen_fd = -1;
    }
    if (l->dir[0]) {
        unlink(l->sock);
        unlink(l->qlog);
        rmdir(l->dir);
        l->dir[0] = 0;
    }
}

/* The UART is gone: the message says why, with QEMU's end and its own words. */
static int uart_closed(link_pil_t *l, uint32_t seq, const char *when, char *err, size_t err_len)
{
    char st[64], log[256];
    /* give QEMU a moment to exit, so the message says how it ended */
    for (int i = 0; i < 50 && l->qemu > 0; i++) {
        siginfo_t si;
        memset(&si, 0, sizeof si);
        if (waitid(P_PID, (id_t)l->qemu, &si, WEXITED | WNOHANG | WNOWAIT) != 0 || si.si_pid != 0)
            break;
        struct timespec ts = {0, 10 * 1000 * 1000};
        nanosleep(&ts, NULL);
    }
    const char *how = qemu_state(l, st, sizeof st);
    qemu_log_line(l, log, sizeof log);
    return cm_fail(err, err_len, "seq %u: the PIL image's UART closed %s: QEMU %s%s%s", (unsigned)seq, when,
                   how, log[0] ? ": " : "", log);
}

static int write_all(link_pil_t *l, const char *buf, size_t n, uint32_t seq, char *err, size_t err_len)
{
    while (n) {
        ssize_t w = send(l->fd, buf, n, MSG_NOSIGNAL);
        if (w < 0 && errno == EINTR)
            continue;
        if (w < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
            struct pollfd p = {l->fd, POLLOUT, 0};
            poll(&p, 1, 100);
            continue;
        }
        if (w <= 0)
            return uart_closed(l, seq, "while sending", err, err_len);
        buf += w;
        n -= (size_t)w;
    }
    return 0;
}

static int send_tick(link_pil_t *l, const cm_sensor_t *s, const cm_operator_t *op, char *err, size_t err_len)
{
    cm_can_frame_t f[CM_CAN_SIM_FRAMES];
    char buf[CM_CAN_SIM_FRAMES * CM_SLCAN_FRAME_LEN];
    size_t n = 0;
    if (cs_ident_encode_tick(&l->ident, &l->tx, s, op, f, err, err_len) != 0)
        return -1;
    for (unsigned i = 0; i < CM_CAN_SIM_FRAMES; i++)
        n += cm_slcan_format(&f[i], buf + n);
    if (write_all(l, buf, n, s->seq, err, err_len) != 0)
        return -1;
    l->st.frames_sent += CM_CAN_SIM_FRAMES;
    return 0;
}

/* One line from the image: 1 with the answer to a tick in *cmd, 0 otherwise. */
static int take_line(link_pil_t *l, cm_command_t *cmd)
{
    cm_can_frame_t f;
    if (l->line_overflow || (l->line_len && cm_slcan_parse(l->line, (unsigned)l->line_len, &f) != 0)) {
        /* "\r" alone is an SLCAN acknowledgement; V/N answers are not frames either */
        if (l->line_overflow || (l->line[0] != 'V' && l->line[0] != 'N'))
            l->st.bad_lines++;
        return 0;
    }
    if (!l->line_len)
        return 0;
    l->st.frames_received++;
    if (f.id == CM_PIL_ID_DIAG) {
        cm_pil_diag_t d;
        if (cm_pil_diag_decode(&f, &d) != 0) {
            l->st.bad_lines++;
            return 0;
        }
        l->diag_seen = 1;
        l->st.peer_line_rejects = d.line_rejects;
        l->st.peer_watchdog_episodes = d.watchdog_episodes;
        if (d.step_ticks > 0) {
            l->st.steps_timed++;
            l->st.step_ticks_sum += d.step_ticks;
            if (d.step_ticks > l->st.step_ticks_max)
                l->st.step_ticks_max = d.step_ticks;
        }
        return 0;
    }
    const uint64_t wd_before = l->rx.watchdog_cmds;
    int r = cm_can_sim_rx(&l->rx, &f, cmd, NULL);
    for (unsigned k = 0; k < CM_CAN_REJ_KINDS; k++) {
        l->st.rejects[k] = l->rx.rejects[k];
        l->st.peer_rejects[k] = l->rx.peer_rejects[k];
    }
    l->st.watchdog_cmds = l->rx.watchdog_cmds;
    if ((r == CM_CAN_RX_TICK || l->rx.watchdog_cmds != wd_before) && l->cur && !l->ident_err &&
        cs_ident_on_reply(&l->ident, &l->rx.ident, l->cur, cm_clock_ms(), l->opts.timeout_ms, l->ident_msg,
                          sizeof l->ident_msg) != 0)
        l->ident_err = 1;
    if (r == CM_CAN_RX_TICK) {
        l->diag_seen = 0;
        return 1;
    }
    return 0;
}

/* Reads what the image sent within timeout_ms. 1 when a line completed the
 * answer to seq (Status(seq) and the PilDiag after it), 2 when it read bytes
 * without that, 0 on timeout, -1 on a closed UART (message in err). */
static int take(link_pil_t *l, uint32_t seq, int timeout_ms, int *have_cmd, cm_command_t *cmd, char *err,
                size_t err_len)
{
    struct pollfd p = {l->fd, POLLIN, 0};
    int r = poll(&p, 1, timeout_ms);
    if (r < 0 && errno == EINTR)
        return 0;
    if (r <= 0)
        return 0;
    char buf[512];
    ssize_t n = recv(l->fd, buf, sizeof buf, MSG_DONTWAIT);
    if (n < 0 && (errno == EINTR || errno == EAGAIN || errno == EWOULDBLOCK))
        return 0;
    if (n <= 0)
        return uart_closed(l, seq, "while waiting for its answer", err, err_len);
    int done = 2;
    for (ssize_t i = 0; i < n; i++) {
        char c = buf[i];
        if (c == '\a') {
            l->st.bels++;
            continue;
        }
        if (c != '\r') {
            if (l->line_len < sizeof l->line)
                l->line[l->line_len++] = c;
            else
                l->line_overflow = 1;
            continue;
        }
        cm_command_t c2;
        if (take_line(l, &c2)) {
            if (c2.seq == seq) {
                *cmd = c2;
                *have_cmd = 1;
            }
            if (l->opts.realtime)
                cs_realtime_note(&l->rt, &c2, &l->st.rt);
        }
        l->line_len = 0;
        l->line_overflow = 0;
        if (*have_cmd && l->diag_seen)
            done = 1;
    }
    if (l->ident_err) {
        return cm_fail(err, err_len, "%s", l->ident_msg);
    }
    return done;
}

static int stopped(const link_pil_t *l, uint32_t seq, char *err, size_t err_len)
{
    if (!l->opts.stop || !*l->opts.stop)
        return 0;
    cm_fail(err, err_len, "seq %u: stopped by signal %d while waiting for the PIL image", (unsigned)seq,
            (int)*l->opts.stop);
    return 1;
}

static int exchange_lockstep(void *ctx, const cm_sensor_t *s, const cm_operator_t *op, cm_command_t *cmd,
                             char *err, size_t err_len)
{
    link_pil_t *l = ctx;
    const int64_t t0 = cm_clock_us();
    int have = 0;
    cm_command_t got;
    l->cur = s;
    for (int attempt = 0; attempt <= l->opts.retries; attempt++) {
        if (attempt > 0) {
            l->st.retransmissions++;
            cs_ident_on_resend(&l->ident);
        }
        if (send_tick(l, s, op, err, err_len) != 0)
            return -1;
        const int64_t deadline = cm_clock_us() + (int64_t)l->opts.timeout_ms * 1000;
        for (;;) {
            if (stopped(l, s->seq, err, err_len))
                return -1;
            int64_t left_us = deadline - cm_clock_us();
            if (left_us < 0)
                break;
            int r = take(l, s->seq, (int)((left_us + 999) / 1000), &have, &got, err, err_len);
            if (r < 0)
                return -1;
            if (r == 1) {
                *cmd = got;
                l->st.ticks++;
                cm_rtt_record(&l->rtt, cm_clock_us() - t0);
                cs_ident_apply(&l->ident, s, op, cmd);
                return 0;
            }
        }
        if (have) {
            /* the answer came, its PilDiag did not: the command stands */
            *cmd = got;
            l->st.ticks++;
            cs_ident_apply(&l->ident, s, op, cmd);
            return 0;
        }
    }
    return cm_fail(err, err_len,
                   "no command for seq %u from the PIL image (QEMU %s) after %d sends %d ms apart",
                   (unsigned)s->seq, l->machine, l->opts.retries + 1, l->opts.timeout_ms);
}

/* Tick k goes out at t0 + k * period on the wall clock; the image steps on
 * its own SysTick with the newest tick it holds. The command applied is the
 * newest valid answer, while it is at most CS_LINK_PIL_MAX_AGE_TICKS old. */
static int exchange_realtime(void *ctx, const cm_sensor_t *s, const cm_operator_t *op, cm_command_t *cmd,
                             char *err, size_t err_len)
{
    link_pil_t *l = ctx;
    int have = 0;
    cm_command_t got;
    const int64_t due = cs_realtime_begin(&l->rt, s->seq, cm_clock_us(), &l->st.rt);
    l->cur = s;
    for (int64_t left; (left = due - cm_clock_us()) > 0;) {
        if (stopped(l, s->seq, err, err_len))
            return -1;
        if (take(l, s->seq, (int)((left + 999) / 1000), &have, &got, err, err_len) < 0)
            return -1;
    }
    for (int r = 2; r == 2;) /* what is queued: answers to earlier ticks */
        if ((r = take(l, s->seq, 0, &have, &got, err, err_len)) < 0)
            return -1;
    have = 0;
    if (send_tick(l, s, op, err, err_len) != 0)
        return -1;
    cs_realtime_sent(&l->rt);
    const int64_t answer_by = due + (int64_t)l->opts.answer_ms * 1000;
    while (!cs_realtime_answered(&l->rt)) {
        int64_t left = answer_by - cm_clock_us();
        if (stopped(l, s->seq, err, err_len))
            return -1;
        if (left <= 0)
            break;
        if (take(l, s->seq, (int)((left + 999) / 1000), &have, &got, err, err_len) < 0)
            return -1;
    }
    l->st.ticks++;
    cs_realtime_end(&l->rt, s, cmd, &l->st.rt);
    cs_ident_apply(&l->ident, s, op, cmd);
    return 0;
}

static int cmp_u32(const void *a, const void *b)
{
    uint32_t x = *(const uint32_t *)a, y = *(const uint32_t *)b;
    return x < y ? -1 : x > y;
}

/* The report: on stderr, in DIR/pil.txt and pil.json, and added to summary.txt. */
static void report(link_pil_t *l)
{
    const cs_link_pil_stats_t *st = &l->st;
    uint64_t rejected = 0;
    for (unsigned k = 0; k < CM_CAN_REJ_KINDS; k++)
        rejected += st->rejects[k];
    double ns_per_tick = 1e9 / l->cpu_hz; /* = instructions per SysTick count under -icount shift=0 */
    double mean_ticks = st->steps_timed ? (double)st->step_ticks_sum / (double)st->steps_timed : 0;
    double mean_insns = mean_ticks * ns_per_tick, max_insns = st->step_ticks_max * ns_per_tick;
    double rtt_med = 0, rtt_p99 = 0;
    if (l->rtt.n) {
        uint32_t *c = malloc(l->rtt.n * sizeof *c);
        if (c) {
            memcpy(c, l->rtt.us, l->rtt.n * sizeof *c);
            qsort(c, l->rtt.n, sizeof *c, cmp_u32);
            rtt_med = c[l->rtt.n / 2];
            rtt_p99 = c[(size_t)((double)(l->rtt.n - 1) * 0.99)];
            free(c);
        }
    }
    /* share of the period at the 16 MHz clock: 1 cycle per instruction is
     * the M0+'s floor; loads, stores and taken branches take 2 */
    double share1 = mean_insns / (l->cpu_hz * (CM_PERIOD_MS / 1000.0)) * 100.0;
    double share1_max = max_insns / (l->cpu_hz * (CM_PERIOD_MS / 1000.0)) * 100.0;
    char text[6144];
    snprintf(text, sizeof text,
             "PIL: %s on QEMU %s (-icount shift=0), %" PRIu64 " ticks %s over the UART (SLCAN), "
             "boot %.0f ms; round trip median %.0f us, p99 %.0f us. cm_step on the target (SysTick, %" PRIu64
             " steps): mean %.0f, max %.0f instructions, i.e. at %u MHz and 1 cycle per instruction "
             "%.2f %% (max %.2f %%) of the %d ms period (1.5 cycles: %.2f %%). Frames %" PRIu64
             " sent, %" PRIu64 " received, %" PRIu64 " retransmissions, %" PRIu64
             " rejected here (dlc %" PRIu64 " crc %" PRIu64 " counter %" PRIu64 " range %" PRIu64
             " stale %" PRIu64 " unknown %" PRIu64 "), %" PRIu64
             " bad lines; the image rejected: lines %" PRIu32
             ", dlc %u crc %u counter %u range %u stale %u unknown %u; watchdog episodes %" PRIu32
             ", watchdog commands %" PRIu64 ".\n",
             l->image, l->machine, st->ticks, l->opts.realtime ? "in real time" : "in lockstep", st->boot_ms,
             rtt_med, rtt_p99, st->steps_timed, mean_insns, max_insns, l->cpu_hz / 1000000u, share1,
             share1_max, CM_PERIOD_MS, share1 * 1.5, st->frames_sent, st->frames_received,
             st->retransmissions, rejected, st->rejects[0], st->rejects[1], st->rejects[2], st->rejects[3],
             st->rejects[4], st->rejects[5], st->bad_lines, st->peer_line_rejects, st->peer_rejects[0],
             st->peer_rejects[1], st->peer_rejects[2], st->peer_rejects[3], st->peer_rejects[4],
             st->peer_rejects[5], st->peer_watchdog_episodes, st->watchdog_cmds);
    if (l->opts.realtime) {
        size_t u = strlen(text);
        snprintf(
            text + u, sizeof text - u,
            "PIL real time (the image on its own SysTick): %" PRIu64
            " ticks of %d ms: answers on time %" PRIu64 ", late %" PRIu64 ", missing %" PRIu64
            ", future-seq %" PRIu64 "; overruns %" PRIu64
            " (worst %.1f ms); ticks on the safe command after %d periods without a newer answer %" PRIu64
            ".\n",
            st->ticks, CM_PERIOD_MS, st->rt.on_time, st->rt.late, st->rt.missing, st->rt.future,
            st->rt.overruns, st->rt.max_overrun_ms, CS_LINK_PIL_MAX_AGE_TICKS, st->rt.expired);
    }
    fprintf(stderr, "cablesim: %s", text);
    if (!l->report_dir[0])
        return;
    char path[4200];
    snprintf(path, sizeof path, "%s/pil.txt", l->report_dir);
    FILE *f = fopen(path, "w");
    if (!f || fputs(text, f) < 0 || fclose(f) != 0)
        fprintf(stderr, "cablesim: %s: cannot write the PIL report: %s\n", path, strerror(errno));
    snprintf(path, sizeof path, "%s/summary.txt", l->report_dir);
    if ((f = fopen(path, "a")) != NULL) {
        fprintf(f, "\n%s", text);
        fclose(f);
    }
    snprintf(path, sizeof path, "%s/pil.json", l->report_dir);
    if ((f = fopen(path, "w")) != NULL) {
        fprintf(f,
                "{\"machine\": \"%s\", \"ticks\": %" PRIu64 ", \"boot_ms\": %.1f, \"rtt_median_us\": %.0f, "
                "\"rtt_p99_us\": %.0f, \"step_insns_mean\": %.1f, \"step_insns_max\": %.0f, "
                "\"step_share_of_period_pct_1cpi\": %.4f, \"steps_timed\": %" PRIu64
                ", \"retransmissions\": %" PRIu64 ", \"rejected\": %" PRIu64 ", \"bad_lines\": %" PRIu64
                ", \"image_line_rejects\": %" PRIu32 ", \"image_watchdog_episodes\": %" PRIu32
                ", \"realtime\": %s, \"on_time\": %" PRIu64 ", \"late\": %" PRIu64 ", \"missing\": %" PRIu64
                ", \"expired\": %" PRIu64 ", \"overruns\": %" PRIu64 "}\n",
                l->machine, st->ticks, st->boot_ms, rtt_med, rtt_p99, mean_insns, max_insns, share1,
                st->steps_timed, st->retransmissions, rejected, st->bad_lines, st->peer_line_rejects,
                st->peer_watchdog_episodes, l->opts.realtime ? "true" : "false", st->rt.on_time, st->rt.late,
                st->rt.missing, st->rt.expired, st->rt.overruns);
        fclose(f);
    }
}

/* Reads whatever the image still sends for a moment (a last PilDiag). */
static void drain(link_pil_t *l)
{
    if (l->fd < 0)
        return;
    char err[64];
    int have = 0;
    cm_command_t c;
    for (int i = 0; i < 5; i++)
        if (take(l, UINT32_MAX, 20, &have, &c, err, sizeof err) < 0)
            break;
}

static void close_link(void *ctx)
{
    link_pil_t *l = ctx;
    drain(l);
    report(l);
    stop_qemu(l);
    if (l->rtt_out) {
        if (cm_rtt_write(&l->rtt, l->rtt_out) != 0)
            fprintf(stderr, "cablesim: %s: cannot write the round-trip times\n", l->rtt_out);
    }
    cm_rtt_free(&l->rtt);
    free(l->rtt_out);
    free(l);
}

/* 0 if path is a 32-bit little-endian ARM ELF executable; else a message. */
static int check_elf(const char *path, char *err, size_t err_len)
{
    unsigned char h[20];
    FILE *f = fopen(path, "rb");
    if (!f) {
        return cm_fail(err, err_len, "image %s: %s (make arm-pil builds the PIL image)", path,
                       strerror(errno));
    }
    size_t n = fread(h, 1, sizeof h, f);
    fclose(f);
    if (n < sizeof h || memcmp(h, "\177ELF", 4) != 0 || h[4] != 1 || h[5] != 1 || h[16] != 2 || h[18] != 40 ||
        h[19] != 0) {
        return cm_fail(err, err_len, "image %s: not a 32-bit ARM ELF executable", path);
    }
    return 0;
}

/* The boards with a PIL port: QEMU machine, image folders under build/arm
 * (the defaults' and the tension mode's, pil_main.c), clock. */
static const struct {
    const char *machine, *config, *sea_config;
    uint32_t cpu_hz;
} boards[] = {
    {"microbit", "pil-microbit", "pil-microbit-sea", 16000000u}, /* nRF51 (Cortex-M0), the M0+ core objects */
    {"mps2-an386", "pil-an386", "pil-an386-sea", 25000000u},     /* Cortex-M4, the M4F image's core objects */
};

static void default_image(const char *config, char *out, size_t len)
{
    char exe[4096];
    ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (n > 0) {
        exe[n] = 0;
        char *slash = strrchr(exe, '/');
        if (slash) {
            *slash = 0; /* .../build/bin */
            if (snprintf(out, len, "%s/../arm/%s/cablemgr.elf", exe, config) < (int)len)
                return;
        }
    }
    snprintf(out, len, "build/arm/%s/cablemgr.elf", config);
}

static pid_t spawn_qemu(link_pil_t *l, char *err, size_t err_len)
{
    char chardev[256];
    snprintf(chardev, sizeof chardev, "socket,id=uart,path=%s", l->sock);
    const char *qemu = getenv("CABLESIM_QEMU");
    if (!qemu || !*qemu)
        qemu = "qemu-system-arm";
    char *argv[] = {(char *)qemu, "-M",           l->machine, "-nographic", "-monitor",
                    "none",       "-icount",      "shift=0",  "-chardev",   chardev,
                    "-serial",    "chardev:uart", "-kernel",  l->image,     NULL};
    int ep[2];
    if (pipe2(ep, O_CLOEXEC) != 0) {
        return cm_fail(err, err_len, "pipe: %s", strerror(errno));
    }
    pid_t pid = fork();
    if (pid < 0) {
        cm_fail(err, err_len, "fork: %s", strerror(errno));
        close(ep[0]);
        close(ep[1]);
        return -1;
    }
    if (pid == 0) {
        /* its own process group (a terminal's ^C goes to cablesim, which
         * stops QEMU), and gone with cablesim */
        setpgid(0, 0);
        prctl(PR_SET_PDEATHSIG, SIGKILL);
        int dn = open("/dev/null", O_RDWR);
        int lf = open(l->qlog, O_WRONLY | O_CREAT | O_TRUNC, 0600);
        if (dn >= 0)
            dup2(dn, 0);
        if (lf >= 0) {
            dup2(lf, 1);
            dup2(lf, 2);
        }
        execvp(qemu, argv);
        int e = errno;
        if (write(ep[1], &e, sizeof e) < 0) {
        }
        _exit(127);
    }
    close(ep[1]);
    int e = 0;
    ssize_t r = read(ep[0], &e, sizeof e);
    close(ep[0]);
    if (r == (ssize_t)sizeof e) {
        waitpid(pid, NULL, 0);
        return cm_fail(err, err_len, "cannot start %s: %s (Debian package qemu-system-arm)", qemu,
                       strerror(e));
    }
    return pid;
}

/* QEMU connects, and the image names itself; 0 or a message. */
static int boot(link_pil_t *l, char *err, size_t err_len)
{
    const int64_t t0 = cm_clock_us(), deadline = t0 + (int64_t)CS_LINK_PIL_BOOT_MS * 1000;
    char st[64], log[256];
    while (l->fd < 0) {
        struct pollfd p = {l->listen_fd, POLLIN, 0};
        if (poll(&p, 1, 20) > 0) {
            l->fd = accept4(l->listen_fd, NULL, NULL, SOCK_CLOEXEC);
            break;
        }
        const char *how = qemu_state(l, st, sizeof st);
        if (l->qemu < 0 || cm_clock_us() > deadline) {
            qemu_log_line(l, log, sizeof log);
            return cm_fail(err, err_len, "QEMU -M %s with %s did not connect its UART (QEMU %s%s%s)",
                           l->machine, l->image, how, log[0] ? ": " : "", log);
        }
    }
    if (l->fd < 0) {
        return cm_fail(err, err_len, "accept: %s", strerror(errno));
    }
    /* "N": the image's identity, sent until it answers (the UART starts
     * receiving only once the image has enabled it; bytes wait until then) */
    if (write_all(l, "N\r", 2, 0, err, err_len) != 0)
        return -1;
    char got[64];
    size_t n = 0;
    while (cm_clock_us() < deadline) {
        struct pollfd p = {l->fd, POLLIN, 0};
        if (poll(&p, 1, 20) <= 0)
            continue;
        char c;
        ssize_t r = recv(l->fd, &c, 1, 0);
        if (r <= 0) {
            qemu_log_line(l, log, sizeof log);
            return cm_fail(err, err_len,
                           "%s on QEMU -M %s closed its UART before naming itself (QEMU %s%s%s)", l->image,
                           l->machine, qemu_state(l, st, sizeof st), log[0] ? ": " : "", log);
        }
        if (c == '\r' || c == '\a') {
            got[n] = 0;
            if (!strcmp(got, CM_PIL_IDENT)) {
                l->st.boot_ms = (double)(cm_clock_us() - t0) / 1000.0;
                return 0;
            }
            n = 0;
            continue;
        }
        if (n < sizeof got - 1)
            got[n++] = c;
    }
    snprintf(
        err, err_len,
        "%s on QEMU -M %s did not answer as the cablemgr PIL image (SLCAN \"N\" -> \"%s\") within %d ms: "
        "not a PIL image for this machine? (the shipped images have no UART; make arm-pil builds "
        "build/arm/pil-microbit/ and pil-an386/cablemgr.elf)",
        l->image, l->machine, CM_PIL_IDENT, CS_LINK_PIL_BOOT_MS);
    return -1;
}

cs_link_t *cs_link_pil_open(const cs_link_pil_opts_t *opts, char *err, size_t err_len)
{
    const char *field = NULL;
    cm_params_t dflt, sea;
    memset(&dflt, 0, sizeof dflt);
    cm_params_default(&dflt);
    sea = dflt;
    cm_pil_sea_params(&sea);
    /* Two images per board: the defaults, and seastate4_ahc.ini's
     * (cmpil/cm_pil_sea.h: the tension mode on, the fast winch's limits);
     * the image's NodeParams digest is checked against the scenario's all
     * the same. */
    int tension_mode = 0;
    if (opts->params && cs_link_pil_params_equal(opts->params, &dflt, &field) != 0) {
        const char *sea_field = NULL;
        if (cs_link_pil_params_equal(opts->params, &sea, &sea_field) != 0) {
            cm_fail(err, err_len,
                    "the PIL images hold the firmware's default controller parameters (one "
                    "seastate4_ahc.ini's, with tension_mode = 1), and this scenario's differ (%s): run it in "
                    "process, over LCM or CAN, or build an image with them",
                    opts->params->tension_mode ? sea_field : field);
            return NULL;
        }
        tension_mode = 1;
    }
    const char *machine = opts->machine ? opts->machine : "microbit";
    unsigned b = 0;
    while (b < sizeof boards / sizeof boards[0] && strcmp(boards[b].machine, machine) != 0)
        b++;
    if (b == sizeof boards / sizeof boards[0]) {
        snprintf(
            err, err_len,
            "--machine %s: the PIL port exists for microbit (nRF51 UART) and mps2-an386 (CMSDK UART) only",
            machine);
        return NULL;
    }
    link_pil_t *l = calloc(1, sizeof *l);
    if (!l) {
        cm_fail(err, err_len, "out of memory");
        return NULL;
    }
    l->fd = l->listen_fd = -1;
    l->qemu = -1;
    cs_ident_init(&l->ident, opts->params, opts->params_source);
    l->ident.by_resends = !opts->realtime; /* real time sends each tick once */
    cs_realtime_init(&l->rt, CS_LINK_PIL_MAX_AGE_TICKS);
    l->opts = *opts;
    l->opts.timeout_ms = opts->timeout_ms > 0 ? opts->timeout_ms : CS_LINK_PIL_TIMEOUT_MS_DEFAULT;
    l->opts.retries = opts->retries >= 0 ? opts->retries : CS_LINK_PIL_RETRIES_DEFAULT;
    l->opts.answer_ms = opts->answer_ms > 0 && opts->answer_ms < CM_PERIOD_MS ? opts->answer_ms
                                                                              : CS_LINK_PIL_ANSWER_MS_DEFAULT;
    snprintf(l->machine, sizeof l->machine, "%s", machine);
    l->cpu_hz = boards[b].cpu_hz;
    if (opts->image)
        snprintf(l->image, sizeof l->image, "%s", opts->image);
    else
        default_image(tension_mode ? boards[b].sea_config : boards[b].config, l->image, sizeof l->image);
    if (opts->report_dir)
        snprintf(l->report_dir, sizeof l->report_dir, "%s", opts->report_dir);
    if (opts->rtt_out && (l->rtt_out = strdup(opts->rtt_out)) == NULL) {
        free(l);
        cm_fail(err, err_len, "out of memory");
        return NULL;
    }
    if (check_elf(l->image, err, err_len) != 0)
        goto fail;
    const char *tmp = getenv("TMPDIR");
    snprintf(l->dir, sizeof l->dir, "%s/cablesim-pil-XXXXXX", tmp && strlen(tmp) < 32 ? tmp : "/tmp");
    if (!mkdtemp(l->dir)) {
        cm_fail(err, err_len, "mkdtemp %s: %s", l->dir, strerror(errno));
        l->dir[0] = 0;
        goto fail;
    }
    snprintf(l->sock, sizeof l->sock, "%s/uart.sock", l->dir);
    snprintf(l->qlog, sizeof l->qlog, "%s/qemu.log", l->dir);
    struct sockaddr_un a;
    memset(&a, 0, sizeof a);
    a.sun_family = AF_UNIX;
    if (snprintf(a.sun_path, sizeof a.sun_path, "%s", l->sock) >= (int)sizeof a.sun_path) {
        cm_fail(err, err_len, "socket path too long: %s (set TMPDIR to a shorter folder)", l->sock);
        goto fail;
    }
    l->listen_fd = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (l->listen_fd < 0 || bind(l->listen_fd, (struct sockaddr *)&a, sizeof a) != 0 ||
        listen(l->listen_fd, 1) != 0) {
        cm_fail(err, err_len, "unix socket %s: %s", l->sock, strerror(errno));
        goto fail;
    }
    l->qemu = spawn_qemu(l, err, err_len);
    if (l->qemu < 0)
        goto fail;
    if (boot(l, err, err_len) != 0)
        goto fail;
    if (l->opts.realtime && write_all(l, "!R\r", 3, 0, err, err_len) != 0)
        goto fail;
    cm_can_tx_init(&l->tx);
    cm_can_sim_rx_init(&l->rx);
    l->link.ctx = l;
    l->link.exchange = l->opts.realtime ? exchange_realtime : exchange_lockstep;
    l->link.publish_state = NULL;
    l->link.close = close_link;
    return &l->link;
fail:
    stop_qemu(l);
    free(l->rtt_out);
    free(l);
    return NULL;
}

void cs_link_pil_stats(const cs_link_t *link, cs_link_pil_stats_t *out)
{
    const link_pil_t *l = link->ctx;
    *out = l->st;
    out->restarts = l->ident.restarts;
    out->held_ticks = l->ident.held_ticks;
}
