/* The documented default parameters; every number is explained in
 * sim/PARAMETERS.md. */
#include <string.h>

#include "cablesim/system.h"

#define FT_M 0.3048
#define LBF_N 4.448222
#define DEG_RAD (3.14159265358979323846 / 180.0)

void cs_system_model_default(cs_system_model_t *m, int n)
{
    memset(m, 0, sizeof *m);
    cs_cable_model_default(&m->cable, n);
    m->ship = (cs_ship_model_t){.speed_time_constant_s = 30.0,
                                .tow_point_m = {-30.0, 0.0, 0.0},
                                .yaw_time_constant_s = 10.0,
                                .max_turn_rate_rps = 0.2 * DEG_RAD,
                                .heading_gain_per_s = 1.0 / 40.0,
                                .heading0_rad = 0.0};

    /* Calibration (paper Sec. III.B): top speed 7.5 ft/s under a 70 lb pull. */
    const double drag = 34.0, v_top = 7.5 * FT_M, pull = 70.0 * LBF_N;
    m->uuv = (cs_uuv_model_t){
        .mass_kg = 300.0,
        .added_mass_kg = 60.0,
        .max_thrust_n = drag * v_top * v_top + pull,
        .max_reverse_thrust_n = 200.0,
        .drag_coeff_n_per_mps2 = drag,
        .speed_kp = 600.0,
        .speed_ki = 150.0,
        .max_vertical_force_n = 500.0,
        .depth_kp = 300.0,
        .depth_kd = 1200.0,
        .depth_ki = 20.0,
        .vertical_drag_coeff_n_per_mps2 = 400.0,
        .lateral_drag_coeff_n_per_mps2 = 400.0,
        .tension_feedforward = 0.5,
        .antiwindup_time_s = 2.0,
        .max_sway_force_n = 400.0,
        .sway_kp = 40.0,
        .sway_kd = 400.0,
        .sway_ki = 1.0,
        .heading_gain_per_s = 0.5,
        .max_turn_rate_rps = 3.0 * DEG_RAD,
        .max_crab_rad = 30.0 * DEG_RAD,
        .los_lookahead_m = 100.0,
    };
    m->winch = (cs_winch_model_t){.max_rate_mps = 2.5 * FT_M, .max_accel_mps2 = 0.15, .time_constant_s = 3.0};
    m->current.n_points = 0;
    /* (s + 5)^3 = s^3 + 15 s^2 + 75 s + 125: a triple pole at -5 rad/s. */
    m->constraint = (cs_constraint_model_t){
        .k1 = 15.0,
        .k2 = 75.0,
        .k3 = 125.0,
        .solver = CS_LAMBDA_NEWTON,
        .tol_n = 1e-7,
        .max_iter = 50,
        .tip_mode = CS_TIP_VEHICLE,
    };
    /* one step per control tick: the extrapolated semi-implicit step is stable
     * there at any n; its accuracy there: sim/src/system/README.md */
    m->dt_s = 0.1;
    m->integrator = CS_INTEGRATOR_EXTRAPOLATED;
    m->min_scope_m = 5.0;
    cs_waves_model_default(&m->waves);
}
