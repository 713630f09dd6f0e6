/* The two loops of the cable management law as pure functions, for the
 * supervisor (cm_ctrl.c) and for the unit tests. */
#ifndef CABLEMGR_CM_LAW_H
#define CABLEMGR_CM_LAW_H

#include <stdint.h>
#include "cablemgr/cm_params.h"

/* Proportional term K_T e, LSB 1e-8 m/s (e: LSB 1e-4 N, |e| <= 1677721500). */
int32_t cm_law_p_e8(const cm_params_t *p, int32_t e_100un);

/* One integration step I += K_I e dt (dt = CM_PERIOD_MS) with the remainder
 * carried in *rem (LSB 1e-17 m/s), then I limited to +-L_s. I: LSB 1e-8 m/s. */
void cm_law_integrate(const cm_params_t *p, int32_t *integ_e8, int32_t *rem, int32_t e_100un);

/* Unlimited PI sum P + I rounded to the payout LSB (1e-6 m/s). */
int32_t cm_law_pi_umps(const cm_params_t *p, int32_t integ_e8, int32_t e_100un);

/* x limited to +-lim; *held = 1 if the limit acted. */
int32_t cm_law_limit(int32_t x, int32_t lim, uint8_t *held);

/* Scope loop: ship speed + limit(K_V (L_c - L), +-speed_limit), LSB 1e-6 m/s,
 * saturated to the cm_io.h output range; L_c in 1e-5 m (the goal's fine
 * LSB), L in 1 mm. *limited = 1 if the limiter acted, *saturated = 1 if the
 * output range did. */
int32_t cm_law_vehicle_umps(const cm_params_t *p, int32_t ship_mmps, int32_t scope_goal_10um,
                            int32_t scope_mm, uint8_t *limited, uint8_t *saturated);

/* The turn feed-forward (firmware/README.md "Turns"): the chord rate the
 * formation's bend predicts, c' = V (1 - cos phi) (b - a) / s, times the
 * gain g: a payout rate (> 0 out as the chord lengthens), LSB 1e-6 m/s,
 * limited to +-rate_max. *x_mm carries b - a (LSB 1 mm) from period to
 * period: -s while the bend is below CM_TURN_BEND_MIN_CDEG, then growing by
 * 2 V T per period up to +s. s (the stand-off) is the scope goal, LSB 1e-5 m. */
#define CM_TURN_BEND_MIN_CDEG 100
int32_t cm_law_turn_ff_umps(const cm_params_t *p, int32_t ship_mmps, int32_t bend_cdeg,
                            int32_t scope_goal_10um, int32_t *x_mm);

/* The turn mode (firmware/README.md "Turns"; turn_margin_mmps > 0). While
 * the bend is CM_TURN_BEND_MIN_CDEG or more either way the winch holds the
 * scope, payout = K_L (L_c - L), K_L = 0.05 /s (a 20 s time constant: fast
 * against the turn's minutes, slow against the winch's 5 s lag), and the
 * vehicle holds the tension, speed = V + K_TV e + I, I <- I + K_TI e T,
 * e = T_c - T, K_TV = 1.25e-3 (m/s)/N, K_TI = 2.44e-3 (m/s)/(N s): against
 * the vehicle's speed loop (600 N per m/s, sim/PARAMETERS.md) the integral's
 * loop gain is about 1.5 /s, 0.15 a period. I and the term stay
 * within [-|V|, +margin]: the vehicle is never asked astern, nor faster than
 * the margin above the ship. When the bend falls below the threshold the
 * tension law re-enters bumpless and the term fades out at CM_TURN_FADE_UMPS
 * a period (5 mm/s^2: 0.5 m/s in 100 s) on top of the scope loop. */
#define CM_TURN_FADE_UMPS 500
/* The winch's payout in the turn, LSB 1e-6 m/s, limited to +-rate_max
 * (*held = 1 then). L_c in 1e-5 m, L in 1 mm. */
int32_t cm_law_turn_winch_umps(const cm_params_t *p, int32_t scope_goal_10um, int32_t scope_mm,
                               uint8_t *held);
/* The vehicle's term in the turn (added to the ship's speed), LSB 1e-6 m/s;
 * slack = T_c - T in 1e-4 N; *i_umps carries I; *limited = 1 if the term
 * is held at -|V| or +margin. */
int32_t cm_law_turn_term_umps(const cm_params_t *p, int32_t ship_mmps, int32_t slack_100un, int32_t *i_umps,
                              uint8_t *limited);

#endif
