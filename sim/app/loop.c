#include "loop.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "outcome.h"
#include "outdir.h"
#include "cablesim/quantize.h"
#include "runlog.h"
#include "summary.h"
#include "cablesim/system.h"
#include "cmhost/cm_clock.h"
#include "link_state.h"

#define DEG_PER_RAD (180.0 / 3.14159265358979323846)

/* Apply one [commands] line to the operator message and the held
 * ship/vehicle set points. op_seq moves only when the operator message changes. */
static void apply_event(const cs_op_event_t *ev, cm_operator_t *op, cs_system_cmd_t *plant)
{
    const double deg = 3.14159265358979323846 / 180.0;
    if (ev->have & CS_OP_MODE)
        op->mode_request = (uint8_t)ev->mode;
    if (ev->have & CS_OP_SCOPE_GOAL) {
        op->override_scope = (uint8_t)ev->scope_override;
        if (ev->scope_override)
            CS_QUANTIZE(ev->scope_goal_m, CM_SIG_OP_SCOPE_GOAL_MM,
                        &op->scope_goal_mm); /* range checked at parse */
    }
    if (ev->have & CS_OP_TENSION_GOAL) {
        op->override_tension = (uint8_t)ev->tension_override;
        if (ev->tension_override)
            CS_QUANTIZE(ev->tension_goal_n, CM_SIG_OP_TENSION_GOAL_CN, &op->tension_goal_cn);
    }
    if (ev->have & CS_OP_MANUAL_RATE)
        CS_QUANTIZE(ev->manual_payout_mps, CM_SIG_MANUAL_PAYOUT_UMPS, &op->manual_payout_umps);
    if (ev->have & CS_OP_TO_CONTROLLER) {
        op->fault_reset = (uint8_t)((ev->have & CS_OP_FAULT_RESET) != 0);
        op->op_seq++;
    }
    if (ev->have & CS_OP_SHIP_SPEED)
        plant->ship_speed_cmd_mps = ev->ship_speed_mps;
    if (ev->have & CS_OP_VEHICLE_DEPTH)
        plant->vehicle_depth_cmd_m = ev->vehicle_depth_m;
    if (ev->have & CS_OP_SHIP_HEADING)
        plant->ship_heading_cmd_rad = ev->ship_heading_deg * deg;
    if (ev->have & CS_OP_SHIP_TURN_RATE)
        plant->ship_turn_rate_max_rps = ev->ship_turn_rate_dps * deg;
    if (ev->have & CS_OP_VEHICLE_OFFSET)
        plant->vehicle_offset_cmd_m = ev->vehicle_offset_m;
}

/* The steady start's progress on a terminal: one line, rewritten. */
static void start_progress(void *ctx, const char *phase, double frac)
{
    (void)ctx;
    fprintf(stderr, "\rinitial state: %-28s %3.0f %%", phase, 100.0 * frac);
    if (frac >= 1.0)
        fprintf(stderr, "\r%60s\r", "");
}

/* "of line N (t = T s: name=value ...)": the operator command a rejection
 * refers to. */
static void describe_event(const cs_op_event_t *ev, char *buf, size_t len)
{
    int k = snprintf(buf, len, "of line %d (t = %.9g s:", ev->line, ev->t_s);
    size_t n = k > 0 && (size_t)k < len ? (size_t)k : 0;
    n += cs_op_event_format(ev, CS_OP_TO_CONTROLLER, buf + n, len - n);
    snprintf(buf + n, len - n, ")");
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
static int write_summary(cs_summary_files_t *files, const cs_outcome_t *outcome, int rc, int quiet)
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
        cs_outcome_text(outcome, text, TEXT_LEN);
        if (cs_outcome_json(outcome, rc, json, JSON_LEN) >= JSON_LEN)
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

/* How far run_open got: what run_close must undo. */
enum { OPENED_NOTHING = 0, OPENED_FILES, OPENED_LOG };

/* One run's state between ticks. */
typedef struct {
    const cs_loop_args_t *a;
    const cs_scenario_t *sc;
    cs_system_t *sys;
    cs_runlog_t log;
    cs_summary_t sum;
    cm_operator_t op;       /* the operator message, as the [commands] lines left it */
    cs_system_cmd_t plant;  /* the set points held while the system steps */
    int sheave_failed;      /* [commands] sheave_sensor=fail: its samples flagged invalid */
    int next_event;         /* the first [commands] line not yet given */
    char last_command[320]; /* the last one given to the controller, described */
    long n_ticks, steps_per_tick, snap_every;
    int progress; /* a progress line on the terminal */
    double t0_wall, last_progress;
    double t_init_wall, t0_cpu; /* when the run started (before the initial state), CPU at the first tick */
    cs_summary_files_t files;   /* summary.txt.tmp and summary.json.tmp, reserved */
    int opened;                 /* OPENED_* */
    int failed;                 /* stopped by an error (r->err) */
    char err[4600];
} run_t;

/* One tick's exchange with the controller. */
typedef struct {
    long k;
    cs_system_obs_t obs;
    cm_sensor_t sensor;
    cm_command_t cmd;
    cs_command_si_t si;
} tick_t;

/* How a phase ended. */
typedef enum { PHASE_OK, PHASE_STOP, PHASE_FAIL } phase_t;

/* schedule: the [commands] lines due at t_s, in order. */
static void phase_schedule(run_t *r, double t_s)
{
    const cs_scenario_t *sc = r->sc;
    while (r->next_event < sc->n_events && sc->events[r->next_event].t_s <= t_s + 1e-9) {
        const cs_op_event_t *ev = &sc->events[r->next_event++];
        apply_event(ev, &r->op, &r->plant);
        if (ev->have & CS_OP_SHEAVE_SENSOR)
            r->sheave_failed = ev->sheave_sensor;
        if (ev->have & CS_OP_TO_CONTROLLER)
            describe_event(ev, r->last_command, sizeof r->last_command);
    }
}

/* A sound run keeps the tip on the vehicle to within millimetres (the
 * stabilized constraint: 1.2 mm at most in the scenarios' snap loads); beyond
 * [run] diverged_constraint_m (1 m) the step has lost the dynamics (snap loads
 * in a seaway at 0.1 s, say), and every number after it would be garbage
 * reported as physics. 1 (reason in r->err) when the stepped-to state obs is
 * past that. */
static int diverged(run_t *r, const cs_system_obs_t *obs)
{
    if (obs->constraint_error_m <= r->sc->diverged_constraint_m)
        return 0;
    const cs_system_model_t *m = &r->sc->model;
    snprintf(
        r->err, sizeof r->err,
        "the integration diverged at t = %.1f s: the tip constraint error reached %.3g m (a sound run "
        "stays within millimetres); the step (%s, dt = %g s) is too large for this run's dynamics: try a "
        "smaller [run] dt_s / --dt (dividing %g s, e.g. 0.01 or 0.005)",
        obs->t_s, obs->constraint_error_m, cs_integrator_name(m->integrator), m->dt_s, CS_TICK_S);
    return 1;
}

/* exchange: the system observed and quantized into the sensor sample, the
 * sample and the operator message out over the link, the command in, and the
 * command (back in SI) held for the steps of this tick. */
static phase_t phase_exchange(run_t *r, tick_t *t)
{
    cs_system_observe(r->sys, &t->obs);
    /* the state a step reached (tick 0 is the initial state, not stepped to) */
    if (t->k > 0 && diverged(r, &t->obs))
        return PHASE_FAIL;
    if (cs_quantize_sensor(&t->obs, (uint32_t)t->k, &t->sensor, r->err, sizeof r->err) != 0)
        return PHASE_FAIL;
    if (r->sheave_failed)
        t->sensor.sheave_tension_valid = 0; /* a failed load cell, as its interface reports one */
    const cs_link_t *link = r->a->link;
    if (link->exchange(link->ctx, &t->sensor, &r->op, &t->cmd, r->err, sizeof r->err) != 0)
        /* a link gives up its wait when a stop is requested: that is the
         * stop, not a failure; the tick is then not logged */
        return *r->a->stop_signal ? PHASE_STOP : PHASE_FAIL;
    if (t->cmd.seq != t->sensor.seq) {
        /* lockstep: a reply to another tick must never be applied */
        snprintf(r->err, sizeof r->err, "the link answered seq %lu with a command of seq %lu",
                 (unsigned long)t->sensor.seq, (unsigned long)t->cmd.seq);
        return PHASE_FAIL;
    }
    cs_command_to_si(&t->cmd, &t->si);
    r->plant.payout_rate_cmd_mps = t->si.payout_rate_cmd_mps;
    r->plant.vehicle_speed_cmd_mps = t->si.vehicle_speed_cmd_mps;
    r->plant.sheave_tension_cmd_n = t->si.sheave_tension_cmd_n;
    r->plant.drive_tension_mode = t->si.drive_tension_mode;
    cs_system_set_cmd(r->sys, &r->plant);
    return PHASE_OK;
}

/* The cable's angle below the horizontal as it leaves the tow point (node
 * 0): its first rod's. */
static double departure_deg(const cs_system_obs_t *obs)
{
    if (obs->n_nodes < 2)
        return NAN;
    const double *p = obs->node_pos_m;
    return atan2(p[2] - p[5], hypot(p[3] - p[0], p[4] - p[1])) * DEG_PER_RAD;
}

/* log: the tick's row (and every snap_every ticks the cable's shape), the
 * summary's statistics of exactly the ticks whose rows are in the CSV, the
 * state published for a viewer, the progress line. */
static phase_t phase_log(run_t *r, const tick_t *t)
{
    const cs_system_obs_t *obs = &t->obs;
    const cs_command_si_t *si = &t->si;
    const cs_row_t row = {
        obs->t_s,
        obs->scope_m,
        si->scope_goal_m,
        obs->tension_n,
        si->tension_goal_n,
        obs->payout_rate_mps,
        si->payout_rate_cmd_mps,
        obs->ship_pos_m[0],
        obs->ship_speed_mps,
        obs->uuv_pos_m[0],
        obs->uuv_pos_m[1],
        obs->uuv_pos_m[2],
        obs->uuv_vel_mps[0],
        si->vehicle_speed_cmd_mps,
        obs->constraint_error_m,
        obs->lambda_iterations,
        t->cmd.mode,
        t->cmd.status,
        .ship_y_m = obs->ship_pos_m[1],
        .ship_heading_deg = obs->ship_heading_rad * DEG_PER_RAD,
        .uuv_heading_deg = obs->uuv_heading_rad * DEG_PER_RAD,
        .cross_track_m = obs->cross_track_m,
        .tow_x_m = obs->tow_pos_m[0],
        .tow_y_m = obs->tow_pos_m[1],
        .tow_z_m = obs->tow_pos_m[2],
        .wave_elevation_m = obs->wave_elevation_m,
        .tow_tension_n = obs->tow_tension_n,
        .stretched_length_m = obs->stretched_length_m,
        .sheave_tension_cmd_n = si->sheave_tension_cmd_n,
        .drive_tension_mode = si->drive_tension_mode,
        .status_ext = t->cmd.status_ext,
    };
    const int row_written = cs_runlog_row(&r->log, &row) == 0;
    const int written =
        row_written &&
        (t->k % r->snap_every != 0 || cs_runlog_shape(&r->log, obs->t_s, obs->n_nodes, obs->node_pos_m) == 0);
    if (row_written) {
        cs_summary_add(&r->sum, obs->t_s, obs->scope_m, si->scope_goal_m, obs->tension_n, si->tension_goal_n,
                       obs->constraint_error_m, obs->lambda_iterations, obs->lambda_failures);
        cs_summary_add_controller(&r->sum, t->cmd.mode, t->cmd.status, on_given_goal(&r->op, &t->cmd),
                                  r->last_command[0] ? r->last_command : NULL);
        cs_summary_add_stiffness(&r->sum, r->sc->model.dt_s, obs->drag_rate_dt, obs->stiff_axial,
                                 obs->stiff_steps);
        cs_summary_add_track(&r->sum, obs->t_s, row.cross_track_m);
        cs_summary_add_tow(&r->sum, obs->tow_tension_n);
        if (r->log.columns & CS_RUNLOG_COLS_ELASTIC)
            cs_summary_add_stretch(&r->sum, obs->stretched_length_m);
        cs_summary_add_geometry(
            &r->sum, hypot(obs->uuv_pos_m[0] - obs->tow_pos_m[0], obs->uuv_pos_m[1] - obs->tow_pos_m[1]),
            departure_deg(obs));
        cs_summary_add_plant(&r->sum, obs->uuv_thrust_n, obs->uuv_vertical_force_n, obs->uuv_sway_force_n,
                             obs->payout_rate_mps, &r->sc->model);
    }
    if (!written) {
        snprintf(r->err, sizeof r->err, "%s", r->log.err);
        return PHASE_FAIL;
    }
    const cs_link_t *link = r->a->link;
    if (link->publish_state) {
        const cs_link_state_t st = cs_link_state_from_row(&row, obs->n_nodes, obs->node_pos_m, obs->lambda_n);
        link->publish_state(link->ctx, &st);
    }
    if (r->progress) {
        double w = cm_clock_s();
        if (w - r->last_progress >= 0.25 || t->k == r->n_ticks) {
            r->last_progress = w;
            fprintf(stderr, "\rt %7.1f/%.1f s  scope %8.2f m  tension %7.1f N  RTF %6.1fx  ", obs->t_s,
                    r->sc->duration_s, obs->scope_m, obs->tension_n,
                    w > r->t0_wall ? obs->t_s / (w - r->t0_wall) : 0.0);
        }
    }
    return PHASE_OK;
}

/* step: the physics from this tick to the next, under the held command. */

static phase_t phase_step(run_t *r)
{
    for (long i = 0; i < r->steps_per_tick; i++)
        if (cs_system_step(r->sys, r->err, sizeof r->err) != 0) {
            /* the failed step's counts (a failed lambda solve, stiff steps)
             * belong in the summary, its state does not */
            cs_system_obs_t obs;
            cs_system_observe(r->sys, &obs);
            cs_summary_count(&r->sum, obs.lambda_failures, obs.stiff_steps);
            return PHASE_FAIL;
        }
    return PHASE_OK;
}

/* The system, set up in its initial state. 0 ok; 1 stopped by a signal while
 * finding the initial state (a clean stop with no ticks); -1 failed (r->err). */
static int setup_system(run_t *r)
{
    const cs_loop_args_t *a = r->a;
    char why[512] = "";
    r->sys = cs_system_new(&r->sc->model, why, sizeof why);
    if (!r->sys) {
        snprintf(r->err, sizeof r->err, "%s: %s", a->scenario_path, why);
        return -1;
    }
    cs_system_set_cancel(r->sys, a->stop_signal);
    if (!a->quiet && isatty(STDERR_FILENO))
        cs_system_set_progress(r->sys, start_progress, NULL);
    if (init_system(r->sys, r->sc, why, sizeof why) == 0)
        return 0;
    if (*a->stop_signal)
        return 1;
    /* the explicit reference blown up in the start's relaxation: name the step */
    const double dt = r->sc->model.dt_s;
    if (r->sc->model.integrator == CS_INTEGRATOR_RK4)
        snprintf(
            r->err, sizeof r->err,
            "%s: initial condition: %.300s (the explicit RK4 reference at dt = %g s on %d rods: a smaller "
            "step, dt %g s, or integrator extrapolated, stable at any step)",
            a->scenario_path, why, dt, r->sc->model.cable.n, dt / 2);
    else
        snprintf(r->err, sizeof r->err, "%s: initial condition: %s", a->scenario_path, why);
    return -1;
}

/* open: the output folder, the summary files (reserved), the CSVs, the
 * summary's rule and the system in its initial state. 0: the ticks may run;
 * 1: stopped by a signal while finding the initial state; -1: failed
 * (r->err). r->opened says how far it got, for run_close. */
static int run_open(run_t *r)
{
    const cs_loop_args_t *a = r->a;
    const cs_scenario_t *sc = r->sc;
    r->t_init_wall = cm_clock_s();
    /* the folder first: nothing else is worth doing if the run cannot be kept */
    if (cs_outdir_prepare(a->out_dir, a->force, r->err, sizeof r->err) != 0 ||
        cs_summary_files_open(&r->files, a->out_dir, r->err, sizeof r->err) != 0)
        return -1;
    r->opened = OPENED_FILES;
    cm_params_t default_params;
    cm_params_default(&default_params);
    const unsigned columns =
        (cs_cable_is_elastic(&sc->model.cable) ? CS_RUNLOG_COLS_ELASTIC : 0u) |
        ((a->params ? a->params : &default_params)->tension_mode ? CS_RUNLOG_COLS_DRIVE : 0u);
    if (cs_runlog_open(&r->log, a->out_dir, columns, r->err, sizeof r->err) != 0)
        return -1;
    r->opened = OPENED_LOG;
    cs_summary_init(&r->sum, sc->transient_s);
    cs_summary_rule_t rule;
    cs_outcome_rule(&sc->model, a->params ? a->params : &default_params, sc->duration_s, &rule);
    cs_summary_set_rule(&r->sum, &rule);
    const int setup = setup_system(r);
    r->failed = setup < 0;

    r->n_ticks = lround(sc->duration_s / CS_TICK_S);
    r->steps_per_tick = lround(CS_TICK_S / sc->model.dt_s);
    r->snap_every = lround(sc->snapshot_interval_s / CS_TICK_S);
    r->progress = !a->quiet && isatty(STDERR_FILENO);
    r->plant.ship_speed_cmd_mps = sc->ship_speed_cmd_mps;
    r->plant.vehicle_depth_cmd_m = sc->vehicle_depth_cmd_m;
    r->plant.ship_heading_cmd_rad = sc->model.ship.heading0_rad;
    r->plant.ship_turn_rate_max_rps = sc->model.ship.max_turn_rate_rps;
    r->t0_wall = cm_clock_s();
    r->last_progress = r->t0_wall;
    r->t0_cpu = cm_clock_cpu_s();
    return setup;
}

/* run ticks: schedule, exchange, log, then step to the next tick (the last
 * tick is logged and not stepped from), until the end, a stop or a failure. */
static void run_ticks(run_t *r)
{
    for (long k = 0; k <= r->n_ticks; k++) {
        tick_t t = {.k = k};
        phase_schedule(r, k * CS_TICK_S);
        phase_t ph = phase_exchange(r, &t);
        if (ph == PHASE_OK)
            ph = phase_log(r, &t);
        if (ph == PHASE_OK && !*r->a->stop_signal && k < r->n_ticks)
            ph = phase_step(r);
        else if (ph == PHASE_OK)
            ph = PHASE_STOP;
        if (ph != PHASE_OK) {
            r->failed = ph == PHASE_FAIL;
            return;
        }
    }
}

/* close, the one way out: the CSVs closed, the outcome computed once, the
 * summary files written (or, when the run never got its files, the reason on
 * stderr and those opened removed). Returns the exit status. */
static int run_close(run_t *r)
{
    const cs_loop_args_t *a = r->a;
    const cs_scenario_t *sc = r->sc;
    if (r->opened != OPENED_LOG) {
        fprintf(stderr, "cablesim: %s\n", r->err);
        if (r->opened == OPENED_FILES)
            cs_summary_files_discard(&r->files);
        return 1;
    }
    if (r->progress)
        fputc('\n', stderr);
    const double wall_s = cm_clock_s() - r->t0_wall, cpu_s = cm_clock_cpu_s() - r->t0_cpu;
    if (cs_runlog_close(&r->log) != 0 && !r->failed) {
        snprintf(r->err, sizeof r->err, "%s", r->log.err);
        r->failed = 1;
    }
    const int failed = r->failed;
    if (failed)
        fprintf(stderr, "cablesim: %s\n", r->err);
    const int sig = *a->stop_signal;
    const cs_summary_meta_t meta = {.scenario = a->scenario_path,
                                    .duration_s = sc->duration_s,
                                    .wall_s = wall_s,
                                    .cpu_s = cpu_s,
                                    .init_wall_s = r->t0_wall - r->t_init_wall,
                                    .interrupted_by = failed ? 0 : sig,
                                    .error = failed ? r->err : NULL,
                                    .commands_unused = failed || sig ? 0 : sc->n_events - r->next_event};
    int rc = failed ? 1 : sig ? 128 + sig : 0;
    /* the outcome once: the --expect check and both summary files read it */
    cs_outcome_t outcome;
    cs_outcome_compute(&r->sum, &meta, &outcome);
    if (rc == 0 && a->expect && strcmp(a->expect, cs_verdict_name(outcome.verdict)) != 0) {
        fprintf(stderr, "cablesim: expected the verdict %s, the run ended %s\n", a->expect,
                cs_verdict_name(outcome.verdict));
        rc = CS_EXIT_UNEXPECTED;
    }
    return write_summary(&r->files, &outcome, rc, a->quiet);
}

/* open -> run ticks -> close, with one cleanup path. */
int cs_run_loop(const cs_loop_args_t *a)
{
    run_t *r = calloc(1, sizeof *r);
    if (!r) {
        fprintf(stderr, "cablesim: no memory for the run\n");
        return 1;
    }
    r->a = a;
    r->sc = a->scenario;
    if (run_open(r) == 0)
        run_ticks(r);
    const int rc = run_close(r);
    cs_system_free(r->sys);
    free(r);
    return rc;
}
