/* The link's per-tick state (cablesim/link.h) from the app's timeseries row:
 * the link layer knows nothing of the run log, so the app copies the columns
 * the state message carries, the very doubles written to timeseries.csv. */
#ifndef CABLESIM_APP_LINK_STATE_H
#define CABLESIM_APP_LINK_STATE_H

#include "cablesim/link.h"
#include "runlog.h"

static inline cs_link_state_t cs_link_state_from_row(const cs_row_t *row, int n_nodes,
                                                     const double *node_xyz_m, const double lambda_n[3])
{
    cs_link_state_t st = {
        .t_s = row->t_s,
        .n_nodes = n_nodes,
        .node_xyz_m = node_xyz_m,
        .lambda_n = {lambda_n[0], lambda_n[1], lambda_n[2]},
        .constraint_error_m = row->constraint_error_m,
        .lambda_iterations = row->lambda_iterations,
        .mode = row->mode,
        .status = row->status,
    };
#define CS_COPY_COLUMN(name) st.name = row->name;
    CS_LINK_STATE_VALUES(CS_COPY_COLUMN)
#undef CS_COPY_COLUMN
    return st;
}

#endif
