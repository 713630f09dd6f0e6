/* A scenario file read whole: the simulator's sections by cs_scenario_load,
 * the controller's ([controller], [goal_table]) by the firmware's own
 * cm_config_load, exactly as the controller process reads the same file. */
#ifndef CABLESIM_SCENARIO_CTRL_H
#define CABLESIM_SCENARIO_CTRL_H

#include <stddef.h>

#include "cablemgr/cablemgr.h"
#include "cablesim/scenario.h"

/* params starts from cm_params_default. 0 ok; -1 with "FILE:LINE: ..." in err. */
int cs_scenario_load_all(const char *path, cs_scenario_t *sc, cm_params_t *params, char *err, size_t err_len);

#endif
