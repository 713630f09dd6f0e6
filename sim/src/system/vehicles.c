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

double cs_uuv_top_speed(const cs_uuv_model_t *m, double pull_n)
{
    double net = m->max_thrust_n - pull_n;
    if (net <= 0.0)
        return 0.0;
    return sqrt(net / m->drag_coeff_n_per_mps2);
}
