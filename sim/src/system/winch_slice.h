/* The slice every winch model shares: [scope, payout rate], the scope's
 * rate the payout rate, the rate's the model's acceleration (io's
 * scope_acc_mps2). Not a public API. */
#ifndef CABLESIM_SYSTEM_WINCH_SLICE_H
#define CABLESIM_SYSTEM_WINCH_SLICE_H

#include <math.h>

#include "cablesim/sys_part.h"

enum { CS_WINCH_SCOPE_M, CS_WINCH_RATE_MPS, CS_WINCH_N_STATES };

static inline int cs__winch_slice_n_states(const cs_system_model_t *m)
{
    (void)m;
    return CS_WINCH_N_STATES;
}

static inline void cs__winch_slice_load(const double *x, cs_part_io_t *io)
{
    io->scope_m = x[CS_WINCH_SCOPE_M];
    io->scope_rate_mps = x[CS_WINCH_RATE_MPS];
}

static inline void cs__winch_slice_store(const cs_system_model_t *m, const cs_part_io_t *io, double *x)
{
    (void)m;
    x[CS_WINCH_SCOPE_M] = io->scope_m;
    x[CS_WINCH_RATE_MPS] = io->scope_rate_mps;
}

static inline void cs__winch_slice_deriv(const cs_system_model_t *m, const double *x, const cs_part_io_t *io,
                                         double *dx)
{
    (void)m;
    dx[CS_WINCH_SCOPE_M] = x[CS_WINCH_RATE_MPS];
    dx[CS_WINCH_RATE_MPS] = io->scope_acc_mps2;
}

/* the rate first, the scope from the new rate */
static inline void cs__winch_slice_advance(double *x, const double *dx, double h)
{
    x[CS_WINCH_RATE_MPS] += h * dx[CS_WINCH_RATE_MPS];
    x[CS_WINCH_SCOPE_M] += h * x[CS_WINCH_RATE_MPS];
}

/* the start: the scope asked for, the drum at rest */
static inline int cs__winch_slice_trim(const cs_system_model_t *m, const cs_part_trim_t *t, double *x,
                                       char *err, size_t err_len)
{
    (void)m;
    (void)err;
    (void)err_len;
    x[CS_WINCH_SCOPE_M] = t->scope_m;
    x[CS_WINCH_RATE_MPS] = 0.0;
    return 0;
}

/* the power at the line, T v (W), as last observed: what a real drive would
 * need (the column of the winch models that have a power rating) */
static inline double cs__winch_slice_power_w(const cs_system_model_t *m, const cs_system_obs_t *o)
{
    (void)m;
    return o->tow_tension_n * fabs(o->payout_rate_mps);
}

#endif
