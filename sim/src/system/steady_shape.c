/* The steady tow: in the ship's frame the cable is at rest and the water
 * flows past. One shooting scheme serves the continuum answer (many short
 * rods, the physics) and the discrete model's own equilibrium (its n rods, the
 * start): from the vehicle, the force the vehicle puts on the cable is carried
 * rod by rod toward the tow point. Each rod is a rigid link loaded at its
 * midpoint by its drag (Eq. 23, with the current at the midpoint's depth) and
 * wet weight (Eq. 25), exactly as the dynamic model loads it; at rest its
 * moment balance about the inner hinge puts it along F_out + R/2, and the
 * force passed on is F_out + R.
 *
 * The unknown is the direction of the tip force, T0 (cos psi cos phi, sin
 * phi, -sin psi cos phi). The vehicle that holds its track (a sway channel,
 * as the time-domain model's in steady state) sits on it, at its commanded
 * lateral offset, its sway force carrying the cable's lateral pull and the
 * current's on its hull: phi is then found by a secant (bracketed once the
 * sign changes) for "vehicle on its track". A vehicle without lateral control
 * cannot be pulled sideways at rest (phi = 0, lambda_y = 0, its lateral
 * position an output; its hull's lateral drag in a cross current is left out).
 * For each phi, psi is scanned over the whole circle (every branch reachable:
 * the cable may return to the tow point from behind, ship-end angle past 90
 * deg) for the first root of "tow point at the right height" coming up from
 * straight down, then refined. Without a current across the track the first
 * phi = 0 already has the vehicle on it. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#include "system_internal.h"

#define FINE_RODS                                                                                            \
    500 /* the continuum's discretization (midpoint rule, O(1/N^2): stand-off within 1 cm of N = 4000) */
#define COARSE_RODS 100 /* the scan's */
#define SCAN_POINTS 40

typedef struct {
    const cs_current_model_t *current; /* NULL or n_points = 0: still water */
    double speed;                      /* ship speed over ground, along +x */
    double vehicle_z;                  /* absolute z of the vehicle (-depth) */
    double ka, kn, w;                  /* per length: 1/2 rho pi D C_f, 1/2 rho D C_dn, wet weight */
    const double *guess;               /* NULL, or each rod's direction to start from (tow point first) */
    double phi;                        /* the tip force's lateral angle */
} tow_t;

static void tow_init(tow_t *p, const cs_cable_model_t *cm, const cs_current_model_t *cur, double speed,
                     double vehicle_z)
{
    const double D = cm->diameter_m, rw = cm->water_density_kgpm3, area = M_PI * D * D / 4.0;
    p->current = cur && cur->n_points > 0 ? cur : NULL;
    p->guess = NULL;
    p->phi = 0.0;
    p->speed = speed;
    p->vehicle_z = vehicle_z;
    int drag = !(cm->flags & CS_CABLE_NO_DRAG);
    p->ka = drag ? 0.5 * rw * M_PI * D * cm->axial_friction_coeff : 0.0;
    p->kn = drag ? 0.5 * rw * D * cm->normal_drag_coeff : 0.0;
    if (cm->flags & CS_CABLE_NO_WEIGHT)
        p->w = 0.0;
    else if (cm->flags & CS_CABLE_NO_BUOYANCY)
        p->w = cm->cable_density_kgpm3 * area * cm->gravity_mps2;
    else
        p->w = (cm->cable_density_kgpm3 - rw) * area * cm->gravity_mps2;
}

/* Load per length on a rod at rest in the ship's frame along u (tow -> tip). */
static void rod_load(const tow_t *p, const double u[3], double z_abs, double f[3])
{
    double water[3] = {0.0, 0.0, 0.0};
    if (p->current) {
        double pos[3] = {0.0, 0.0, z_abs};
        cs__system_current_at((void *)p->current, pos, 0.0, water);
    }
    double vr[3] = {p->speed - water[0], -water[1], -water[2]};
    double v1 = vr[0] * u[0] + vr[1] * u[1] + vr[2] * u[2], vn[3];
    for (int i = 0; i < 3; i++)
        vn[i] = vr[i] - v1 * u[i];
    double vnn = sqrt(vn[0] * vn[0] + vn[1] * vn[1] + vn[2] * vn[2]);
    for (int i = 0; i < 3; i++)
        f[i] = -(p->ka * fabs(v1) * v1 * u[i] + p->kn * vnn * vn[i]);
    f[2] -= p->w;
}

/* One rod's direction at rest: u along F + (L/2) f(u), by a damped fixed
 * point (contracting at once on short rods; long rods in strong drag need the
 * damping). -1 if it does not settle. */
static int rod_dir(const tow_t *p, const double F[3], const double p_out[3], double L, double u[3], int warm)
{
    double Fn = sqrt(F[0] * F[0] + F[1] * F[1] + F[2] * F[2]);
    if (!(Fn > 0.0))
        return -1;
    if (!warm) /* else the previous rod's direction, closer still */
        for (int i = 0; i < 3; i++)
            u[i] = F[i] / Fn;
    double omega = 1.0, dprev = INFINITY;
    for (int it = 0; it < 300; it++) {
        double f[3], g[3];
        rod_load(p, u, p->vehicle_z + p_out[2] - 0.5 * L * u[2], f);
        for (int i = 0; i < 3; i++)
            g[i] = F[i] + 0.5 * L * f[i];
        double gn = sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
        if (!(gn > 0.0))
            return -1;
        double d = 0.0, un[3];
        for (int i = 0; i < 3; i++) {
            un[i] = g[i] / gn;
            d += (un[i] - u[i]) * (un[i] - u[i]);
        }
        d = sqrt(d);
        if (d < 1e-13)
            return 0;
        if (d > dprev && omega > 1.0 / 64)
            omega *= 0.5;
        dprev = d;
        double nu = 0.0;
        for (int i = 0; i < 3; i++) {
            u[i] += omega * (un[i] - u[i]);
            nu += u[i] * u[i];
        }
        nu = sqrt(nu);
        for (int i = 0; i < 3; i++)
            u[i] /= nu;
    }
    return -1;
}

/* The rest residual of a rod along u = normalize(u0 + a e1 + b e2): the part
 * of F + (L/2) f(u) across the rod, on e1 and e2 (a frame across u0, so that
 * no direction is singular: a looping cable passes through the vertical). */
static void rest_residual(const tow_t *p, const double F[3], const double p_out[3], double L,
                          const double u0[3], const double e1[3], const double e2[3], double a, double b,
                          double R[2], double u[3], double *G_along)
{
    double nu = 0.0, f[3], G[3];
    for (int i = 0; i < 3; i++) {
        u[i] = u0[i] + a * e1[i] + b * e2[i];
        nu += u[i] * u[i];
    }
    nu = sqrt(nu);
    for (int i = 0; i < 3; i++)
        u[i] /= nu;
    rod_load(p, u, p->vehicle_z + p_out[2] - 0.5 * L * u[2], f);
    for (int i = 0; i < 3; i++)
        G[i] = F[i] + 0.5 * L * f[i];
    double ga = u[0] * G[0] + u[1] * G[1] + u[2] * G[2];
    R[0] = R[1] = 0.0;
    for (int i = 0; i < 3; i++) {
        double gp = G[i] - ga * u[i];
        R[0] += e1[i] * gp;
        R[1] += e2[i] * gp;
    }
    *G_along = ga;
}

/* Two unit vectors across u. */
static void across(const double u[3], double e1[3], double e2[3])
{
    double t[3] = {0.0, 0.0, 0.0};
    int k = fabs(u[0]) < fabs(u[1]) ? (fabs(u[0]) < fabs(u[2]) ? 0 : 2) : (fabs(u[1]) < fabs(u[2]) ? 1 : 2);
    t[k] = 1.0;
    double d = u[0] * t[0] + u[1] * t[1] + u[2] * t[2], n = 0.0;
    for (int i = 0; i < 3; i++) {
        e1[i] = t[i] - d * u[i];
        n += e1[i] * e1[i];
    }
    n = sqrt(n);
    for (int i = 0; i < 3; i++)
        e1[i] /= n;
    e2[0] = u[1] * e1[2] - u[2] * e1[1];
    e2[1] = u[2] * e1[0] - u[0] * e1[2];
    e2[2] = u[0] * e1[1] - u[1] * e1[0];
}

/* Long rods in strong drag: Newton across the rod from the start u (the
 * fixed point may jump to another rest direction there), re-centred each
 * iteration, backtracking on the residual. -1 if it does not converge to a
 * rod in tension. */
static int rod_dir_newton(const tow_t *p, const double F[3], const double p_out[3], double L, double u[3])
{
    const double Fn = sqrt(F[0] * F[0] + F[1] * F[1] + F[2] * F[2]);
    double e1[3], e2[3], R[2], Ga, un[3];
    across(u, e1, e2);
    rest_residual(p, F, p_out, L, u, e1, e2, 0.0, 0.0, R, un, &Ga);
    for (int it = 0; it < 60; it++) {
        double r0 = hypot(R[0], R[1]);
        if (r0 < 1e-11 * Fn)
            return Ga > 0.0 ? 0 : -1;
        const double h = 1e-7;
        double Ra[2], Rb[2], g2, tmp[3];
        rest_residual(p, F, p_out, L, u, e1, e2, h, 0.0, Ra, tmp, &g2);
        rest_residual(p, F, p_out, L, u, e1, e2, 0.0, h, Rb, tmp, &g2);
        double J[4] = {(Ra[0] - R[0]) / h, (Rb[0] - R[0]) / h, (Ra[1] - R[1]) / h, (Rb[1] - R[1]) / h};
        double det = J[0] * J[3] - J[1] * J[2];
        if (!(fabs(det) > 0.0))
            return -1;
        double da = -(J[3] * R[0] - J[1] * R[1]) / det, db = -(J[0] * R[1] - J[2] * R[0]) / det;
        double s = 1.0, Rn[2], Gn;
        for (int ls = 0; ls < 30; ls++, s *= 0.5) {
            rest_residual(p, F, p_out, L, u, e1, e2, s * da, s * db, Rn, un, &Gn);
            if (hypot(Rn[0], Rn[1]) < r0)
                break;
        }
        memcpy(u, un, 3 * sizeof(double));
        across(u, e1, e2);
        rest_residual(p, F, p_out, L, u, e1, e2, 0.0, 0.0, R, un, &Ga);
    }
    return -1;
}

typedef struct {
    double tow_rel[3];   /* tow point relative to the vehicle */
    double tow_force[3]; /* the cable's pull on the tow point, along the cable (tow -> tip) */
} shot_t;

/* From the vehicle over N rods with the tip force lambda = T0 (cos psi cos
 * phi, sin phi, -sin psi cos phi) (phi = p->phi). rods (if not NULL) get each rod's direction, tow point's
 * rod first (3 N). 0 ok, -1 if a rod found no rest direction. */
static int shoot(const tow_t *p, double S, double T0, double psi, int N, shot_t *o, double *rods)
{
    const double L = S / N;
    const double cp = cos(p->phi);
    double F[3] = {T0 * cos(psi) * cp, T0 * sin(p->phi), -T0 * sin(psi) * cp}, pos[3] = {0.0, 0.0, 0.0},
           u[3] = {0, 0, 0};
    for (int k = 0; k < N; k++) {
        if (p->guess) {
            /* long rods have other rest directions too (streaming back with
             * the flow): start each from the continuum's chord */
            const double *g = p->guess + 3 * (N - 1 - k);
            double gn = sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
            for (int i = 0; i < 3; i++)
                u[i] = g[i] / gn;
        }
        if (p->guess ? rod_dir_newton(p, F, pos, L, u) : rod_dir(p, F, pos, L, u, k > 0))
            return -1;
        double f[3];
        rod_load(p, u, p->vehicle_z + pos[2] - 0.5 * L * u[2], f);
        for (int i = 0; i < 3; i++) {
            F[i] += L * f[i];
            pos[i] -= L * u[i];
        }
        if (rods)
            memcpy(rods + 3 * (N - 1 - k), u, 3 * sizeof(double));
    }
    memcpy(o->tow_rel, pos, sizeof pos);
    memcpy(o->tow_force, F, sizeof F);
    return 0;
}

/* Regula falsi (Illinois) between lo and hi (either order) with g(lo) < 0 <=
 * g(hi), N rods. */
static int refine(const tow_t *p, double S, double T0, double below, int N, double lo, double glo, double hi,
                  double ghi, double *psi, shot_t *shot)
{
    int side = 0;
    for (int it = 0; it < 100; it++) {
        double m = (lo * ghi - hi * glo) / (ghi - glo);
        if (!(m > fmin(lo, hi) && m < fmax(lo, hi)))
            m = 0.5 * (lo + hi);
        shot_t sm;
        if (shoot(p, S, T0, m, N, &sm, NULL) != 0)
            return -1;
        double gm = sm.tow_rel[2] - below;
        *psi = m;
        *shot = sm;
        if (fabs(gm) < 1e-10 * S || fabs(hi - lo) < 1e-14)
            return 0;
        if (gm < 0.0) {
            lo = m;
            glo = gm;
            if (side == -1)
                ghi *= 0.5;
            side = -1;
        } else {
            hi = m;
            ghi = gm;
            if (side == 1)
                glo *= 0.5;
            side = 1;
        }
    }
    return -1;
}

/* The tip angle whose shape puts the tow point `below` above the vehicle:
 * scan on coarse rods for the first crossing coming up from straight down,
 * refine there, then refine on N rods from a narrow bracket around it
 * (widened until it holds the sign change). 0 ok with *psi and *shot; -1
 * none (max_reach: the highest the tow point got in the scan). */
static int find_tip_angle(const tow_t *p, double S, double T0, double below, int N, double *psi, shot_t *shot,
                          double *max_reach)
{
    if (p->guess) {
        /* next to a known answer (the continuum's): widen a bracket around it */
        const double g0 = *psi;
        *max_reach = -INFINITY;
        for (double d = 1e-3; d < M_PI; d *= 2.0) {
            shot_t slo, shi;
            if (shoot(p, S, T0, g0 - d, N, &slo, NULL) || shoot(p, S, T0, g0 + d, N, &shi, NULL))
                continue;
            double glo = slo.tow_rel[2] - below, ghi = shi.tow_rel[2] - below;
            *max_reach = fmax(*max_reach, fmax(slo.tow_rel[2], shi.tow_rel[2]));
            /* coarse rods may turn the other way (a long rod's drag outweighs the pull's angle) */
            if (glo < 0.0 && ghi >= 0.0)
                return refine(p, S, T0, below, N, g0 - d, glo, g0 + d, ghi, psi, shot);
            if (ghi < 0.0 && glo >= 0.0)
                return refine(p, S, T0, below, N, g0 + d, ghi, g0 - d, glo, psi, shot);
        }
        return -1;
    }
    const int Nc = N < COARSE_RODS ? N : COARSE_RODS;
    const double a0 = -M_PI / 2 + 1e-6, a1 = 3 * M_PI / 2 - 1e-6, step = (a1 - a0) / SCAN_POINTS;
    double prev_a = NAN, prev_g = NAN;
    *max_reach = -INFINITY;
    for (int i = 0; i <= SCAN_POINTS; i++) {
        double a = a0 + i * step;
        shot_t sh;
        if (shoot(p, S, T0, a, Nc, &sh, NULL) != 0) {
            prev_a = NAN;
            continue;
        }
        double g = sh.tow_rel[2] - below;
        if (sh.tow_rel[2] > *max_reach)
            *max_reach = sh.tow_rel[2];
        if (isfinite(prev_a) && prev_g < 0.0 && g >= 0.0) {
            double pc;
            shot_t sc;
            if (refine(p, S, T0, below, Nc, prev_a, prev_g, a, g, &pc, &sc) != 0)
                return -1;
            if (Nc == N) {
                *psi = pc;
                *shot = sc;
                return 0;
            }
            double d = 1e-4;
            for (int widen = 0; widen < 12; widen++, d *= 4.0) {
                double lo = fmax(a0, pc - d), hi = fmin(a1, pc + d);
                shot_t slo, shi;
                if (shoot(p, S, T0, lo, N, &slo, NULL) || shoot(p, S, T0, hi, N, &shi, NULL))
                    return -1;
                double glo = slo.tow_rel[2] - below, ghi = shi.tow_rel[2] - below;
                if (glo < 0.0 && ghi >= 0.0)
                    return refine(p, S, T0, below, N, lo, glo, hi, ghi, psi, shot);
            }
            return -1;
        }
        prev_a = a;
        prev_g = g;
    }
    return -1;
}

/* The shape at the lateral angle phi: its tip angle (*psi the guess with
 * p->guess, the answer), the shot, and g: how far the tow point is to port of
 * where the vehicle on its track puts it (tow_y, relative to the vehicle). */
static int at_phi(tow_t *p, double phi, double S, double T0, double below, int N, double tow_y, double *psi,
                  shot_t *sh, double *reach, double *g)
{
    p->phi = phi;
    double ps = *psi;
    if (find_tip_angle(p, S, T0, below, N, &ps, sh, reach) != 0)
        return -1;
    *psi = ps;
    *g = sh->tow_rel[1] - tow_y;
    return 0;
}

/* The vehicle on its track: the lateral angle phi (from p->phi, whose shape
 * *psi, *sh already hold, g0 its miss) that puts the tow point at tow_y from
 * the vehicle. A secant until the miss changes sign (the tow point moves
 * about -S dphi sideways: the first step), then regula falsi (Illinois) in
 * the bracket. 0 with p->phi, *psi, *sh; -1 if no shape holds the vehicle on
 * its track. */
static int hold_track(tow_t *p, double S, double T0, double below, int N, double tow_y, double g0,
                      double *psi, shot_t *sh, double *reach)
{
    const double tol = 1e-10 * S, big = 0.3, lim = 0.5 * M_PI - 1e-6;
    double x0 = p->phi, x1 = NAN, g1 = NAN, psi1 = *psi;
    shot_t s1;
    if (fabs(g0) <= tol)
        return 0;
    double step = fmax(-big, fmin(big, g0 / S));
    for (int k = 0; k < 30 && !isfinite(x1); k++, step *= 0.5) {
        double x = fmax(-lim, fmin(lim, x0 + step)), ps = *psi, g;
        if (at_phi(p, x, S, T0, below, N, tow_y, &ps, &s1, reach, &g) == 0) {
            x1 = x;
            g1 = g;
            psi1 = ps;
        }
    }
    if (!isfinite(x1))
        return -1;
    double psi0 = *psi;
    shot_t s0 = *sh;
    int side = 0;
    for (int it = 0; it < 100; it++) {
        if (fabs(g1) <= tol) {
            p->phi = x1;
            *psi = psi1;
            *sh = s1;
            return 0;
        }
        const int bracket = (g0 < 0.0) != (g1 < 0.0);
        double x = x1 - g1 * (x1 - x0) / (g1 - g0);
        if (bracket) {
            if (!(x > fmin(x0, x1) && x < fmax(x0, x1)))
                x = 0.5 * (x0 + x1);
        } else if (!isfinite(x) || fabs(x - x1) > big) {
            x = x1 + (x - x1 > 0.0 ? big : -big);
        }
        x = fmax(-lim, fmin(lim, x));
        if (!bracket && x == x1)
            return -1;
        double ps = psi1, g;
        shot_t sx;
        if (at_phi(p, x, S, T0, below, N, tow_y, &ps, &sx, reach, &g) != 0)
            return -1;
        if (!bracket) {
            x0 = x1;
            g0 = g1;
            psi0 = psi1;
            s0 = s1;
            x1 = x;
            g1 = g;
            psi1 = ps;
            s1 = sx;
            continue;
        }
        /* keep the bracket: x replaces the end of its own sign */
        if ((g < 0.0) == (g1 < 0.0)) {
            x1 = x;
            g1 = g;
            psi1 = ps;
            s1 = sx;
            if (side == 1)
                g0 *= 0.5;
            side = 1;
        } else {
            x0 = x;
            g0 = g;
            psi0 = ps;
            s0 = sx;
            if (side == -1)
                g1 *= 0.5;
            side = -1;
        }
        if (fabs(g0) < fabs(g1) && fabs(g0) <= tol) {
            p->phi = x0;
            *psi = psi0;
            *sh = s0;
            return 0;
        }
        if (fabs(x1 - x0) < 1e-15)
            break;
    }
    return -1;
}

/* the reason a steady state does not exist, in the result (sys_err.h) */
#define say(r, ...) set_err((r)->reason, sizeof(r)->reason, __VA_ARGS__)

/* The shape of the steady tow: the tip angle psi (and p->phi) whose
 * shooting has the vehicle below + at tow_y (on its track when track), the
 * rods sampled into rq->rod_dir if asked. 1 found; 0 with the reason in r. */
static int find_shape(tow_t *p, const cs_steady_req_t *rq, double below, double tow_y, int track, int N,
                      double *psi, shot_t *sh, cs_steady_result_t *r)
{
    const double S = rq->scope_m, T0 = rq->tension_n, V = rq->ship_speed_mps;
    double reach = 0.0, miss = 0.0;
    *psi = rq->tip_angle_guess_deg * M_PI / 180.0;
    int found = at_phi(p, track ? rq->lateral_angle_guess_deg * M_PI / 180.0 : 0.0, S, T0, below, N, tow_y,
                       psi, sh, &reach, &miss) == 0;
    if (found && track && fabs(miss) > 1e-10 * S &&
        hold_track(p, S, T0, below, N, tow_y, miss, psi, sh, &reach) != 0) {
        say(r,
            "no steady tow shape holds the vehicle on its track %.1f m below the tow point: %.1f m of cable "
            "with %.1f N at the vehicle, bent by the current across the track",
            below, S, T0);
        return 0;
    }
    if (!found) {
        if (isfinite(reach))
            say(r,
                "no steady tow shape: with %.1f N at the vehicle and %.3f m/s through the water, %.1f m of "
                "cable reaches at most %.1f m below the tow point (drag and weight bend it), %.1f m asked",
                T0, V, S, reach, below);
        else
            say(r, "no steady tow shape with %.1f N at the vehicle on %.1f m of cable", T0, S);
        return 0;
    }
    if (rq->rod_dir && shoot(p, S, T0, *psi, N, sh, rq->rod_dir) != 0) {
        say(r, "the steady shape could not be sampled on %d rods", N);
        return 0;
    }
    return 1;
}

/* The found shape's geometry: angles, the vehicle's place, lambda, the tow
 * point's tension and the cable's direction there, d (from the tow point
 * into the water: the tangent there is along the force, the first rod's
 * direction being the tangent half a rod further in). */
static void shape_result(const tow_t *p, double T0, double psi, const shot_t *sh, cs_steady_result_t *r,
                         double d[3])
{
    r->tip_angle_deg = psi * 180.0 / M_PI;
    r->lateral_angle_deg = p->phi * 180.0 / M_PI;
    for (int i = 0; i < 3; i++)
        r->vehicle_rel_m[i] = -sh->tow_rel[i];
    r->standoff_m = r->vehicle_rel_m[0];
    r->lateral_m = r->vehicle_rel_m[1];
    r->lambda_n[0] = T0 * cos(psi) * cos(p->phi);
    r->lambda_n[1] = T0 * sin(p->phi);
    r->lambda_n[2] = -T0 * sin(psi) * cos(p->phi);
    r->tow_tension_n = sqrt(sh->tow_force[0] * sh->tow_force[0] + sh->tow_force[1] * sh->tow_force[1] +
                            sh->tow_force[2] * sh->tow_force[2]);
    for (int i = 0; i < 3; i++)
        d[i] = sh->tow_force[i] / r->tow_tension_n;
    r->ship_angle_deg = atan2(-d[2], d[0]) * 180.0 / M_PI;
    r->ship_depression_deg = asin(fmax(-1.0, fmin(1.0, -d[2]))) * 180.0 / M_PI;
}

int cs_steady_solve(const cs_system_model_t *m, const cs_steady_req_t *rq, cs_steady_result_t *r)
{
    memset(r, 0, sizeof *r);
    const double S = rq->scope_m, T0 = rq->tension_n, V = rq->ship_speed_mps, depth = rq->depth_m;
    const int N = rq->n_rods > 0 ? rq->n_rods : FINE_RODS;
    if (!(S > 0.0) || !isfinite(S) || !(T0 > 0.0) || !isfinite(T0) || !isfinite(V) || !isfinite(depth) ||
        depth < 0.0 || rq->n_rods < 0 || rq->n_rods > 100000) {
        say(r, "needs scope > 0, tension > 0, a finite speed and a depth >= 0 (got %g m, %g N, %g m/s, %g m)",
            S, T0, V, depth);
        return -1;
    }
    const cs_part_t *ship = cs_part_of(m, CS_PART_SHIP), *vehicle = cs_part_of(m, CS_PART_VEHICLE);
    double tow_point[3];
    ship->tow_point(m, tow_point);
    const double below = depth + tow_point[2];
    if (below >= S) {
        say(r, "a scope of %.1f m cannot reach the vehicle %.1f m below the tow point", S, below);
        return 0;
    }
    tow_t p;
    tow_init(&p, &m->cable, &m->current, V, -depth);
    if (rq->rod_guess && rq->n_rods < 1) {
        say(r, "a shape guess needs n_rods");
        return -1;
    }
    p.guess = rq->rod_guess;
    const int track = vehicle->holds_track(m);
    /* on the track: the vehicle at its offset from the ship's track, the tow
     * point at tow_y from it */
    const double tow_y = tow_point[1] - rq->lateral_offset_m;
    double psi, d[3];
    shot_t sh;
    if (!find_shape(&p, rq, below, tow_y, track, N, &psi, &sh, r))
        return 0;
    shape_result(&p, T0, psi, &sh, r, d);
    /* The vehicle at rest in the ship's frame, in the water at its depth:
     * what that takes, and whether it has it (its part's steady). */
    cs_part_steady_t in = {
        .ship_speed_mps = V, .depth_m = depth, .lateral_offset_m = rq->lateral_offset_m, .tension_n = T0};
    if (p.current) {
        double pos[3] = {0.0, 0.0, -depth};
        cs__system_current_at((void *)p.current, pos, 0.0, in.water_mps);
    }
    if (vehicle->steady(m, &in, r) != 0)
        return 0;
    r->exists = 1;
    const double amin = rq->min_ship_angle_deg > 0.0 ? rq->min_ship_angle_deg : CS_STEADY_MIN_SHIP_ANGLE_DEG;
    if (r->ship_depression_deg < amin) {
        say(r,
            "the cable leaves the tow point %.1f deg below the horizontal, leading %s; clearing the ship "
            "needs at least %.1f deg",
            r->ship_depression_deg, d[0] >= 0.0 ? "forward under the hull" : "aft into the propeller wash",
            amin);
        return 0;
    }
    r->feasible = 1;
    return 0;
}

int cs_steady_tow_shape(const cs_cable_model_t *cm, double scope_m, double water_vel_x_mps, double tension_n,
                        double depth_below_tow_m, int n, double *node_rel_m, double *standoff_m,
                        double *tow_tension_n)
{
    if (!(tension_n > 0.0) || !(scope_m > 0.0) || n < 1 || n > 1000 || !(depth_below_tow_m < scope_m))
        return -1;
    tow_t p;
    tow_init(&p, cm, NULL, -water_vel_x_mps, -depth_below_tow_m);
    const int N = n * ((FINE_RODS + n - 1) / n);
    double psi, reach;
    shot_t sh;
    if (find_tip_angle(&p, scope_m, tension_n, depth_below_tow_m, N, &psi, &sh, &reach) != 0)
        return -1;
    double *rods = malloc(3 * (size_t)N * sizeof(double));
    if (!rods || shoot(&p, scope_m, tension_n, psi, N, &sh, rods) != 0) {
        free(rods);
        return -1;
    }
    const int stride = N / n;
    double pos[3] = {0.0, 0.0, 0.0};
    memcpy(node_rel_m, pos, sizeof pos);
    for (int k = 0; k < n; k++) {
        for (int j = 0; j < stride; j++)
            for (int i = 0; i < 3; i++)
                pos[i] += scope_m / N * rods[3 * (k * stride + j) + i];
        memcpy(node_rel_m + 3 * (k + 1), pos, sizeof pos);
    }
    free(rods);
    *standoff_m = -sh.tow_rel[0];
    if (tow_tension_n)
        *tow_tension_n = sqrt(sh.tow_force[0] * sh.tow_force[0] + sh.tow_force[1] * sh.tow_force[1] +
                              sh.tow_force[2] * sh.tow_force[2]);
    return 0;
}
