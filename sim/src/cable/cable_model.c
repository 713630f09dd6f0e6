/* Cable model: validation, derived quantities, hinge frames, external forces,
 * kinematics and energy. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cable_internal.h"

const double cs__tow_frame[3][3] = {{0.0, -1.0, 0.0}, {-1.0, 0.0, 0.0}, {0.0, 0.0, -1.0}};

int cs__cable_error(char *err, size_t err_len, const char *prefix, const char *fmt, ...)
{
    if (err && err_len) {
        int k = snprintf(err, err_len, "%s: ", prefix);
        if (k >= 0 && (size_t)k < err_len) {
            va_list ap;
            va_start(ap, fmt);
            vsnprintf(err + k, err_len - (size_t)k, fmt, ap);
            va_end(ap);
        }
    }
    return -1;
}

/* "cable model: FIELD WHY" */
static int model_error(char *err, size_t err_len, const char *field, const char *why)
{
    return cs__cable_error(err, err_len, "cable model", "%s %s", field, why);
}

int cs_cable_is_elastic(const cs_cable_model_t *m)
{
    return m && isfinite(m->ea_n);
}

void cs_cable_model_default(cs_cable_model_t *m, int n)
{
    /* every number and its reason: sim/PARAMETERS.md, "Cable" */
    *m = (cs_cable_model_t){
        .n = n,
        .diameter_m = 0.004,
        .cable_density_kgpm3 = 1300.0,
        .water_density_kgpm3 = 1025.0,
        .gravity_mps2 = 9.81,
        .axial_friction_coeff = 0.003,
        .normal_drag_coeff = 1.2,
        .added_mass_coeff = 1.0,
        .hinge_stiffness_nm_per_rad = 0.002,
        .hinge_damping_nms_per_rad = 0.05,
        .flags = 0,
        .ea_n = INFINITY, /* inextensible; the system's default stretches (PARAMETERS.md) */
        .axial_damping_ns = 0.0,
    };
}

double *cs__block_alloc(double **const slots[], const size_t lens[], size_t count)
{
    size_t total = 0;
    for (size_t i = 0; i < count; i++)
        total += lens[i];
    double *block = calloc(total ? total : 1, sizeof *block);
    if (!block)
        return NULL;
    double *b = block;
    for (size_t i = 0; i < count; i++) {
        *slots[i] = b;
        b += lens[i];
    }
    return block;
}

int cs_cable_model_check(const cs_cable_model_t *m, char *err, size_t err_len)
{
    if (!m)
        return model_error(err, err_len, "model", "is NULL");
    if (m->n < 1 || m->n > 1000)
        return model_error(err, err_len, "n", "must be 1..1000");
    struct {
        const char *name;
        double v;
        int positive; /* 1: > 0, 0: >= 0 */
    } f[] = {
        {"diameter_m", m->diameter_m, 1},
        {"cable_density_kgpm3", m->cable_density_kgpm3, 1},
        {"water_density_kgpm3", m->water_density_kgpm3, 0},
        {"gravity_mps2", m->gravity_mps2, 0},
        {"axial_friction_coeff", m->axial_friction_coeff, 0},
        {"normal_drag_coeff", m->normal_drag_coeff, 0},
        {"added_mass_coeff", m->added_mass_coeff, 0},
        {"hinge_stiffness_nm_per_rad", m->hinge_stiffness_nm_per_rad, 0},
        {"hinge_damping_nms_per_rad", m->hinge_damping_nms_per_rad, 0},
    };
    for (size_t i = 0; i < sizeof f / sizeof f[0]; i++) {
        if (!isfinite(f[i].v))
            return model_error(err, err_len, f[i].name, "must be finite");
        if (f[i].positive ? !(f[i].v > 0.0) : !(f[i].v >= 0.0))
            return model_error(err, err_len, f[i].name, f[i].positive ? "must be > 0" : "must be >= 0");
    }
    if (m->flags & ~CS_CABLE_FLAGS_ALL)
        return model_error(err, err_len, "flags", "has unknown bits");
    if (isnan(m->ea_n) || !(m->ea_n > 0.0))
        return model_error(err, err_len, "ea_n", "must be > 0 (INFINITY: inextensible)");
    if (!isfinite(m->axial_damping_ns) || !(m->axial_damping_ns >= 0.0))
        return model_error(err, err_len, "axial_damping_ns", "must be finite and >= 0");
    return 0;
}

int cs_cable_state_check(const cs_cable_model_t *m, const cs_cable_state_t *s, char *err, size_t err_len)
{
    static const char who[] = "cable state";
    if (!s || !s->q_rad || !s->qd_radps)
        return cs__cable_error(err, err_len, who, "missing arrays");
    if (!isfinite(s->scope_m) || !(s->scope_m > 0.0))
        return cs__cable_error(err, err_len, who, "scope_m must be finite and > 0 (got %g)", s->scope_m);
    if (!isfinite(s->scope_rate_mps) || !isfinite(s->scope_acc_mps2))
        return cs__cable_error(err, err_len, who, "scope rate/acceleration must be finite");
    for (int i = 0; i < 2 * m->n; i++)
        if (!isfinite(s->q_rad[i]) || !isfinite(s->qd_radps[i]))
            return cs__cable_error(err, err_len, who, "hinge coordinate %d is not finite", i);
    if (cs_cable_is_elastic(m)) {
        if (!s->strain || !s->strain_rate_ps)
            return cs__cable_error(err, err_len, who, "an elastic model needs strain arrays");
        for (int j = 0; j < m->n; j++)
            if (!isfinite(s->strain[j]) || !isfinite(s->strain_rate_ps[j]) || !(s->strain[j] > -1.0))
                return cs__cable_error(err, err_len, who, "strain %d must be finite and > -1 (got %g)", j,
                                       s->strain[j]);
    }
    return 0;
}

double cs_cable_stretched_length(const cs_cable_model_t *m, const cs_cable_state_t *s)
{
    if (!cs_cable_is_elastic(m) || !s->strain)
        return s->scope_m;
    double sum = 0.0;
    for (int j = 0; j < m->n; j++)
        sum += s->strain[j];
    return s->scope_m + s->scope_m / m->n * sum;
}

double cs_cable_axial_force(const cs_cable_model_t *m, const cs_cable_state_t *s, int j)
{
    if (!cs_cable_is_elastic(m) || !s->strain || j < 0 || j >= m->n)
        return 0.0;
    const double N = m->ea_n * s->strain[j] + m->axial_damping_ns * s->strain_rate_ps[j];
    return N > 0.0 ? N : 0.0;
}

void cs__cable_derive(const cs_cable_model_t *m, const cs_cable_state_t *s, cs__cable_derived_t *d)
{
    const double area = CS_PI * m->diameter_m * m->diameter_m / 4.0;
    d->len_m = s->scope_m / m->n;
    d->len_rate_mps = s->scope_rate_mps / m->n;
    d->len_acc_mps2 = s->scope_acc_mps2 / m->n;
    d->scope_rate_mps = s->scope_rate_mps;
    d->mu_kgpm = m->cable_density_kgpm3 * area;
    double added =
        (m->flags & CS_CABLE_NO_ADDED_MASS) ? 0.0 : m->added_mass_coeff * m->water_density_kgpm3 * area;
    d->mu_normal_kgpm = d->mu_kgpm + added;
    d->mu_axial_kgpm = d->mu_kgpm + ((m->flags & CS_CABLE_ISOTROPIC_ADDED_MASS) ? added : 0.0);
    if (m->flags & CS_CABLE_NO_WEIGHT)
        d->wet_weight_npm = 0.0;
    else if (m->flags & CS_CABLE_NO_BUOYANCY)
        d->wet_weight_npm = m->cable_density_kgpm3 * area * m->gravity_mps2;
    else /* Eq. 25 with the cross-section area (the printed pi D L is a typo for pi D^2 L / 4) */
        d->wet_weight_npm = (m->cable_density_kgpm3 - m->water_density_kgpm3) * area * m->gravity_mps2;
    d->hinge_k = m->hinge_stiffness_nm_per_rad;
    d->hinge_c = m->hinge_damping_nms_per_rad;
    d->elastic = cs_cable_is_elastic(m);
    d->ea_n = d->elastic ? m->ea_n : 0.0;
    d->axial_c_ns = m->axial_damping_ns;
}

void cs__hinge_frame(const double parent[3][3], double q1, double q2, double a1[3], double a2[3],
                     double child[3][3])
{
    const double c1 = cos(q1), s1 = sin(q1), c2 = cos(q2), s2 = sin(q2);
    double mid1[3], mid2[3]; /* intermediate frame e2', e3' (e1' = parent e1) */
    for (int i = 0; i < 3; i++) {
        mid1[i] = c1 * parent[1][i] + s1 * parent[2][i];
        mid2[i] = -s1 * parent[1][i] + c1 * parent[2][i];
    }
    v3_copy(parent[0], a1);
    v3_copy(mid1, a2);
    for (int i = 0; i < 3; i++) {
        child[0][i] = c2 * parent[0][i] - s2 * mid2[i];
        child[1][i] = mid1[i];
        child[2][i] = s2 * parent[0][i] + c2 * mid2[i];
    }
}

void cs__rod_force(const cs_cable_model_t *m, const cs__cable_derived_t *d, const cs_cable_env_t *env, int j,
                   const double u[3], const double mid_pos[3], const double mid_vel[3], double force_n[3],
                   double *drag_rate_per_s, double damping[9])
{
    if (drag_rate_per_s)
        *drag_rate_per_s = 0.0;
    if (damping)
        memset(damping, 0, 9 * sizeof(double));
    const double L = d->len_m;
    force_n[0] = 0.0;
    force_n[1] = 0.0;
    force_n[2] = -d->wet_weight_npm * L;
    if (!(m->flags & CS_CABLE_NO_DRAG)) {
        double water[3] = {0.0, 0.0, 0.0};
        if (env->current)
            env->current(env->current_ctx, mid_pos, env->t_s, water);
        double vr[3], vn[3];
        for (int i = 0; i < 3; i++)
            vr[i] = mid_vel[i] - water[i];
        const double v1 = v3_dot(vr, u);
        v3_axpy(vr, -v1, u, vn);
        const double vn_mag = sqrt(v3_dot(vn, vn));
        const double ka = 0.5 * m->water_density_kgpm3 * CS_PI * m->diameter_m * L * m->axial_friction_coeff;
        const double kn = 0.5 * m->water_density_kgpm3 * m->diameter_m * L * m->normal_drag_coeff;
        for (int i = 0; i < 3; i++)
            force_n[i] -= ka * fabs(v1) * v1 * u[i] + kn * vn_mag * vn[i];
        if (drag_rate_per_s) {
            /* d(k |v| v)/dv = 2 k |v| along v, per apparent mass of the rod */
            const double rn = 2.0 * kn * vn_mag / (d->mu_normal_kgpm * L);
            const double ra = 2.0 * ka * fabs(v1) / (d->mu_axial_kgpm * L);
            *drag_rate_per_s = rn > ra ? rn : ra;
        }
        if (damping) {
            const double ca = 2.0 * ka * fabs(v1), cn = kn * vn_mag;
            const double cv = vn_mag > 0.0 ? kn / vn_mag : 0.0;
            for (int r = 0; r < 3; r++)
                for (int c = 0; c < 3; c++) {
                    const double uu = u[r] * u[c];
                    damping[3 * r + c] = ca * uu + cn * ((r == c ? 1.0 : 0.0) - uu) + cv * vn[r] * vn[c];
                }
        }
    }
    if (j == 0 && !(m->flags & CS_CABLE_NO_MASS_FLUX)) {
        /* Material leaves the tow point with the ship's velocity plus the
         * payout rate along the rod; the force is the momentum it brings
         * relative to rod 1 (Eq. 26 with velocities relative to the ship). */
        const double sd = d->scope_rate_mps;
        for (int i = 0; i < 3; i++)
            force_n[i] -= d->mu_kgpm * sd * (mid_vel[i] - env->tow_vel_mps[i] - sd * u[i]);
    }
}

/* Forward kinematics shared by the public kinematics, energy and set_shape
 * callers: rod j's frame, angular velocity and hinge point/velocity. */
typedef struct {
    double frame[3][3];
    double omega[3];
    double pos[3], vel[3]; /* hinge point Q_j */
} kin_cursor_t;

static void kin_start(const cs_cable_env_t *env, kin_cursor_t *k)
{
    memcpy(k->frame, cs__tow_frame, sizeof k->frame);
    k->omega[0] = k->omega[1] = k->omega[2] = 0.0;
    v3_copy(env->tow_pos_m, k->pos);
    v3_copy(env->tow_vel_mps, k->vel);
}

/* Advances to rod j: updates frame and omega to rod j's (pos/vel stay at Q_j). */
static void kin_rod(kin_cursor_t *k, const double *q, const double *qd, int j)
{
    double a1[3], a2[3], child[3][3];
    cs__hinge_frame(k->frame, q[2 * j], q[2 * j + 1], a1, a2, child);
    for (int a = 0; a < 3; a++)
        v3_copy(child[a], k->frame[a]);
    for (int i = 0; i < 3; i++)
        k->omega[i] += a1[i] * qd[2 * j] + a2[i] * qd[2 * j + 1];
}

/* Elastic model: moves from the hinge point Q_j to the inner end of rod j's
 * mass, O_j = Q_j + L eps_j u_j (the prismatic joint). */
static void kin_stretch(kin_cursor_t *k, const cs__cable_derived_t *d, const cs_cable_state_t *s, int j)
{
    if (!d->elastic)
        return;
    const double *u = k->frame[2], e = s->strain[j];
    const double dl = d->len_m * e, dld = d->len_m * s->strain_rate_ps[j] + d->len_rate_mps * e;
    double udot[3];
    v3_cross(k->omega, u, udot);
    for (int i = 0; i < 3; i++) {
        k->pos[i] += dl * u[i];
        k->vel[i] += dld * u[i] + dl * udot[i];
    }
}

/* Moves from O_j (Q_j when inextensible) to Q_{j+1}; returns u_dot of rod j in udot. */
static void kin_next(kin_cursor_t *k, const cs__cable_derived_t *d, double udot[3])
{
    const double *u = k->frame[2];
    v3_cross(k->omega, u, udot);
    for (int i = 0; i < 3; i++) {
        k->pos[i] += d->len_m * u[i];
        k->vel[i] += d->len_rate_mps * u[i] + d->len_m * udot[i];
    }
}

void cs_cable_kinematics(const cs_cable_model_t *m, const cs_cable_state_t *s, const cs_cable_env_t *env,
                         double *node_pos_m, double *node_vel_mps)
{
    cs__cable_derived_t d;
    cs__cable_derive(m, s, &d);
    kin_cursor_t k;
    kin_start(env, &k);
    for (int j = 0; j <= m->n; j++) {
        if (node_pos_m)
            v3_copy(k.pos, node_pos_m + 3 * j);
        if (node_vel_mps)
            v3_copy(k.vel, node_vel_mps + 3 * j);
        if (j == m->n)
            break;
        double udot[3];
        kin_rod(&k, s->q_rad, s->qd_radps, j);
        kin_stretch(&k, &d, s, j);
        kin_next(&k, &d, udot);
    }
}

void cs_cable_set_shape(const cs_cable_model_t *m, cs_cable_state_t *s, const double *rod_dir)
{
    double frame[3][3];
    for (int a = 0; a < 3; a++)
        v3_copy(cs__tow_frame[a], frame[a]);
    for (int j = 0; j < m->n; j++) {
        const double *dv = rod_dir + 3 * j;
        /* direction in the parent frame: (sin q2, -sin q1 cos q2, cos q1 cos q2) */
        const double b0 = v3_dot(frame[0], dv), b1 = v3_dot(frame[1], dv), b2 = v3_dot(frame[2], dv);
        const double q2 = atan2(b0, hypot(b1, b2));
        const double q1 = (b1 == 0.0 && b2 == 0.0) ? 0.0 : atan2(-b1, b2);
        s->q_rad[2 * j] = q1;
        s->q_rad[2 * j + 1] = q2;
        s->qd_radps[2 * j] = 0.0;
        s->qd_radps[2 * j + 1] = 0.0;
        double a1[3], a2[3], child[3][3];
        cs__hinge_frame(frame, q1, q2, a1, a2, child);
        for (int a = 0; a < 3; a++)
            v3_copy(child[a], frame[a]);
    }
}

double cs_cable_energy(const cs_cable_model_t *m, const cs_cable_state_t *s, const cs_cable_env_t *env)
{
    cs__cable_derived_t d;
    cs__cable_derive(m, s, &d);
    /* two-point Gauss rule: exact for the kinetic energy, quadratic along a rod */
    const double g[2] = {0.5 - 0.5 / sqrt(3.0), 0.5 + 0.5 / sqrt(3.0)};
    kin_cursor_t k;
    kin_start(env, &k);
    double kinetic = 0.0, potential = 0.0;
    for (int j = 0; j < m->n; j++) {
        kin_rod(&k, s->q_rad, s->qd_radps, j);
        kin_stretch(&k, &d, s, j);
        const double *u = k.frame[2];
        double udot[3];
        v3_cross(k.omega, u, udot);
        for (int p = 0; p < 2; p++) {
            double v[3], lv[3];
            for (int i = 0; i < 3; i++)
                v[i] = k.vel[i] + g[p] * (d.len_rate_mps * u[i] + d.len_m * udot[i]);
            cs__lambda_apply(&d, u, v, lv);
            kinetic += 0.5 * 0.5 * d.len_m * v3_dot(v, lv);
        }
        potential += d.wet_weight_npm * d.len_m * (k.pos[2] + 0.5 * d.len_m * u[2]);
        if (j > 0)
            potential += 0.5 * d.hinge_k *
                         (s->q_rad[2 * j] * s->q_rad[2 * j] + s->q_rad[2 * j + 1] * s->q_rad[2 * j + 1]);
        if (d.elastic && s->strain[j] > 0.0) /* the spring holds no energy slack */
            potential += 0.5 * d.ea_n * d.len_m * s->strain[j] * s->strain[j];
        kin_next(&k, &d, udot);
    }
    return kinetic + potential;
}

/* |R(z)|^2 - 1 for RK4's stability function R(z) = 1 + z + z^2/2 + z^3/6 +
 * z^4/24 at z = r (c + i s): written as 2 Re w + |w|^2 with R = 1 + w, so the
 * sign is right near the origin, where |R| is 1 to within r^4. */
static double rk4_excess(double r, double c, double s)
{
    const double x = r * c, y = r * s;
    /* z^k by complex products */
    const double x2 = x * x - y * y, y2 = 2.0 * x * y;
    const double x3 = x2 * x - y2 * y, y3 = x2 * y + y2 * x;
    const double x4 = x3 * x - y3 * y, y4 = x3 * y + y3 * x;
    const double wr = x + x2 / 2.0 + x3 / 6.0 + x4 / 24.0, wi = y + y2 / 2.0 + y3 / 6.0 + y4 / 24.0;
    return 2.0 * wr + wr * wr + wi * wi;
}

/* The first radius along the unit direction (c, s), c <= 0, where z leaves
 * RK4's stability region: 2.785 on the negative real axis, 2 sqrt 2 on the
 * imaginary one, between 2.62 (about 120 deg) and 2.95 (100 deg) elsewhere.
 * A scan in steps of 0.05 (the region is star-shaped along these rays, no
 * thinner feature) and bisection to 1e-12. */
static double rk4_radius(double c, double s)
{
    double lo = 0.0, hi = 0.05;
    while (hi < 4.0 && rk4_excess(hi, c, s) <= 0.0)
        lo = hi, hi += 0.05;
    for (int i = 0; i < 50 && hi - lo > 1e-12; i++) {
        const double mid = 0.5 * (lo + hi);
        if (rk4_excess(mid, c, s) <= 0.0)
            lo = mid;
        else
            hi = mid;
    }
    return 0.5 * (lo + hi);
}

double cs__axial_rate(int n, double len_m, double mu_axial_kgpm, double ea_n, double c_ns)
{
    if (n < 1 || !(len_m > 0.0) || !(mu_axial_kgpm > 0.0) || !isfinite(ea_n) || !(ea_n > 0.0))
        return 0.0;
    /* the highest mode of the uniform fixed-free chain (README.md, "The
     * elastic cable's axial modes"): omega^2 = 4 k/m sin^2((2n-1) pi / (2 (2n+1))),
     * k = EA/L, m = mu_a L; the damper c_a/L in parallel with each spring is
     * proportional to it, so the mode keeps its shape and its damper rate is
     * beta = (c_a/EA) omega^2: s^2 + beta s + omega^2 = 0 */
    const double sn = sin((2.0 * n - 1.0) * CS_PI / (2.0 * (2.0 * n + 1.0)));
    const double w2 = 4.0 * ea_n / (mu_axial_kgpm * len_m * len_m) * sn * sn;
    const double b = (c_ns > 0.0 ? c_ns : 0.0) / ea_n * w2, disc = 0.25 * b * b - w2;
    const double re = disc >= 0.0 ? -(0.5 * b + sqrt(disc)) : -0.5 * b, im = disc >= 0.0 ? 0.0 : sqrt(-disc);
    const double mag = hypot(re, im);
    if (!(mag > 0.0) || !isfinite(mag))
        return 0.0;
    /* the real rate RK4 bounds at the same step: stable while rate dt <= 2.785;
     * an overdamped mode lies on the real axis, where the boundary is the
     * root of R(-r) = -1 (the scan is for the complex modes) */
    const double r = im == 0.0 ? 2.785293563405282 : rk4_radius(re / mag, im / mag);
    return CS__RK4_REAL_LIMIT * mag / r;
}

double cs_cable_axial_rate(const cs_cable_model_t *m, double rod_len_m)
{
    /* the axial inertia, EA and damper as the step derives them (only the
     * scope is read from the state) */
    const cs_cable_state_t s = {.scope_m = rod_len_m * m->n};
    cs__cable_derived_t d;
    cs__cable_derive(m, &s, &d);
    return cs__axial_rate(m->n, rod_len_m, d.mu_axial_kgpm, d.ea_n, d.axial_c_ns);
}
