/* The run's one-paragraph summary, accumulated tick by tick: final scope and
 * tension against their goals, settling time (scope within 0.5 % and tension
 * within 5 % of their goals from then on), scope overshoot past the goal after
 * the last goal change, peak constraint error after the transient, lambda
 * solver statistics, wall time and real-time factor. */
#ifndef CABLESIM_SUMMARY_H
#define CABLESIM_SUMMARY_H

#include <stddef.h>

#define CS_SETTLE_SCOPE_FRAC 0.005
#define CS_SETTLE_TENSION_FRAC 0.05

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
} cs_summary_t;

void cs_summary_init(cs_summary_t *s, double transient_s);
void cs_summary_add(cs_summary_t *s, double t_s, double scope_m, double scope_goal_m, double tension_n,
                    double tension_goal_n, double constraint_error_m, int lambda_iterations,
                    int lambda_failures);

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
    double wall_s;      /* of the ticks (what the real-time factor is measured on) */
    double cpu_s;       /* CPU time of this process over the ticks */
    double init_wall_s; /* finding the initial state */
    int interrupted_by; /* signal number, 0 = none */
    const char *error;  /* NULL = none */
} cs_summary_meta_t;

/* A run that stopped by an error after RK4 went past its stiffness limit
 * diverged: its last values are not physical and the summary says so. */
int cs_summary_diverged(const cs_summary_t *s, const cs_summary_meta_t *m);

/* Wall times below this give no meaningful real-time factor. */
#define CS_SUMMARY_MIN_WALL_S 0.01

void cs_summary_format(const cs_summary_t *s, const cs_summary_meta_t *m, char *buf, size_t len);

#endif
