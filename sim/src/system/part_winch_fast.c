/* The fast, electrically driven winch (cablesim/winch_fast.h) as a part:
 * the paper winch's slice, a short lag, higher rate and acceleration limits
 * and a power limit that lowers the rate limit as the tension grows. Its
 * values and their reasons: sim/PARAMETERS.md, "The fast winch". */
#include <math.h>
#include <stddef.h>

#include "cablesim/sys_part.h"
#include "sys_err.h"
#include "sys_math.h"
#include "winch_slice.h"

double cs_winch_fast_rate_limit(const cs_winch_fast_model_t *m, double tension_n)
{
    const double t = fabs(tension_n);
    return t * m->max_rate_mps > m->max_power_w ? m->max_power_w / t : m->max_rate_mps;
}

double cs_winch_fast_accel(const cs_winch_fast_model_t *m, double rate_mps, double rate_cmd_mps,
                           double tension_n)
{
    const double limit = cs_winch_fast_rate_limit(m, tension_n);
    const double target = clamp(rate_cmd_mps, -limit, limit);
    return clamp((target - rate_mps) / m->time_constant_s, -m->max_accel_mps2, m->max_accel_mps2);
}

#define P(f) offsetof(cs_system_model_t, winch_fast.f)
static const cs_key_row_t KEYS[] = {
    /* the upper bound: the payout rate command's range, which the app adds */
    {"winch", "fast_max_rate_mps", CS_KEY_DOUBLE, P(max_rate_mps), 0, 1e3, 1, 0},
    {"winch", "fast_max_accel_mps2", CS_KEY_DOUBLE, P(max_accel_mps2), 0, 100, 1, 0},
    {"winch", "fast_time_constant_s", CS_KEY_DOUBLE, P(time_constant_s), 0, 100, 1, 0},
    {"winch", "fast_max_power_w", CS_KEY_DOUBLE, P(max_power_w), 0, 1e8, 1, 0},
    {"winch", "fast_tension_gain_mps_per_n", CS_KEY_DOUBLE, P(tension_gain_mps_per_n), 0, 1, 1, 0},
};
#undef P

static void defaults(cs_system_model_t *m)
{
    m->winch_fast = (cs_winch_fast_model_t){.max_rate_mps = 2.0,
                                            .max_accel_mps2 = 2.0,
                                            .time_constant_s = 0.15,
                                            .max_power_w = 3000.0,
                                            .tension_gain_mps_per_n = 0.03};
}

static int check(const cs_system_model_t *m, char *err, size_t err_len)
{
    const cs_winch_fast_model_t *w = &m->winch_fast;
    CHECK(isfinite(w->max_rate_mps) && w->max_rate_mps > 0.0, "winch_fast.max_rate_mps must be > 0, got %g",
          w->max_rate_mps);
    CHECK(isfinite(w->max_accel_mps2) && w->max_accel_mps2 > 0.0,
          "winch_fast.max_accel_mps2 must be > 0, got %g", w->max_accel_mps2);
    CHECK(isfinite(w->time_constant_s) && w->time_constant_s > 0.0,
          "winch_fast.time_constant_s must be > 0, got %g", w->time_constant_s);
    CHECK(isfinite(w->max_power_w) && w->max_power_w > 0.0, "winch_fast.max_power_w must be > 0, got %g",
          w->max_power_w);
    CHECK(isfinite(w->tension_gain_mps_per_n) && w->tension_gain_mps_per_n > 0.0,
          "winch_fast.tension_gain_mps_per_n must be > 0, got %g", w->tension_gain_mps_per_n);
    return 0;
}

static void load(const cs_system_model_t *m, const double *x, cs_part_io_t *io)
{
    cs__winch_slice_load(x, io);
    /* in tension mode the drive's own loop sets its rate command from the
     * line's tension: the same lag and limits then act on it */
    const double cmd = io->cmd->drive_tension_mode ? m->winch_fast.tension_gain_mps_per_n *
                                                         (io->line_tension_n - io->cmd->sheave_tension_cmd_n)
                                                   : io->cmd->payout_rate_cmd_mps;
    io->scope_acc_mps2 = cs_winch_fast_accel(&m->winch_fast, io->scope_rate_mps, cmd, io->line_tension_n);
}

static const cs_part_column_t COLUMNS[] = {{"winch_power_w", cs__winch_slice_power_w}};

const cs_part_t cs_part_winch_fast = {
    .name = "fast",
    .role = CS_PART_WINCH,
    .section = "winch",
    .params_offset = offsetof(cs_system_model_t, winch_fast),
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
    .columns = COLUMNS,
    .n_columns = sizeof COLUMNS / sizeof COLUMNS[0],
};
