/* Small math helpers shared inside sim/src/system (not a public API). */
#ifndef CABLESIM_SYSTEM_SYS_MATH_H
#define CABLESIM_SYSTEM_SYS_MATH_H

#include <math.h>

/* Euclidean length of v. */
static inline double norm3(const double v[3])
{
    return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

/* x limited to [lo, hi]. */
static inline double clamp(double x, double lo, double hi)
{
    return x < lo ? lo : (x > hi ? hi : x);
}

#endif
