/* The tip-constraint force (paper Sec. II.C). With the stabilized constraint
 * e'' + k1 e' + k2 e + k3 int e = 0 and a_P = G + H lambda, lambda solves
 *   F(lambda) = G + H lambda - a_tip(lambda) + kterm = 0.
 * Newton uses J = H - d a_tip / d lambda, which adds the holder's own
 * compliance to the cable's and so stays well conditioned where H alone is
 * nearly singular (a taut cable). Eq. 33 is kept as written for comparison: it
 * inverts H alone and converges only while the cable tip is more compliant
 * than the vehicle. */
#include <float.h>
#include <math.h>
#include <string.h>

#include "cablesim/sys_parts.h"
#include "sys_math.h"

int cs_solve3(const double A[9], const double b[3], double x[3])
{
    double M[3][4];
    double scale = 0.0;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            M[i][j] = A[3 * i + j];
            scale = fmax(scale, fabs(M[i][j]));
        }
        M[i][3] = b[i];
    }
    if (!(scale > 0.0) || !isfinite(scale))
        return -1;
    for (int c = 0; c < 3; c++) {
        int p = c;
        for (int r = c + 1; r < 3; r++)
            if (fabs(M[r][c]) > fabs(M[p][c]))
                p = r;
        if (fabs(M[p][c]) <= 1e-13 * scale)
            return -1;
        if (p != c)
            for (int j = 0; j < 4; j++) {
                double t = M[c][j];
                M[c][j] = M[p][j];
                M[p][j] = t;
            }
        for (int r = c + 1; r < 3; r++) {
            double f = M[r][c] / M[c][c];
            for (int j = c; j < 4; j++)
                M[r][j] -= f * M[c][j];
        }
    }
    for (int i = 2; i >= 0; i--) {
        double s = M[i][3];
        for (int j = i + 1; j < 3; j++)
            s -= M[i][j] * x[j];
        x[i] = s / M[i][i];
    }
    return 0;
}

static void residual(const double G[3], const double H[9], const double kterm[3], const double a[3],
                     const double l[3], double F[3])
{
    for (int i = 0; i < 3; i++)
        F[i] = G[i] + H[3 * i] * l[0] + H[3 * i + 1] * l[1] + H[3 * i + 2] * l[2] - a[i] + kterm[i];
}

/* The lambda solve gave up: res says so and why (a static string); -1, its
 * functions' failure value (the system layer's messages are set_err's). */
static int not_converged(cs_lambda_result_t *res, const char *why)
{
    res->converged = 0;
    res->why = why;
    return -1;
}

static int solve_newton(const cs_constraint_model_t *c, const double G[3], const double H[9],
                        const double kterm[3], cs_tip_accel_fn accel, void *ctx, double l[3],
                        cs_lambda_result_t *res)
{
    double a[3], da[9], F[3], J[9], d[3];
    accel(ctx, l, a, da);
    residual(G, H, kterm, a, l, F);
    for (int it = 0; it <= c->max_iter; it++) {
        for (int i = 0; i < 9; i++)
            J[i] = H[i] - da[i];
        if (cs_solve3(J, F, d) != 0)
            return not_converged(res, "singular");
        double dn = norm3(d);
        if (!isfinite(dn))
            return not_converged(res, "non-finite");
        /* |J^-1 F| is the force by which lambda misses the solution of the
         * local linear model: the convergence measure in newtons. */
        res->residual_n = dn;
        /* What double precision can resolve: F is a difference of terms of
         * size fscale (for a taut cable G and H lambda are huge and cancel),
         * so lambda is known to eps fscale |J^-1| at best, |J^-1| >= |d|/|F|. */
        double fn = norm3(F), hn = 0.0;
        for (int i = 0; i < 9; i++)
            hn += H[i] * H[i];
        double fscale = norm3(G) + sqrt(hn) * norm3(l) + norm3(a) + norm3(kterm);
        double floor_n = fn > 0.0 ? 64.0 * DBL_EPSILON * fscale * dn / fn : 0.0;
        if (dn <= c->tol_n || dn <= floor_n) {
            res->converged = 1;
            res->at_roundoff = dn > c->tol_n;
            res->why = NULL;
            return 0;
        }
        if (it == c->max_iter)
            break;
        res->iterations++;
        /* Backtracking on |F|: the holder's Jacobian is piecewise constant,
         * and a full step across a limiter can overshoot. */
        double f0 = norm3(F), t = 1.0, ln[3], an[3], dan[9], Fn[3];
        for (int k = 0; k < 30; k++) {
            for (int i = 0; i < 3; i++)
                ln[i] = l[i] - t * d[i];
            accel(ctx, ln, an, dan);
            residual(G, H, kterm, an, ln, Fn);
            if (norm3(Fn) <= (1.0 - 1e-4 * t) * f0 || k == 29)
                break;
            t *= 0.5;
        }
        memcpy(l, ln, sizeof ln);
        memcpy(a, an, sizeof an);
        memcpy(da, dan, sizeof dan);
        memcpy(F, Fn, sizeof Fn);
    }
    return not_converged(res, "max_iter");
}

static int solve_eq33(const cs_constraint_model_t *c, const double G[3], const double H[9],
                      const double kterm[3], cs_tip_accel_fn accel, void *ctx, double l[3],
                      cs_lambda_result_t *res)
{
    /* Started, as in the paper, from the holder's acceleration with the
     * (unknown) cable force neglected. */
    double a[3], da[9], b[3], ln[3];
    l[0] = l[1] = l[2] = 0.0;
    for (int it = 0; it < c->max_iter; it++) {
        accel(ctx, l, a, da);
        for (int i = 0; i < 3; i++)
            b[i] = a[i] - G[i] - kterm[i];
        if (cs_solve3(H, b, ln) != 0)
            return not_converged(res, "singular");
        res->iterations++;
        double step[3] = {ln[0] - l[0], ln[1] - l[1], ln[2] - l[2]};
        double sn = norm3(step);
        memcpy(l, ln, sizeof ln);
        if (!isfinite(sn))
            return not_converged(res, "non-finite");
        res->residual_n = sn;
        if (sn <= c->tol_n) {
            res->converged = 1;
            res->why = NULL;
            return 0;
        }
        /* A tip force of a million tonnes is no tension any cable carries. */
        if (norm3(l) > 1e10)
            return not_converged(res, "diverged");
    }
    return not_converged(res, "max_iter");
}

int cs_lambda_solve(const cs_constraint_model_t *c, const double G[3], const double H[9],
                    const double kterm[3], cs_tip_accel_fn accel, void *ctx, double lambda_n[3],
                    cs_lambda_result_t *res)
{
    res->iterations = 0;
    res->converged = 0;
    res->residual_n = INFINITY;
    res->why = NULL;
    res->at_roundoff = 0;
    if (c->solver == CS_LAMBDA_EQ33)
        return solve_eq33(c, G, H, kterm, accel, ctx, lambda_n, res);
    return solve_newton(c, G, H, kterm, accel, ctx, lambda_n, res);
}
