/* The ship as a part (sys_part.h): its slice [x, y, heading, yaw rate,
 * speed], its keys, defaults and check; its tow point, with the sea's motion
 * (waves.h), is the cable's root. The models themselves: ship.c. */
#include <math.h>
#include <stddef.h>

#include "cablesim/sys_part.h"
#include "sys_err.h"

#define DEG_RAD (3.14159265358979323846 / 180.0)

enum { X_M, Y_M, PSI_RAD, R_RPS, V_MPS, N_STATES };

#define P(f) offsetof(cs_system_model_t, ship.f)
static const cs_key_row_t KEYS[] = {
    {"ship", "speed_time_constant_s", CS_KEY_DOUBLE, P(speed_time_constant_s), 0, 1e4, 1, 0},
    {"ship", "tow_point_m", CS_KEY_VEC3, P(tow_point_m), -1e3, 1e3, 0, 0},
    /* yaw (sim/src/system/README.md "Ship and vehicle in 3-D"); headings from
     * +x, positive toward +y (port), not wrapped */
    {"ship", "heading_deg", CS_KEY_DEG, P(heading0_rad), -720, 720, 0, 0},
    {"ship", "yaw_time_constant_s", CS_KEY_DOUBLE, P(yaw_time_constant_s), 0, 1e3, 1, 0},
    {"ship", "max_turn_rate_dps", CS_KEY_DEG, P(max_turn_rate_rps), 0, 30, 1, 0},
    {"ship", "heading_gain_per_s", CS_KEY_DOUBLE, P(heading_gain_per_s), 0, 100, 1, 0},
};
#undef P

static void defaults(cs_system_model_t *m)
{
    m->ship = (cs_ship_model_t){.speed_time_constant_s = 30.0,
                                .tow_point_m = {-30.0, 0.0, 0.0},
                                .yaw_time_constant_s = 10.0,
                                .max_turn_rate_rps = 0.2 * DEG_RAD,
                                .heading_gain_per_s = 1.0 / 40.0,
                                .heading0_rad = 0.0};
}

static int pos_finite(double v)
{
    return isfinite(v) && v > 0.0;
}

static int check(const cs_system_model_t *sm, char *err, size_t err_len)
{
    const cs_ship_model_t *m = &sm->ship;
    CHECK(pos_finite(m->speed_time_constant_s), "ship.speed_time_constant_s must be > 0, got %g",
          m->speed_time_constant_s);
    for (int i = 0; i < 3; i++)
        CHECK(isfinite(m->tow_point_m[i]), "ship.tow_point_m[%d] is not finite", i);
    CHECK(m->tow_point_m[2] <= 0.0, "ship.tow_point_m[2] must be <= 0 (the cable is all submerged)");
    CHECK(pos_finite(m->yaw_time_constant_s), "ship.yaw_time_constant_s must be > 0, got %g",
          m->yaw_time_constant_s);
    CHECK(pos_finite(m->max_turn_rate_rps), "ship.max_turn_rate_rps must be > 0, got %g",
          m->max_turn_rate_rps);
    CHECK(pos_finite(m->heading_gain_per_s), "ship.heading_gain_per_s must be > 0, got %g",
          m->heading_gain_per_s);
    CHECK(isfinite(m->heading0_rad) && fabs(m->heading0_rad) <= 4.0 * 3.14159265358979323846,
          "ship.heading0_rad must be finite and within +-4 pi, got %g", m->heading0_rad);
    return 0;
}

static int n_states(const cs_system_model_t *m)
{
    (void)m;
    return N_STATES;
}

/* The sea's motion of the tow point (waves.h), rotated from the ship's frame
 * (surge along its heading) into the inertial one. The wave motion is small
 * against the lever arm: its part of the rotating frame's terms is left
 * out. */
static void add_waves(const cs_system_model_t *m, cs_part_io_t *io)
{
    const double heading = io->ship.heading_rad;
    const double c = cos(heading), sn = sin(heading);
    const double *pos = io->ship.pos_m, vel[2] = {io->ship.speed_mps * c, io->ship.speed_mps * sn};
    cs_wave_motion_t w;
    cs_waves_tow_motion(io->waves, io->t_s, pos, vel, heading, m->ship.tow_point_m, &w);
    io->tow_pos_m[0] += c * w.disp_m[0];
    io->tow_pos_m[1] += sn * w.disp_m[0];
    io->tow_pos_m[2] += w.disp_m[2];
    io->tow_vel_mps[0] += c * w.vel_mps[0];
    io->tow_vel_mps[1] += sn * w.vel_mps[0];
    io->tow_vel_mps[2] += w.vel_mps[2];
    io->tow_acc_mps2[0] += c * w.acc_mps2[0];
    io->tow_acc_mps2[1] += sn * w.acc_mps2[0];
    io->tow_acc_mps2[2] += w.acc_mps2[2];
    io->wave_elevation_m = w.elevation_m;
}

static void load(const cs_system_model_t *m, const double *x, cs_part_io_t *io)
{
    cs_ship_state_t *sh = &io->ship;
    sh->pos_m[0] = x[X_M];
    sh->pos_m[1] = x[Y_M];
    sh->heading_rad = x[PSI_RAD];
    sh->yaw_rate_rps = x[R_RPS];
    sh->speed_mps = x[V_MPS];
    io->ship_speed_acc_mps2 = cs_ship_accel(&m->ship, x[V_MPS], io->cmd->ship_speed_cmd_mps);
    io->ship_yaw_acc_rps2 =
        cs_ship_yaw_accel(&m->ship, sh->heading_rad, sh->yaw_rate_rps, io->ship_heading_cmd_rad,
                          cs_ship_turn_limit(&m->ship, io->cmd->ship_turn_rate_max_rps));
    cs_ship_tow_kinematics(&m->ship, sh, io->ship_speed_acc_mps2, io->ship_yaw_acc_rps2, io->tow_pos_m,
                           io->tow_vel_mps, io->tow_acc_mps2);
    io->wave_elevation_m = 0.0;
    if (io->waves)
        add_waves(m, io);
}

static void store(const cs_system_model_t *m, const cs_part_io_t *io, double *x)
{
    (void)m;
    x[X_M] = io->ship.pos_m[0];
    x[Y_M] = io->ship.pos_m[1];
    x[PSI_RAD] = io->ship.heading_rad;
    x[R_RPS] = io->ship.yaw_rate_rps;
    x[V_MPS] = io->ship.speed_mps;
}

static void deriv(const cs_system_model_t *m, const double *x, const cs_part_io_t *io, double *dx)
{
    (void)m;
    dx[X_M] = x[V_MPS] * cos(io->ship.heading_rad);
    dx[Y_M] = x[V_MPS] * sin(io->ship.heading_rad);
    dx[V_MPS] = io->ship_speed_acc_mps2;
    dx[PSI_RAD] = io->ship.yaw_rate_rps;
    dx[R_RPS] = io->ship_yaw_acc_rps2;
}

/* The rates first, then heading and position from the new ones. */
static void advance(double *x, const double *dx, double h)
{
    x[V_MPS] += h * dx[V_MPS];
    x[R_RPS] += h * dx[R_RPS];
    x[PSI_RAD] += h * x[R_RPS];
    x[X_M] += h * (x[V_MPS] * cos(x[PSI_RAD]));
    x[Y_M] += h * (x[V_MPS] * sin(x[PSI_RAD]));
}

/* The start: at the origin on heading 0 (the system turns the whole start
 * onto heading0), at its speed, not turning. */
static int trim(const cs_system_model_t *m, const cs_part_trim_t *t, double *x, char *err, size_t err_len)
{
    (void)m;
    (void)err;
    (void)err_len;
    for (int i = 0; i < N_STATES; i++)
        x[i] = 0.0;
    x[V_MPS] = t->ship_speed_mps;
    return 0;
}

static void tow_point(const cs_system_model_t *m, double p[3])
{
    for (int i = 0; i < 3; i++)
        p[i] = m->ship.tow_point_m[i];
}

const cs_part_t cs_part_ship = {
    .name = "paper",
    .role = CS_PART_SHIP,
    .section = "ship",
    .params_offset = offsetof(cs_system_model_t, ship),
    .keys = KEYS,
    .n_keys = sizeof KEYS / sizeof KEYS[0],
    .defaults = defaults,
    .check = check,
    .n_states = n_states,
    .load = load,
    .store = store,
    .deriv = deriv,
    .advance = advance,
    .trim = trim,
    .tow_point = tow_point,
};
