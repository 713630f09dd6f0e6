/* The run's one-paragraph summary, accumulated tick by tick: the verdict,
 * final scope and tension against their goals, settling time (scope within
 * 0.5 % and tension within 5 % of their goals, and the controller in AUTO on
 * the goals the operator gave it with no fault, safe hold, render or rejected
 * command, from then on), scope overshoot past the goal after the last goal
 * change, peak constraint error after the transient, the controller's events
 * with their times, lambda solver statistics, wall time and real-time factor.
 * The same numbers go to summary.txt (cs_summary_format) and summary.json
 * (cs_summary_json). */
#ifndef CABLESIM_SUMMARY_H
#define CABLESIM_SUMMARY_H

#include <stddef.h>
#include <stdint.h>

#include "cablemgr/cm_status.h"
#include "cablesim/system.h"

#define CS_SETTLE_SCOPE_FRAC 0.005
#define CS_SETTLE_TENSION_FRAC 0.05

/* One thing the controller did, with its time (t_s of the tick it showed). */
typedef struct {
    double t_s;
    char kind[24]; /* mode, command_rejected, fault, fault_cleared, safe_hold, ... */
    char detail[200];
} cs_event_t;

#define CS_SUMMARY_MAX_EVENTS 48

/* Tension waves kept for the significant tension (at Tp ~ 9 s, 10 h of a
 * sea state); later waves are counted, not kept. */
#define CS_SUMMARY_MAX_PEAKS 4096
/* The cross-track error is judged from this time on (issue: "below 5 m
 * after 120 s"). */
#define CS_CROSS_TRACK_FROM_S 120.0

/* A tension's statistics over the ticks from transient_s on: mean and
 * variance (Welford), and the waves: a wave runs from one up-crossing of the
 * reference (the goal, or the running mean) by the tension to the next, its
 * peak is the largest tension in it (the last, unfinished wave not
 * counted). */
typedef struct {
    long ticks;
    double from_t_s, mean_n, m2_n2, max_n;
    double prev_excess_n; /* tension - reference at the previous tick */
    int in_wave;
    double wave_peak_n;
    int n_peaks, peaks_dropped;
    double peaks_n[CS_SUMMARY_MAX_PEAKS];
} cs_tension_stats_t;

/* The significant tension: the mean of the highest third of the waves'
 * peaks (as H1/3 of a wave record), or NAN with fewer than three waves.
 * n_waves (if not NULL): the waves it is over. */
double cs_tension_stats_significant(const cs_tension_stats_t *st, int *n_waves);
/* The standard deviation (NAN: no tick). */
double cs_tension_stats_std(const cs_tension_stats_t *st);

/* Slack: the tension below the slack level (CS_SLACK_FRAC of the goal in
 * force, outcome.h). An interval runs from the first tick below it
 * to the first tick back at or above it; its snap load is the largest
 * tension from that tick through the next CS_SNAP_WINDOW_S (the load that
 * ends the slack when the cable comes taut). */
#define CS_SNAP_WINDOW_S 2.0
#define CS_SLACK_MAX_EVENTS 64
typedef struct {
    double t_s, duration_s; /* start, and the time to the first tick taut again */
    double snap_n, snap_t_s;
} cs_slack_event_t;
typedef struct {
    int in_slack; /* at the last tick */
    double start_t_s;
    int snap_open; /* within CS_SNAP_WINDOW_S after an interval ended */
    double snap_until_t_s;
    int snap_idx;    /* the event the window belongs to (-1: not kept) */
    int n, not_kept; /* intervals kept (the first CS_SLACK_MAX_EVENTS) and counted beyond */
    double total_s, longest_s, longest_t_s;
    double max_snap_n, max_snap_t_s; /* the largest snap load (< 0: none) */
    double cur_snap_n;               /* of the open window */
    cs_slack_event_t ev[CS_SLACK_MAX_EVENTS];
} cs_slack_track_t;

/* What "settled" must show (outcome.h derives it from the law's
 * gains, the winch and the sea): the bands held continuously for the last
 * dwell_s of the run; in a sea state (sea), the statistics of the judged
 * window (the last dwell_s of the planned run, from judge_from_t_s) within
 * their limits. All zero (cs_summary_init): any stay in the bands to the end
 * counts, as before the rule. */
typedef struct {
    double dwell_s;
    double judge_from_t_s;
    int sea;
    double tension_std_max_frac; /* of the goal, in a sea state */
    double slack_frac;           /* slack: tension below this fraction of the goal in force */
    double slowest_s;            /* the loop's slowest time constant, and what it is */
    char slowest_what[64];
    double wave_groups_s; /* in a sea state: the wave groups the window must hold */
} cs_summary_rule_t;

/* The judged window's statistics (ticks from rule.judge_from_t_s on). */
typedef struct {
    long ticks;
    double from_t_s;
    double scope_sum_m;
    double tension_mean_n, tension_m2_n2, tension_min_n, tension_max_n;
    double scope_goal_m, tension_goal_n; /* at the window's first tick */
    int goal_changed;                    /* a goal changed inside the window */
    long render_ticks;                   /* over-tension: RENDER set */
    double first_render_t_s;
    long slack_ticks, tow_slack_ticks; /* at the vehicle, at the ship end */
    double first_slack_t_s, first_tow_slack_t_s;
    long not_asked_ticks; /* not in AUTO on the given goals, or a fault, hold or rejection */
    double first_not_asked_t_s;
} cs_window_t;

/* The limits and conditions a run may spend time in: the controller's
 * status bits (cm_status.h) and mode, the plant's saturations, the bands.
 * Each is counted tick by tick (cs_limit_track_t) so that a verdict other
 * than settled can name its causes with their times and fractions. */
typedef enum {
    CS_LIM_SCOPE_BAND = 0, /* scope outside its band about the goal */
    CS_LIM_TENSION_BAND,   /* tension outside its band */
    CS_LIM_NOT_AUTO,       /* the controller not in AUTO */
    CS_LIM_OFF_GOAL,       /* the goals in force not the operator's */
    CS_LIM_SCOPE_MIN,      /* controller bits, as cm_status.h */
    CS_LIM_SCOPE_MAX,
    CS_LIM_RATE_LIMIT,
    CS_LIM_SPEED_LIMIT,
    CS_LIM_OUTPUT_SAT,
    CS_LIM_INT_AT_LIMIT,
    CS_LIM_INT_FROZEN,
    CS_LIM_GOAL_CLAMPED,
    CS_LIM_RENDER,
    CS_LIM_SAFE_HOLD,
    CS_LIM_FAULT, /* any of CS_FAULT_BITS */
    CS_LIM_OP_REJECTED,
    CS_LIM_THRUST_MAX, /* the plant: the vehicle's actuators at their saturation */
    CS_LIM_THRUST_REVERSE,
    CS_LIM_VERTICAL_SAT,
    CS_LIM_SWAY_SAT,
    CS_LIM_WINCH_RATE,  /* the winch at its rate limit */
    CS_LIM_WINCH_ACCEL, /* the winch at its acceleration limit over the whole tick */
    CS_LIM_COUNT
} cs_limit_t;

typedef struct {
    long ticks;
    double first_t_s, last_t_s;
    double since_t_s; /* start of the current stretch (while on) */
    int on;           /* at the last tick */
    int stretches;
} cs_limit_track_t;

/* summary.json's name ("scope_min", "thrust_saturated", ...) and the words
 * of summary.txt for a limit. */
const char *cs_limit_name(cs_limit_t l);
const char *cs_limit_text(cs_limit_t l);

typedef struct {
    double transient_s;
    cs_summary_rule_t rule;
    cs_limit_track_t limits[CS_LIM_COUNT];
    double prev_payout_rate_mps, prev_plant_t_s; /* the winch's acceleration over a tick */
    /* the plant at the last tick: the vehicle's thrust and what it has, the
     * ship end's tension, the stand-off and the cable's departure angle */
    double thrust_n, thrust_available_n, thrust_max_n; /* thrust_max_n: the largest over the run */
    double tow_tension_n;
    /* an elastic cable's stretch (cs_summary_add_stretch): its stretched
     * length at the last tick, the stretch over the unstretched scope then
     * and at its largest */
    int stretch_ticks;
    double stretched_length_m, stretch_m, stretch_max_m, stretch_max_t_s;
    double standoff_m, departure_deg;
    int geometry_ticks;
    int plant_ticks;
    cs_window_t win;
    int ticks;
    double t_s, scope_m, scope_goal_m, tension_n, tension_goal_n;
    double last_out_of_band_s; /* < 0: never */
    int ever_out_of_band;
    double first_t_s;
    double step_start_scope_m, step_goal_m; /* at the last goal change */
    double step_t_s;                        /* time of the last goal change (first tick if none) */
    double overshoot_m;
    double peak_constraint_error_m;
    double peak_constraint_error_t_s;
    long lambda_iterations;
    int max_lambda_iterations;
    int lambda_failures;
    /* explicit RK4's drag-stiffness limit (sim/PARAMETERS.md "Step size") */
    double dt_s;
    double peak_drag_rate_per_s; /* largest drag_rate_dt / dt seen */
    long stiff_steps;            /* steps above the limit, cumulative */
    /* the first tick with a stiff step (< 0: none), and the peak drag rate of
     * the ticks not yet blown up (rate x dt <= CS_BLOWN_UP_RATE_DT): a
     * blown-up state's rate says nothing about the step the physics needs */
    double stiff_onset_t_s;
    double bounded_drag_rate_per_s;
    /* 1: the elastic cable's axial rate, not the drag, set the peak (and
     * the bounded peak): the warning names the limit */
    int peak_axial, bounded_axial;
    /* tension over every tick */
    double tension_min_n, tension_max_n, tension_sq_error_sum_n2;
    /* the tension's statistics from transient_s on, at the vehicle (waves
     * about the goal) and at the ship end (waves about its running mean) */
    cs_tension_stats_t stat, tow_stat;
    /* slack intervals at the vehicle and at the ship end, over the run */
    cs_slack_track_t slack, tow_slack;
    /* the vehicle's cross-track error (cs_summary_add_track) */
    double cross_track_max_m;         /* largest |error| from CS_CROSS_TRACK_FROM_S on */
    int cross_track_ticks;            /* ticks from then on */
    double cross_track_abs_max_all_m; /* largest |error| over the run */
    /* the controller (cs_summary_add_controller) */
    int ctrl_ticks;
    int mode;              /* at the last tick (enum cm_mode) */
    unsigned status;       /* at the last tick (cm_status.h bits) */
    int on_goal;           /* at the last tick: the goals in force are the operator's */
    double first_auto_t_s; /* < 0: never in AUTO */
    int commands_rejected;
    double last_rejected_t_s;
    int n_events, events_dropped;
    cs_event_t events[CS_SUMMARY_MAX_EVENTS];
} cs_summary_t;

void cs_summary_init(cs_summary_t *s, double transient_s);
/* Before the first tick: the rule the verdict applies. */
void cs_summary_set_rule(cs_summary_t *s, const cs_summary_rule_t *rule);
void cs_summary_add(cs_summary_t *s, double t_s, double scope_m, double scope_goal_m, double tension_n,
                    double tension_goal_n, double constraint_error_m, int lambda_iterations,
                    int lambda_failures);

/* Per tick, after cs_summary_add: the mode and status word the controller
 * answered with, whether its goals in force are the ones the operator gave
 * (on_goal: an override in force equals the commanded value, or the goal is
 * the table's when the operator asked for the table), and what the operator
 * last commanded (for the message of a rejection; may be NULL). A tick not in
 * AUTO, off the given goals, or with a fault, safe hold, render or rejected
 * command counts as outside the bands: "Settled" needs the controller doing
 * what it was asked. Changes of mode and of those bits become events. */
void cs_summary_add_controller(cs_summary_t *s, int mode, unsigned status, int on_goal,
                               const char *last_command);

/* Per tick, after cs_summary_add: the tension at the ship end (the tow
 * point), for its slack. */
void cs_summary_add_tow(cs_summary_t *s, double tow_tension_n);

/* Per tick, after cs_summary_add, for an elastic cable only: its stretched
 * length (the tick's scope is the unstretched length). */
void cs_summary_add_stretch(cs_summary_t *s, double stretched_length_m);

/* Per tick, after cs_summary_add: the plant's actuators against their
 * limits (the vehicle's thrust, vertical and sway force after saturation,
 * the winch's rate and its change over the tick). */
void cs_summary_add_plant(cs_summary_t *s, double thrust_n, double vertical_force_n, double sway_force_n,
                          double payout_rate_mps, const cs_system_model_t *model);

/* Per tick: the stand-off (the vehicle's horizontal distance from the tow
 * point) and the cable's departure angle at the tow point (its first rod,
 * degrees below the horizontal). */
void cs_summary_add_geometry(cs_summary_t *s, double standoff_m, double departure_deg);

/* Per tick: the vehicle's signed distance from its commanded track (m). */
void cs_summary_add_track(cs_summary_t *s, double t_s, double cross_track_m);

/* The significant tension: the mean of the highest third of the waves'
 * peaks (as H1/3 of a wave record; the waves as in cs_summary_t), or NAN
 * with fewer than three waves. n_waves (if not NULL): the waves it is over. */
double cs_summary_significant_tension(const cs_summary_t *s, int *n_waves);
/* The tension's standard deviation over the window (NAN: no tick in it). */
double cs_summary_tension_std(const cs_summary_t *s);

/* Per tick, from the observation: drag_rate_dt, stiff_axial (1 when that
 * rate is the elastic cable's axial one) and stiff_steps of cs_system_obs_t,
 * dt the model's step. */
void cs_summary_add_stiffness(cs_summary_t *s, double dt_s, double rate_dt, int axial, long stiff_steps);
/* RK4's real-axis stability bound: a step is stiff when drag_rate_dt exceeds it. */
#define CS_RK4_STABLE_RATE_DT 2.785
/* Four times the bound: an RK4 step amplifies such a mode by > 100, so a
 * state showing it is already blowing up. */
#define CS_BLOWN_UP_RATE_DT (4 * CS_RK4_STABLE_RATE_DT)

/* The cumulative counters alone, from a failed step's observation (whose
 * state is not logged). */
void cs_summary_count(cs_summary_t *s, int lambda_failures, long stiff_steps);

/* The status bits that stop the law doing what it was asked (faults), and
 * the bits whose changes become events, with the events' names. */
#define CS_FAULT_BITS                                                                                        \
    (CM_ST_TENSION_INVALID | CM_ST_TENSION_STALE | CM_ST_SCOPE_IMPLAUSIBLE | CM_ST_AUX_INVALID)
typedef struct {
    unsigned bit;
    const char *name, *kind, *cleared;
} cs_watched_bit_t;
#define CS_N_WATCHED 6
extern const cs_watched_bit_t CS_WATCHED[CS_N_WATCHED];

/* Settling time, or < 0 if the run ends outside the bands. */
double cs_summary_settling_time(const cs_summary_t *s);

typedef struct {
    const char *scenario;
    double duration_s;
    double wall_s;       /* of the ticks (what the real-time factor is measured on) */
    double cpu_s;        /* CPU time of this process over the ticks */
    double init_wall_s;  /* finding the initial state */
    int interrupted_by;  /* signal number, 0 = none */
    const char *error;   /* NULL = none */
    int commands_unused; /* [commands] lines after the end of the run (--duration) */
} cs_summary_meta_t;

/* How the run ended, as the controller and the physics show it. */
typedef enum {
    CS_VERDICT_SETTLED = 0,      /* in the bands, in AUTO on the given goals, to the end */
    CS_VERDICT_NOT_SETTLED,      /* in AUTO, but not (or no longer) in the bands at the end */
    CS_VERDICT_TOO_SHORT,        /* in AUTO, and the run too short to show the dwell the rule needs */
    CS_VERDICT_NEVER_AUTO,       /* the controller was never in AUTO */
    CS_VERDICT_COMMAND_REJECTED, /* the operator's last command was rejected */
    CS_VERDICT_FAULT,            /* a status fault, safe hold or render at the end */
    CS_VERDICT_INTERRUPTED,      /* stopped by SIGINT/SIGTERM */
    CS_VERDICT_FAILED,           /* stopped by an error (I/O, link, solver, divergence) */
    CS_VERDICT_COUNT
} cs_verdict_t;

cs_verdict_t cs_summary_verdict(const cs_summary_t *s, const cs_summary_meta_t *m);
/* "settled", "not_settled", "too_short", "never_auto", "command_rejected",
 * "fault", "interrupted", "failed" (the words of summary.json and --expect). */
const char *cs_verdict_name(cs_verdict_t v);
/* The verdict named, or -1. */
int cs_verdict_parse(const char *name);

/* A run that stopped by an error after RK4 went past its stiffness limit
 * diverged: its last values are not physical and the summary says so. */
int cs_summary_diverged(const cs_summary_t *s, const cs_summary_meta_t *m);

/* When any step exceeded RK4's limit: the largest dt_s RK4 stays stable at for
 * the drag rates seen that the parser accepts (cs_system_dt_advice: a divisor
 * of 0.1 s that prints exactly), 0 when there is none; else < 0. */
double cs_summary_safe_dt_s(const cs_summary_t *s, const cs_summary_meta_t *m);

/* Wall times below this give no meaningful real-time factor. */
#define CS_SUMMARY_MIN_WALL_S 0.01

void cs_summary_format(const cs_summary_t *s, const cs_summary_meta_t *m, char *buf, size_t len);

/* summary.json: one flat object with every number of the summary, the unit
 * in each key, the verdict, exit_status and the events (the contract in
 * sim/app/README.md). Returns the length written (truncated output ends the
 * object properly only if len was enough: check < len). */
size_t cs_summary_json(const cs_summary_t *s, const cs_summary_meta_t *m, int exit_status, char *buf,
                       size_t len);

#endif
