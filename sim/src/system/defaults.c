/* The documented default parameters; every number is explained in
 * sim/PARAMETERS.md. */
#include <string.h>

#include "cablesim/sys_part.h"

void cs_system_model_default(cs_system_model_t *m, int n)
{
    memset(m, 0, sizeof *m);
    cs_cable_model_default(&m->cable, n);
    /* each registered part's own (sys_part_list.h); the first of each role in force */
    for (size_t i = 0; i < cs_parts_count(); i++)
        cs_parts_at(i)->defaults(m);
    m->current.n_points = 0;
    /* (s + 5)^3 = s^3 + 15 s^2 + 75 s + 125: a triple pole at -5 rad/s. */
    m->constraint = (cs_constraint_model_t){
        .k1 = 15.0,
        .k2 = 75.0,
        .k3 = 125.0,
        .solver = CS_LAMBDA_NEWTON,
        .tol_n = 1e-7,
        .max_iter = 50,
        .tip_mode = CS_TIP_VEHICLE,
    };
    /* one step per control tick: the extrapolated semi-implicit step is stable
     * there at any n; its accuracy there: sim/src/system/README.md */
    m->dt_s = 0.1;
    m->integrator = CS_INTEGRATOR_EXTRAPOLATED;
    m->min_scope_m = 5.0;
    cs_waves_model_default(&m->waves);
}
