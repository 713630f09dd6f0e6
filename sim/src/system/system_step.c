/* The three fixed-step integrators over the composed system (README.md
 * derives them); they see the state as nx numbers and the composer's
 * evaluation and linearly implicit substep (system.c).
 * - extrapolated (default): the semi-implicit step Richardson-extrapolated.
 * - semi-implicit: one linearly implicit Euler step, the cable's
 *   drag Jacobian and geometric stiffness in the recursion, the tip constraint
 *   discretised for the step; one cable evaluation per step.
 * - rk4: classical RK4 with the lambda solve in every stage; the derivative at
 *   the end of a step is kept as the first stage of the next one (and gives the
 *   observation its lambda, constraint error and node positions), so a step
 *   costs four cable evaluations. */
#include <string.h>

#include "system_internal.h"

/* The two stiff-stable steps start from a solved state (the geometric
 * stiffness needs its tensions) and end alike: observe, keep the step's
 * stiffness, drop the reusable stage. */
static int stiff_step_begin(cs_system_t *s)
{
    s->iters_step = 0;
    s->stiff_step = 0.0;
    s->stiff_axial = 0;
    return !cs_cable_work_tension(cs__system_work(s)) && cs__system_eval_here(s) != 0 ? -1 : 0;
}

static int stiff_step_end(cs_system_t *s, int failed, char *err, size_t err_len)
{
    s->have_k1 = 0;
    if (failed) {
        set_err(err, err_len, "%s", s->fail_msg);
        return -1;
    }
    cs__system_observe_state(s);
    s->last_stiff_step = s->stiff_step;
    s->last_stiff_axial = s->stiff_axial;
    return cs__system_check_after_step(s, err, err_len);
}

static int step_semi_implicit(cs_system_t *s, char *err, size_t err_len)
{
    const int failed = stiff_step_begin(s) != 0 || cs__system_euler_substep(s, s->m.dt_s) != 0;
    return stiff_step_end(s, failed, err, err_len);
}

/* Richardson extrapolation of the semi-implicit step (README.md): one step
 * of h and two of h/2 from the same state, x = 2 x_{h/2,h/2} - x_h, which
 * cancels the first-order error (the extrapolated linearly implicit Euler of
 * LIMEX/SEULEX, its second column). Stability function 2/(1 - z/2)^2 -
 * 1/(1 - z): below 1 in modulus on the left half-plane, 0 at infinity. Both
 * branches start from the same tensions (one W matrix per step size). Three
 * cable evaluations. */
static int step_extrapolated(cs_system_t *s, char *err, size_t err_len)
{
    const double h = s->m.dt_s, t0 = s->t;
    const int nx = s->nx, n = s->n;
    double *x0 = s->xs, *xh = s->k[2], *T0 = s->k[3];
    if (stiff_step_begin(s) != 0)
        return stiff_step_end(s, 1, err, err_len);
    memcpy(x0, s->x, (size_t)nx * sizeof(double));
    memcpy(T0, cs_cable_work_tension(cs__system_work(s)), (size_t)n * sizeof(double));
    double warm0[3], lh[3];
    memcpy(warm0, s->lambda_warm, sizeof warm0);
    s->slack_seen = 0;
    if (cs__system_euler_substep(s, h) != 0)
        return stiff_step_end(s, 1, err, err_len);
    memcpy(xh, s->x, (size_t)nx * sizeof(double));
    memcpy(lh, s->lambda, sizeof lh);
    memcpy(s->x, x0, (size_t)nx * sizeof(double));
    s->t = t0;
    memcpy(s->lambda_warm, warm0, sizeof warm0);
    cs_cable_work_set_tension(cs__system_work(s), T0);
    if (cs__system_euler_substep(s, 0.5 * h) != 0 || cs__system_euler_substep(s, 0.5 * h) != 0)
        return stiff_step_end(s, 1, err, err_len);
    /* A slack rod in any of the three makes the step non-smooth (the clip's
     * kink): the extrapolation's error cancellation needs a smooth step and
     * doubles the branches' disagreement instead, so the step keeps the two
     * half steps' result there (first order across the snap). */
    if (s->slack_seen > 0) {
        s->unextrapolated++;
    } else {
        for (int i = 0; i < nx; i++)
            s->x[i] = 2.0 * s->x[i] - xh[i];
        for (int i = 0; i < 3; i++)
            s->lambda[i] = 2.0 * s->lambda[i] - lh[i];
    }
    s->t = t0 + h;
    return stiff_step_end(s, 0, err, err_len);
}

static int step_rk4(cs_system_t *s, char *err, size_t err_len)
{
    const double h = s->m.dt_s;
    const int nx = s->nx;
    double l[3], e[3];
    s->iters_step = 0;
    s->stiff_step = 0.0;
    s->stiff_axial = 0;
    if (!s->have_k1 && cs__system_eval_here(s) != 0)
        goto failed;
    static const double c[3] = {0.5, 0.5, 1.0};
    for (int st = 1; st < 4; st++) {
        for (int i = 0; i < nx; i++)
            s->xs[i] = s->x[i] + c[st - 1] * h * s->k[st - 1][i];
        if (cs__system_deriv(s, s->t + c[st - 1] * h, s->xs, s->k[st], l, e, &s->iters_step, NULL, 0.0) != 0)
            goto failed;
    }
    for (int i = 0; i < nx; i++)
        s->x[i] += h / 6.0 * (s->k[0][i] + 2.0 * (s->k[1][i] + s->k[2][i]) + s->k[3][i]);
    s->t += h;
    if (cs__system_check_after_step(s, err, err_len) != 0)
        return -1;
    if (cs__system_eval_here(s) != 0)
        goto failed;
    /* RK4's real-axis stability bound: beyond it the drag relaxation of
     * some rod, or an elastic cable's highest axial mode, is integrated
     * unstably (reported, see PARAMETERS.md). */
    s->last_stiff_step = s->stiff_step;
    s->last_stiff_axial = s->stiff_axial;
    if (s->stiff_step > 2.785)
        s->stiff_steps++;
    return cs__system_check_after_step(s, err, err_len);
failed:
    s->have_k1 = 0;
    set_err(err, err_len, "%s", s->fail_msg);
    return -1;
}

int cs_system_step(cs_system_t *s, char *err, size_t err_len)
{
    if (cs__system_guidance_advance(s))
        s->have_k1 = 0;
    if (s->m.integrator == CS_INTEGRATOR_RK4)
        return step_rk4(s, err, err_len);
    if (s->m.integrator == CS_INTEGRATOR_EXTRAPOLATED)
        return step_extrapolated(s, err, err_len);
    return step_semi_implicit(s, err, err_len);
}
