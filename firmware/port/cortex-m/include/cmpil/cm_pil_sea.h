/* The parameters of the tension-mode PIL images (pil-microbit-sea,
 * pil-an386-sea): the firmware's defaults with sim/scenarios/seastate4_ahc.ini's
 * [controller] section (the sea, the fast winch, the mode on). The one place
 * the images (pil_main.c, CM_PIL_TENSION_MODE) and the simulator's link
 * (sim/src/link/link_pil.c, which picks the image whose parameters equal the
 * scenario's) take them from; tests/pil/test_pil.py runs that scenario over
 * PIL, so the link refuses it, naming the field, the day the two differ.
 * Portable C99, no state. */
#ifndef CM_PIL_SEA_H
#define CM_PIL_SEA_H

#include "cablemgr/cm_params.h"

/* *p: the defaults (cm_params_default) made the sea's. */
static inline void cm_pil_sea_params(cm_params_t *p)
{
    p->tension_mode = 1;                 /* tension_mode = 1 */
    p->drive_gain_nmps_per_n = 30000000; /* drive_gain_mps_per_n = 0.03 (the default) */
    p->rate_max_umps = 2000000;          /* rate_max_mps = 2 */
    p->drive_power_max_w = 3000;         /* drive_power_max_w = 3000 */
    p->scope_jump_max_mm = 300;          /* scope_jump_max_m = 0.3 */
}

#endif
