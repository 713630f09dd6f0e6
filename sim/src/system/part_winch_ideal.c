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

double cs_winch_ideal_copy_rate(const double v_mps[3], const double from_m[3], const double to_m[3],
                                double angle_rad)
{
    const double dx = to_m[0] - from_m[0], dy = to_m[1] - from_m[1], h = hypot(dx, dy);
    if (!(h > 0.0))
        return 0.0;
    const double u[3] = {cos(angle_rad) * dx / h, cos(angle_rad) * dy / h, -sin(angle_rad)};
    return -(v_mps[0] * u[0] + v_mps[1] * u[1] + v_mps[2] * u[2]);
}

#define P(f) offsetof(cs_system_model_t, winch_ideal.f)
static const cs_key_row_t KEYS[] = {
    {"winch", "ideal_drum_mass_kg", CS_KEY_DOUBLE, P(drum_mass_kg), 0, 1e4, 1, 0},
    {"winch", "ideal_copy_motion", CS_KEY_INT, P(copy_motion), 0, 1, 0, 0},
    {"winch", "ideal_copy_angle_deg", CS_KEY_DEG, P(copy_angle_rad), 0, 90, 0, 0},
};
#undef P

static void defaults(cs_system_model_t *m)
{
    /* sim/PARAMETERS.md, "The ideal winch": the results of sea state 4 move
     * less than 1 % below it at dt 5 ms */
    m->winch_ideal = (cs_winch_ideal_model_t){.drum_mass_kg = 5.0, .copy_motion = 0, .copy_angle_rad = 0.0};
}

static int check(const cs_system_model_t *m, char *err, size_t err_len)
{
    const double mass = m->winch_ideal.drum_mass_kg;
    CHECK(isfinite(mass) && mass > 0.0, "winch_ideal.drum_mass_kg must be > 0, got %g", mass);
    const cs_winch_ideal_model_t *w = &m->winch_ideal;
    CHECK(w->copy_motion == 0 || w->copy_motion == 1, "winch_ideal.copy_motion must be 0 or 1, got %d",
          w->copy_motion);
    CHECK(isfinite(w->copy_angle_rad) && w->copy_angle_rad >= 0.0 && w->copy_angle_rad <= 1.5707963267948966,
          "winch_ideal.copy_angle_rad must be in [0, pi/2], got %g", w->copy_angle_rad);
    return 0;
}

static void load(const cs_system_model_t *m, const double *x, cs_part_io_t *io)
{
    cs__winch_slice_load(x, io);
    const cs_winch_ideal_model_t *w = &m->winch_ideal;
    double cmd = io->cmd->payout_rate_cmd_mps;
    if (w->copy_motion && !io->cmd->drive_tension_mode) {
        /* the sheave's motion against the ship's steady way: what the sea adds */
        const double v[3] = {io->tow_vel_mps[0] - io->ship.speed_mps * cos(io->ship.heading_rad),
                             io->tow_vel_mps[1] - io->ship.speed_mps * sin(io->ship.heading_rad),
                             io->tow_vel_mps[2]};
        cmd += cs_winch_ideal_copy_rate(v, io->tow_pos_m, io->uuv.pos_m, w->copy_angle_rad);
    }
    io->scope_acc_mps2 =
        cs_winch_ideal_accel(w, io->cmd->drive_tension_mode, io->line_tension_n,
                             io->cmd->sheave_tension_cmd_n, io->scope_rate_mps, cmd, m->dt_s);
}

static const cs_part_column_t COLUMNS[] = {{"winch_power_w", cs__winch_slice_power_w}};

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
