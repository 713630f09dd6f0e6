/* The run's outcome, computed once at the end from what the summary
 * accumulated tick by tick (summary.h): the verdict, the settling
 * time, the statistics, whether the run diverged and the step it needed.
 * summary.txt (cs_outcome_text) and summary.json (cs_outcome_json) are two
 * views of this one record: neither asks for a number again. */
#ifndef CABLESIM_OUTCOME_H
#define CABLESIM_OUTCOME_H

#include <stddef.h>

#include "cablemgr/cm_params.h"
#include "summary.h"
#include "cablesim/system.h"

/* The dwell rule (sim/app/README.md, "The verdict"). "Settled" needs the
 * bands held, in AUTO on the given goals, continuously for the last
 * dwell_s of the run, dwell_s being the loop's slowest time constant: the
 * scope loop's 1/K_V, the tension loop's integral time K_T/K_I or the
 * winch's rate lag, whichever is longest (100 s, 1/K_V, at the paper's
 * gains). A stay shorter than that may be a crossing, not a settling. In a
 * sea state the window also holds CS_SEA_WAVE_GROUPS groups of
 * CS_WAVES_PER_GROUP waves at the peak period (30 Tp: 264 s at Tp 8.8 s)
 * and the verdict is statistical over it: the mean scope and the mean
 * tension within their bands, the tension's standard deviation at most
 * CS_SEA_TENSION_STD_MAX_FRAC of the goal, no over-tension (RENDER) and no
 * slack (below CS_SLACK_FRAC of the goal) at either end. */
#define CS_SEA_WAVE_GROUPS 5
#define CS_WAVES_PER_GROUP 6
/* A Gaussian tension 4 standard deviations below its mean comes once in
 * 3e4 ticks (an hour at 10 Hz): at 25 % of the goal the cable goes slack
 * less often than that. */
#define CS_SEA_TENSION_STD_MAX_FRAC 0.25
/* Slack: the tension below 1 % of the goal in force (3.1 N at 70 lb). */
#define CS_SLACK_FRAC 0.01

/* The rule for a run of duration_s under these gains, winch and sea. */
void cs_outcome_rule(const cs_system_model_t *model, const cm_params_t *params, double duration_s,
                     cs_summary_rule_t *rule);

/* One criterion of the verdict, judged. */
typedef struct {
    const char *name; /* summary.json's key: "dwell", "tension_std", ... */
    int pass;
    double value, limit; /* in the criterion's unit (NAN when it has none) */
    char text[200];      /* what it says, with the numbers */
} cs_check_t;
#define CS_OUTCOME_MAX_CHECKS 12

/* A cause of a verdict other than settled: a limit or condition the run
 * spent time in, with its share of the ticks and its times. */
typedef struct {
    cs_limit_t lim;
    double frac; /* of the run's ticks */
    const cs_limit_track_t *k;
    char text[240]; /* summary.txt's words, with the times */
} cs_cause_t;

typedef struct {
    const cs_summary_t *acc;       /* what the ticks accumulated (final values, events, counters) */
    const cs_summary_meta_t *meta; /* how the run ended */
    cs_verdict_t verdict;
    int has_ticks;    /* at least one tick was logged */
    int diverged;     /* cs_summary_diverged */
    int values;       /* the final values are physical (ticks, not diverged) */
    double settle_s;  /* settling time, < 0: none */
    int goal_changed; /* the scope goal changed after the first tick */
    double scope_step_m;
    double overshoot_pct; /* of the step, when the step is > 1 m */
    double scope_error_pct, tension_error_pct;
    double tension_rms_error_n;
    double tension_std_n;        /* over the statistics window (NAN: no tick in it) */
    double tension_sig_n;        /* significant tension (NAN: fewer than three waves) */
    int tension_waves;           /* waves the significant tension is over */
    double tow_std_n, tow_sig_n; /* the same at the ship end */
    int tow_waves;
    double safe_dt_s;         /* cs_summary_safe_dt_s */
    double advice_rate_per_s; /* the stiffness rate the step advice is for */
    int advice_axial;         /* 1: that rate is the elastic cable's axial one, 0: the drag's */
    double lambda_per_tick;
    double sim_s; /* simulated time of the ticks */
    int rtf;      /* the wall and CPU times are long enough for a real-time factor */
    double rtf_wall, rtf_cpu;
    /* the verdict's criteria, judged (none for a run that did not complete) */
    int n_checks;
    cs_check_t checks[CS_OUTCOME_MAX_CHECKS];
    double dwell_s; /* calm: how long the bands held at the end (< 0: not at the end) */
    /* sea: the judged window's statistics */
    double win_scope_mean_m, win_tension_mean_n, win_tension_std_n, win_to_t_s;
    /* the causes (a verdict other than settled): the limits set at the end
     * first, longest-standing first, then the others by their share */
    int n_causes;
    cs_cause_t causes[CS_LIM_COUNT];
} cs_outcome_t;

void cs_outcome_compute(const cs_summary_t *s, const cs_summary_meta_t *m, cs_outcome_t *o);

/* summary.txt's paragraph. */
void cs_outcome_text(const cs_outcome_t *o, char *buf, size_t len);

/* summary.json: one flat object with every number of the summary, the unit
 * in each key, the verdict, exit_status and the events (the contract in
 * sim/app/README.md). Returns the length the whole object needs (it fits
 * when < len). */
size_t cs_outcome_json(const cs_outcome_t *o, int exit_status, char *buf, size_t len);

/* "OFF", "AUTO", "MANUAL", "ESTOP" or "UNKNOWN". */
const char *cs_mode_name(int mode);

#endif
