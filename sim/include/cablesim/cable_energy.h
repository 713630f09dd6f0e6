/* The cable's energy and the power of every force on it, so that a run can
 * check dE/dt = the sum of the powers (sim/src/cable/README.md, "Energy
 * balance", derives each term from the model's equations).
 *
 * Energy: kinetic with the apparent mass the model has (cable + added mass,
 * the added mass normal to the rod unless CS_CABLE_ISOTROPIC_ADDED_MASS),
 * absolute velocities; potential of the wet weight (weight minus buoyancy,
 * zero at z = 0) and of the hinge springs.
 *
 * Powers are those of the forces as the model applies them, at the velocities
 * of their points: the ship's force at the tow point, the vehicle's lambda at
 * the tip, drag and Eq. 26 at each rod's midpoint, the hinge dampers on the
 * hinge rates. The payout (L' != 0) adds two terms: the energy of the mass the
 * growing rods gain, and the work of the cable's internal tension on the
 * stretching rods (what the winch takes back when it pays out under
 * tension). The normal-only added mass adds one: its force is not the
 * derivative of a kinetic energy (Lambda changes as the rod turns). */
#ifndef CABLESIM_CABLE_ENERGY_H
#define CABLESIM_CABLE_ENERGY_H

#include "cablesim/cable.h"

typedef struct {
    double kinetic_j;          /* 1/2 int v . Lambda v ds */
    double weight_potential_j; /* sum over rods of wet weight * L * z_mid */
    double spring_potential_j; /* 1/2 k sum q^2, hinges 2..n */
    double total_j;
} cs_cable_energy_t;

/* 0, or -1 (out untouched) when the model or state is invalid (as
 * cs_cable_model_check / cs_cable_state_check), the tow point not finite, or
 * the model elastic (the balance below is the inextensible rods'; an elastic
 * cable's energy with its spring: cs_cable_energy). */
int cs_cable_energy_parts(const cs_cable_model_t *m, const cs_cable_state_t *s, const cs_cable_env_t *env,
                          cs_cable_energy_t *out);

typedef struct {
    double tow_w;              /* force of the ship on the cable . tow-point velocity */
    double tip_w;              /* lambda . tip velocity */
    double drag_w;             /* sum F_drag . v_mid = current_w - drag_dissipation_w */
    double drag_dissipation_w; /* -sum F_drag . (v_mid - water): >= 0, lost to the water */
    double current_w;          /* sum F_drag . water: the current's work on the cable */
    double damper_w;           /* -c sum qd^2 over hinges 2..n: <= 0 */
    double flux_force_w;       /* Eq. 26's force on rod 1 . its midpoint velocity */
    double payout_mass_w;      /* (L'/L) kinetic + wet weight * L' * sum z_mid: the energy of the
                                  mass the rods gain (lose when reeling in) */
    double payout_stretch_w;   /* -(L'/L) sum over rods of int N ds: the internal tension N
                                  working on the stretching rods */
    double added_mass_w;       /* (mu_axial - mu_normal) int (u.v)(u'.v) ds: 0 when isotropic */
    double total_w;            /* their sum (drag counted once, as drag_w) = dE/dt */
    double tow_force_n[3];     /* the ship's force on the cable, from the rods' equations */
} cs_cable_power_t;

/* The powers at the state s for its hinge accelerations qdd (2n: those the
 * model gives for lambda, e.g. cs_cable_aba_qdd) and the tip force lambda_n.
 * The forces between rods are recovered from the rods' equations of motion
 * (from the tip, f_n = -lambda), so nothing here reads the recursion's work.
 * 0, or -1 (out untouched) on invalid input as cs_cable_energy_parts, or a
 * qdd or lambda that is not finite. Allocates nothing. */
int cs_cable_power(const cs_cable_model_t *m, const cs_cable_state_t *s, const cs_cable_env_t *env,
                   const double *qdd, const double lambda_n[3], cs_cable_power_t *out);

#endif
