/* The link's per-tick state (cablesim/link.h) from the app's timeseries row:
 * the link layer knows nothing of the run log, so the app copies the columns
 * the state message carries, the very doubles written to timeseries.csv. */
#ifndef CABLESIM_APP_LINK_STATE_H
#define CABLESIM_APP_LINK_STATE_H

#include "cablesim/link.h"
#include "cablesim/runlog.h"

static inline cs_link_state_t cs_link_state_from_row(const cs_row_t *row, int n_nodes,
                                                     const double *node_xyz_m, const double lambda_n[3])
{
    const cs_link_state_t st = {
        .t_s = row->t_s,
        .n_nodes = n_nodes,
        .node_xyz_m = node_xyz_m,
        .lambda_n = {lambda_n[0], lambda_n[1], lambda_n[2]},
        .constraint_error_m = row->constraint_error_m,
        .lambda_iterations = row->lambda_iterations,
        .scope_m = row->scope_m,
        .scope_cmd_m = row->scope_cmd_m,
        .tension_n = row->tension_n,
        .tension_cmd_n = row->tension_cmd_n,
        .payout_rate_mps = row->payout_rate_mps,
        .payout_rate_cmd_mps = row->payout_rate_cmd_mps,
        .ship_x_m = row->ship_x_m,
        .ship_speed_mps = row->ship_speed_mps,
        .uuv_x_m = row->uuv_x_m,
        .uuv_y_m = row->uuv_y_m,
        .uuv_z_m = row->uuv_z_m,
        .uuv_speed_mps = row->uuv_speed_mps,
        .vehicle_speed_cmd_mps = row->vehicle_speed_cmd_mps,
        .mode = row->mode,
        .status = row->status,
    };
    return st;
}

#endif
