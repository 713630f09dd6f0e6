#include "scenario_ctrl.h"

#include <math.h>
#include <stdio.h>

#include "cmhost/cm_config.h"

/* The hook: the controller's sections to its config reader. */
static int controller_item(void *ctx, const char *section, const char *key, const char *value, int line,
                           int continuation, char *err, size_t err_len)
{
    return cm_config_file_item(ctx, section, key, value, line, continuation, err, err_len);
}

int cs_scenario_load_all(const char *path, cs_scenario_t *sc, cm_params_t *params, char *err, size_t err_len)
{
    cm_params_default(params);
    cm_config_file_t file;
    cm_config_file_begin(&file, params);
    if (cs_scenario_load(path, sc, controller_item, &file, err, err_len) != 0)
        return -1;
    return cm_config_file_end(&file, path, 0, params, err, err_len) == 0 ? 0 : -1;
}

#define M_PER_FT 0.3048
#define N_PER_LBF 4.448222

int cs_scenario_check_goals(const char *path, const cs_scenario_t *sc, const cm_params_t *params, int strict,
                            FILE *warn, char *err, size_t err_len)
{
    int n = 0;
    for (int i = 0; i < sc->n_events; i++) {
        const cs_op_event_t *ev = &sc->events[i];
        char msg[512] = "";
        /* compared in the controller's LSBs, as it will compare them */
        if ((ev->have & CS_OP_SCOPE_GOAL) && ev->scope_override) {
            const long long mm = llround(ev->scope_goal_m * 1e3);
            if (mm < params->scope_min_mm || mm > params->scope_max_mm)
                snprintf(
                    msg, sizeof msg,
                    "%s:%d: [commands] at: scope goal %.9g m (%.1f ft) is outside the controller's scope "
                    "window [%.9g, %.9g] m ([%.1f, %.1f] ft; [controller] scope_min_m, scope_max_m): the "
                    "controller will reject this command",
                    path, ev->line, ev->scope_goal_m, ev->scope_goal_m / M_PER_FT,
                    1e-3 * params->scope_min_mm, 1e-3 * params->scope_max_mm,
                    1e-3 * params->scope_min_mm / M_PER_FT, 1e-3 * params->scope_max_mm / M_PER_FT);
        }
        if (!msg[0] && (ev->have & CS_OP_TENSION_GOAL) && ev->tension_override) {
            const long long cn = llround(ev->tension_goal_n * 1e2);
            const long long hi_cn = (long long)params->render_cn - params->render_hyst_cn;
            if (cn < 1 || cn >= hi_cn)
                snprintf(
                    msg, sizeof msg,
                    "%s:%d: [commands] at: tension goal %.9g N (%.2f lb) is outside the controller's window "
                    "(0, %.9g) N (below [controller] render_n - render_hysteresis_n): the controller will "
                    "reject this command",
                    path, ev->line, ev->tension_goal_n, ev->tension_goal_n / N_PER_LBF, 1e-2 * (double)hi_cn);
        }
        if (!msg[0])
            continue;
        if (strict) {
            snprintf(err, err_len, "%s (an error under --strict)", msg);
            return -1;
        }
        if (warn)
            fprintf(warn, "cablesim: warning: %s\n", msg);
        n++;
    }
    return n;
}
