/* Ship (Fig. 4), winch (Fig. 6) and UUV (Fig. 5) right-hand sides. */
#include <math.h>

#include "cablesim/sys_parts.h"

static double clamp(double x, double lo, double hi)
{
    return x < lo ? lo : (x > hi ? hi : x);
}

double cs_ship_accel(const cs_ship_model_t *m, double speed_mps, double speed_cmd_mps)
{
    return (speed_cmd_mps - speed_mps) / m->speed_time_constant_s;
}

double cs_winch_accel(const cs_winch_model_t *m, double rate_mps, double rate_cmd_mps)
{
    /* The motor cannot run faster than its rate limit, whatever it is told; the
     * lag's output is then the acceleration, limited by the motor's torque. */
    double target = clamp(rate_cmd_mps, -m->max_rate_mps, m->max_rate_mps);
    return clamp((target - rate_mps) / m->time_constant_s, -m->max_accel_mps2, m->max_accel_mps2);
}

void cs_uuv_eval(const cs_uuv_model_t *m, const cs_uuv_state_t *s, double speed_cmd_mps, double depth_cmd_m,
                 const double lambda_n[3], cs_uuv_out_t *out)
{
    const double mass = m->mass_kg + m->added_mass_kg;
    const double ff = m->tension_feedforward;
    /* Cable force on the vehicle. */
    const double fx = -lambda_n[0], fy = -lambda_n[1], fz = -lambda_n[2];
    const double *v = s->vel_mps;

    /* Speed channel: PI on the along-track speed, part of the measured cable
     * pull fed forward, thrust saturated both ways. */
    double ev = speed_cmd_mps - v[0];
    double u = m->speed_kp * ev + m->speed_ki * s->speed_int_m - ff * fx;
    double thrust = clamp(u, -m->max_reverse_thrust_n, m->max_thrust_n);
    out->thrust_saturated = thrust != u;
    out->thrust_n = thrust;
    out->acc_mps2[0] = (thrust - m->drag_coeff_n_per_mps2 * v[0] * fabs(v[0]) + fx) / mass;
    out->dacc_dlambda[0] = -(1.0 - (out->thrust_saturated ? 0.0 : ff)) / mass;
    out->dacc_dvel[0] =
        -((out->thrust_saturated ? 0.0 : m->speed_kp) + 2.0 * m->drag_coeff_n_per_mps2 * fabs(v[0])) / mass;
    /* Back-calculation: while saturated the integrator is driven toward the
     * value that just brings the demand back to the limit (no reset windup). */
    out->speed_int_rate = m->speed_ki > 0.0 ? ev + (thrust - u) / (m->speed_ki * m->antiwindup_time_s) : 0.0;

    /* Depth channel: PID on depth (z = -depth), saturated vertical force. */
    double ez = -depth_cmd_m - s->pos_m[2];
    double uz = m->depth_kp * ez - m->depth_kd * v[2] + m->depth_ki * s->depth_int_ms - ff * fz;
    double fv = clamp(uz, -m->max_vertical_force_n, m->max_vertical_force_n);
    out->vertical_saturated = fv != uz;
    out->vertical_force_n = fv;
    out->acc_mps2[2] = (fv - m->vertical_drag_coeff_n_per_mps2 * v[2] * fabs(v[2]) + fz) / mass;
    out->dacc_dlambda[2] = -(1.0 - (out->vertical_saturated ? 0.0 : ff)) / mass;
    out->dacc_dvel[2] = -((out->vertical_saturated ? 0.0 : m->depth_kd) +
                          2.0 * m->vertical_drag_coeff_n_per_mps2 * fabs(v[2])) /
                        mass;
    out->depth_int_rate = m->depth_ki > 0.0 ? ez + (fv - uz) / (m->depth_ki * m->antiwindup_time_s) : 0.0;

    /* Lateral: no control; drag and the cable only. */
    out->acc_mps2[1] = (-m->lateral_drag_coeff_n_per_mps2 * v[1] * fabs(v[1]) + fy) / mass;
    out->dacc_dlambda[1] = -1.0 / mass;
    out->dacc_dvel[1] = -2.0 * m->lateral_drag_coeff_n_per_mps2 * fabs(v[1]) / mass;
}

/* One channel of the implicit step: m a = clamp(u0 - g h a, lo, hi) + f0 - d h a,
 * u0 the loop's demand at the step's start, g its gain on the velocity, f0 the
 * other forces at the start (drag, the cable), d the drag's slope. The left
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

void cs_uuv_eval_implicit(const cs_uuv_model_t *m, const cs_uuv_state_t *s, double speed_cmd_mps,
                          double depth_cmd_m, const double lambda_n[3], double h_s, cs_uuv_out_t *out)
{
    cs_uuv_eval(m, s, speed_cmd_mps, depth_cmd_m, lambda_n, out);
    if (!(h_s > 0.0))
        return;
    const double mass = m->mass_kg + m->added_mass_kg;
    const double ff = m->tension_feedforward;
    const double *v = s->vel_mps;
    /* the demands at the step's start, before the limiters */
    const double u = m->speed_kp * (speed_cmd_mps - v[0]) + m->speed_ki * s->speed_int_m + ff * lambda_n[0];
    const double uz = m->depth_kp * (-depth_cmd_m - s->pos_m[2]) - m->depth_kd * v[2] +
                      m->depth_ki * s->depth_int_ms + ff * lambda_n[2];
    const double d0 = 2.0 * m->drag_coeff_n_per_mps2 * fabs(v[0]);
    const double d2 = 2.0 * m->vertical_drag_coeff_n_per_mps2 * fabs(v[2]);
    const double d1 = 2.0 * m->lateral_drag_coeff_n_per_mps2 * fabs(v[1]);
    implicit_channel(mass, u, m->speed_kp, -m->max_reverse_thrust_n, m->max_thrust_n,
                     -m->drag_coeff_n_per_mps2 * v[0] * fabs(v[0]) - lambda_n[0], d0, h_s, &out->acc_mps2[0],
                     &out->thrust_n, &out->thrust_saturated);
    out->dacc_dlambda[0] = -(1.0 - (out->thrust_saturated ? 0.0 : ff)) /
                           (mass + ((out->thrust_saturated ? 0.0 : m->speed_kp) + d0) * h_s);
    implicit_channel(mass, uz, m->depth_kd, -m->max_vertical_force_n, m->max_vertical_force_n,
                     -m->vertical_drag_coeff_n_per_mps2 * v[2] * fabs(v[2]) - lambda_n[2], d2, h_s,
                     &out->acc_mps2[2], &out->vertical_force_n, &out->vertical_saturated);
    out->dacc_dlambda[2] = -(1.0 - (out->vertical_saturated ? 0.0 : ff)) /
                           (mass + ((out->vertical_saturated ? 0.0 : m->depth_kd) + d2) * h_s);
    out->acc_mps2[1] =
        (-m->lateral_drag_coeff_n_per_mps2 * v[1] * fabs(v[1]) - lambda_n[1]) / (mass + d1 * h_s);
    out->dacc_dlambda[1] = -1.0 / (mass + d1 * h_s);
}

double cs_uuv_top_speed(const cs_uuv_model_t *m, double pull_n)
{
    double net = m->max_thrust_n - pull_n;
    if (net <= 0.0)
        return 0.0;
    return sqrt(net / m->drag_coeff_n_per_mps2);
}
