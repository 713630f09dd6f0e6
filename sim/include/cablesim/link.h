/* How the simulator reaches a controller. The simulator owns time: at tick k it
 * calls exchange() with sensor seq k and the latest operator command, and gets
 * back the command with seq k, which it holds until tick k+1. Implementations:
 * in-process (the firmware core linked in), LCM, SocketCAN. */
#ifndef CABLESIM_LINK_H
#define CABLESIM_LINK_H

#include <stddef.h>

#include "cablemgr/cm_io.h"

typedef struct cs_link cs_link_t;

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
    double scope_m, scope_cmd_m;
    double tension_n, tension_cmd_n;
    double payout_rate_mps, payout_rate_cmd_mps;
    double ship_x_m, ship_speed_mps;
    double uuv_x_m, uuv_y_m, uuv_z_m, uuv_speed_mps;
    double vehicle_speed_cmd_mps;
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
