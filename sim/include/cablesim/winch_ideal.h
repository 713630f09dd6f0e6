/* The ideal tension-regulating winch, the floor of every comparison at sea
 * (sim/src/system/README.md, "The ideal winch"): no lag of a rate loop, no
 * rate, acceleration or power limit, no friction. In tension mode
 * (cs_system_cmd_t.drive_tension_mode) its drum is a pure torque source:
 * the motor pulls T_set, the line T_line, and the drum's line-equivalent
 * inertia M takes the difference, M L'' = T_line - T_set. As M -> 0 the
 * sheave tension is held at T_set exactly (the boundary condition on the
 * cable's top end); M only makes that limit integrable, and the floor is
 * taken where the results no longer move with M. In rate mode it pays out
 * its command within one step. Chosen by [winch] model = ideal; its one value
 * is [winch] ideal_drum_mass_kg. */
#ifndef CABLESIM_WINCH_IDEAL_H
#define CABLESIM_WINCH_IDEAL_H

typedef struct {
    /* M, kg: stable on the explicit step while h Z / M < 2 and h sqrt(K/M) < 2
     * (Z, K: the top rod's axial damping and stiffness as the drum sees them) */
    double drum_mass_kg;
    /* The wrong design, kept to show that it is (README "At sea"): in rate
     * mode, also pay out the sheave's motion along the cable, -v_sheave . u
     * (v_sheave against the ship's way: the sea's part),
     * u the cable's direction at the sheave: toward the vehicle in plan,
     * copy_angle_deg below the horizontal (the textbook heave compensation of
     * a vertical lift, u straight down). 0: off. */
    int copy_motion;
    double copy_angle_rad;
} cs_winch_ideal_model_t;

/* The payout acceleration: (T_line - T_set) / M in tension mode, the
 * command reached within one step dt_s otherwise. */
double cs_winch_ideal_accel(const cs_winch_ideal_model_t *m, int tension_mode, double line_tension_n,
                            double tension_set_n, double rate_mps, double rate_cmd_mps, double dt_s);

/* -v . u, the payout that copies the sheave's velocity v_mps along the
 * cable's direction u at it (toward to_m in plan, angle_rad below the
 * horizontal) */
double cs_winch_ideal_copy_rate(const double v_mps[3], const double from_m[3], const double to_m[3],
                                double angle_rad);

#endif
