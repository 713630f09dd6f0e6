/* A fast, electrically driven winch of the class used for heave
 * compensation (sim/PARAMETERS.md, "The fast winch"): the payout rate follows
 * its command through a short first-order lag, limited in rate, in
 * acceleration and in power: the line's power T v may not pass max_power_w,
 * so the rate limit falls as the tension grows (max_power_w / T above
 * max_power_w / max_rate_mps). Chosen by [winch] model = fast; its values are
 * [winch] fast_max_rate_mps, fast_max_accel_mps2, fast_time_constant_s,
 * fast_max_power_w and fast_tension_gain_mps_per_n (the tension mode's). */
#ifndef CABLESIM_WINCH_FAST_H
#define CABLESIM_WINCH_FAST_H

typedef struct {
    double max_rate_mps;    /* line speed at low tension */
    double max_accel_mps2;  /* the drive's torque over the drum's inertia, as a line acceleration */
    double time_constant_s; /* the rate loop's first-order lag */
    double max_power_w;     /* the drive's continuous power at the line, T v */
    /* The drive's tension mode: its loop's gain k, rate command
     * k (T_line - T_set), (m/s)/N; stable while k (EA/L) T_loop < 2. */
    double tension_gain_mps_per_n;
} cs_winch_fast_model_t;

/* The rate limit at line tension tension_n (N, its magnitude counts):
 * min(max_rate_mps, max_power_w / |T|). */
double cs_winch_fast_rate_limit(const cs_winch_fast_model_t *m, double tension_n);
/* Payout acceleration for the current rate and command at line tension
 * tension_n: the command limited to the rate limit, the lag's output to the
 * acceleration limit. */
double cs_winch_fast_accel(const cs_winch_fast_model_t *m, double rate_mps, double rate_cmd_mps,
                           double tension_n);

#endif
