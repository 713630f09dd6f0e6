/* The scripted 600 s input history (6000 periods) shared by the vector CRC
 * (host vs. target) and the floating-point reference test. Open loop: the
 * inputs do not depend on the controller's outputs, so two implementations
 * of the law see exactly the same samples. It visits: off, auto, tension
 * swings, rate saturation, integrator limit and recovery, render with its
 * hysteresis, invalid/out-of-range/stale tension, a payout-counter jump and
 * its reset, scope override with the scope limiter, manual (and its rate
 * limit), bumpless return to auto, scope below min / above max, e-stop and
 * its latch, a rejected operator command, ship speed and depth sweeps beyond
 * the goal table, and out-of-range depth samples, a tension_fresh flag of 2,
 * render while the payout counter is faulted, and a ship faster than the
 * vehicle command's range during e-stop. */
#ifndef FWT_SCRIPT_H
#define FWT_SCRIPT_H

#include "cablemgr/cablemgr.h"

#define FWT_SCRIPT_STEPS 6000u

typedef struct {
    uint32_t k;       /* next period */
    int32_t scope_mm; /* integrated payout counter */
    cm_operator_t op; /* current operator command */
} fwt_script_t;

/* Parameters of the script: the defaults with a narrow scope window
 * (470..500 m) and K_V = 0.05 1/s so that the scope limits are reached. */
void fwt_script_params(cm_params_t *p);
void fwt_script_init(fwt_script_t *sc);
void fwt_script_next(fwt_script_t *sc, cm_sensor_t *s, cm_operator_t *op);

/* The whole history through c (initialised here on p): visit(ctx, ...) after
 * every period. Returns cm_init's code (the script does not run if < 0). */
typedef void (*fwt_visit_fn)(void *ctx, uint32_t k, const cm_sensor_t *s, const cm_operator_t *op,
                             const cm_command_t *out);
int fwt_script_run(const cm_params_t *p, cm_ctrl_t *c, fwt_visit_fn visit, void *ctx);

#endif
