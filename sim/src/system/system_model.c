/* The system's model as a whole: its check (the parts' included), the
 * integrators' names, the step's rule, the current profile. */
#include <math.h>
#include <string.h>

#include "system_internal.h"

/* ---- current profile ------------------------------------------------------ */

void cs__system_current_at(void *ctx, const double pos[3], double t_s, double vel[3])
{
    (void)t_s;
    const cs_current_model_t *c = ctx;
    double d = -pos[2];
    int k = c->n_points;
    if (k == 1 || d <= c->depth_m[0]) {
        memcpy(vel, c->vel_mps[0], 3 * sizeof(double));
        return;
    }
    if (d >= c->depth_m[k - 1]) {
        memcpy(vel, c->vel_mps[k - 1], 3 * sizeof(double));
        return;
    }
    int i = 0;
    while (d > c->depth_m[i + 1])
        i++;
    double f = (d - c->depth_m[i]) / (c->depth_m[i + 1] - c->depth_m[i]);
    for (int j = 0; j < 3; j++)
        vel[j] = (1 - f) * c->vel_mps[i][j] + f * c->vel_mps[i + 1][j];
}

/* ---- validation ----------------------------------------------------------- */

static int pos_finite(double v)
{
    return isfinite(v) && v > 0.0;
}

static int nonneg_finite(double v)
{
    return isfinite(v) && v >= 0.0;
}

int cs__system_model_check(const cs_system_model_t *m, char *err, size_t err_len)
{
    char cerr[200];
    if (cs_cable_model_check(&m->cable, cerr, sizeof cerr) != 0) {
        set_err(err, err_len, "cable: %s", cerr);
        return -1;
    }
    CHECK(isfinite(m->dt_s) && m->dt_s >= CS_DT_MIN_S * (1.0 - 1e-9),
          "dt_s must be at least %g s (the lower bound: finer steps gain nothing measurable), "
          "got %g",
          CS_DT_MIN_S, m->dt_s);
    CHECK(m->dt_s <= CS_DT_MAX_S * (1.0 + 1e-9),
          "dt_s must be at most %g s (the upper bound: the control period), got %g", CS_DT_MAX_S, m->dt_s);
    CHECK(cs_integrator_name(m->integrator) != NULL,
          "integrator must be %d (semi-implicit), %d (rk4) or %d (extrapolated), got %d",
          CS_INTEGRATOR_SEMI_IMPLICIT, CS_INTEGRATOR_RK4, CS_INTEGRATOR_EXTRAPOLATED, m->integrator);
    CHECK(!m->dense_oracle || m->integrator == CS_INTEGRATOR_RK4,
          "dense_oracle evaluates plain accelerations: it needs integrator rk4");
    CHECK(nonneg_finite(m->min_scope_m), "min_scope_m must be >= 0, got %g", m->min_scope_m);
    /* every registered part's parameters, whether in force or not: a
     * scenario's values are all checked */
    for (size_t i = 0; i < cs_parts_count(); i++)
        if (cs_parts_at(i)->check(m, err, err_len) != 0)
            return -1;
    for (int r = 0; r < CS_PART_ROLES; r++)
        CHECK(cs_part_of(m, r) != NULL, "part_model[%d] names no registered part (%d)", r, m->part_model[r]);
    const cs_current_model_t *c = &m->current;
    CHECK(c->n_points >= 0 && c->n_points <= 16, "current.n_points must be 0..16, got %d", c->n_points);
    for (int i = 0; i < c->n_points; i++) {
        CHECK(nonneg_finite(c->depth_m[i]), "current.depth_m[%d] must be >= 0", i);
        CHECK(i == 0 || c->depth_m[i] > c->depth_m[i - 1], "current.depth_m must increase (point %d)", i);
        for (int j = 0; j < 3; j++)
            CHECK(isfinite(c->vel_mps[i][j]), "current.vel_mps[%d][%d] is not finite", i, j);
    }
    const cs_constraint_model_t *k = &m->constraint;
    CHECK(nonneg_finite(k->k1) && nonneg_finite(k->k2) && nonneg_finite(k->k3),
          "constraint.k1, k2, k3 must be >= 0");
    /* Routh-Hurwitz for s^3 + k1 s^2 + k2 s + k3: the error must decay. */
    CHECK(k->k1 > 0.0 && k->k2 > 0.0 && k->k1 * k->k2 > k->k3,
          "constraint gains make e'' + k1 e' + k2 e + k3 int e = 0 unstable (need k1, k2 > 0, k1 k2 > k3)");
    CHECK(k->solver == CS_LAMBDA_NEWTON || k->solver == CS_LAMBDA_EQ33, "constraint.solver must be 0 or 1");
    CHECK(pos_finite(k->tol_n), "constraint.tol_n must be > 0, got %g", k->tol_n);
    CHECK(k->max_iter >= 1 && k->max_iter <= 10000, "constraint.max_iter must be 1..10000, got %d",
          k->max_iter);
    CHECK(k->tip_mode >= CS_TIP_VEHICLE && k->tip_mode <= CS_TIP_FREE, "constraint.tip_mode must be 0..2");
    return cs_waves_model_check(&m->waves, err, err_len);
}

/* ---- integrators ---------------------------------------------------------- */

const char *cs_integrator_name(int integrator)
{
    switch (integrator) {
    case CS_INTEGRATOR_SEMI_IMPLICIT:
        return "semi-implicit";
    case CS_INTEGRATOR_RK4:
        return "rk4";
    case CS_INTEGRATOR_EXTRAPOLATED:
        return "extrapolated";
    default:
        return NULL;
    }
}

int cs_integrator_from_name(const char *name)
{
    for (int i = CS_INTEGRATOR_SEMI_IMPLICIT; i <= CS_INTEGRATOR_EXTRAPOLATED; i++)
        if (name && !strcmp(name, cs_integrator_name(i)))
            return i;
    return -1;
}

int cs_system_dt_check(double dt_s, double *snapped_s, char *err, size_t err_len)
{
    if (!isfinite(dt_s) || dt_s <= 0.0) {
        set_err(err, err_len, "dt %g s is not a positive time", dt_s);
        return -1;
    }
    if (dt_s < CS_DT_MIN_S * (1.0 - 1e-9)) {
        set_err(err, err_len,
                "dt %g s is below the lower bound %g s (a finer step gains nothing measurable here and "
                "takes more than 10^7 steps for a 900 s run)",
                dt_s, CS_DT_MIN_S);
        return -1;
    }
    if (dt_s > CS_DT_MAX_S * (1.0 + 1e-9)) {
        set_err(err, err_len, "dt %g s is above the upper bound %g s (the control period)", dt_s,
                CS_DT_MAX_S);
        return -1;
    }
    const double steps = CS_DT_MAX_S / dt_s, k = floor(steps + 0.5);
    if (fabs(steps - k) > 1e-5 * steps) {
        const double lo = floor(steps), hi = lo + 1.0;
        set_err(
            err, err_len,
            "dt %.9g s does not divide the %g s control period; the nearest steps that do are %g s and %g s",
            dt_s, CS_DT_MAX_S, CS_DT_MAX_S / hi, CS_DT_MAX_S / lo);
        return -1;
    }
    if (snapped_s)
        *snapped_s = CS_DT_MAX_S / k;
    return 0;
}
