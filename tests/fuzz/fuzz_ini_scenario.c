/* The simulator's scenario loader on any file, as cablesim reads one
 * (cs_scenario_load_all: one read, its own sections by sim/app/scenario.c,
 * the controller's by the node's config reader through the hook). Oracles: an error starts with FILE:LINE:
 * naming a line of the file; an accepted scenario has no NUL byte, values inside the
 * ranges scenario.c documents, and parameters cm_params_check accepts. */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "scenario_ctrl.h"
#include "fuzz_ini.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *path = fuzz_ini_write(data, size);
    static cs_scenario_t sc; /* large: not on the stack */
    cm_params_t p;
    char err[512] = "";
    int r = cs_scenario_load_all(path, &sc, &p, err, sizeof err);
    if (r != 0) {
        FUZZ_CHECK(r == -1, "result %d", r);
        fuzz_ini_check_error(err, path, data, size);
        /* a value strtod reads whole, only out of a double's range, is named as such (issue 23) */
        /* the loader's own words end the message (the last match), and the
         * value is quoted from the message's first quote: a value may hold
         * quotes, even "' is not a number" itself */
        const char *nan_msg = NULL;
        for (const char *m = strstr(err, "' is not a number"); m; m = strstr(m + 1, "' is not a number"))
            nan_msg = m;
        const char *q = nan_msg ? strchr(err, '\'') : NULL;
        if (q && q < nan_msg) {
            q++;
            char value[256];
            size_t len = (size_t)(nan_msg - q) < sizeof value - 1 ? (size_t)(nan_msg - q) : sizeof value - 1;
            memcpy(value, q, len);
            value[len] = 0;
            char *e;
            errno = 0;
            (void)strtod(value, &e);
            FUZZ_CHECK(!(e != value && *e == 0 && errno == ERANGE),
                       "'%s' (out of range) reported as not a number", value);
        }
        return 0;
    }
    fuzz_ini_check_accepted(data, size);
    FUZZ_CHECK(cm_params_check(&p) == CM_OK, "accepted parameters fail cm_params_check");
    FUZZ_CHECK(sc.n_events >= 0 && sc.n_events <= CS_SCENARIO_MAX_EVENTS, "%d events", sc.n_events);
    FUZZ_CHECK(isfinite(sc.duration_s) && sc.duration_s > 0, "duration %g", sc.duration_s);
    FUZZ_CHECK(isfinite(sc.model.dt_s) && sc.model.dt_s > 0, "dt %g", sc.model.dt_s);
    /* issue 23: what the run would stop on with no key named is refused at load */
    FUZZ_CHECK(sc.transient_s < sc.duration_s, "transient %g s not before the end %g s", sc.transient_s,
               sc.duration_s);
    FUZZ_CHECK(sc.initial_scope_m / sc.model.cable.n >= sc.model.cable.diameter_m,
               "rods of %g m thinner than their diameter %g m", sc.initial_scope_m / sc.model.cable.n,
               sc.model.cable.diameter_m);
    if (sc.initial == CS_INITIAL_STEADY) {
        FUZZ_CHECK(sc.initial_tension_n > 0, "a steady start at tension %g N", sc.initial_tension_n);
        FUZZ_CHECK(sc.initial_scope_m > sc.vehicle_depth_cmd_m + sc.model.ship.tow_point_m[2],
                   "a steady start whose scope %g m cannot reach the vehicle", sc.initial_scope_m);
    }
    for (int i = 0; i < sc.n_events; i++) {
        FUZZ_CHECK(isfinite(sc.events[i].t_s) && sc.events[i].t_s >= 0, "event time %g", sc.events[i].t_s);
        FUZZ_CHECK(i == 0 || sc.events[i].t_s >= sc.events[i - 1].t_s, "events out of order");
        FUZZ_CHECK(sc.events[i].have != 0, "an event that changes nothing");
        FUZZ_CHECK(sc.events[i].line >= 1 && sc.events[i].line <= fuzz_ini_lines(data, size), "event line %d",
                   sc.events[i].line);
    }
    return 0;
}
