/* Small 3-vector helpers shared inside sim/src/system (not a public API). */
#ifndef CABLESIM_SYSTEM_VEC3_H
#define CABLESIM_SYSTEM_VEC3_H

#include <math.h>

/* Euclidean length of v. */
static inline double norm3(const double v[3])
{
    return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

#endif
