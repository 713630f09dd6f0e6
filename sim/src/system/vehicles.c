/* The UUV's (Fig. 5, with heading and sway) right-hand sides. */
#include <math.h>

#include "cablesim/sys_parts.h"
#include "sys_math.h"

/* A channel's limiter with back-calculation anti-windup: the force, whether
 * it saturated, and its integrator's rate: the error, plus while saturated the
 * drive that brings the demand back to the limit (no reset windup); 0 for a
 * channel without an integrator (ki = 0). */
static double limit_channel(double demand, double lo, double hi, double err, double ki, double tau_s,
                            int *saturated, double *int_rate)
{
    const double force = clamp(demand, lo, hi);
    *saturated = force != demand;
    *int_rate = ki > 0.0 ? err + (force - demand) / (ki * tau_s) : 0.0;
    return force;
}

/* The vehicle's horizontal axes: e along its heading, n to port of it;
 * t_track along its track (the formation's line or turn path at the
 * vehicle), n_track to port of that. */
typedef struct {
    double c, s;        /* cos, sin of the heading */
    double sig, gam;    /* e . n_track = -(n . t_track), e . t_track = n . n_track */
    double lu, ln;      /* lambda along e, n */
    double ug;          /* ground velocity along t_track: the speed channel's measure */
    double ur, wr;      /* velocity through the water along e, n */
    double ct_rate_mps; /* the cross-track error's rate (ground velocity across the track) */
} axes_t;

static void axes(const cs_uuv_state_t *s, const cs_uuv_ref_t *r, const double l[3], axes_t *a)
{
    const double *v = s->vel_mps, *w = r->current_mps;
    a->c = cos(s->heading_rad);
    a->s = sin(s->heading_rad);
    const double ct = cos(r->track_heading_rad), st = sin(r->track_heading_rad);
    a->sig = -a->c * st + a->s * ct;
    a->gam = a->s * st + a->c * ct;
    a->lu = l[0] * a->c + l[1] * a->s;
    a->ln = -l[0] * a->s + l[1] * a->c;
    /* The speed along the path, not along the heading: crabbed into a
     * current the vehicle then keeps pace with the formation (on a track
     * along +x, ct = 1 and st = 0 exactly, so this is v[0] as before). */
    a->ug = v[0] * ct + v[1] * st;
    const double rx = v[0] - w[0], ry = v[1] - w[1];
    a->ur = rx * a->c + ry * a->s;
    a->wr = -rx * a->s + ry * a->c;
    a->ct_rate_mps = -v[0] * st + v[1] * ct;
}

/* The demands before the limiters (fu, fn: the cable's force on the vehicle
 * along e and n, part of it fed forward). */
static double speed_demand(const cs_uuv_model_t *m, const cs_uuv_state_t *s, const cs_uuv_ref_t *r,
                           const axes_t *a)
{
    const double fu = -a->lu;
    return m->speed_kp * (r->speed_cmd_mps - a->ug) + m->speed_ki * s->speed_int_m -
           m->tension_feedforward * fu;
}

static double sway_demand(const cs_uuv_model_t *m, const cs_uuv_state_t *s, const cs_uuv_ref_t *r,
                          const axes_t *a)
{
    const double fn = -a->ln;
    return m->sway_kp * (-r->cross_track_m) - m->sway_kd * a->ct_rate_mps + m->sway_ki * s->sway_int_ms -
           m->tension_feedforward * fn;
}

static double depth_demand(const cs_uuv_model_t *m, const cs_uuv_state_t *s, const cs_uuv_ref_t *r,
                           const double l[3])
{
    const double fz = -l[2];
    return m->depth_kp * (-r->depth_cmd_m - s->pos_m[2]) - m->depth_kd * s->vel_mps[2] +
           m->depth_ki * s->depth_int_ms - m->tension_feedforward * fz;
}

double cs_uuv_heading_ref(const cs_uuv_model_t *m, const cs_uuv_ref_t *r)
{
    /* Crab: the heading whose velocity through the water, at the commanded
     * speed, makes good the track over ground against the current at the
     * vehicle (its Doppler log measures both); the along-track part kept above
     * 0.1 m/s so that a current faster than the vehicle gives the largest
     * crab, not a reversal. Then the line-of-sight intercept of the track. */
    const double ct = cos(r->track_heading_rad), st = sin(r->track_heading_rad);
    const double wt = r->current_mps[0] * ct + r->current_mps[1] * st;
    const double wn = -r->current_mps[0] * st + r->current_mps[1] * ct;
    const double crab =
        clamp(atan2(-wn, fmax(r->speed_cmd_mps - wt, 0.1)), -m->max_crab_rad, m->max_crab_rad);
    return r->track_heading_rad + crab - atan(r->cross_track_m / m->los_lookahead_m);
}

/* Body-frame Jacobian [[A, 0], [C, B]] (u, n) to the inertial x-y block. */
static void jacobian_xy(const axes_t *a, double A, double B, double C, double dz, double J[9])
{
    const double c = a->c, s = a->s;
    J[0] = c * (c * A - s * C) + s * s * B;
    J[1] = s * (c * A - s * C) - s * c * B;
    J[3] = c * (s * A + c * C) - c * s * B;
    J[4] = s * (s * A + c * C) + c * c * B;
    J[2] = J[5] = J[6] = J[7] = 0.0;
    J[8] = dz;
}

static void to_inertial(const axes_t *a, double au, double an, double acc[3])
{
    acc[0] = au * a->c - an * a->s;
    acc[1] = au * a->s + an * a->c;
}

void cs_uuv_eval(const cs_uuv_model_t *m, const cs_uuv_state_t *s, const cs_uuv_ref_t *r,
                 const double lambda_n[3], cs_uuv_out_t *out)
{
    const double mass = m->mass_kg + m->added_mass_kg;
    const double ff = m->tension_feedforward;
    axes_t a;
    axes(s, r, lambda_n, &a);
    /* Cable force on the vehicle, along e and n and vertical. */
    const double fu = -a.lu, fn = -a.ln, fz = -lambda_n[2];
    const double *v = s->vel_mps;

    /* Speed channel: PI on the ground speed along the track (the path), the
     * thrust along the heading (crabbed, the speed through the water for the
     * same speed made good is 1/cos(crab) more), part of the measured cable
     * pull fed forward, thrust saturated both ways; the hull's drag on its
     * velocity through the water. */
    double ev = r->speed_cmd_mps - a.ug;
    double u = speed_demand(m, s, r, &a);
    const double thrust = limit_channel(u, -m->max_reverse_thrust_n, m->max_thrust_n, ev, m->speed_ki,
                                        m->antiwindup_time_s, &out->thrust_saturated, &out->speed_int_rate);
    out->thrust_n = thrust;
    const double au = (thrust - m->drag_coeff_n_per_mps2 * a.ur * fabs(a.ur) + fu) / mass;
    const double A = -(1.0 - (out->thrust_saturated ? 0.0 : ff)) / mass;

    /* Sway channel: PID on the cross-track error, a saturating force across
     * the heading, the same anti-windup. */
    double us = sway_demand(m, s, r, &a);
    const double fs =
        limit_channel(us, -m->max_sway_force_n, m->max_sway_force_n, -r->cross_track_m, m->sway_ki,
                      m->antiwindup_time_s, &out->sway_saturated, &out->sway_int_rate);
    out->sway_force_n = fs;
    const double an = (fs - m->lateral_drag_coeff_n_per_mps2 * a.wr * fabs(a.wr) + fn) / mass;
    const double B = -(1.0 - (out->sway_saturated ? 0.0 : ff)) / mass;
    to_inertial(&a, au, an, out->acc_mps2);

    /* Depth channel: PID on depth (z = -depth), saturated vertical force. */
    double ez = -r->depth_cmd_m - s->pos_m[2];
    double uz = depth_demand(m, s, r, lambda_n);
    const double fv = limit_channel(uz, -m->max_vertical_force_n, m->max_vertical_force_n, ez, m->depth_ki,
                                    m->antiwindup_time_s, &out->vertical_saturated, &out->depth_int_rate);
    out->vertical_force_n = fv;
    out->acc_mps2[2] = (fv - m->vertical_drag_coeff_n_per_mps2 * v[2] * fabs(v[2]) + fz) / mass;
    const double dz = -(1.0 - (out->vertical_saturated ? 0.0 : ff)) / mass;
    jacobian_xy(&a, A, B, 0.0, dz, out->dacc_dlambda);

    /* Heading: toward the reference at a limited rate (no integrator to wind up). */
    out->heading_rate_rps = clamp(m->heading_gain_per_s * (cs_uuv_heading_ref(m, r) - s->heading_rad),
                                  -m->max_turn_rate_rps, m->max_turn_rate_rps);
}

/* One channel of the implicit step: m a = clamp(u0 - g h a, lo, hi) + f0 - d h a,
 * u0 the loop's demand at the step's start, g >= 0 its gain on the velocity, f0
 * the other forces at the start (drag, the cable), d the drag's slope. The left
 * side grows with a and the right side does not, so the root is unique and
 * continuous in u0 and f0; the limiter's branch is the one the demand at the
 * step's end is on. The unsaturated candidate decides it: if its end demand
 * is past a limit, so is the root's. */
static void implicit_channel(double mass, double u0, double g, double lo, double hi, double f0, double d,
                             double h, double *acc, double *force, int *saturated)
{
    double a = (u0 + f0) / (mass + (g + d) * h);
    double u1 = u0 - g * h * a;
    *saturated = u1 > hi || u1 < lo;
    if (*saturated) {
        u1 = u1 > hi ? hi : lo;
        a = (u1 + f0) / (mass + d * h);
    }
    *acc = a;
    *force = u1;
}

void cs_uuv_eval_implicit(const cs_uuv_model_t *m, const cs_uuv_state_t *s, const cs_uuv_ref_t *r,
                          const double lambda_n[3], double h_s, cs_uuv_out_t *out)
{
    cs_uuv_eval(m, s, r, lambda_n, out);
    if (!(h_s > 0.0))
        return;
    const double mass = m->mass_kg + m->added_mass_kg;
    const double ff = m->tension_feedforward;
    const double *v = s->vel_mps;
    axes_t a;
    axes(s, r, lambda_n, &a);
    /* the demands at the step's start, before the limiters */
    const double u = speed_demand(m, s, r, &a), us = sway_demand(m, s, r, &a);
    const double uz = depth_demand(m, s, r, lambda_n);
    const double d0 = 2.0 * m->drag_coeff_n_per_mps2 * fabs(a.ur);
    const double d2 = 2.0 * m->vertical_drag_coeff_n_per_mps2 * fabs(v[2]);
    const double d1 = 2.0 * m->lateral_drag_coeff_n_per_mps2 * fabs(a.wr);
    /* Surge first: its measure, the speed along the track, changes by
     * gam a_u - sig a_n over the step; the part along e (gam > 0, the
     * heading within 90 deg of the track) is taken at the step's end, the
     * sway's part (sig, the crab's sine: small) explicitly, so the channel
     * keeps the form of implicit_channel (gam = 1 on a straight track with
     * no crab: the gain is speed_kp exactly). */
    double au, an;
    const double gu = m->speed_kp * fmax(a.gam, 0.0);
    implicit_channel(mass, u, gu, -m->max_reverse_thrust_n, m->max_thrust_n,
                     -m->drag_coeff_n_per_mps2 * a.ur * fabs(a.ur) - a.lu, d0, h_s, &au, &out->thrust_n,
                     &out->thrust_saturated);
    const double A = -(1.0 - (out->thrust_saturated ? 0.0 : ff)) /
                     (mass + ((out->thrust_saturated ? 0.0 : gu) + d0) * h_s);
    /* Sway: its damping acts on the rate across the track, sig a_u + gam a_n;
     * the surge's part is known, and only the part along n (gam > 0, the
     * heading within 90 deg of the track) is taken at the step's end, so the
     * channel keeps the form above (a heading across the track, mid-turn,
     * takes that damping explicitly). */
    const double gn = m->sway_kd * fmax(a.gam, 0.0);
    implicit_channel(mass, us - m->sway_kd * h_s * a.sig * au, gn, -m->max_sway_force_n, m->max_sway_force_n,
                     -m->lateral_drag_coeff_n_per_mps2 * a.wr * fabs(a.wr) - a.ln, d1, h_s, &an,
                     &out->sway_force_n, &out->sway_saturated);
    const double den_n = mass + ((out->sway_saturated ? 0.0 : gn) + d1) * h_s;
    const double B = -(1.0 - (out->sway_saturated ? 0.0 : ff)) / den_n;
    const double C = out->sway_saturated ? 0.0 : -m->sway_kd * h_s * a.sig * A / den_n;
    to_inertial(&a, au, an, out->acc_mps2);
    implicit_channel(mass, uz, m->depth_kd, -m->max_vertical_force_n, m->max_vertical_force_n,
                     -m->vertical_drag_coeff_n_per_mps2 * v[2] * fabs(v[2]) - lambda_n[2], d2, h_s,
                     &out->acc_mps2[2], &out->vertical_force_n, &out->vertical_saturated);
    const double dz = -(1.0 - (out->vertical_saturated ? 0.0 : ff)) /
                      (mass + ((out->vertical_saturated ? 0.0 : m->depth_kd) + d2) * h_s);
    jacobian_xy(&a, A, B, C, dz, out->dacc_dlambda);
}

int cs_uuv_trim(const cs_uuv_model_t *m, cs_uuv_state_t *s, const cs_uuv_ref_t *r, const double lambda_n[3],
                double force_n[3])
{
    axes_t a;
    axes(s, r, lambda_n, &a);
    const double *v = s->vel_mps, *p = s->pos_m, ff = m->tension_feedforward;
    const double fu = -a.lu, fn = -a.ln, fz = -lambda_n[2];
    const double thrust = m->drag_coeff_n_per_mps2 * a.ur * fabs(a.ur) - fu;
    const double sway = m->lateral_drag_coeff_n_per_mps2 * a.wr * fabs(a.wr) - fn;
    const double vert = m->vertical_drag_coeff_n_per_mps2 * v[2] * fabs(v[2]) - fz;
    force_n[0] = thrust;
    force_n[1] = sway;
    force_n[2] = vert;
    if (thrust > m->max_thrust_n || thrust < -m->max_reverse_thrust_n)
        return 1;
    if (fabs(vert) > m->max_vertical_force_n)
        return 2;
    if (fabs(sway) > m->max_sway_force_n)
        return 3;
    if (!(m->speed_ki > 0.0) || !(m->depth_ki > 0.0))
        return 4;
    const double ev = r->speed_cmd_mps - a.ug;
    s->speed_int_m = (thrust - m->speed_kp * ev + ff * fu) / m->speed_ki;
    const double ez = -r->depth_cmd_m - p[2];
    s->depth_int_ms = (vert - m->depth_kp * ez + m->depth_kd * v[2] + ff * fz) / m->depth_ki;
    if (m->sway_ki > 0.0)
        s->sway_int_ms =
            (sway - m->sway_kp * (-r->cross_track_m) + m->sway_kd * a.ct_rate_mps + ff * fn) / m->sway_ki;
    else if (sway != 0.0)
        return 5;
    return 0;
}

double cs_uuv_top_speed(const cs_uuv_model_t *m, double pull_n)
{
    double net = m->max_thrust_n - pull_n;
    if (net <= 0.0)
        return 0.0;
    return sqrt(net / m->drag_coeff_n_per_mps2);
}
