/* The vehicle's guidance: the formation's two references through a turn
 * (guidance.h; sim/src/system/README.md, "Turns"). */
#include <math.h>
#include <string.h>

#include "guidance.h"

void cs__guidance_reset(cs_guidance_t *f, const double ship_pos_m[2], double heading_rad)
{
    memset(f, 0, sizeof *f);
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
                          const double vehicle_pos_m[3], const cs_system_cmd_t *cmd)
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
}

int cs__guidance_advance(cs_guidance_t *f, const double ship_pos_m[2])
{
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
    return changed;
}
