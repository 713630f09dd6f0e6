/* The vehicle's guidance: the formation's two references through a turn
 * (sim/src/system/README.md, "Turns"). The vehicle, ahead, turns at once onto
 * the path the ship's own turn will take from the vehicle's place (the
 * ship's yaw model, at its present speed and turn-rate limit), then the new
 * line; the ship holds its heading until it reaches that turn point and
 * turns there, so it follows the vehicle's path. Works on its own state
 * only: it is told where the ship and the vehicle are. Not a public API. */
#ifndef CABLESIM_SYSTEM_GUIDANCE_H
#define CABLESIM_SYSTEM_GUIDANCE_H

#include "cablesim/sys_parts.h"

#define CS_MAX_PENDING_TURNS 16
#define CS_TURN_PATH_MAX 256
typedef struct {
    double point_m[2];       /* where the vehicle turned (on the line it left) */
    double from_rad, to_rad; /* the ship's heading before and after */
} cs_turn_t;

/* The vehicle's track is the formation's current line (through origin_m
 * along heading_rad) shifted by the commanded offset; the ship holds its
 * heading command until it reaches each pending turn point, then turns. */
typedef struct {
    double origin_m[2], heading_rad; /* the formation's line (after its latest turn) */
    /* the latest turn's path (the ship's own, predicted), from the turn
     * point: x, y, heading; the reference runs along the line it left up to
     * there, then this, then the line above. n_path 0: the line alone. */
    int n_path;
    double path[3 * CS_TURN_PATH_MAX];
    double from_rad;
    double heading_cmd_rad;      /* the last heading command seen */
    double ship_heading_cmd_rad; /* what the ship's autopilot holds now */
    int n_pending;
    cs_turn_t pending[CS_MAX_PENDING_TURNS];
} cs_guidance_t;

/* A fresh formation on the ship's line: through ship_pos_m along heading_rad. */
void cs__guidance_reset(cs_guidance_t *g, const double ship_pos_m[2], double heading_rad);
/* A new heading command: the vehicle's new line from its place vehicle_pos_m
 * (the path of the ship's turn at ship_speed_mps), and the ship's turn
 * queued. Nothing when the heading command is the one seen last. */
void cs__guidance_command(cs_guidance_t *g, const cs_ship_model_t *ship, double ship_speed_mps,
                          const double vehicle_pos_m[3], const cs_system_cmd_t *cmd);
/* At a step's start: the ship turns at each turn point it has reached (its
 * reference point at ship_pos_m); 1 when its heading command changed. */
int cs__guidance_advance(cs_guidance_t *g, const double ship_pos_m[2]);
/* The signed distance (+ to port) of pos from the formation's track (its
 * line, or the path through its latest turn), and the track's heading there
 * (heading_rad may be NULL). */
double cs__guidance_lateral(const cs_guidance_t *g, const double pos[3], double *heading_rad);

#endif
