/* Both ends of the CAN lockstep loop around a small integer test law, to
 * exercise the real SocketCAN links (sim/src/link/link_can.c,
 * firmware/port/host/node_can.c) without the simulator's physics:
 *   can_loop_peer ctrl --can-if IF [--idle-exit-ms MS] [--start-wait-ms MS]
 *   can_loop_peer sim --can-if IF --ticks N [--bench] [--timeout-ms MS --retries R]
 *   can_loop_peer inproc --ticks N
 * sim and inproc print one CSV line per tick; over CAN they must be
 * byte-identical to in process. The closed loop (scope integrates the payout
 * command) makes any lost or misordered command change every later line. */
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cablesim/link_can.h"
#include "can_node_io.h"
#include "cmhost/cm_clock.h"
#include "cmhost/cm_rtt.h"

static void test_law(const cm_sensor_t *s, const cm_operator_t *op, cm_command_t *c)
{
    int64_t p =
        ((int64_t)s->tension_cn - op->tension_goal_cn) * 20 + ((int64_t)op->scope_goal_mm - s->scope_mm) * 3;
    if (p > CM_SIG_MAX(CM_SIG_PAYOUT_RATE_CMD_UMPS)) {
        p = CM_SIG_MAX(CM_SIG_PAYOUT_RATE_CMD_UMPS);
    }
    if (p < CM_SIG_MIN(CM_SIG_PAYOUT_RATE_CMD_UMPS)) {
        p = CM_SIG_MIN(CM_SIG_PAYOUT_RATE_CMD_UMPS);
    }
    memset(c, 0, sizeof *c);
    c->seq = s->seq;
    c->payout_rate_cmd_umps = (int32_t)p;
    c->vehicle_speed_cmd_umps = s->ship_speed_mmps * 1000 + s->lateral_offset_dm;
    c->mode = op->mode_request;
    c->status = (uint16_t)(s->tension_valid ? 0 : 1);
    c->scope_goal_mm = op->scope_goal_mm;
    c->tension_goal_cn = op->tension_goal_cn;
}

/* The plant of the loop: tick k's sensors from the command of tick k-1. */
static void plant(uint32_t k, const cm_command_t *prev, cm_sensor_t *s, cm_operator_t *op)
{
    int32_t scope = k == 0 ? 487680 : s->scope_mm + prev->payout_rate_cmd_umps / 10000;
    memset(op, 0, sizeof *op);
    op->op_seq = 1 + k / 50;
    op->mode_request = CM_MODE_AUTO;
    op->scope_goal_mm = k < 100 ? 670560 : 304800;
    op->tension_goal_cn = 31138;
    s->seq = k;
    s->scope_mm = scope < 0 ? 0 : scope > CM_SIG_MAX(CM_SIG_SCOPE_MM) ? CM_SIG_MAX(CM_SIG_SCOPE_MM) : scope;
    s->tension_cn = 31138 + (int32_t)((k * 7919u) % 2001u) - 1000 + (s->scope_mm - 487680) / 100;
    if (s->tension_cn < 0) {
        s->tension_cn = 0;
    }
    s->tension_valid = (k % 37) != 5;
    s->tension_fresh = 1;
    s->ship_speed_mmps = 2057;
    s->vehicle_depth_cm = 15240;
    s->lateral_offset_dm = (int32_t)(k % 11) - 5;
}

static void print_line(const cm_sensor_t *s, const cm_command_t *c)
{
    printf("%" PRIu32 ",%" PRId32 ",%" PRId32 ",%" PRId32 ",%" PRId32 ",%u,%u,%" PRId32 ",%" PRId32 "\n",
           c->seq, s->scope_mm, s->tension_cn, c->payout_rate_cmd_umps, c->vehicle_speed_cmd_umps, c->mode,
           c->status, c->scope_goal_mm, c->tension_goal_cn);
}

static int cmp_u32(const void *a, const void *b)
{
    uint32_t x = *(const uint32_t *)a, y = *(const uint32_t *)b;
    return (x > y) - (x < y);
}

static int run_ctrl(const char *ifname, int idle_exit_ms, int start_wait_ms)
{
    node_can_io_t n;
    char err[256];
    cm_command_t cached;
    int have = 0;
    unsigned steps = 0, repeats = 0;
    if (node_can_open(&n, ifname, err, sizeof err) != 0) {
        fprintf(stderr, "can_loop_peer: %s\n", err);
        return 1;
    }
    n.ident.instance_id = 1; /* a scripted controller: one fixed instance, digest 0 */
    fprintf(stderr, "can_loop_peer ctrl: ready on %s\n", ifname);
    fflush(stderr);
    for (;;) {
        cm_sensor_t s;
        cm_operator_t op;
        int r = node_can_recv(&n, have ? idle_exit_ms : start_wait_ms, &s, &op, err, sizeof err);
        if (r < 0) {
            fprintf(stderr, "can_loop_peer: %s\n", err);
            return 1;
        }
        if (r == 0) {
            break;
        }
        if (have && cached.seq == s.seq) {
            repeats++; /* a retransmission: answer again, do not step */
        } else {
            test_law(&s, &op, &cached);
            have = 1;
            steps++;
        }
        if (node_can_send(&n, &cached, 0, err, sizeof err) != 0) {
            fprintf(stderr, "can_loop_peer: %s\n", err);
            return 1;
        }
    }
    fprintf(stderr,
            "can_loop_peer ctrl: steps=%u repeats=%u rejects dlc=%u crc=%u counter=%u range=%u stale=%u "
            "unknown=%u\n",
            steps, repeats, (unsigned)n.rx.rejects[0], (unsigned)n.rx.rejects[1], (unsigned)n.rx.rejects[2],
            (unsigned)n.rx.rejects[3], (unsigned)n.rx.rejects[4], (unsigned)n.rx.rejects[5]);
    node_can_close(&n);
    return 0;
}

static int run_sim(const char *ifname, uint32_t ticks, int bench, const cs_link_can_opts_t *opts)
{
    cs_link_t *link = NULL;
    char err[256];
    cm_sensor_t s;
    cm_operator_t op;
    cm_command_t c = {0};
    cm_rtt_log_t rtt = {0};
    if (ifname && (link = cs_link_can_open(ifname, opts, err, sizeof err)) == NULL) {
        fprintf(stderr, "can_loop_peer: %s\n", err);
        return 1;
    }
    memset(&s, 0, sizeof s);
    for (uint32_t k = 0; k < ticks; k++) {
        cm_command_t prev = c;
        plant(k, &prev, &s, &op);
        if (ifname) {
            const int64_t t0_us = cm_clock_us();
            if (link->exchange(link->ctx, &s, &op, &c, err, sizeof err) != 0) {
                fprintf(stderr, "can_loop_peer: %s\n", err);
                fflush(stdout);
                return 1;
            }
            if (bench) {
                cm_rtt_record(&rtt, cm_clock_us() - t0_us);
            }
        } else {
            test_law(&s, &op, &c);
        }
        if (!bench) {
            print_line(&s, &c);
        }
    }
    if (ifname) {
        cs_link_can_stats_t st;
        cs_link_can_stats(link, &st);
        fprintf(stderr,
                "can_loop_peer sim: sent=%" PRIu64 " received=%" PRIu64 " retransmissions=%" PRIu64
                " error_frames=%" PRIu64 "\n",
                st.frames_sent, st.frames_received, st.retransmissions, st.error_frames);
        link->close(link->ctx);
    }
    if (rtt.n) {
        const size_t n = rtt.n;
        qsort(rtt.us, n, sizeof *rtt.us, cmp_u32);
        printf("ticks=%zu median_us=%.1f p99_us=%.1f max_us=%.1f\n", n, (double)rtt.us[n / 2],
               (double)rtt.us[(size_t)((n - 1) * 0.99)], (double)rtt.us[n - 1]);
    }
    cm_rtt_free(&rtt);
    return 0;
}

int main(int argc, char **argv)
{
    const char *ifname = NULL;
    uint32_t ticks = 200;
    int bench = 0, idle_exit_ms = 3000, start_wait_ms = -1;
    cs_link_can_opts_t opts = {CS_LINK_CAN_TIMEOUT_MS_DEFAULT,
                               CS_LINK_CAN_RETRIES_DEFAULT,
                               0,
                               CS_LINK_CAN_ANSWER_MS_DEFAULT,
                               NULL,
                               NULL,
                               NULL, /* no parameters: digest 0, not checked */
                               NULL};
    if (argc < 2) {
        fprintf(stderr, "usage: can_loop_peer ctrl|sim|inproc [--can-if IF] [--ticks N] [--bench]\n");
        return 2;
    }
    for (int i = 2; i < argc; i++) {
        if (!strcmp(argv[i], "--can-if") && i + 1 < argc) {
            ifname = argv[++i];
        } else if (!strcmp(argv[i], "--ticks") && i + 1 < argc) {
            ticks = (uint32_t)strtoul(argv[++i], NULL, 10);
        } else if (!strcmp(argv[i], "--idle-exit-ms") && i + 1 < argc) {
            idle_exit_ms = atoi(argv[++i]);
        } else if (!strcmp(argv[i], "--start-wait-ms") && i + 1 < argc) {
            start_wait_ms = atoi(argv[++i]);
        } else if (!strcmp(argv[i], "--timeout-ms") && i + 1 < argc) {
            opts.timeout_ms = atoi(argv[++i]);
        } else if (!strcmp(argv[i], "--retries") && i + 1 < argc) {
            opts.retries = atoi(argv[++i]);
        } else if (!strcmp(argv[i], "--bench")) {
            bench = 1;
        } else {
            fprintf(stderr, "can_loop_peer: unknown argument %s\n", argv[i]);
            return 2;
        }
    }
    if (!strcmp(argv[1], "ctrl")) {
        return ifname ? run_ctrl(ifname, idle_exit_ms, start_wait_ms < 0 ? idle_exit_ms : start_wait_ms) : 2;
    }
    if (!strcmp(argv[1], "sim")) {
        return ifname ? run_sim(ifname, ticks, bench, &opts) : 2;
    }
    if (!strcmp(argv[1], "inproc")) {
        return run_sim(NULL, ticks, 0, &opts);
    }
    fprintf(stderr, "can_loop_peer: unknown mode %s\n", argv[1]);
    return 2;
}
