#include "cablesim/scenario_ctrl.h"

#include "cm_config.h"

/* The controller's sections pass the simulator's parser; cm_config_load then
 * validates them (unknown keys, values, continuation lines of long lists and
 * the cross-checks of cm_params_check) with its own file:line messages. */
static int controller_section(void *ctx, const char *section, const char *key, const char *value, char *err,
                              size_t err_len)
{
    (void)ctx;
    (void)section;
    (void)key;
    (void)value;
    (void)err;
    (void)err_len;
    return 0;
}

int cs_scenario_load_all(const char *path, cs_scenario_t *sc, cm_params_t *params, char *err, size_t err_len)
{
    if (cs_scenario_load(path, sc, controller_section, NULL, err, err_len) != 0)
        return -1;
    cm_params_default(params);
    return cm_config_load(path, params, err, err_len) == 0 ? 0 : -1;
}
