/* The vehicle's guidance: the formation's two references through a turn
 * (guidance.h; sim/src/system/README.md, "Turns"). */
#include <math.h>
#include <string.h>

#include "guidance.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

void cs__guidance_reset(cs_guidance_t *f, const cs_uuv_model_t *uuv, const double ship_pos_m[2],
                        double heading_rad)
{
    memset(f, 0, sizeof *f);
    f->chord_radius_ratio = uuv->chord_radius_ratio;
    f->chord_speed_ratio = uuv->chord_speed_ratio;
    f->origin_m[0] = ship_pos_m[0];
    f->origin_m[1] = ship_pos_m[1];
    f->heading_rad = heading_rad;
    f->heading_cmd_rad = f->heading_rad;
    f->ship_heading_cmd_rad = f->heading_rad;
}

/* Distance to the ray from q along heading h (dir = +1 ahead of q, -1
 * behind it), with the signed lateral distance; the nearest point of a
 * ray behind/ahead is q itself past its end. */
static double ray_dist(const double q[2], double h, double dir, const double p[2], double *lat)
{
    const double c = cos(h), sn = sin(h), dx = p[0] - q[0], dy = p[1] - q[1];
    const double along = c * dx + sn * dy;
    *lat = -sn * dx + c * dy;
    return along * dir >= 0.0 ? fabs(*lat) : sqrt(dx * dx + dy * dy);
}

double cs__guidance_lateral(const cs_guidance_t *f, const double pos[3], double *heading_rad)
{
    double lat;
    if (f->n_path < 2) {
        ray_dist(f->origin_m, f->heading_rad, 1.0, pos, &lat);
        if (heading_rad)
            *heading_rad = f->heading_rad;
        return lat;
    }
    /* the line left (up to the turn point), the path, the new line */
    const double *path = f->path, *end = path + 3 * (f->n_path - 1);
    double best = ray_dist(path, f->from_rad, -1.0, pos, &lat), best_h = f->from_rad, l;
    double d = ray_dist(end, end[2], 1.0, pos, &l);
    if (d < best) {
        best = d;
        lat = l;
        best_h = end[2];
    }
    for (int i = 0; i + 1 < f->n_path; i++) {
        const double *a = path + 3 * i, *b = a + 3;
        const double ex = b[0] - a[0], ey = b[1] - a[1], len2 = ex * ex + ey * ey;
        if (!(len2 > 0.0))
            continue;
        const double dx = pos[0] - a[0], dy = pos[1] - a[1];
        double t = (ex * dx + ey * dy) / len2;
        t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
        const double rx = dx - t * ex, ry = dy - t * ey, dd = sqrt(rx * rx + ry * ry);
        if (dd < best) {
            best = dd;
            lat = (ex * dy - ey * dx) / sqrt(len2);
            best_h = a[2] + t * (b[2] - a[2]);
        }
    }
    if (heading_rad)
        *heading_rad = best_h;
    return lat;
}

void cs__guidance_command(cs_guidance_t *f, const cs_ship_model_t *ship, double ship_speed_mps,
                          const double ship_pos_m[2], const double vehicle_pos_m[3],
                          const cs_system_cmd_t *cmd, double t_s)
{
    if (cmd->ship_heading_cmd_rad == f->heading_cmd_rad)
        return;
    const double *pv = vehicle_pos_m;
    /* the turn point: the vehicle's place on the track it leaves (less its
     * offset), the track's heading there */
    double from, lat = cs__guidance_lateral(f, pv, &from);
    cs_turn_t t = {.point_m = {pv[0] + sin(from) * lat, pv[1] - cos(from) * lat},
                   .from_rad = from,
                   .to_rad = cmd->ship_heading_cmd_rad};
    double d[2];
    int np = 0;
    (void)cs_ship_turn_path(ship, ship_speed_mps, t.from_rad, t.to_rad,
                            cs_ship_turn_limit(ship, cmd->ship_turn_rate_max_rps), d, f->path,
                            CS_TURN_PATH_MAX, &np);
    for (int i = 0; i < np; i++) {
        f->path[3 * i] += t.point_m[0];
        f->path[3 * i + 1] += t.point_m[1];
    }
    f->n_path = np;
    f->from_rad = from;
    f->origin_m[0] = t.point_m[0] + d[0];
    f->origin_m[1] = t.point_m[1] + d[1];
    f->heading_rad = t.to_rad;
    f->heading_cmd_rad = cmd->ship_heading_cmd_rad;
    if (f->n_pending == CS_MAX_PENDING_TURNS) {
        /* more turns queued than the ship can still be short of: the oldest
         * is taken now */
        f->ship_heading_cmd_rad = f->pending[0].to_rad;
        memmove(f->pending, f->pending + 1, (CS_MAX_PENDING_TURNS - 1) * sizeof f->pending[0]);
        f->n_pending--;
    }
    f->pending[f->n_pending++] = t;
    /* a turn tighter than the ratio of the stand-off: the chord held */
    const double dx = pv[0] - ship_pos_m[0], dy = pv[1] - ship_pos_m[1];
    const double rate = cs_ship_turn_limit(ship, cmd->ship_turn_rate_max_rps);
    if (f->chord_radius_ratio > 0.0 && rate > 0.0 &&
        fabs(ship_speed_mps) / rate < f->chord_radius_ratio * sqrt(dx * dx + dy * dy)) {
        if (!f->chord_active) {
            f->chord_dir_rad = from; /* the vehicle ahead on the line it leaves */
            f->chord_since_s = t_s;
        }
        f->chord_active = 1;
        f->chord_to_rad = t.to_rad;
    }
}

static double wrap_pi(double a)
{
    return a - 2.0 * M_PI * floor((a + M_PI) / (2.0 * M_PI));
}

/* The chord's direction, ship to vehicle, unwrapped near the last step's. */
static double chord_dir(const cs_guidance_t *f, const double ship_pos_m[2], const double pos[3],
                        double *chord_m)
{
    const double dx = pos[0] - ship_pos_m[0], dy = pos[1] - ship_pos_m[1];
    *chord_m = sqrt(dx * dx + dy * dy);
    return f->chord_dir_rad + wrap_pi(atan2(dy, dx) - f->chord_dir_rad);
}

/* The chord c at direction th, the ship at V along psi: the vehicle at
 * ship + c (cos th, sin th) moves at v = V e_psi + c th' n_th (c held), so
 * |v|^2 = V^2 + c^2 th'^2 + 2 V c th' sin(psi - th); |v| = k V at
 * c th' / V = s + sqrt(s^2 + k^2 - 1), s = sin(th - psi) toward the turn's
 * side: turning the chord ahead of the ship's heading costs less speed. The
 * rate rises over the first CHORD_RAMP_S (the track's heading does not jump
 * at the command) and falls in proportion to what is left of the turn over
 * its last CHORD_SETTLE_S (the vehicle's velocity comes back to the ship's
 * gently: it has to reverse its run across the chord). Both measured on the
 * 90 deg turns at 0.5 and 1 deg/s (README "Holding the chord"). */
#define CHORD_RAMP_S 30.0
#define CHORD_SETTLE_S 90.0
double cs__guidance_vehicle_track(const cs_guidance_t *f, double t_s, const cs_ship_state_t *ship,
                                  const double pos[3], double offset_m, double *heading_rad)
{
    if (!f->chord_active)
        return cs__guidance_lateral(f, pos, heading_rad) - offset_m;
    double c;
    const double th = chord_dir(f, ship->pos_m, pos, &c), left = f->chord_to_rad - th;
    const double side = left >= 0.0 ? 1.0 : -1.0, V = fabs(ship->speed_mps), k = f->chord_speed_ratio;
    const double sn = side * sin(th - ship->heading_rad);
    double rate = c > 0.0 ? V / c * (sn + sqrt(sn * sn + k * k - 1.0)) : 0.0;
    rate *= fmin(1.0, (t_s - f->chord_since_s) / CHORD_RAMP_S);
    rate = fmin(rate, fabs(left) / CHORD_SETTLE_S);
    /* the velocity in the chord's axes: along it the ship's, across it the
     * ship's plus the turn's */
    const double along = V * cos(ship->heading_rad - th);
    const double across = V * sin(ship->heading_rad - th) + side * c * rate;
    *heading_rad = th + atan2(across, along);
    return 0.0;
}

/* a held chord ends within this of the new heading (ship and chord) */
#define CHORD_DONE_RAD (0.1 * M_PI / 180.0)
#define CHORD_STALL_RAD (30.0 * M_PI / 180.0)
int cs__guidance_advance(cs_guidance_t *f, const cs_ship_state_t *ship, const double vehicle_pos_m[3])
{
    const double *ship_pos_m = ship->pos_m;
    int changed = 0;
    while (f->n_pending > 0) {
        const cs_turn_t *t = &f->pending[0];
        const double past = cos(t->from_rad) * (ship_pos_m[0] - t->point_m[0]) +
                            sin(t->from_rad) * (ship_pos_m[1] - t->point_m[1]);
        if (past < 0.0)
            break;
        f->ship_heading_cmd_rad = t->to_rad;
        memmove(f->pending, f->pending + 1, (size_t)(f->n_pending - 1) * sizeof f->pending[0]);
        f->n_pending--;
        changed = 1;
    }
    if (f->chord_active) {
        double c;
        f->chord_dir_rad = chord_dir(f, ship_pos_m, vehicle_pos_m, &c);
        const double side = f->chord_to_rad >= f->chord_dir_rad ? 1.0 : -1.0;
        const int done = f->n_pending == 0 && fabs(ship->heading_rad - f->chord_to_rad) < CHORD_DONE_RAD &&
                         fabs(f->chord_dir_rad - f->chord_to_rad) < CHORD_DONE_RAD;
        /* the ship's heading far past the chord's: the chord turns at
         * (k - 1) V / c at best from there (it stalls), the path is better */
        const int stalled = side * (ship->heading_rad - f->chord_dir_rad) > CHORD_STALL_RAD;
        if (done || stalled) {
            f->chord_active = 0;
            changed = 1;
        }
    }
    return changed;
}
