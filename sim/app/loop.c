#include "cablesim/loop.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "cablesim/outdir.h"
#include "cablesim/quantize.h"
#include "cablesim/runlog.h"
#include "cablesim/summary.h"
#include "cablesim/system.h"

static double clock_s(clockid_t id)
{
    struct timespec ts;
    clock_gettime(id, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static double now_s(void)
{
    return clock_s(CLOCK_MONOTONIC);
}

/* Apply one [commands] line to the operator message and the held
 * ship/vehicle set points. op_seq moves only when the operator message changes. */
static void apply_event(const cs_op_event_t *ev, cm_operator_t *op, double *ship_speed_mps, double *depth_m)
{
    const unsigned op_bits =
        CS_OP_MODE | CS_OP_SCOPE_GOAL | CS_OP_TENSION_GOAL | CS_OP_MANUAL_RATE | CS_OP_FAULT_RESET;
    if (ev->have & CS_OP_MODE)
        op->mode_request = (uint8_t)ev->mode;
    if (ev->have & CS_OP_SCOPE_GOAL) {
        op->override_scope = (uint8_t)ev->scope_override;
        if (ev->scope_override)
            CS_QUANTIZE(ev->scope_goal_m, CM_SIG_OP_SCOPE_GOAL_MM, &op->scope_goal_mm); /* range checked at parse */
    }
    if (ev->have & CS_OP_TENSION_GOAL) {
        op->override_tension = (uint8_t)ev->tension_override;
        if (ev->tension_override)
            CS_QUANTIZE(ev->tension_goal_n, CM_SIG_OP_TENSION_GOAL_CN, &op->tension_goal_cn);
    }
    if (ev->have & CS_OP_MANUAL_RATE)
        CS_QUANTIZE(ev->manual_payout_mps, CM_SIG_MANUAL_PAYOUT_UMPS, &op->manual_payout_umps);
    if (ev->have & op_bits) {
        op->fault_reset = (uint8_t)((ev->have & CS_OP_FAULT_RESET) != 0);
        op->op_seq++;
    }
    if (ev->have & CS_OP_SHIP_SPEED)
        *ship_speed_mps = ev->ship_speed_mps;
    if (ev->have & CS_OP_VEHICLE_DEPTH)
        *depth_m = ev->vehicle_depth_m;
}

/* The steady start's progress on a terminal: one line, rewritten. */
static void start_progress(void *ctx, const char *phase, double frac)
{
    (void)ctx;
    fprintf(stderr, "\rinitial state: %-28s %3.0f %%", phase, 100.0 * frac);
    if (frac >= 1.0)
        fprintf(stderr, "\r%60s\r", "");
}

/* "line N: name=value ...": the operator command a rejection refers to. */
static void describe_event(const cs_op_event_t *ev, char *buf, size_t len)
{
    static const char *const modes[] = {"off", "auto", "manual", "estop"};
    size_t n = 0;
    int k = snprintf(buf, len, "of line %d (t = %.9g s:", ev->line, ev->t_s);
    n = k > 0 && (size_t)k < len ? (size_t)k : 0;
#define ADD(...)                                                                                             \
    do {                                                                                                     \
        int w = snprintf(buf + n, len - n, __VA_ARGS__);                                                     \
        if (w > 0 && (size_t)w < len - n)                                                                    \
            n += (size_t)w;                                                                                  \
    } while (0)
    if (ev->have & CS_OP_MODE)
        ADD(" mode=%s", ev->mode >= 0 && ev->mode < 4 ? modes[ev->mode] : "?");
    if (ev->have & CS_OP_SCOPE_GOAL) {
        if (ev->scope_override)
            ADD(" scope_goal_m=%.9g", ev->scope_goal_m);
        else
            ADD(" scope_goal_m=table");
    }
    if (ev->have & CS_OP_TENSION_GOAL) {
        if (ev->tension_override)
            ADD(" tension_goal_n=%.9g", ev->tension_goal_n);
        else
            ADD(" tension_goal_n=table");
    }
    if (ev->have & CS_OP_MANUAL_RATE)
        ADD(" manual_payout_mps=%.9g", ev->manual_payout_mps);
    if (ev->have & CS_OP_FAULT_RESET)
        ADD(" fault_reset=1");
    ADD(")");
#undef ADD
}

/* The controller holds the goals the operator gave: each override in force
 * is the commanded value (a rejected command leaves the old ones in force). */
static int on_given_goal(const cm_operator_t *op, const cm_command_t *cmd)
{
    if (op->override_scope && cmd->scope_goal_mm != op->scope_goal_mm)
        return 0;
    if (op->override_tension && cmd->tension_goal_cn != op->tension_goal_cn)
        return 0;
    return 1;
}

static int init_system(cs_system_t *sys, const cs_scenario_t *sc, char *err, size_t err_len)
{
    if (sc->initial == CS_INITIAL_STRAIGHT) {
        if (cs_system_init_straight(sys, sc->initial_scope_m, sc->ship_speed_cmd_mps, sc->initial_dir) != 0) {
            snprintf(err, err_len, "cannot set up the straight initial cable");
            return -1;
        }
        return 0;
    }
    return cs_system_init_steady(sys, sc->initial_scope_m, sc->ship_speed_cmd_mps, sc->vehicle_depth_cmd_m,
                                 sc->initial_tension_n, err, err_len);
}

/* The summary's two files, and the text on stdout. Returns the exit status:
 * rc, or CS_EXIT_NO_SUMMARY with the text on stderr when the files cannot be
 * written. */
static int write_summary(cs_summary_files_t *files, const cs_summary_t *sum, const cs_summary_meta_t *meta,
                         int rc, int quiet)
{
    enum { TEXT_LEN = 8192, JSON_LEN = 4 * CS_SUMMARY_JSON_RESERVE };
    char *text = malloc(TEXT_LEN), *json = malloc(JSON_LEN);
    char err[4600] = "";
    int written = 0;
    if (text)
        text[0] = '\0';
    if (!text || !json)
        snprintf(err, sizeof err, "%s: no memory for the summary", files->dir);
    else {
        cs_summary_format(sum, meta, text, TEXT_LEN);
        if (cs_summary_json(sum, meta, rc, json, JSON_LEN) >= JSON_LEN)
            snprintf(err, sizeof err, "%s/summary.json: the summary does not fit its buffer", files->dir);
        else
            written = cs_summary_files_commit(files, text, json, err, sizeof err) == 0;
    }
    if (!written) {
        cs_summary_files_discard(files);
        fprintf(stderr, "cablesim: %s\ncablesim: the summary could not be written; it was:\n%s\n", err,
                text ? text : "(none)");
        rc = CS_EXIT_NO_SUMMARY;
    } else if (!quiet) {
        printf("%s\n", text);
        fflush(stdout);
    }
    free(text);
    free(json);
    return rc;
}

int cs_run_loop(const cs_loop_args_t *a)
{
    const cs_scenario_t *sc = a->scenario;
    char err[4600] = "";
    int failed = 0;
    const double t_init_wall = now_s();
    /* the folder first: nothing else is worth doing if the run cannot be kept */
    cs_summary_files_t files;
    if (cs_outdir_prepare(a->out_dir, a->force, err, sizeof err) != 0 ||
        cs_summary_files_open(&files, a->out_dir, err, sizeof err) != 0) {
        fprintf(stderr, "cablesim: %s\n", err);
        return 1;
    }
    cs_runlog_t log;
    if (cs_runlog_open(&log, a->out_dir, err, sizeof err) != 0) {
        fprintf(stderr, "cablesim: %s\n", err);
        cs_summary_files_discard(&files);
        return 1;
    }
    cs_summary_t sum;
    cs_summary_init(&sum, sc->transient_s);
    char why[512] = "";
    cs_system_t *sys = cs_system_new(&sc->model, why, sizeof why);
    int init_stopped = 1; /* no ticks */
    if (!sys) {
        snprintf(err, sizeof err, "%s: %s", a->scenario_path, why);
        failed = 1;
    } else {
        cs_system_set_cancel(sys, a->stop_signal);
        if (!a->quiet && isatty(STDERR_FILENO))
            cs_system_set_progress(sys, start_progress, NULL);
        /* stopped while finding the initial state: a clean stop with no ticks */
        init_stopped = init_system(sys, sc, why, sizeof why) != 0;
        if (init_stopped && !*a->stop_signal) {
            snprintf(err, sizeof err, "%s: initial condition: %s", a->scenario_path, why);
            failed = 1;
        }
    }

    const long n_ticks = lround(sc->duration_s / CS_TICK_S);
    const long steps_per_tick = lround(CS_TICK_S / sc->model.dt_s);
    const long snap_every = lround(sc->snapshot_interval_s / CS_TICK_S);
    const int progress = !a->quiet && isatty(STDERR_FILENO);
    cm_operator_t op;
    memset(&op, 0, sizeof op);
    char last_command[320] = "";
    double ship_speed_mps = sc->ship_speed_cmd_mps, depth_m = sc->vehicle_depth_cmd_m;
    int next_event = 0;
    const double t0_wall = now_s(), t0_cpu = clock_s(CLOCK_PROCESS_CPUTIME_ID);
    double last_progress = t0_wall;

    for (long k = 0; !init_stopped && k <= n_ticks; k++) {
        const double t_s = k * CS_TICK_S;
        while (next_event < sc->n_events && sc->events[next_event].t_s <= t_s + 1e-9) {
            const cs_op_event_t *ev = &sc->events[next_event++];
            apply_event(ev, &op, &ship_speed_mps, &depth_m);
            if (ev->have & ~(unsigned)(CS_OP_SHIP_SPEED | CS_OP_VEHICLE_DEPTH))
                describe_event(ev, last_command, sizeof last_command);
        }
        cs_system_obs_t obs;
        cs_system_observe(sys, &obs);
        cm_sensor_t sensor;
        cm_command_t cmd;
        if (cs_quantize_sensor(&obs, (uint32_t)k, &sensor, err, sizeof err) != 0) {
            failed = 1;
            break;
        }
        if (a->link->exchange(a->link->ctx, &sensor, &op, &cmd, err, sizeof err) != 0) {
            /* a link gives up its wait when a stop is requested: that is the
             * stop, not a failure; tick k is then not logged */
            failed = !*a->stop_signal;
            break;
        }
        if (cmd.seq != sensor.seq) {
            /* lockstep: a reply to another tick must never be applied */
            snprintf(err, sizeof err, "the link answered seq %lu with a command of seq %lu",
                     (unsigned long)sensor.seq, (unsigned long)cmd.seq);
            failed = 1;
            break;
        }
        cs_command_si_t si;
        cs_command_to_si(&cmd, &si);
        const cs_system_cmd_t scmd = {ship_speed_mps, si.payout_rate_cmd_mps, si.vehicle_speed_cmd_mps,
                                      depth_m};
        cs_system_set_cmd(sys, &scmd);

        const cs_row_t row = {obs.t_s,
                              obs.scope_m,
                              si.scope_goal_m,
                              obs.tension_n,
                              si.tension_goal_n,
                              obs.payout_rate_mps,
                              si.payout_rate_cmd_mps,
                              obs.ship_pos_m[0],
                              obs.ship_speed_mps,
                              obs.uuv_pos_m[0],
                              obs.uuv_pos_m[1],
                              obs.uuv_pos_m[2],
                              obs.uuv_vel_mps[0],
                              si.vehicle_speed_cmd_mps,
                              obs.constraint_error_m,
                              obs.lambda_iterations,
                              cmd.mode,
                              cmd.status};
        /* the summary counts exactly the ticks whose rows are in the CSV */
        const int row_written = cs_runlog_row(&log, &row) == 0;
        const int written = row_written && (k % snap_every != 0 ||
                                            cs_runlog_shape(&log, obs.t_s, obs.n_nodes, obs.node_pos_m) == 0);
        if (row_written) {
            cs_summary_add(&sum, obs.t_s, obs.scope_m, si.scope_goal_m, obs.tension_n, si.tension_goal_n,
                           obs.constraint_error_m, obs.lambda_iterations, obs.lambda_failures);
            cs_summary_add_controller(&sum, cmd.mode, cmd.status, on_given_goal(&op, &cmd),
                                      last_command[0] ? last_command : NULL);
            cs_summary_add_stiffness(&sum, sc->model.dt_s, obs.drag_rate_dt, obs.stiff_steps);
        }
        if (!written) {
            snprintf(err, sizeof err, "%s", log.err);
            failed = 1;
            break;
        }
        if (a->link->publish_state) {
            const cs_link_state_t st =
                cs_link_state_from_row(&row, obs.n_nodes, obs.node_pos_m, obs.lambda_n);
            a->link->publish_state(a->link->ctx, &st);
        }
        if (progress) {
            double w = now_s();
            if (w - last_progress >= 0.25 || k == n_ticks) {
                last_progress = w;
                fprintf(stderr, "\rt %7.1f/%.1f s  scope %8.2f m  tension %7.1f N  RTF %6.1fx  ", obs.t_s,
                        sc->duration_s, obs.scope_m, obs.tension_n,
                        w > t0_wall ? obs.t_s / (w - t0_wall) : 0.0);
            }
        }
        if (*a->stop_signal || k == n_ticks)
            break;
        for (long i = 0; i < steps_per_tick; i++)
            if (cs_system_step(sys, err, sizeof err) != 0) {
                failed = 1;
                break;
            }
        if (failed) {
            /* the failed step's counts (a failed lambda solve, stiff steps)
             * belong in the summary, its state does not */
            cs_system_observe(sys, &obs);
            cs_summary_count(&sum, obs.lambda_failures, obs.stiff_steps);
            break;
        }
    }
    if (progress)
        fputc('\n', stderr);
    const double wall_s = now_s() - t0_wall, cpu_s = clock_s(CLOCK_PROCESS_CPUTIME_ID) - t0_cpu;
    if (cs_runlog_close(&log) != 0 && !failed) {
        snprintf(err, sizeof err, "%s", log.err);
        failed = 1;
    }
    if (failed)
        fprintf(stderr, "cablesim: %s\n", err);
    const int sig = *a->stop_signal;
    const cs_summary_meta_t meta = {.scenario = a->scenario_path,
                                    .duration_s = sc->duration_s,
                                    .wall_s = wall_s,
                                    .cpu_s = cpu_s,
                                    .init_wall_s = t0_wall - t_init_wall,
                                    .interrupted_by = failed ? 0 : sig,
                                    .error = failed ? err : NULL,
                                    .commands_unused = failed || sig ? 0 : sc->n_events - next_event};
    int rc = failed ? 1 : sig ? 128 + sig : 0;
    const cs_verdict_t verdict = cs_summary_verdict(&sum, &meta);
    if (rc == 0 && a->expect && strcmp(a->expect, cs_verdict_name(verdict)) != 0) {
        fprintf(stderr, "cablesim: expected the verdict %s, the run ended %s\n", a->expect,
                cs_verdict_name(verdict));
        rc = CS_EXIT_UNEXPECTED;
    }
    rc = write_summary(&files, &sum, &meta, rc, a->quiet);
    cs_system_free(sys);
    return rc;
}
