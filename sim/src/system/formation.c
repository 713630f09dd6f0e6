/* The formation's two references through a turn (sim/src/system/README.md,
 * "Turns"): the vehicle, ahead, turns onto the new line at once; the ship
 * holds its heading until it reaches the point where the vehicle turned and
 * turns there. The new line is where the ship's own turn from that point
 * will bring it (its yaw model, at its present speed and turn-rate limit),
 * so that the ship, following the vehicle's line, ends up on it. */
#include <math.h>
#include <string.h>

#include "system_internal.h"

void cs__formation_reset(cs_system_t *s)
{
    cs_formation_t *f = &s->form;
    const int n = s->n;
    memset(f, 0, sizeof *f);
    f->origin_m[0] = s->x[IX_SHIP_X];
    f->origin_m[1] = s->x[IX_SHIP_Y(n)];
    f->heading_rad = s->x[IX_SHIP_PSI(n)];
    f->heading_cmd_rad = f->heading_rad;
    f->ship_heading_cmd_rad = f->heading_rad;
}

double cs__formation_lateral(const cs_system_t *s, const double pos[3])
{
    const cs_formation_t *f = &s->form;
    return -sin(f->heading_rad) * (pos[0] - f->origin_m[0]) + cos(f->heading_rad) * (pos[1] - f->origin_m[1]);
}

void cs__formation_command(cs_system_t *s, const cs_system_cmd_t *cmd)
{
    cs_formation_t *f = &s->form;
    if (cmd->ship_heading_cmd_rad == f->heading_cmd_rad)
        return;
    const int n = s->n;
    const double *pv = s->x + IX_UPOS(n);
    const double c = cos(f->heading_rad), sn = sin(f->heading_rad);
    /* the turn point: the vehicle's place on the line it leaves */
    const double along = c * (pv[0] - f->origin_m[0]) + sn * (pv[1] - f->origin_m[1]);
    cs_turn_t t = {.point_m = {f->origin_m[0] + along * c, f->origin_m[1] + along * sn},
                   .from_rad = f->heading_rad,
                   .to_rad = cmd->ship_heading_cmd_rad};
    double d[2];
    (void)cs_ship_turn_path(&s->m.ship, s->x[IX_SHIP_V], t.from_rad, t.to_rad,
                            cs_ship_turn_limit(&s->m.ship, cmd->ship_turn_rate_max_rps), d);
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

int cs__formation_advance(cs_system_t *s)
{
    cs_formation_t *f = &s->form;
    const int n = s->n;
    int changed = 0;
    while (f->n_pending > 0) {
        const cs_turn_t *t = &f->pending[0];
        const double past = cos(t->from_rad) * (s->x[IX_SHIP_X] - t->point_m[0]) +
                            sin(t->from_rad) * (s->x[IX_SHIP_Y(n)] - t->point_m[1]);
        if (past < 0.0)
            break;
        f->ship_heading_cmd_rad = t->to_rad;
        memmove(f->pending, f->pending + 1, (size_t)(f->n_pending - 1) * sizeof f->pending[0]);
        f->n_pending--;
        changed = 1;
    }
    return changed;
}
