/* `cablesim template`: the template scenario (sim/scenarios/template.ini),
 * written from the scenario key table (cs_scenario_key: place, range,
 * default) and each key's unit and meaning below. A key without a row here is
 * still written (unit and meaning "see sim/PARAMETERS.md"), and the test that
 * compares the committed template with this output names it. */
#include <stdio.h>
#include <string.h>

#include "scenario.h"
#include "template.h"

typedef struct {
    const char *section, *key;
    const char *unit;    /* "" for a pure number */
    const char *meaning; /* one line */
    const char *value;   /* the template's value when the default does not run (the paper's deployment) */
    const char *range;   /* when the table's range is not the whole rule */
} key_doc_t;

static const key_doc_t DOCS[] = {
    {"run", "n", "", "rods the cable is divided into", "50", NULL},
    {"run", "dt_s", "s", "integration step; rk4 needs a smaller one (cablesim --help)", NULL,
     "0.0001..0.1, dividing the 0.1 s control period"},
    {"run", "integrator", "",
     "extrapolated: stiff-stable, 2nd order; semi-implicit: its 1st-order step; rk4: the explicit reference",
     NULL, NULL},
    {"run", "duration_s", "s", "simulated time", "900", NULL},
    {"run", "snapshot_interval_s", "s", "how often the cable's shape goes into shapes.csv", NULL,
     "a multiple of 0.1, >= 0.1"},
    {"run", "transient_s", "s",
     "the summary's peak constraint error and tension statistics are taken from then on", NULL, NULL},
    {"run", "diverged_constraint_m", "m", "a tip constraint error beyond it stops the run as diverged", NULL,
     NULL},
    {"run", "initial", "",
     "start: steady (the steady tow at initial_tension_n) or straight (along initial_dir)", "steady", NULL},
    {"run", "initial_scope_m", "m", "cable paid out at the start", "487.68", NULL},
    {"run", "initial_dir", "", "straight start: the rods' direction x y z (ship frame, z up)", NULL, NULL},
    {"run", "initial_tension_n", "N", "steady start: the tension at the vehicle the shape is relaxed for",
     "311.38", NULL},
    {"cable", "diameter_m", "m", "outer diameter", NULL, NULL},
    {"cable", "density_kgpm3", "kg/m^3", "the cable's mean density (mass per length / cross-section)", NULL,
     NULL},
    {"cable", "water_density_kgpm3", "kg/m^3", "sea water", NULL, NULL},
    {"cable", "gravity_mps2", "m/s^2", "gravity", NULL, NULL},
    {"cable", "axial_friction_coeff", "", "tangential skin-friction coefficient C_f", NULL, NULL},
    {"cable", "normal_drag_coeff", "", "normal drag coefficient C_dn (a cylinder: about 1.2)", NULL, NULL},
    {"cable", "added_mass_coeff", "", "added-mass coefficient C_m (a cylinder: 1)", NULL, NULL},
    {"cable", "hinge_stiffness_nm_per_rad", "N m/rad", "bending spring between rods", NULL, NULL},
    {"cable", "hinge_damping_nms_per_rad", "N m s/rad", "bending damper between rods", NULL, NULL},
    {"cable", "ea_n", "N",
     "axial stiffness EA: inf is the inextensible cable; the 4 mm aramid tether about 1e6 "
     "(sim/PARAMETERS.md)",
     NULL, NULL},
    {"cable", "axial_damping_ns", "N s", "axial damper c_a per unit strain rate (with a finite ea_n)", NULL,
     NULL},
    {"ship", "speed_cmd_mps", "m/s", "ship speed, held until a command changes it", "1.8288", NULL},
    {"ship", "speed_time_constant_s", "s", "first-order lag of the ship's speed", NULL, NULL},
    {"ship", "tow_point_m", "m", "the tow point x y z in the ship's frame (x forward, y to port, z up)", NULL,
     NULL},
    {"ship", "heading_deg", "deg", "the start's heading from +x, + toward +y", NULL, NULL},
    {"ship", "yaw_time_constant_s", "s", "lag of the yaw rate to the autopilot's command", NULL, NULL},
    {"ship", "max_turn_rate_dps", "deg/s", "the ship's turn-rate limit", NULL, NULL},
    {"ship", "heading_gain_per_s", "1/s", "yaw-rate command per rad of heading error", NULL, NULL},
    {"uuv", "depth_cmd_m", "m", "vehicle depth below the surface, held until a command changes it", "50",
     NULL},
    {"uuv", "mass_kg", "kg", "the vehicle's mass", NULL, NULL},
    {"uuv", "added_mass_kg", "kg", "its added mass (all axes)", NULL, NULL},
    {"uuv", "max_thrust_n", "N", "thrust ahead at full power", NULL, NULL},
    {"uuv", "max_reverse_thrust_n", "N", "thrust astern at full power", NULL, NULL},
    {"uuv", "drag_coeff_n_per_mps2", "N/(m/s)^2", "hull drag along the heading", NULL, NULL},
    {"uuv", "speed_kp", "N/(m/s)", "speed loop, proportional", NULL, NULL},
    {"uuv", "speed_ki", "N/m", "speed loop, integral", NULL, NULL},
    {"uuv", "max_vertical_force_n", "N", "dive planes and trim", NULL, NULL},
    {"uuv", "depth_kp", "N/m", "depth loop, proportional", NULL, NULL},
    {"uuv", "depth_kd", "N/(m/s)", "depth loop, derivative", NULL, NULL},
    {"uuv", "depth_ki", "N/(m s)", "depth loop, integral", NULL, NULL},
    {"uuv", "vertical_drag_coeff_n_per_mps2", "N/(m/s)^2", "hull drag, vertical", NULL, NULL},
    {"uuv", "lateral_drag_coeff_n_per_mps2", "N/(m/s)^2", "hull drag, across the heading", NULL, NULL},
    {"uuv", "tension_feedforward", "", "fraction of the measured cable pull fed forward to the thrust", NULL,
     NULL},
    {"uuv", "antiwindup_time_s", "s", "back-calculation tracking time of the loops' integrators", NULL, NULL},
    {"uuv", "max_sway_force_n", "N", "side thrusters (the cross-track channel)", NULL, NULL},
    {"uuv", "sway_kp", "N/m", "cross-track loop, proportional", NULL, NULL},
    {"uuv", "sway_kd", "N/(m/s)", "cross-track loop, derivative", NULL, NULL},
    {"uuv", "sway_ki", "N/(m s)", "cross-track loop, integral", NULL, NULL},
    {"uuv", "heading_gain_per_s", "1/s", "turn-rate command per rad of heading error", NULL, NULL},
    {"uuv", "max_turn_rate_dps", "deg/s", "the vehicle's turn-rate limit", NULL, NULL},
    {"uuv", "max_crab_deg", "deg", "largest heading off the track to make it good against a current", NULL,
     NULL},
    {"uuv", "los_lookahead_m", "m", "line-of-sight lookahead onto the track", NULL, NULL},
    {"uuv", "chord_radius_ratio", "",
     "a turn of radius below this many stand-offs: hold the chord to the ship, not its path (0: never)", NULL,
     NULL},
    {"uuv", "chord_speed_ratio", "",
     "holding the chord: the ground speed it may take, in ship's speeds (the chord's turn rate)", NULL, NULL},
    {"winch", "max_rate_mps", "m/s", "payout rate limit", NULL, NULL},
    {"winch", "max_accel_mps2", "m/s^2", "payout acceleration limit", NULL, NULL},
    {"winch", "time_constant_s", "s",
     "the drive's rate response (below about 2.3 s the tension loop limit-cycles)", NULL, NULL},
    {"winch", "min_scope_m", "m", "the least scope the drum holds: the run fails below it", NULL, NULL},
    {"winch", "model", "",
     "paper: the paper's hydraulic winch (the keys below); fast: the electric AHC-class drive (fast_); "
     "ideal: the floor at sea (ideal_)",
     NULL, NULL},
    {"winch", "fast_max_rate_mps", "m/s", "fast winch: line speed limit", NULL, NULL},
    {"winch", "fast_max_accel_mps2", "m/s^2", "fast winch: line acceleration limit", NULL, NULL},
    {"winch", "fast_time_constant_s", "s", "fast winch: its rate loop's lag", NULL, NULL},
    {"winch", "fast_max_power_w", "W", "fast winch: drive power (the rate limit falls as power / tension)",
     NULL, NULL},
    {"ship", "model", "", "the ship's model (sim/src/system/README.md, parts)", NULL, NULL},
    {"uuv", "model", "", "the vehicle's model (sim/src/system/README.md, parts)", NULL, NULL},
    {"winch", "fast_tension_gain_mps_per_n", "(m/s)/N",
     "the fast drive's tension mode: rate k (T_line - T_set), [controller] tension_mode", NULL, NULL},
    {"winch", "ideal_drum_mass_kg", "kg",
     "ideal winch: its torque drum's inertia at the line, M L'' = T_line - T_set", NULL, NULL},
    {"winch", "ideal_copy_motion", "",
     "1: the ideal winch also pays out the sheave's along-cable motion (the wrong design, README At sea)",
     NULL, NULL},
    {"winch", "ideal_copy_angle_deg", "deg",
     "the cable's angle below the horizontal at the sheave, for the copy", NULL, NULL},
    {"constraint", "k1", "1/s", "tip constraint error dynamics e'' + k1 e' + k2 e + k3 int(e) = 0", NULL,
     NULL},
    {"constraint", "k2", "1/s^2", "see k1", NULL, NULL},
    {"constraint", "k3", "1/s^3", "see k1", NULL, NULL},
    {"constraint", "solver", "", "the tip force's solver", NULL, NULL},
    {"constraint", "tol_n", "N", "its residual tolerance", NULL, NULL},
    {"constraint", "max_iter", "", "its iteration limit", NULL, NULL},
    {"waves", "hs_m", "m", "significant wave height; 0 = calm (the other [waves] keys then change nothing)",
     NULL, NULL},
    {"waves", "tp_s", "s", "peak period", NULL, NULL},
    {"waves", "gamma", "", "JONSWAP peak enhancement", NULL, NULL},
    {"waves", "heading_deg", "deg", "the direction the waves travel toward (180: head seas)", NULL, NULL},
    {"waves", "seed", "", "the same seed gives the same sea", NULL, NULL},
    {"waves", "components", "", "wave components summed", NULL, NULL},
    {"waves", "ship_length_m", "m", "the waterplane the hull averages the sea over", NULL, NULL},
    {"waves", "ship_beam_m", "m", "and its beam", NULL, NULL},
    {"waves", "ramp_s", "s", "the motion ramps in over", NULL, NULL},
    {"waves", "regular", "", "1: one regular wave of height hs_m and period tp_s instead of the spectrum",
     NULL, NULL},
};
#define N_DOCS (sizeof DOCS / sizeof DOCS[0])

static const key_doc_t *doc_of(const cs_scenario_key_t *k)
{
    for (size_t i = 0; i < N_DOCS; i++)
        if (!strcmp(DOCS[i].section, k->section) && !strcmp(DOCS[i].key, k->key))
            return &DOCS[i];
    return NULL;
}

int cs_template_undocumented(const char **section, const char **key)
{
    cs_scenario_key_t k;
    for (size_t i = 0; cs_scenario_key(i, &k) == 0; i++)
        if (!doc_of(&k)) {
            *section = k.section;
            *key = k.key;
            return 1;
        }
    return 0;
}

static void section(FILE *f, const char *name)
{
    fprintf(f, "\n[%s]\n", name);
    cs_scenario_key_t k;
    for (size_t i = 0; cs_scenario_key(i, &k) == 0; i++) {
        if (strcmp(k.section, name))
            continue;
        const key_doc_t *d = doc_of(&k);
        fputs(";", f);
        if (d && d->meaning[0])
            fprintf(f, " %s.", d->meaning);
        else if (!d)
            fputs(" (sim/PARAMETERS.md)", f);
        if (d && d->unit[0])
            fprintf(f, " Unit: %s.", d->unit);
        if (d && d->range)
            fprintf(f, " Range: %s.", d->range);
        else if (k.is_number)
            fprintf(f, " Range: %c%.9g, %.9g].", k.min_open ? '(' : '[', k.min, k.max);
        else
            fprintf(f, " Takes %s.", k.takes);
        if (k.required)
            fputs(" Required.\n", f);
        else
            fprintf(f, " Default: %s.\n", k.default_text);
        /* the paper's deployment where the key has no default that runs */
        fprintf(f, "%s = %s\n", k.key, d && d->value ? d->value : k.required ? "?" : k.default_text);
    }
}

void cs_template_write(FILE *f)
{
    fputs("; Scenario template: every key the simulator reads, with its unit, range and default.\n"
          "; Written by `cablesim template` from the scenario key table (sim/app/scenario.c, template.c);\n"
          "; tests/py/test_first_hour.py keeps this file equal to the program's output: regenerate it with\n"
          ";   build/bin/cablesim template > sim/scenarios/template.ini\n"
          "; Use: copy it, enter your cable, vehicle and goal, and run\n"
          ";   build/bin/cablesim run my.ini --out runs/my --strict\n"
          "; which gives either the run (summary.txt: its verdict) or, for a goal the vehicle cannot hold,\n"
          "; what would work, with the numbers (the same as `build/bin/cablesim feasible my.ini`).\n"
          "; Optional keys are given here at their defaults (each one's reason: sim/PARAMETERS.md); a\n"
          "; deleted line keeps the default. The format: sim/scenarios/README.md. SI units throughout.\n",
          f);
    static const char *const SECTIONS[] = {"run", "cable", "ship", "uuv", "winch", "constraint", "waves"};
    for (size_t i = 0; i < sizeof SECTIONS / sizeof SECTIONS[0]; i++)
        section(f, SECTIONS[i]);
    fputs("\n[current]\n"
          "; The water's velocity over depth: repeated point = depth_m vx_mps vy_mps vz_mps, depths\n"
          "; increasing, at most 16 (piecewise linear). None: still water. For example, 0.3 m/s across:\n"
          "; point = 0 0 0.3 0\n"
          "\n[controller]\n"
          "; The controller's gains and limits (keys: firmware/port/hostlib/include/cmhost/cm_config.h);\n"
          "; absent keys keep the paper's. A goal table written by `cablesim envelope` is referenced, not\n"
          "; pasted (its path relative to this file):\n"
          "; goal_table = runs/envelope/goal_table.ini\n"
          "\n[commands]\n"
          "; The operator over time: at = T_S name=value ... (mode=off/auto/manual/estop, scope_goal_m,\n"
          "; tension_goal_n (a number, or table), manual_payout_mps, fault_reset=1, ship_speed_mps,\n"
          "; vehicle_depth_m, ship_heading_deg, ship_turn_rate_dps, vehicle_offset_m). Your goal:\n"
          "at = 0 mode=auto scope_goal_m=670.56 tension_goal_n=311.38   ; 2200 ft, 70 lb\n",
          f);
}
