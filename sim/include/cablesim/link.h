/* How the simulator reaches a controller. The simulator owns time: at tick k it
 * calls exchange() with sensor seq k and the latest operator command, and gets
 * back the command with seq k, which it holds until tick k+1. Implementations:
 * in-process (the firmware core linked in), LCM, SocketCAN. */
#ifndef CABLESIM_LINK_H
#define CABLESIM_LINK_H

#include <stddef.h>

#include "cablemgr/cm_io.h"

typedef struct cs_link cs_link_t;

/* The tick's values the published state carries besides the cable's, each a
 * double named as its timeseries.csv column (and as its state_t.lcm field):
 * X(name) for each, so the struct, the app's copy from its row and a link's
 * message are written from this one list. */
#define CS_LINK_STATE_VALUES(X)                                                                              \
    X(scope_m)                                                                                               \
    X(scope_cmd_m)                                                                                           \
    X(tension_n)                                                                                             \
    X(tension_cmd_n)                                                                                         \
    X(payout_rate_mps)                                                                                       \
    X(payout_rate_cmd_mps)                                                                                   \
    X(ship_x_m)                                                                                              \
    X(ship_speed_mps)                                                                                        \
    X(uuv_x_m)                                                                                               \
    X(uuv_y_m)                                                                                               \
    X(uuv_z_m)                                                                                               \
    X(uuv_speed_mps)                                                                                         \
    X(vehicle_speed_cmd_mps)                                                                                 \
    X(ship_y_m)                                                                                              \
    X(ship_heading_deg)                                                                                      \
    X(uuv_heading_deg)                                                                                       \
    X(cross_track_m)                                                                                         \
    X(tow_x_m)                                                                                               \
    X(tow_y_m)                                                                                               \
    X(tow_z_m)                                                                                               \
    X(wave_elevation_m)                                                                                      \
    X(tow_tension_n)

/* Simulator state published once per tick for viewers and loggers (optional):
 * the cable's nodes and tip force, and the tick's values exactly as the run
 * writes them to timeseries.csv (the app fills them from its row, so a log of
 * the published state reproduces those columns). */
typedef struct {
    double t_s;
    int n_nodes;              /* n + 1 hinge/tip points */
    const double *node_xyz_m; /* 3 * n_nodes, inertial, z up */
    double lambda_n[3];       /* tip force of the vehicle on the cable */
    double constraint_error_m;
    int lambda_iterations;
#define CS_LINK_STATE_FIELD(name) double name;
    CS_LINK_STATE_VALUES(CS_LINK_STATE_FIELD)
#undef CS_LINK_STATE_FIELD
    int mode;
    unsigned status;
} cs_link_state_t;

struct cs_link {
    void *ctx;
    /* 0 on success; < 0 on failure with a message naming seq and peer in err. */
    int (*exchange)(void *ctx, const cm_sensor_t *sensor, const cm_operator_t *op, cm_command_t *cmd,
                    char *err, size_t err_len);
    /* May be NULL. */
    void (*publish_state)(void *ctx, const cs_link_state_t *state);
    void (*close)(void *ctx);
};

#endif
