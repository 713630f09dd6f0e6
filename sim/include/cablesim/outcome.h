/* The run's outcome, computed once at the end from what the summary
 * accumulated tick by tick (cablesim/summary.h): the verdict, the settling
 * time, the statistics, whether the run diverged and the step it needed.
 * summary.txt (cs_outcome_text) and summary.json (cs_outcome_json) are two
 * views of this one record: neither asks for a number again. */
#ifndef CABLESIM_OUTCOME_H
#define CABLESIM_OUTCOME_H

#include <stddef.h>

#include "cablesim/summary.h"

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
    double tension_std_n;     /* over the statistics window (NAN: no tick in it) */
    double tension_sig_n;     /* significant tension (NAN: fewer than three waves) */
    int tension_waves;        /* waves the significant tension is over */
    double safe_dt_s;         /* cs_summary_safe_dt_s */
    double advice_rate_per_s; /* the drag rate the step advice is for */
    double lambda_per_tick;
    double sim_s; /* simulated time of the ticks */
    int rtf;      /* the wall and CPU times are long enough for a real-time factor */
    double rtf_wall, rtf_cpu;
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
