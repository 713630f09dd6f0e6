/* Sea state: a seeded JONSWAP realisation of long-crested waves and the
 * ship's quasi-static heave/pitch response at its tow point.
 *
 * The model (cs_waves_model_t) holds the parameters; cs_waves_realise turns
 * it, once, into a realisation (cs_waves_t: the components' frequencies,
 * wave numbers, amplitudes and phases, fixed-size arrays, no pointers); the
 * evaluation cs_waves_tow_motion is a pure function of the realisation and
 * the time, allocates nothing and keeps no state.
 *
 * Frequencies and phases come from the seed through splitmix64 (the 64-bit
 * generator of Steele, Lea and Flood, "Fast splittable pseudorandom number
 * generators", 2014; integer arithmetic only, written out in waves.c), so the
 * realisation's inputs are bit-identical on every machine; the time series
 * adds libm's cos/sin on top (the same on every run with one libm).
 *
 * Spectrum (DNV-RP-C205, 3.5.5): S(w) = (5/16) Hs^2 wp^4 w^-5
 * exp(-5/4 (w/wp)^-4) gamma^exp(-(w - wp)^2 / (2 sigma^2 wp^2)), sigma = 0.07
 * below the peak, 0.09 above, discretised in n_components equal bands of
 * [0.5 wp, 4 wp], one component per band at a seeded random frequency inside
 * it (no common period: the record does not repeat), amplitude
 * sqrt(2 S(w_i) dw). The amplitudes are then scaled so that the components'
 * variance sum a_i^2 / 2 is exactly m0 = Hs^2 / 16 (the scale replaces
 * DNV's approximate normaliser 1 - 0.287 ln gamma; the tests check the two
 * agree within 3 %).
 *
 * Response (the RAO, sim/src/system/README.md "Waves"): the hull is a
 * rectangular waterplane of length L and beam B that follows the wave
 * surface averaged over it, quasi-statically (no heave/pitch resonance, no
 * radiation damping). Heave is the mean elevation over the waterplane, pitch
 * the least-squares slope along it:
 *   heave = a cos(theta) sinc(kx L/2) sinc(ky B/2),
 *   pitch = 3 a kx sin(theta) (sin x - x cos x) / x^3 sinc(ky B/2), x = kx L/2,
 * with kx, ky the wave number along and across the ship. Long waves
 * (k L << 1) are followed (heave = elevation, pitch = slope), waves short
 * against the hull average out (|sinc| < 2 / (k L)). The tow point at
 * (x_t, 0, z_t) in the ship frame then moves by
 *   surge = -z_t pitch, heave = heave + x_t pitch
 * (small angles, pitch bow-up positive): a stern tow point adds the pitch's
 * heave over its lever arm. The phase theta = w t - k (d . p_ship) + phi is
 * taken at the ship's reference point p_ship moving at v_ship (the encounter
 * frequency w - k d . v_ship); the ship's acceleration is neglected in the
 * tow point's acceleration (its term k a_ship a is below 1e-3 of w^2 a at
 * these speeds). The motion is multiplied by a quintic ramp over ramp_s from
 * t = 0 (with its derivatives), so a run starts from the calm steady state. */
#ifndef CABLESIM_WAVES_H
#define CABLESIM_WAVES_H

#include <stddef.h>
#include <stdint.h>

#define CS_WAVES_MAX_COMPONENTS 512
#define CS_WAVES_DEFAULT_COMPONENTS 200
#define CS_WAVES_DEFAULT_GAMMA 3.3
#define CS_WAVES_DEFAULT_SHIP_LENGTH_M 60.0
#define CS_WAVES_DEFAULT_SHIP_BEAM_M 12.0
#define CS_WAVES_DEFAULT_RAMP_S 30.0

typedef struct {
    double hs_m;        /* significant wave height; 0 = calm (no motion at all) */
    double tp_s;        /* peak period */
    double gamma;       /* JONSWAP peak enhancement, 1 (Pierson-Moskowitz) .. 7 */
    double heading_rad; /* direction the waves travel toward (0 = +x, + toward +y) */
    uint64_t seed;
    int n_components;     /* 1 .. CS_WAVES_MAX_COMPONENTS */
    double gravity_mps2;  /* deep-water dispersion w^2 = g k */
    double ship_length_m; /* RAO: waterplane length (averaging of short waves) */
    double ship_beam_m;   /* RAO: waterplane beam */
    double ramp_s;        /* the motion ramps in over this time from t = 0 (>= 0) */
    /* 1: one regular wave instead of the spectrum, of height hs_m (crest to
     * trough) and period tp_s, phase 0 (the seed and gamma unused) */
    int regular;
} cs_waves_model_t;

/* The realisation: derived once from the model, read-only afterwards. */
typedef struct {
    cs_waves_model_t m;
    int n; /* components in use (0 when calm) */
    double omega_radps[CS_WAVES_MAX_COMPONENTS];
    double k_radpm[CS_WAVES_MAX_COMPONENTS];
    double amp_m[CS_WAVES_MAX_COMPONENTS]; /* elevation amplitude */
    double phase_rad[CS_WAVES_MAX_COMPONENTS];
    double d_omega_radps; /* band width */
    double scale;         /* the m0 normalisation applied to the raw amplitudes */
} cs_waves_t;

/* The tow point's wave motion, ship frame (x surge forward, y sway = 0, z
 * heave up), and what the ship and the sea do there. */
typedef struct {
    double disp_m[3], vel_mps[3], acc_mps2[3];
    double heave_m, pitch_rad; /* of the ship's reference point, and its pitch (bow up +) */
    double elevation_m;        /* wave elevation at the ship's reference point */
} cs_wave_motion_t;

/* Defaults: calm (hs_m = 0), tp 8.8 s, gamma 3.3, head seas (heading pi),
 * seed 1, 200 components, g 9.81, ship 60 m x 12 m (sim/PARAMETERS.md), ramp 30 s. */
void cs_waves_model_default(cs_waves_model_t *m);

/* 0 and the model valid, or -1 and a message naming the field. */
int cs_waves_model_check(const cs_waves_model_t *m, char *err, size_t err_len);

/* Builds the realisation (validates first). 0 ok, -1 with the message. */
int cs_waves_realise(const cs_waves_model_t *m, cs_waves_t *w, char *err, size_t err_len);

/* 1 when the realisation moves anything (hs_m > 0). */
int cs_waves_active(const cs_waves_t *w);

/* The one-sided spectrum S(w) (m^2 s/rad) of the model before the
 * discretisation's normalisation, DNV's normaliser included. */
double cs_waves_spectrum(const cs_waves_model_t *m, double omega_radps);

/* Variance of the realisation's elevation, sum a_i^2 / 2 (= hs^2 / 16). */
double cs_waves_variance_m2(const cs_waves_t *w);

/* The wave elevation at a fixed point (x, y) and time t (no ramp). */
double cs_waves_elevation(const cs_waves_t *w, double t_s, double x_m, double y_m);

/* The tow point's motion at time t: the ship's reference point at ship_pos_m
 * (x, y) moving at ship_vel_mps (x, y), heading ship_heading_rad, the tow
 * point at tow_point_m (ship frame, relative to the reference point). Pure. */
void cs_waves_tow_motion(const cs_waves_t *w, double t_s, const double ship_pos_m[2],
                         const double ship_vel_mps[2], double ship_heading_rad, const double tow_point_m[3],
                         cs_wave_motion_t *out);

/* splitmix64: advances *state and returns the next 64-bit output. */
uint64_t cs_splitmix64(uint64_t *state);
/* A double in [0, 1) from the top 53 bits of the next output. */
double cs_splitmix64_unit(uint64_t *state);

#endif
