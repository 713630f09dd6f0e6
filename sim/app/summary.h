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

typedef struct {
    double transient_s;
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
    /* tension over every tick */
    double tension_min_n, tension_max_n, tension_sq_error_sum_n2;
    /* tension statistics over the ticks from transient_s on (cs_summary_add):
     * mean and variance (Welford), and the waves: a wave runs from one
     * up-crossing of the tension goal by the tension to the next, its peak
     * is the largest tension in it (the last, unfinished wave not counted) */
    long stat_ticks;
    double stat_from_t_s, stat_mean_n, stat_m2_n2, stat_max_n;
    double prev_excess_n; /* tension - goal at the previous tick of the window */
    int in_wave;
    double wave_peak_n;
    int n_peaks, peaks_dropped;
    double peaks_n[CS_SUMMARY_MAX_PEAKS];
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

/* Per tick: the vehicle's signed distance from its commanded track (m). */
void cs_summary_add_track(cs_summary_t *s, double t_s, double cross_track_m);

/* The significant tension: the mean of the highest third of the waves'
 * peaks (as H1/3 of a wave record; the waves as in cs_summary_t), or NAN
 * with fewer than three waves. n_waves (if not NULL): the waves it is over. */
double cs_summary_significant_tension(const cs_summary_t *s, int *n_waves);
/* The tension's standard deviation over the window (NAN: no tick in it). */
double cs_summary_tension_std(const cs_summary_t *s);

/* Per tick, from the observation: drag_rate_dt and stiff_steps of
 * cs_system_obs_t, dt the model's step. */
void cs_summary_add_stiffness(cs_summary_t *s, double dt_s, double drag_rate_dt, long stiff_steps);
/* RK4's real-axis stability bound: a step is stiff when drag_rate_dt exceeds it. */
#define CS_RK4_STABLE_RATE_DT 2.785
/* Four times the bound: an RK4 step amplifies such a mode by > 100, so a
 * state showing it is already blowing up. */
#define CS_BLOWN_UP_RATE_DT (4 * CS_RK4_STABLE_RATE_DT)

/* The cumulative counters alone, from a failed step's observation (whose
 * state is not logged). */
void cs_summary_count(cs_summary_t *s, int lambda_failures, long stiff_steps);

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
    CS_VERDICT_NEVER_AUTO,       /* the controller was never in AUTO */
    CS_VERDICT_COMMAND_REJECTED, /* the operator's last command was rejected */
    CS_VERDICT_FAULT,            /* a status fault, safe hold or render at the end */
    CS_VERDICT_INTERRUPTED,      /* stopped by SIGINT/SIGTERM */
    CS_VERDICT_FAILED,           /* stopped by an error (I/O, link, solver, divergence) */
    CS_VERDICT_COUNT
} cs_verdict_t;

cs_verdict_t cs_summary_verdict(const cs_summary_t *s, const cs_summary_meta_t *m);
/* "settled", "not_settled", "never_auto", "command_rejected", "fault",
 * "interrupted", "failed" (the words of summary.json and --expect). */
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
