/* JONSWAP realisation and the ship's quasi-static response at the tow point
 * (the formulas and their reasons: cablesim/waves.h). */
#include "cablesim/waves.h"
#include "sys_err.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define TWO_PI 6.283185307179586476925286766559

/* The band of the discretisation, in units of the peak frequency: below
 * 0.5 wp the spectrum is exp(-20) of its peak; above 4 wp lies 0.5 % of m0
 * (the w^-5 tail), and the hull's averaging (sim/src/system/README.md)
 * removes what is there. */
#define BAND_LO 0.5
#define BAND_HI 4.0

/* The steepest sea accepted, 2 pi Hs / (g Tp^2): DNV-RP-C205's limit of the
 * average steepness of a wind sea (steeper seas break). */
#define MAX_STEEPNESS (1.0 / 15.0)

uint64_t cs_splitmix64(uint64_t *state)
{
    uint64_t z = (*state += UINT64_C(0x9E3779B97F4A7C15));
    z = (z ^ (z >> 30)) * UINT64_C(0xBF58476D1CE4E5B9);
    z = (z ^ (z >> 27)) * UINT64_C(0x94D049BB133111EB);
    return z ^ (z >> 31);
}

double cs_splitmix64_unit(uint64_t *state)
{
    return (double)(cs_splitmix64(state) >> 11) * 0x1.0p-53;
}

void cs_waves_model_default(cs_waves_model_t *m)
{
    *m = (cs_waves_model_t){
        .hs_m = 0.0,
        .tp_s = 8.8,
        .gamma = CS_WAVES_DEFAULT_GAMMA,
        .heading_rad = TWO_PI / 2.0,
        .seed = 1,
        .n_components = CS_WAVES_DEFAULT_COMPONENTS,
        .gravity_mps2 = 9.81,
        .ship_length_m = CS_WAVES_DEFAULT_SHIP_LENGTH_M,
        .ship_beam_m = CS_WAVES_DEFAULT_SHIP_BEAM_M,
        .ramp_s = CS_WAVES_DEFAULT_RAMP_S,
    };
}

int cs_waves_model_check(const cs_waves_model_t *m, char *err, size_t err_len)
{
    CHECK(isfinite(m->hs_m) && m->hs_m >= 0.0 && m->hs_m <= 20.0, "waves.hs_m must be in [0, 20] m, got %g",
          m->hs_m);
    CHECK(isfinite(m->tp_s) && m->tp_s >= 1.0 && m->tp_s <= 30.0, "waves.tp_s must be in [1, 30] s, got %g",
          m->tp_s);
    CHECK(isfinite(m->gamma) && m->gamma >= 1.0 && m->gamma <= 7.0,
          "waves.gamma must be in [1, 7] (1: Pierson-Moskowitz), got %g", m->gamma);
    CHECK(isfinite(m->heading_rad), "waves.heading_rad is not finite");
    CHECK(m->regular == 0 || m->regular == 1, "waves.regular must be 0 or 1, got %d", m->regular);
    CHECK(m->n_components >= 1 && m->n_components <= CS_WAVES_MAX_COMPONENTS,
          "waves.n_components must be 1..%d, got %d", CS_WAVES_MAX_COMPONENTS, m->n_components);
    CHECK(isfinite(m->gravity_mps2) && m->gravity_mps2 > 0.0, "waves.gravity_mps2 must be > 0, got %g",
          m->gravity_mps2);
    CHECK(isfinite(m->ship_length_m) && m->ship_length_m > 0.0 && m->ship_length_m <= 500.0,
          "waves.ship_length_m must be in (0, 500] m, got %g", m->ship_length_m);
    CHECK(isfinite(m->ship_beam_m) && m->ship_beam_m > 0.0 && m->ship_beam_m <= 100.0,
          "waves.ship_beam_m must be in (0, 100] m, got %g", m->ship_beam_m);
    CHECK(isfinite(m->ramp_s) && m->ramp_s >= 0.0 && m->ramp_s <= 1e4,
          "waves.ramp_s must be in [0, 10000] s, got %g", m->ramp_s);
    const double steep = TWO_PI * m->hs_m / (m->gravity_mps2 * m->tp_s * m->tp_s);
    CHECK(steep <= MAX_STEEPNESS,
          "waves: hs_m = %g m at tp_s = %g s is a steepness 2 pi Hs / (g Tp^2) = %.3f above 1/15 "
          "(such a sea breaks; the largest Hs at this Tp is %.2f m)",
          m->hs_m, m->tp_s, steep, MAX_STEEPNESS * m->gravity_mps2 * m->tp_s * m->tp_s / TWO_PI);
    return 0;
}

double cs_waves_spectrum(const cs_waves_model_t *m, double w)
{
    if (!(w > 0.0))
        return 0.0;
    const double wp = TWO_PI / m->tp_s;
    const double sigma = w <= wp ? 0.07 : 0.09;
    const double r = (w - wp) / (sigma * wp);
    const double pm = 5.0 / 16.0 * m->hs_m * m->hs_m * pow(wp, 4) * pow(w, -5) * exp(-1.25 * pow(wp / w, 4));
    return (1.0 - 0.287 * log(m->gamma)) * pm * pow(m->gamma, exp(-0.5 * r * r));
}

int cs_waves_realise(const cs_waves_model_t *m, cs_waves_t *w, char *err, size_t err_len)
{
    memset(w, 0, sizeof *w);
    if (cs_waves_model_check(m, err, err_len) != 0)
        return -1;
    w->m = *m;
    if (m->hs_m == 0.0)
        return 0;
    if (m->regular) {
        /* a regular wave of height H: amplitude H / 2, variance H^2 / 8 */
        const double om = TWO_PI / m->tp_s;
        w->omega_radps[0] = om;
        w->k_radpm[0] = om * om / m->gravity_mps2;
        w->amp_m[0] = 0.5 * m->hs_m;
        w->phase_rad[0] = 0.0;
        w->scale = 1.0;
        w->n = 1;
        return 0;
    }
    const int n = m->n_components;
    const double wp = TWO_PI / m->tp_s, lo = BAND_LO * wp;
    w->d_omega_radps = (BAND_HI - BAND_LO) * wp / n;
    uint64_t state = m->seed;
    double var = 0.0;
    for (int i = 0; i < n; i++) {
        /* frequency first, then phase: two draws per component, in order */
        const double u = cs_splitmix64_unit(&state);
        const double v = cs_splitmix64_unit(&state);
        const double om = lo + (i + u) * w->d_omega_radps;
        w->omega_radps[i] = om;
        w->k_radpm[i] = om * om / m->gravity_mps2;
        w->phase_rad[i] = TWO_PI * v;
        w->amp_m[i] = sqrt(2.0 * cs_waves_spectrum(m, om) * w->d_omega_radps);
        var += 0.5 * w->amp_m[i] * w->amp_m[i];
    }
    CHECK(var > 0.0, "waves: the discretised spectrum has no energy (tp_s %g s)", m->tp_s);
    w->scale = sqrt(m->hs_m * m->hs_m / 16.0 / var);
    for (int i = 0; i < n; i++)
        w->amp_m[i] *= w->scale;
    w->n = n;
    return 0;
}

int cs_waves_active(const cs_waves_t *w)
{
    return w->n > 0;
}

double cs_waves_variance_m2(const cs_waves_t *w)
{
    double v = 0.0;
    for (int i = 0; i < w->n; i++)
        v += 0.5 * w->amp_m[i] * w->amp_m[i];
    return v;
}

double cs_waves_elevation(const cs_waves_t *w, double t_s, double x_m, double y_m)
{
    const double dx = cos(w->m.heading_rad), dy = sin(w->m.heading_rad);
    double eta = 0.0;
    for (int i = 0; i < w->n; i++)
        eta += w->amp_m[i] *
               cos(w->omega_radps[i] * t_s - w->k_radpm[i] * (dx * x_m + dy * y_m) + w->phase_rad[i]);
    return eta;
}

/* sin(x)/x */
static double sinc(double x)
{
    return fabs(x) < 1e-4 ? 1.0 - x * x / 6.0 : sin(x) / x;
}

/* 3 (sin x - x cos x) / x^3: the least-squares slope of cos over [-x, x]
 * relative to the slope at the centre (1 at x = 0); the series where the
 * difference cancels. */
static double slope_factor(double x)
{
    const double x2 = x * x;
    if (fabs(x) < 0.05)
        return 3.0 * (1.0 / 3.0 - x2 / 30.0 + x2 * x2 / 840.0);
    return 3.0 * (sin(x) - x * cos(x)) / (x2 * x);
}

/* The quintic 10 s^3 - 15 s^4 + 6 s^5 over [0, T] and its two derivatives:
 * 0 to 1 with zero velocity and acceleration at both ends. */
static void ramp(double t, double T, double r[3])
{
    if (T <= 0.0 || t >= T) {
        r[0] = 1.0, r[1] = r[2] = 0.0;
        return;
    }
    if (t <= 0.0) {
        r[0] = r[1] = r[2] = 0.0;
        return;
    }
    const double s = t / T;
    r[0] = s * s * s * (10.0 + s * (-15.0 + 6.0 * s));
    r[1] = s * s * (30.0 + s * (-60.0 + 30.0 * s)) / T;
    r[2] = s * (60.0 + s * (-180.0 + 120.0 * s)) / (T * T);
}

void cs_waves_tow_motion(const cs_waves_t *w, double t_s, const double ship_pos_m[2],
                         const double ship_vel_mps[2], double ship_heading_rad, const double tow_point_m[3],
                         cs_wave_motion_t *out)
{
    memset(out, 0, sizeof *out);
    if (w->n == 0)
        return;
    const double dx = cos(w->m.heading_rad), dy = sin(w->m.heading_rad);
    const double beta = w->m.heading_rad - ship_heading_rad;
    const double cb = cos(beta), sb = sin(beta);
    const double half_l = 0.5 * w->m.ship_length_m, half_b = 0.5 * w->m.ship_beam_m;
    const double along_p = dx * ship_pos_m[0] + dy * ship_pos_m[1];
    const double along_v = dx * ship_vel_mps[0] + dy * ship_vel_mps[1];
    /* heave and pitch of the reference point and their first two time derivatives */
    double h[3] = {0, 0, 0}, p[3] = {0, 0, 0}, eta = 0.0;
    for (int i = 0; i < w->n; i++) {
        const double k = w->k_radpm[i], a = w->amp_m[i];
        const double kx = k * cb, ky = k * sb;
        const double th = w->omega_radps[i] * t_s - k * along_p + w->phase_rad[i];
        const double we = w->omega_radps[i] - k * along_v; /* encounter frequency */
        const double c = cos(th), s = sin(th);
        const double fy = sinc(ky * half_b);
        const double hg = a * sinc(kx * half_l) * fy;
        const double pg = a * kx * slope_factor(kx * half_l) * fy;
        eta += a * c;
        h[0] += hg * c;
        h[1] -= hg * we * s;
        h[2] -= hg * we * we * c;
        p[0] += pg * s;
        p[1] += pg * we * c;
        p[2] -= pg * we * we * s;
    }
    double r[3];
    ramp(t_s, w->m.ramp_s, r);
    const double xt = tow_point_m[0], zt = tow_point_m[2];
    /* f = (surge, heave) of the tow point before the ramp, with derivatives */
    double f[2][3];
    for (int d = 0; d < 3; d++) {
        f[0][d] = -zt * p[d];
        f[1][d] = h[d] + xt * p[d];
    }
    for (int c = 0; c < 2; c++) {
        const int axis = c == 0 ? 0 : 2;
        out->disp_m[axis] = r[0] * f[c][0];
        out->vel_mps[axis] = r[1] * f[c][0] + r[0] * f[c][1];
        out->acc_mps2[axis] = r[2] * f[c][0] + 2.0 * r[1] * f[c][1] + r[0] * f[c][2];
    }
    out->heave_m = r[0] * h[0];
    out->pitch_rad = r[0] * p[0];
    out->elevation_m = eta;
}
