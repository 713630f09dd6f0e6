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
    /* Holding the chord (the vehicle model's chord_radius_ratio; README
     * "Holding the chord"): from a heading command whose turn radius is below
     * that many stand-offs until ship and chord are on the new heading, the
     * vehicle's track is the chord's turn, not the path above. */
    double chord_radius_ratio;
    double chord_speed_ratio;
    int chord_active;
    double chord_to_rad;  /* the heading the chord turns to */
    double chord_since_s; /* when it began to turn */
    double chord_dir_rad; /* the chord's direction (ship to vehicle) at the last step's start, unwrapped */
} cs_guidance_t;

/* A fresh formation on the ship's line: through ship_pos_m along heading_rad;
 * the vehicle's track through turns from its model (chord_radius_ratio). */
void cs__guidance_reset(cs_guidance_t *g, const cs_uuv_model_t *uuv, const double ship_pos_m[2],
                        double heading_rad);
/* A new heading command at t_s: the vehicle's new line from its place
 * vehicle_pos_m (the path of the ship's turn at ship_speed_mps), and the
 * ship's turn queued; the chord held when the turn is tight for the stand-off
 * (ship_pos_m to the vehicle). Nothing when the heading command is the one
 * seen last. */
void cs__guidance_command(cs_guidance_t *g, const cs_ship_model_t *ship, double ship_speed_mps,
                          const double ship_pos_m[2], const double vehicle_pos_m[3],
                          const cs_system_cmd_t *cmd, double t_s);
/* At a step's start: the ship turns at each turn point it has reached (its
 * reference point at ship_pos_m); 1 when its heading command changed. A
 * held chord ends when the ship and the chord are on the new heading. */
int cs__guidance_advance(cs_guidance_t *g, const cs_ship_state_t *ship, const double vehicle_pos_m[3]);
/* The vehicle's track at pos: the cross-track error (its lateral distance
 * less offset_m) and the track's heading. Holding the chord: the direction of
 * the ground velocity that turns the chord toward the new heading at the
 * rate a speed of chord_speed_ratio x the ship's allows (README "Holding the
 * chord"), no cross-track error. */
double cs__guidance_vehicle_track(const cs_guidance_t *g, double t_s, const cs_ship_state_t *ship,
                                  const double pos[3], double offset_m, double *heading_rad);
/* The signed distance (+ to port) of pos from the formation's track (its
 * line, or the path through its latest turn), and the track's heading there
 * (heading_rad may be NULL). */
double cs__guidance_lateral(const cs_guidance_t *g, const double pos[3], double *heading_rad);

#endif
