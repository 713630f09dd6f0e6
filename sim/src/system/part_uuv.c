/* The vehicle as a part (sys_part.h, Fig. 5 with heading and sway): its
 * slice [position, velocity, speed integral, depth integral, heading, sway
 * integral] (cs_uuv_state_t's order), its keys, defaults and check, its
 * acceleration at the tip with its Jacobian for the lambda solve, its trim
 * for the steady start and what its steady tow takes. The models
 * themselves: vehicles.c; its guidance: guidance.c. */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include "cablesim/sys_part.h"
#include "sys_err.h"

#define FT_M 0.3048
#define LBF_N 4.448222
#define DEG_RAD (3.14159265358979323846 / 180.0)

enum { POS_M = 0, VEL_MPS = 3, SPEED_INT = 6, DEPTH_INT = 7, PSI_RAD = 8, SWAY_INT = 9, N_STATES = 10 };

#define P(f) offsetof(cs_system_model_t, uuv.f)
static const cs_key_row_t KEYS[] = {
    {"uuv", "mass_kg", CS_KEY_DOUBLE, P(mass_kg), 0, 1e6, 1, 0},
    {"uuv", "added_mass_kg", CS_KEY_DOUBLE, P(added_mass_kg), 0, 1e6, 0, 0},
    {"uuv", "max_thrust_n", CS_KEY_DOUBLE, P(max_thrust_n), 0, 1e6, 1, 0},
    {"uuv", "max_reverse_thrust_n", CS_KEY_DOUBLE, P(max_reverse_thrust_n), 0, 1e6, 0, 0},
    {"uuv", "lateral_drag_coeff_n_per_mps2", CS_KEY_DOUBLE, P(lateral_drag_coeff_n_per_mps2), 0, 1e6, 0, 0},
    {"uuv", "tension_feedforward", CS_KEY_DOUBLE, P(tension_feedforward), 0, 1, 0, 0},
    {"uuv", "antiwindup_time_s", CS_KEY_DOUBLE, P(antiwindup_time_s), 0, 1e4, 1, 0},
    {"uuv", "drag_coeff_n_per_mps2", CS_KEY_DOUBLE, P(drag_coeff_n_per_mps2), 0, 1e6, 1, 0},
    {"uuv", "speed_kp", CS_KEY_DOUBLE, P(speed_kp), 0, 1e7, 0, 0},
    {"uuv", "speed_ki", CS_KEY_DOUBLE, P(speed_ki), 0, 1e7, 0, 0},
    {"uuv", "max_vertical_force_n", CS_KEY_DOUBLE, P(max_vertical_force_n), 0, 1e6, 1, 0},
    {"uuv", "depth_kp", CS_KEY_DOUBLE, P(depth_kp), 0, 1e7, 0, 0},
    {"uuv", "depth_kd", CS_KEY_DOUBLE, P(depth_kd), 0, 1e7, 0, 0},
    {"uuv", "depth_ki", CS_KEY_DOUBLE, P(depth_ki), 0, 1e7, 0, 0},
    {"uuv", "vertical_drag_coeff_n_per_mps2", CS_KEY_DOUBLE, P(vertical_drag_coeff_n_per_mps2), 0, 1e6, 0, 0},
    {"uuv", "max_sway_force_n", CS_KEY_DOUBLE, P(max_sway_force_n), 0, 1e6, 1, 0},
    {"uuv", "sway_kp", CS_KEY_DOUBLE, P(sway_kp), 0, 1e7, 0, 0},
    {"uuv", "sway_kd", CS_KEY_DOUBLE, P(sway_kd), 0, 1e7, 0, 0},
    {"uuv", "sway_ki", CS_KEY_DOUBLE, P(sway_ki), 0, 1e7, 0, 0},
    {"uuv", "heading_gain_per_s", CS_KEY_DOUBLE, P(heading_gain_per_s), 0, 100, 1, 0},
    {"uuv", "max_turn_rate_dps", CS_KEY_DEG, P(max_turn_rate_rps), 0, 90, 1, 0},
    {"uuv", "max_crab_deg", CS_KEY_DEG, P(max_crab_rad), 0, 89, 0, 0},
    {"uuv", "los_lookahead_m", CS_KEY_DOUBLE, P(los_lookahead_m), 0, 1e5, 1, 0},
    {"uuv", "chord_radius_ratio", CS_KEY_DOUBLE, P(chord_radius_ratio), 0, 10, 0, 0},
    {"uuv", "chord_speed_ratio", CS_KEY_DOUBLE, P(chord_speed_ratio), 1, 2, 1, 0},
};
#undef P

static void defaults(cs_system_model_t *m)
{
    /* Calibration (paper Sec. III.B): top speed 7.5 ft/s under a 70 lb pull. */
    const double drag = 34.0, v_top = 7.5 * FT_M, pull = 70.0 * LBF_N;
    m->uuv = (cs_uuv_model_t){
        .mass_kg = 300.0,
        .added_mass_kg = 60.0,
        .max_thrust_n = drag * v_top * v_top + pull,
        .max_reverse_thrust_n = 200.0,
        .drag_coeff_n_per_mps2 = drag,
        .speed_kp = 600.0,
        .speed_ki = 150.0,
        .max_vertical_force_n = 500.0,
        .depth_kp = 300.0,
        .depth_kd = 1200.0,
        .depth_ki = 20.0,
        .vertical_drag_coeff_n_per_mps2 = 400.0,
        .lateral_drag_coeff_n_per_mps2 = 400.0,
        .tension_feedforward = 0.5,
        .antiwindup_time_s = 2.0,
        .max_sway_force_n = 400.0,
        .sway_kp = 40.0,
        .sway_kd = 400.0,
        .sway_ki = 1.0,
        .heading_gain_per_s = 0.5,
        .max_turn_rate_rps = 3.0 * DEG_RAD,
        .max_crab_rad = 30.0 * DEG_RAD,
        .los_lookahead_m = 100.0,
        .chord_radius_ratio = 0.0,
        .chord_speed_ratio = 1.1,
    };
}

static int pos_finite(double v)
{
    return isfinite(v) && v > 0.0;
}

static int nonneg_finite(double v)
{
    return isfinite(v) && v >= 0.0;
}

static int check(const cs_system_model_t *m, char *err, size_t err_len)
{
    const cs_uuv_model_t *u = &m->uuv;
    CHECK(pos_finite(u->mass_kg), "uuv.mass_kg must be > 0, got %g", u->mass_kg);
    CHECK(nonneg_finite(u->added_mass_kg), "uuv.added_mass_kg must be >= 0, got %g", u->added_mass_kg);
    CHECK(pos_finite(u->max_thrust_n), "uuv.max_thrust_n must be > 0, got %g", u->max_thrust_n);
    CHECK(nonneg_finite(u->max_reverse_thrust_n), "uuv.max_reverse_thrust_n must be >= 0, got %g",
          u->max_reverse_thrust_n);
    CHECK(pos_finite(u->drag_coeff_n_per_mps2), "uuv.drag_coeff_n_per_mps2 must be > 0, got %g",
          u->drag_coeff_n_per_mps2);
    CHECK(nonneg_finite(u->speed_kp), "uuv.speed_kp must be >= 0, got %g", u->speed_kp);
    CHECK(nonneg_finite(u->speed_ki), "uuv.speed_ki must be >= 0, got %g", u->speed_ki);
    CHECK(pos_finite(u->max_vertical_force_n), "uuv.max_vertical_force_n must be > 0, got %g",
          u->max_vertical_force_n);
    CHECK(nonneg_finite(u->depth_kp), "uuv.depth_kp must be >= 0, got %g", u->depth_kp);
    CHECK(nonneg_finite(u->depth_kd), "uuv.depth_kd must be >= 0, got %g", u->depth_kd);
    CHECK(nonneg_finite(u->depth_ki), "uuv.depth_ki must be >= 0, got %g", u->depth_ki);
    CHECK(nonneg_finite(u->vertical_drag_coeff_n_per_mps2),
          "uuv.vertical_drag_coeff_n_per_mps2 must be >= 0");
    CHECK(nonneg_finite(u->lateral_drag_coeff_n_per_mps2), "uuv.lateral_drag_coeff_n_per_mps2 must be >= 0");
    CHECK(isfinite(u->tension_feedforward) && u->tension_feedforward >= 0.0 && u->tension_feedforward < 1.0,
          "uuv.tension_feedforward must be in [0, 1) (1 makes the vehicle rigid and lambda indeterminate "
          "on a straight cable), got %g",
          u->tension_feedforward);
    CHECK(pos_finite(u->antiwindup_time_s), "uuv.antiwindup_time_s must be > 0, got %g",
          u->antiwindup_time_s);
    CHECK(pos_finite(u->max_sway_force_n), "uuv.max_sway_force_n must be > 0, got %g", u->max_sway_force_n);
    CHECK(nonneg_finite(u->sway_kp), "uuv.sway_kp must be >= 0, got %g", u->sway_kp);
    CHECK(nonneg_finite(u->sway_kd), "uuv.sway_kd must be >= 0, got %g", u->sway_kd);
    CHECK(nonneg_finite(u->sway_ki), "uuv.sway_ki must be >= 0, got %g", u->sway_ki);
    CHECK(pos_finite(u->heading_gain_per_s), "uuv.heading_gain_per_s must be > 0, got %g",
          u->heading_gain_per_s);
    CHECK(pos_finite(u->max_turn_rate_rps), "uuv.max_turn_rate_rps must be > 0, got %g",
          u->max_turn_rate_rps);
    CHECK(nonneg_finite(u->max_crab_rad) && u->max_crab_rad < 0.5 * 3.14159265358979323846,
          "uuv.max_crab_rad must be in [0, pi/2), got %g", u->max_crab_rad);
    CHECK(pos_finite(u->los_lookahead_m), "uuv.los_lookahead_m must be > 0, got %g", u->los_lookahead_m);
    CHECK(isfinite(u->chord_radius_ratio) && u->chord_radius_ratio >= 0.0 && u->chord_radius_ratio <= 10.0,
          "uuv.chord_radius_ratio must be in [0, 10], got %g", u->chord_radius_ratio);
    CHECK(isfinite(u->chord_speed_ratio) && u->chord_speed_ratio > 1.0 && u->chord_speed_ratio <= 2.0,
          "uuv.chord_speed_ratio must be in (1, 2], got %g", u->chord_speed_ratio);
    return 0;
}

static int n_states(const cs_system_model_t *m)
{
    (void)m;
    return N_STATES;
}

static void load(const cs_system_model_t *m, const double *x, cs_part_io_t *io)
{
    (void)m;
    cs_uuv_state_t *u = &io->uuv;
    memcpy(u->pos_m, x + POS_M, sizeof u->pos_m);
    memcpy(u->vel_mps, x + VEL_MPS, sizeof u->vel_mps);
    u->speed_int_m = x[SPEED_INT];
    u->depth_int_ms = x[DEPTH_INT];
    u->heading_rad = x[PSI_RAD];
    u->sway_int_ms = x[SWAY_INT];
}

static void store(const cs_system_model_t *m, const cs_part_io_t *io, double *x)
{
    (void)m;
    const cs_uuv_state_t *u = &io->uuv;
    memcpy(x + POS_M, u->pos_m, sizeof u->pos_m);
    memcpy(x + VEL_MPS, u->vel_mps, sizeof u->vel_mps);
    x[SPEED_INT] = u->speed_int_m;
    x[DEPTH_INT] = u->depth_int_ms;
    x[PSI_RAD] = u->heading_rad;
    x[SWAY_INT] = u->sway_int_ms;
}

static void deriv(const cs_system_model_t *m, const double *x, const cs_part_io_t *io, double *dx)
{
    (void)m;
    (void)x;
    const cs_uuv_out_t *o = &io->uuv_out;
    memcpy(dx + POS_M, io->uuv.vel_mps, 3 * sizeof(double));
    memcpy(dx + VEL_MPS, o->acc_mps2, 3 * sizeof(double));
    dx[SPEED_INT] = o->speed_int_rate;
    dx[DEPTH_INT] = o->depth_int_rate;
    dx[PSI_RAD] = o->heading_rate_rps;
    dx[SWAY_INT] = o->sway_int_rate;
}

/* velocities first, positions from the new ones; the loops' integrators and
 * the heading with their rates */
static void advance(double *x, const double *dx, double h)
{
    for (int i = 0; i < 3; i++) {
        x[VEL_MPS + i] += h * dx[VEL_MPS + i];
        x[POS_M + i] += h * x[VEL_MPS + i];
    }
    x[SPEED_INT] += h * dx[SPEED_INT];
    x[DEPTH_INT] += h * dx[DEPTH_INT];
    x[PSI_RAD] += h * dx[PSI_RAD];
    x[SWAY_INT] += h * dx[SWAY_INT];
}

/* h > 0: the vehicle's own damping (drag, the loops' D terms) at the step's
 * end, a = a(v + h a), each limiter on the branch of the step's end demand:
 * a(lambda) stays continuous (deciding the branch at the start made it jump
 * at the limit, where the Newton then had no root). */
static void tip_accel(const cs_system_model_t *m, const cs_part_io_t *io, const double l[3], double h,
                      cs_uuv_out_t *out)
{
    cs_uuv_eval_implicit(&m->uuv, &io->uuv, &io->uuv_ref, l, h, out);
}

/* Heads for its reference (the crab in a current); without a tip force the
 * thrust balancing the hull's drag at the ship's speed, with one every
 * channel in equilibrium (cs_uuv_trim). */
static int trim(const cs_system_model_t *m, const cs_part_trim_t *t, double *x, char *err, size_t err_len)
{
    const cs_uuv_model_t *u = &m->uuv;
    if (!t->lambda_n) {
        const double v = t->ship_speed_mps;
        if (u->speed_ki > 0.0)
            x[SPEED_INT] = u->drag_coeff_n_per_mps2 * v * fabs(v) / u->speed_ki;
        x[PSI_RAD] = cs_uuv_heading_ref(u, t->uuv_ref);
        return 0;
    }
    x[PSI_RAD] = cs_uuv_heading_ref(u, t->uuv_ref);
    cs_part_io_t io;
    load(m, x, &io);
    double f[3];
    /* The speed loop's measure is the ground speed along the track, V at
     * rest in the ship's frame, crabbed or not: the command stays V. */
    switch (cs_uuv_trim(u, &io.uuv, t->uuv_ref, t->lambda_n, f)) {
    case 1:
        set_err(err, err_len, "the steady state needs %.1f N of thrust; the vehicle has %.1f..%.1f N", f[0],
                -u->max_reverse_thrust_n, u->max_thrust_n);
        return -1;
    case 2:
        set_err(err, err_len, "the steady state needs %.1f N of vertical force; the vehicle has %.1f N", f[2],
                u->max_vertical_force_n);
        return -1;
    case 3:
        set_err(err, err_len,
                "the steady state needs %.1f N of sway force to hold the track; the vehicle has %.1f N", f[1],
                u->max_sway_force_n);
        return -1;
    case 4:
        set_err(err, err_len, "a steady state needs integral action (uuv.speed_ki, uuv.depth_ki > 0)");
        return -1;
    case 5:
        set_err(err, err_len,
                "holding the track takes a steady %.1f N of sway force: it needs uuv.sway_ki > 0", f[1]);
        return -1;
    default:
        break;
    }
    x[SPEED_INT] = io.uuv.speed_int_m;
    x[DEPTH_INT] = io.uuv.depth_int_ms;
    x[SWAY_INT] = io.uuv.sway_int_ms;
    return 0;
}

int cs_uuv_holds_track(const cs_uuv_model_t *u)
{
    return u->max_sway_force_n > 0.0 && (u->sway_kp > 0.0 || u->sway_ki > 0.0);
}

static int holds_track(const cs_system_model_t *m)
{
    return cs_uuv_holds_track(&m->uuv);
}

static double inertia_kg(const cs_system_model_t *m)
{
    return m->uuv.mass_kg + m->uuv.added_mass_kg;
}

/* The vehicle at rest in the ship's frame. On its track: as the time-domain
 * vehicle in steady state (cs_uuv_trim), heading on the track plus its crab
 * into the current at the vehicle, thrust and sway force against the hull's
 * drag through the water and the cable's pull, the depth channel carrying
 * the cable's vertical pull. Without lateral control: thrust against hull
 * drag at the ship's speed plus the cable's pull. */
static int steady(const cs_system_model_t *m, const cs_part_steady_t *in, cs_steady_result_t *r)
{
    const cs_uuv_model_t *u = &m->uuv;
    const double V = in->ship_speed_mps, T0 = in->tension_n;
    const int track = cs_uuv_holds_track(u);
    r->holds_track = track;
    if (track) {
        cs_uuv_state_t us = {.pos_m = {0.0, in->lateral_offset_m, -in->depth_m}, .vel_mps = {V, 0.0, 0.0}};
        cs_uuv_ref_t ur = {.speed_cmd_mps = V, .depth_cmd_m = in->depth_m, .track_heading_rad = 0.0};
        memcpy(ur.current_mps, in->water_mps, sizeof ur.current_mps);
        /* the speed loop's measure, the ground speed along the track, is V
         * (the ship's pace) crabbed or not: the command V, its crab */
        us.heading_rad = cs_uuv_heading_ref(u, &ur);
        double f[3];
        (void)cs_uuv_trim(u, &us, &ur, r->lambda_n, f);
        r->thrust_n = f[0];
        r->sway_force_n = f[1];
        r->vertical_force_n = f[2];
        r->heading_deg = us.heading_rad * 180.0 / 3.14159265358979323846;
    } else {
        r->thrust_n = u->drag_coeff_n_per_mps2 * V * fabs(V) + r->lambda_n[0];
        r->vertical_force_n = r->lambda_n[2];
    }
    char *why = r->reason;
    const size_t len = sizeof r->reason;
    if (r->thrust_n > u->max_thrust_n) {
        set_err(why, len,
                "holding %.1f N at %.3f m/s (%.2f ft/s) needs %.1f N of thrust; the vehicle has %.1f N", T0,
                V, V / FT_M, r->thrust_n, u->max_thrust_n);
        return 1;
    }
    if (r->thrust_n < -u->max_reverse_thrust_n) {
        set_err(why, len, "holding %.1f N at %.3f m/s needs %.1f N of reverse thrust; the vehicle has %.1f N",
                T0, V, -r->thrust_n, u->max_reverse_thrust_n);
        return 1;
    }
    if (fabs(r->vertical_force_n) > u->max_vertical_force_n) {
        set_err(why, len,
                "holding %.1f N with the cable %.1f deg from the horizontal at the vehicle needs %.1f N of "
                "vertical force; the vehicle has %.1f N",
                T0, r->tip_angle_deg, fabs(r->vertical_force_n), u->max_vertical_force_n);
        return 1;
    }
    char what[80];
    if (in->water_mps[1] != 0.0 || in->lateral_offset_m == 0.0)
        snprintf(what, sizeof what, "holding the track against a %.2f m/s cross current",
                 fabs(in->water_mps[1]));
    else
        snprintf(what, sizeof what, "holding the track %.1f m to %s of the ship's",
                 fabs(in->lateral_offset_m), in->lateral_offset_m > 0.0 ? "port" : "starboard");
    if (track && fabs(r->sway_force_n) > u->max_sway_force_n) {
        set_err(why, len,
                "%s needs %.1f N of sway force (the cable pulls %.1f N across it); the vehicle has %.1f N",
                what, fabs(r->sway_force_n), fabs(r->lambda_n[1]), u->max_sway_force_n);
        return 1;
    }
    if (track && r->sway_force_n != 0.0 && !(u->sway_ki > 0.0)) {
        set_err(why, len,
                "%s takes a steady %.1f N of sway force: it needs integral action (uuv.sway_ki > 0)", what,
                fabs(r->sway_force_n));
        return 1;
    }
    return 0;
}

const cs_part_t cs_part_uuv = {
    .name = "paper",
    .role = CS_PART_VEHICLE,
    .section = "uuv",
    .params_offset = offsetof(cs_system_model_t, uuv),
    .keys = KEYS,
    .n_keys = sizeof KEYS / sizeof KEYS[0],
    .defaults = defaults,
    .check = check,
    .n_states = n_states,
    .load = load,
    .store = store,
    .deriv = deriv,
    .advance = advance,
    .tip_accel = tip_accel,
    .trim = trim,
    .holds_track = holds_track,
    .inertia_kg = inertia_kg,
    .steady = steady,
};
