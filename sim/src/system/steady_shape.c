/* The continuum steady shape of a planar tow, used to start the relaxation
 * close to the answer: in the ship's frame the cable is at rest and the water
 * flows past; each element balances tension, drag (the continuum form of
 * Eq. 23) and wet weight (Eq. 25):  d(T t)/ds = -f(t),  dr/ds = t,  from the
 * vehicle (s = 0, tension T0, tip angle psi) to the tow point (s = scope). */
#include <math.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#include "cablesim/sys_parts.h"

typedef struct {
    double q_f, q_n; /* 1/2 rho pi D C_f and 1/2 rho D C_dn */
    double w;        /* wet weight per length, N/m (> 0 sinks) */
    double vx;       /* cable velocity relative to the water */
} tow_t;

static void load(const tow_t *p, const double F[2], double f[2])
{
    double T = hypot(F[0], F[1]);
    double t[2] = {F[0] / T, F[1] / T};
    double v1 = p->vx * t[0];
    double vn[2] = {p->vx - v1 * t[0], -v1 * t[1]};
    double vnn = hypot(vn[0], vn[1]);
    f[0] = -(p->q_f * fabs(v1) * v1 * t[0] + p->q_n * vn[0] * vnn);
    f[1] = -(p->q_f * fabs(v1) * v1 * t[1] + p->q_n * vn[1] * vnn) - p->w;
}

/* Integrates with N steps; rec (if not NULL) gets r every stride steps. Returns
 * 0, or -1 if the shape doubles back (the tangent turns forward). */
static int integrate(const tow_t *p, double S, double T0, double psi, int N, int stride, double r[2],
                     double *rec, double *T_end)
{
    double F[2] = {-T0 * cos(psi), T0 * sin(psi)};
    double h = S / N;
    int ok = 0;
    r[0] = r[1] = 0.0;
    if (rec) {
        rec[0] = rec[1] = 0.0;
    }
    for (int i = 0; i < N; i++) {
        double k[4][2], Fs[2] = {F[0], F[1]}, tg[4][2];
        for (int st = 0; st < 4; st++) {
            double T = hypot(Fs[0], Fs[1]);
            tg[st][0] = Fs[0] / T;
            tg[st][1] = Fs[1] / T;
            double f[2];
            load(p, Fs, f);
            k[st][0] = -f[0];
            k[st][1] = -f[1];
            double c = st < 2 ? 0.5 * h : h;
            if (st < 3) {
                Fs[0] = F[0] + c * k[st][0];
                Fs[1] = F[1] + c * k[st][1];
            }
        }
        for (int j = 0; j < 2; j++) {
            F[j] += h / 6.0 * (k[0][j] + 2 * k[1][j] + 2 * k[2][j] + k[3][j]);
            r[j] += h / 6.0 * (tg[0][j] + 2 * tg[1][j] + 2 * tg[2][j] + tg[3][j]);
        }
        if (tg[0][0] >= 0.0)
            ok = -1;
        if (rec && (i + 1) % stride == 0) {
            rec[2 * ((i + 1) / stride)] = r[0];
            rec[2 * ((i + 1) / stride) + 1] = r[1];
        }
    }
    if (T_end)
        *T_end = hypot(F[0], F[1]);
    return ok;
}

int cs_steady_tow_shape(const cs_cable_model_t *cm, double scope_m, double water_vel_x_mps, double tension_n,
                        double depth_below_tow_m, int n, double *node_rel_m, double *standoff_m,
                        double *tow_tension_n)
{
    double D = cm->diameter_m, rw = cm->water_density_kgpm3;
    tow_t p = {
        .q_f = 0.5 * rw * M_PI * D * cm->axial_friction_coeff,
        .q_n = 0.5 * rw * D * cm->normal_drag_coeff,
        .w = (cm->cable_density_kgpm3 - rw) * cm->gravity_mps2 * M_PI * D * D / 4.0,
        .vx = -water_vel_x_mps,
    };
    if (!(tension_n > 0.0) || !(scope_m > 0.0) || n < 1)
        return -1;
    /* Scan the tip angle upward from straight down for the first shape that
     * reaches the tow point's height; the later crossings are looped shapes. */
    const int N = 2000;
    double r[2], lo = -M_PI / 2 + 1e-3, flo;
    integrate(&p, scope_m, tension_n, lo, N, N, r, NULL, NULL);
    flo = r[1] - depth_below_tow_m;
    double hi = lo, fhi = flo;
    int found = 0;
    for (double psi = lo + 2e-3; psi < M_PI / 2; psi += 2e-3) {
        integrate(&p, scope_m, tension_n, psi, N, N, r, NULL, NULL);
        fhi = r[1] - depth_below_tow_m;
        if ((flo < 0.0) != (fhi < 0.0)) {
            lo = psi - 2e-3;
            hi = psi;
            found = 1;
            break;
        }
        flo = fhi;
    }
    if (!found)
        return -1;
    for (int it = 0; it < 60; it++) {
        double mid = 0.5 * (lo + hi);
        integrate(&p, scope_m, tension_n, mid, N, N, r, NULL, NULL);
        double fm = r[1] - depth_below_tow_m;
        if ((fm < 0.0) == (flo < 0.0)) {
            lo = mid;
            flo = fm;
        } else {
            hi = mid;
        }
    }
    /* Final pass on a grid aligned with the rods. */
    if (n > 1000)
        return -1;
    int stride = n >= 4000 ? 1 : 4000 / n;
    double rec[2 * 1001];
    double T_tow;
    if (integrate(&p, scope_m, tension_n, 0.5 * (lo + hi), n * stride, stride, r, rec, &T_tow) != 0)
        return -1;
    /* rec[k] is the point at s = k L from the vehicle; node 0 is the tow point. */
    for (int k = 0; k <= n; k++) {
        int j = n - k;
        node_rel_m[3 * k + 0] = rec[2 * j] - r[0];
        node_rel_m[3 * k + 1] = 0.0;
        node_rel_m[3 * k + 2] = rec[2 * j + 1] - r[1];
    }
    *standoff_m = -r[0];
    if (tow_tension_n)
        *tow_tension_n = T_tow;
    return 0;
}
