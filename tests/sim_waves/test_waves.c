/* The sea state against what it is meant to be: the realisation's variance
 * is the spectrum's m0 (exactly in the component sum, and as a long record's
 * average), its shape is JONSWAP's, the tow point's velocity and
 * acceleration are the time derivatives of its displacement, the hull
 * follows long waves and filters short ones, the seed alone decides the
 * realisation, and bad parameters are refused by name. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "cablesim/waves.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static cs_waves_t W; /* large: not on the stack */
static cs_waves_t W2;

static cs_waves_model_t sea4(void)
{
    cs_waves_model_t m;
    cs_waves_model_default(&m);
    m.hs_m = 1.9;
    m.tp_s = 8.8;
    return m;
}

static void realise(const cs_waves_model_t *m, cs_waves_t *w)
{
    char err[256] = "";
    int rc = cs_waves_realise(m, w, err, sizeof err);
    if (rc != 0)
        print_error("%s\n", err);
    assert_int_equal(rc, 0);
}

/* The published test vector of splitmix64 (seed 1234567; the generator of
 * Steele, Lea and Flood as Vigna's reference splitmix64.c writes it). */
static void test_splitmix64_reference_vector(void **st)
{
    (void)st;
    uint64_t s = 1234567;
    const uint64_t want[5] = {UINT64_C(6457827717110365317), UINT64_C(3203168211198807973),
                              UINT64_C(9817491932198370423), UINT64_C(4593380528125082431),
                              UINT64_C(16408922859458223821)};
    for (int i = 0; i < 5; i++)
        assert_true(cs_splitmix64(&s) == want[i]);
    uint64_t u = 42;
    for (int i = 0; i < 1000; i++) {
        double x = cs_splitmix64_unit(&u);
        assert_true(x >= 0.0 && x < 1.0);
    }
}

/* Sum a_i^2 / 2 = Hs^2 / 16 to round-off (the normalisation), and the scale
 * it took is DNV's approximate normaliser within 3 % (the shape is JONSWAP's
 * and the band holds its energy). */
static void test_variance_sum_is_m0(void **st)
{
    (void)st;
    const double gammas[3] = {1.0, 3.3, 7.0};
    for (int g = 0; g < 3; g++) {
        cs_waves_model_t m = sea4();
        m.gamma = gammas[g];
        realise(&m, &W);
        const double m0 = m.hs_m * m.hs_m / 16.0;
        assert_true(fabs(cs_waves_variance_m2(&W) - m0) < 1e-12 * m0);
        assert_true(fabs(W.scale * W.scale - 1.0) < 0.03);
    }
}

/* A three-hour record at a fixed point: its mean square is the component
 * sum within 3 % for each of five seeds (the cross terms of components at
 * different frequencies average out over the record), its mean near 0. */
static void test_long_record_variance(void **st)
{
    (void)st;
    for (uint64_t seed = 1; seed <= 5; seed++) {
        cs_waves_model_t m = sea4();
        m.seed = seed;
        m.n_components = 100;
        realise(&m, &W);
        const double dt = 0.5, T = 3 * 3600.0;
        double sum = 0.0, sum2 = 0.0;
        long n = 0;
        for (double t = 0.0; t < T; t += dt, n++) {
            double e = cs_waves_elevation(&W, t, 0.0, 0.0);
            sum += e;
            sum2 += e * e;
        }
        const double m0 = cs_waves_variance_m2(&W);
        assert_true(fabs(sum2 / n - m0) < 0.03 * m0);
        assert_true(fabs(sum / n) < 0.02 * sqrt(m0));
    }
}

/* The realisation's mean frequency m1 / m0 is the continuous JONSWAP's
 * (a midpoint integral over a wide band) within 1 %: the components sit
 * where the spectrum puts its energy. */
static void test_spectral_shape(void **st)
{
    (void)st;
    cs_waves_model_t m = sea4();
    realise(&m, &W);
    double m0 = 0.0, m1 = 0.0;
    for (int i = 0; i < W.n; i++) {
        m0 += 0.5 * W.amp_m[i] * W.amp_m[i];
        m1 += 0.5 * W.amp_m[i] * W.amp_m[i] * W.omega_radps[i];
    }
    double c0 = 0.0, c1 = 0.0;
    const double wp = 2 * M_PI / m.tp_s, dw = 1e-4 * wp;
    for (double w = 0.2 * wp + 0.5 * dw; w < 10 * wp; w += dw) {
        const double s = cs_waves_spectrum(&m, w);
        c0 += s * dw;
        c1 += s * w * dw;
    }
    assert_true(fabs(m1 / m0 - c1 / c0) < 0.01 * (c1 / c0));
    /* and the continuous spectrum itself holds Hs^2 / 16 within DNV's 3 % */
    assert_true(fabs(c0 - m.hs_m * m.hs_m / 16.0) < 0.03 * m.hs_m * m.hs_m / 16.0);
}

/* Velocity and acceleration are the time derivatives of the displacement
 * (central differences, h = 1 ms), with the ship moving at constant velocity
 * and the times inside and after the ramp; several headings. */
static void test_derivatives(void **st)
{
    (void)st;
    cs_waves_model_t m = sea4();
    m.ramp_s = 20.0;
    realise(&m, &W);
    const double v[2] = {1.8288 * cos(0.3), 1.8288 * sin(0.3)}, p0[2] = {12.0, -7.0};
    const double tow[3] = {-30.0, 0.0, -3.0}, h = 1e-3;
    const double headings[3] = {0.0, 0.3, 2.0};
    const double times[5] = {3.0, 11.0, 19.9, 25.0, 400.0};
    for (int k = 0; k < 3; k++)
        for (int j = 0; j < 5; j++) {
            cs_wave_motion_t mm, mp, m0;
            double t = times[j];
            double pm[2] = {p0[0] + v[0] * (t - h), p0[1] + v[1] * (t - h)};
            double pp[2] = {p0[0] + v[0] * (t + h), p0[1] + v[1] * (t + h)};
            double pc[2] = {p0[0] + v[0] * t, p0[1] + v[1] * t};
            cs_waves_tow_motion(&W, t - h, pm, v, headings[k], tow, &mm);
            cs_waves_tow_motion(&W, t + h, pp, v, headings[k], tow, &mp);
            cs_waves_tow_motion(&W, t, pc, v, headings[k], tow, &m0);
            for (int a = 0; a < 3; a += 2) {
                const double vel = (mp.disp_m[a] - mm.disp_m[a]) / (2 * h);
                const double acc = (mp.vel_mps[a] - mm.vel_mps[a]) / (2 * h);
                /* central-difference error ~ h^2 w^3 a / 6 with w up to 4 wp: < 1e-5 */
                assert_true(fabs(vel - m0.vel_mps[a]) < 1e-5);
                assert_true(fabs(acc - m0.acc_mps2[a]) < 1e-5);
            }
            assert_true(m0.disp_m[1] == 0.0 && m0.vel_mps[1] == 0.0 && m0.acc_mps2[1] == 0.0);
        }
    /* the motion is not trivially zero */
    cs_wave_motion_t mo;
    cs_waves_tow_motion(&W, 100.0, p0, v, 0.0, tow, &mo);
    assert_true(fabs(mo.disp_m[2]) > 1e-3);
}

/* RMS of the tow point's heave over a record, the ship at rest. */
static double heave_rms(const cs_waves_t *w, const double tow[3], double ship_heading, double *elev_rms)
{
    const double p[2] = {0, 0}, v[2] = {0, 0};
    double s2 = 0.0, e2 = 0.0;
    long n = 0;
    for (double t = 0.0; t < 3600.0; t += 0.5, n++) {
        cs_wave_motion_t mo;
        cs_waves_tow_motion(w, t, p, v, ship_heading, tow, &mo);
        s2 += mo.disp_m[2] * mo.disp_m[2];
        e2 += mo.elevation_m * mo.elevation_m;
    }
    if (elev_rms)
        *elev_rms = sqrt(e2 / n);
    return sqrt(s2 / n);
}

/* A hull short against the waves follows them (the tow point at the
 * reference point heaves with the surface, to round-off); a hull long
 * against them filters them (short waves under a 200 m ship: heave below a
 * fifth of the elevation); the tow point's extra heave is its lever arm
 * times the pitch. */
static void test_rao_limits(void **st)
{
    (void)st;
    cs_waves_model_t m = sea4();
    m.ramp_s = 0.0;
    m.ship_length_m = 1e-3;
    m.ship_beam_m = 1e-3;
    realise(&m, &W);
    const double at_ref[3] = {0, 0, 0}, p[2] = {3.0, 4.0}, v[2] = {0, 0};
    for (double t = 0.0; t < 200.0; t += 7.3) {
        cs_wave_motion_t mo;
        cs_waves_tow_motion(&W, t, p, v, 0.4, at_ref, &mo);
        assert_true(fabs(mo.disp_m[2] - cs_waves_elevation(&W, t, p[0], p[1])) < 1e-6);
        assert_true(fabs(mo.disp_m[0]) < 1e-12);
    }

    cs_waves_model_t s = sea4();
    s.hs_m = 0.5;
    s.tp_s = 4.0; /* peak wavelength 25 m */
    s.ship_length_m = 200.0;
    s.ship_beam_m = 30.0;
    realise(&s, &W);
    double e_rms;
    double h_rms = heave_rms(&W, at_ref, M_PI, &e_rms);
    assert_true(e_rms > 0.1);
    assert_true(h_rms < 0.2 * e_rms);

    /* stern lever arm: heave at the tow point = ship heave + x_t pitch; a
     * tow point below the pitch axis surges by -z_t pitch */
    realise(&(cs_waves_model_t){.hs_m = 1.9,
                                .tp_s = 8.8,
                                .gamma = 3.3,
                                .heading_rad = M_PI,
                                .seed = 9,
                                .n_components = 64,
                                .gravity_mps2 = 9.81,
                                .ship_length_m = 60.0,
                                .ship_beam_m = 12.0,
                                .ramp_s = 0.0},
            &W);
    const double stern[3] = {-30.0, 0.0, -2.0};
    double max_pitch = 0.0;
    for (double t = 0.0; t < 300.0; t += 1.1) {
        cs_wave_motion_t mo;
        cs_waves_tow_motion(&W, t, p, v, 0.0, stern, &mo);
        assert_true(fabs(mo.disp_m[2] - (mo.heave_m - 30.0 * mo.pitch_rad)) < 1e-12);
        assert_true(fabs(mo.disp_m[0] - 2.0 * mo.pitch_rad) < 1e-12);
        if (fabs(mo.pitch_rad) > max_pitch)
            max_pitch = fabs(mo.pitch_rad);
    }
    /* sea state 4 pitches a 60 m hull by degrees, not by tens of degrees */
    assert_true(max_pitch > 0.2 * M_PI / 180 && max_pitch < 10 * M_PI / 180);
}

/* The same seed gives the same realisation, bit for bit; another seed
 * another one; calm water moves nothing. */
static void test_seed(void **st)
{
    (void)st;
    cs_waves_model_t m = sea4();
    realise(&m, &W);
    realise(&m, &W2);
    assert_memory_equal(&W, &W2, sizeof W);
    const double p[2] = {0, 0}, v[2] = {1.8, 0}, tow[3] = {-30, 0, 0};
    cs_wave_motion_t a, b;
    cs_waves_tow_motion(&W, 123.4, p, v, 0.0, tow, &a);
    cs_waves_tow_motion(&W2, 123.4, p, v, 0.0, tow, &b);
    assert_memory_equal(&a, &b, sizeof a);

    m.seed = 2;
    realise(&m, &W2);
    assert_true(memcmp(W.phase_rad, W2.phase_rad, sizeof W.phase_rad) != 0);
    double diff = 0.0;
    for (double t = 0.0; t < 100.0; t += 1.0)
        diff += fabs(cs_waves_elevation(&W, t, 0, 0) - cs_waves_elevation(&W2, t, 0, 0));
    assert_true(diff > 1.0);

    m.hs_m = 0.0;
    realise(&m, &W2);
    assert_false(cs_waves_active(&W2));
    cs_waves_tow_motion(&W2, 50.0, p, v, 0.0, tow, &a);
    cs_wave_motion_t zero;
    memset(&zero, 0, sizeof zero);
    assert_memory_equal(&a, &zero, sizeof a);
}

static void expect_reject(cs_waves_model_t m, const char *field)
{
    char err[256] = "";
    assert_int_equal(cs_waves_realise(&m, &W, err, sizeof err), -1);
    if (!strstr(err, field))
        print_error("message '%s' does not name %s\n", err, field);
    assert_non_null(strstr(err, field));
}

static void test_rejects(void **st)
{
    (void)st;
    cs_waves_model_t m = sea4();
    m.hs_m = -1;
    expect_reject(m, "hs_m");
    m = sea4(), m.hs_m = NAN;
    expect_reject(m, "hs_m");
    m = sea4(), m.tp_s = 0.5;
    expect_reject(m, "tp_s");
    m = sea4(), m.tp_s = INFINITY;
    expect_reject(m, "tp_s");
    m = sea4(), m.gamma = 0.5;
    expect_reject(m, "gamma");
    m = sea4(), m.n_components = 0;
    expect_reject(m, "n_components");
    m = sea4(), m.n_components = CS_WAVES_MAX_COMPONENTS + 1;
    expect_reject(m, "n_components");
    m = sea4(), m.heading_rad = NAN;
    expect_reject(m, "heading");
    m = sea4(), m.ship_length_m = 0;
    expect_reject(m, "ship_length_m");
    m = sea4(), m.ship_beam_m = -2;
    expect_reject(m, "ship_beam_m");
    m = sea4(), m.ramp_s = -1;
    expect_reject(m, "ramp_s");
    m = sea4(), m.hs_m = 10.0, m.tp_s = 5.0; /* steepness 0.26 */
    expect_reject(m, "steepness");
}

/* A regular wave (regular = 1): height H = hs_m crest to trough, period
 * tp_s; the elevation at a fixed point is (H / 2) cos(w t - k (d . x)) with
 * w = 2 pi / T, k = w^2 / g, exactly one component; its variance H^2 / 8;
 * the seed does not matter. Head seas (toward -x) seen at x = 100 m. */
static void test_regular_wave(void **st)
{
    (void)st;
    cs_waves_model_t m = sea4();
    m.regular = 1;
    m.hs_m = 2.0;
    m.tp_s = 8.0;
    m.heading_rad = 3.14159265358979323846;
    realise(&m, &W);
    assert_int_equal(W.n, 1);
    const double w = 2.0 * 3.14159265358979323846 / 8.0, k = w * w / m.gravity_mps2;
    assert_true(fabs(cs_waves_variance_m2(&W) - 0.5) < 1e-15);
    for (double t = 0.0; t < 40.0; t += 0.37)
        assert_true(fabs(cs_waves_elevation(&W, t, 100.0, 0.0) - cos(w * t + k * 100.0)) < 1e-12);
    m.seed = 99;
    realise(&m, &W2);
    assert_true(cs_waves_elevation(&W2, 3.3, 100.0, 0.0) == cs_waves_elevation(&W, 3.3, 100.0, 0.0));
    m.regular = 2;
    char err[256] = "";
    assert_int_equal(cs_waves_realise(&m, &W2, err, sizeof err), -1);
    assert_non_null(strstr(err, "waves.regular"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_splitmix64_reference_vector),
        cmocka_unit_test(test_variance_sum_is_m0),
        cmocka_unit_test(test_long_record_variance),
        cmocka_unit_test(test_spectral_shape),
        cmocka_unit_test(test_derivatives),
        cmocka_unit_test(test_rao_limits),
        cmocka_unit_test(test_seed),
        cmocka_unit_test(test_rejects),
        cmocka_unit_test(test_regular_wave),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
