/* The ideal tension-regulating winch (cablesim/winch_ideal.h) as a part: the
 * winches' slice [scope, payout rate], the drum a pure torque source in
 * tension mode with no limit and no rate loop (its derivation:
 * sim/src/system/README.md, "The ideal winch"). The best a winch can do on
 * a given geometry. */
#include <math.h>
#include <stddef.h>

#include "cablesim/sys_part.h"
#include "sys_err.h"
#include "winch_slice.h"

double cs_winch_ideal_accel(const cs_winch_ideal_model_t *m, int tension_mode, double line_tension_n,
                            double tension_set_n, double rate_mps, double rate_cmd_mps, double dt_s)
{
    return tension_mode ? (line_tension_n - tension_set_n) / m->drum_mass_kg
                        : (rate_cmd_mps - rate_mps) / dt_s;
}

#define P(f) offsetof(cs_system_model_t, winch_ideal.f)
static const cs_key_row_t KEYS[] = {
    {"winch", "ideal_drum_mass_kg", CS_KEY_DOUBLE, P(drum_mass_kg), 0, 1e4, 1, 0},
};
#undef P

static void defaults(cs_system_model_t *m)
{
    /* sim/PARAMETERS.md, "The ideal winch": the results of sea state 4 move
     * less than 1 % below it at dt 5 ms */
    m->winch_ideal = (cs_winch_ideal_model_t){.drum_mass_kg = 5.0};
}

static int check(const cs_system_model_t *m, char *err, size_t err_len)
{
    const double mass = m->winch_ideal.drum_mass_kg;
    CHECK(isfinite(mass) && mass > 0.0, "winch_ideal.drum_mass_kg must be > 0, got %g", mass);
    return 0;
}

static void load(const cs_system_model_t *m, const double *x, cs_part_io_t *io)
{
    cs__winch_slice_load(x, io);
    io->scope_acc_mps2 = cs_winch_ideal_accel(&m->winch_ideal, io->cmd->drive_tension_mode,
                                              io->line_tension_n, io->cmd->sheave_tension_cmd_n,
                                              io->scope_rate_mps, io->cmd->payout_rate_cmd_mps, m->dt_s);
}

/* the power at the line, T v (W), as last observed: what a real drive would need */
static double power_w(const cs_system_model_t *m, const cs_system_obs_t *o)
{
    (void)m;
    return o->tow_tension_n * fabs(o->payout_rate_mps);
}
static const cs_part_column_t COLUMNS[] = {{"winch_power_w", power_w}};

const cs_part_t cs_part_winch_ideal = {
    .name = "ideal",
    .role = CS_PART_WINCH,
    .section = "winch",
    .params_offset = offsetof(cs_system_model_t, winch_ideal),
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
