/* The paper's winch as a part (sys_part.h, Fig. 6): its slice [scope,
 * payout rate], the rate following its command through a first-order lag,
 * limited in rate and acceleration (cs_winch_accel). */
#include <math.h>
#include <stddef.h>

#include "cablesim/sys_part.h"
#include "sys_err.h"
#include "sys_math.h"
#include "winch_slice.h"

#define FT_M 0.3048

double cs_winch_accel(const cs_winch_model_t *m, double rate_mps, double rate_cmd_mps)
{
    /* The motor cannot run faster than its rate limit, whatever it is told; the
     * lag's output is then the acceleration, limited by the motor's torque. */
    double target = clamp(rate_cmd_mps, -m->max_rate_mps, m->max_rate_mps);
    return clamp((target - rate_mps) / m->time_constant_s, -m->max_accel_mps2, m->max_accel_mps2);
}

#define P(f) offsetof(cs_system_model_t, winch.f)
static const cs_key_row_t KEYS[] = {
    /* the upper bound: the payout rate command's range, which the app adds
     * (the controller's signal table, cm_signals.h) */
    {"winch", "max_rate_mps", CS_KEY_DOUBLE, P(max_rate_mps), 0, 1e3, 1, 0},
    {"winch", "max_accel_mps2", CS_KEY_DOUBLE, P(max_accel_mps2), 0, 100, 1, 0},
    {"winch", "time_constant_s", CS_KEY_DOUBLE, P(time_constant_s), 0, 100, 0, 0},
};
#undef P

static void defaults(cs_system_model_t *m)
{
    m->winch = (cs_winch_model_t){.max_rate_mps = 2.5 * FT_M, .max_accel_mps2 = 0.15, .time_constant_s = 3.0};
}

static int check(const cs_system_model_t *m, char *err, size_t err_len)
{
    const cs_winch_model_t *wm = &m->winch;
    CHECK(isfinite(wm->max_rate_mps) && wm->max_rate_mps > 0.0, "winch.max_rate_mps must be > 0, got %g",
          wm->max_rate_mps);
    CHECK(isfinite(wm->max_accel_mps2) && wm->max_accel_mps2 > 0.0,
          "winch.max_accel_mps2 must be > 0, got %g", wm->max_accel_mps2);
    CHECK(isfinite(wm->time_constant_s) && wm->time_constant_s > 0.0,
          "winch.time_constant_s must be > 0, got %g", wm->time_constant_s);
    return 0;
}

static void load(const cs_system_model_t *m, const double *x, cs_part_io_t *io)
{
    cs__winch_slice_load(x, io);
    io->scope_acc_mps2 = cs_winch_accel(&m->winch, io->scope_rate_mps, io->cmd->payout_rate_cmd_mps);
}

const cs_part_t cs_part_winch = {
    .name = "paper",
    .role = CS_PART_WINCH,
    .section = "winch",
    .params_offset = offsetof(cs_system_model_t, winch),
    .keys = KEYS,
    .n_keys = sizeof KEYS / sizeof KEYS[0],
    .defaults = defaults,
    .check = check,
    .n_states = cs__winch_slice_n_states,
    .load = load,
    .store = cs__winch_slice_store,
    .deriv = cs__winch_slice_deriv,
    .advance = cs__winch_slice_advance,
    .trim = cs__winch_slice_trim,
};
