/* How the simulator reaches a controller. The simulator owns time: at tick k it
 * calls exchange() with sensor seq k and the latest operator command, and gets
 * back the command with seq k, which it holds until tick k+1. Implementations:
 * in-process (the firmware core linked in), LCM, SocketCAN. */
#ifndef CABLESIM_LINK_H
#define CABLESIM_LINK_H

#include <stddef.h>

#include "cablemgr/cm_io.h"
#include "cablesim/runlog.h"

typedef struct cs_link cs_link_t;

/* Simulator state published once per tick for viewers and loggers (optional).
 * row is the very row written to timeseries.csv for this tick, so a log of
 * the published state reproduces the CSV exactly; t_s, constraint_error_m and
 * lambda_iterations are copies of row's (cs_link_state_from_row keeps them so). */
typedef struct {
    double t_s;
    int n_nodes;              /* n + 1 hinge/tip points */
    const double *node_xyz_m; /* 3 * n_nodes, inertial, z up */
    double lambda_n[3];       /* tip force of the vehicle on the cable */
    double constraint_error_m;
    int lambda_iterations;
    const cs_row_t *row; /* every timeseries.csv column of this tick */
} cs_link_state_t;

static inline cs_link_state_t cs_link_state_from_row(const cs_row_t *row, int n_nodes,
                                                     const double *node_xyz_m, const double lambda_n[3])
{
    const cs_link_state_t st = {row->t_s,
                                n_nodes,
                                node_xyz_m,
                                {lambda_n[0], lambda_n[1], lambda_n[2]},
                                row->constraint_error_m,
                                row->lambda_iterations,
                                row};
    return st;
}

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
