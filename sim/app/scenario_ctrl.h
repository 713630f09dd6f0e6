/* A scenario file read whole, once: the simulator's sections by
 * cs_scenario_load, the controller's ([controller], [goal_table]) handed by
 * its hook to the node's own config reader (cm_config_file_item), so they
 * mean exactly what they mean to the controller process reading the same
 * file with cm_config_load. */
#ifndef CABLESIM_SCENARIO_CTRL_H
#define CABLESIM_SCENARIO_CTRL_H

#include <stddef.h>
#include <stdio.h>

#include "cablemgr/cablemgr.h"
#include "scenario.h"

/* params starts from cm_params_default. 0 ok; -1 with "FILE:LINE: ..." in err. */
int cs_scenario_load_all(const char *path, cs_scenario_t *sc, cm_params_t *params, char *err, size_t err_len);

/* The operator goals of [commands] that the controller will reject (cm_ctrl.c
 * op_valid): a scope goal outside [scope_min_m, scope_max_m], a tension goal
 * outside (0, render_n - render_hysteresis_n). Each is named with its
 * FILE:LINE, the goal and the window, on warn as "warning: ..." (warn may be
 * NULL). Returns how many there are; with strict, -1 and the first one in err
 * when there is any. */
int cs_scenario_check_goals(const char *path, const cs_scenario_t *sc, const cm_params_t *params, int strict,
                            FILE *warn, char *err, size_t err_len);

#endif
