/* Ship (Fig. 4, with a heading): speed and yaw responses, the tow point's
 * kinematics on the rotating hull, and the path of a turn (the sequencing of
 * the formation's turns needs where the ship will come out of it). */
#include <math.h>

#include "cablesim/sys_parts.h"
#include "sys_math.h"

double cs_ship_accel(const cs_ship_model_t *m, double speed_mps, double speed_cmd_mps)
{
    return (speed_cmd_mps - speed_mps) / m->speed_time_constant_s;
}

double cs_ship_turn_limit(const cs_ship_model_t *m, double turn_rate_cmd_rps)
{
    return turn_rate_cmd_rps > 0.0 && turn_rate_cmd_rps < m->max_turn_rate_rps ? turn_rate_cmd_rps
                                                                               : m->max_turn_rate_rps;
}

double cs_ship_yaw_accel(const cs_ship_model_t *m, double heading_rad, double yaw_rate_rps,
                         double heading_cmd_rad, double turn_limit_rps)
{
    /* Headings are not wrapped: the command says which way to turn. */
    const double rate_cmd =
        clamp(m->heading_gain_per_s * (heading_cmd_rad - heading_rad), -turn_limit_rps, turn_limit_rps);
    return (rate_cmd - yaw_rate_rps) / m->yaw_time_constant_s;
}

void cs_ship_tow_kinematics(const cs_ship_model_t *m, const cs_ship_state_t *s, double speed_acc_mps2,
                            double yaw_acc_rps2, double pos[3], double vel[3], double acc[3])
{
    const double c = cos(s->heading_rad), sn = sin(s->heading_rad);
    const double *tp = m->tow_point_m;
    /* the lever arm in inertial axes; its z does not turn */
    const double rx = tp[0] * c - tp[1] * sn, ry = tp[0] * sn + tp[1] * c;
    const double r = s->yaw_rate_rps, v = s->speed_mps;
    pos[0] = s->pos_m[0] + rx;
    pos[1] = s->pos_m[1] + ry;
    pos[2] = tp[2];
    /* v = V e + w x r, w = r z */
    vel[0] = v * c - r * ry;
    vel[1] = v * sn + r * rx;
    vel[2] = 0.0;
    /* a = V' e + V r n + r' z x r - r^2 r (tangential, centripetal), n = z x e */
    acc[0] = speed_acc_mps2 * c - v * r * sn - yaw_acc_rps2 * ry - r * r * rx;
    acc[1] = speed_acc_mps2 * sn + v * r * c + yaw_acc_rps2 * rx - r * r * ry;
    acc[2] = 0.0;
}

/* The yaw model from a steady heading at a steady speed, in small steps of
 * its explicit Euler (0.01 of the faster of the lag and the loop), until the
 * heading has settled (10 microradians, and its rate times the lag). Returns
 * the steps taken, -1 if it did not settle; with path, samples every
 * `every` steps (x, y, heading). */
static long turn_walk(const cs_ship_model_t *m, double speed_mps, double from, double to, double limit,
                      long every, double *path, int max_samples, int *n_samples, double disp[2])
{
    const double h = 0.01 * fmin(m->yaw_time_constant_s, 0.25 / m->heading_gain_per_s);
    const double t_max =
        10.0 * (fabs(to - from) / limit + m->yaw_time_constant_s + 1.0 / m->heading_gain_per_s);
    double psi = from, r = 0.0, x = 0.0, y = 0.0;
    int ns = 0;
    long k = 0;
    for (; k * h < t_max; k++) {
        if (path && k % every == 0 && ns < max_samples) {
            path[3 * ns] = x;
            path[3 * ns + 1] = y;
            path[3 * ns + 2] = psi;
            ns++;
        }
        if (fabs(psi - to) < 1e-5 && fabs(r) * m->yaw_time_constant_s < 1e-5)
            break;
        r += h * cs_ship_yaw_accel(m, psi, r, to, limit);
        psi += h * r;
        x += h * speed_mps * cos(psi);
        y += h * speed_mps * sin(psi);
    }
    if (path && ns < max_samples) {
        path[3 * ns] = x;
        path[3 * ns + 1] = y;
        path[3 * ns + 2] = psi;
        ns++;
    }
    if (n_samples)
        *n_samples = ns;
    disp[0] = x;
    disp[1] = y;
    return k * h < t_max ? k : -1;
}

int cs_ship_turn_path(const cs_ship_model_t *m, double speed_mps, double heading_from_rad,
                      double heading_to_rad, double turn_limit_rps, double disp_m[2], double *path,
                      int max_samples, int *n_samples)
{
    const long steps =
        turn_walk(m, speed_mps, heading_from_rad, heading_to_rad, turn_limit_rps, 1, NULL, 0, NULL, disp_m);
    if (path && max_samples >= 2) {
        const long total = steps > 0 ? steps : 1;
        const long every = (total + max_samples - 2) / (max_samples - 1);
        turn_walk(m, speed_mps, heading_from_rad, heading_to_rad, turn_limit_rps, every > 0 ? every : 1, path,
                  max_samples, n_samples, disp_m);
    } else if (n_samples) {
        *n_samples = 0;
    }
    return steps >= 0 ? 0 : -1;
}
