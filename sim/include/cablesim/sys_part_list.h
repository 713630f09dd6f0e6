/* The registered parts of the system (sys_part.h): one line each. A line
 * gives the part's name (its descriptor is cs_part_<name>, its parameters
 * the model's member <name>), its role, its parameters' type and its
 * scenario section, its role's ([ship], [uuv], [winch]: the sections the
 * controller's loader skips). A part's header declares its parameters'
 * type; the first part of a role is the default model of that role
 * ([<section>] model chooses another of the same role), the others name
 * their keys with their model's prefix ([winch] fast_max_power_w). Adding a part: sim/src/system/README.md,
 * "Recipes: a new part". */
#ifndef CABLESIM_SYS_PART_LIST_H
#define CABLESIM_SYS_PART_LIST_H

/* What a part is to the system: where its slice of the state sits and what
 * it exchanges with the cable and the tip constraint (sys_part.h). */
enum cs_part_role { CS_PART_SHIP = 0, CS_PART_VEHICLE = 1, CS_PART_WINCH = 2, CS_PART_ROLES = 3 };

#include "cablesim/winch_fast.h"
#include "cablesim/winch_ideal.h"

#define CS_PARTS(X)                                                                                          \
    X(ship, CS_PART_SHIP, cs_ship_model_t, "ship")                                                           \
    X(uuv, CS_PART_VEHICLE, cs_uuv_model_t, "uuv")                                                           \
    X(winch, CS_PART_WINCH, cs_winch_model_t, "winch")                                                       \
    X(winch_fast, CS_PART_WINCH, cs_winch_fast_model_t, "winch")                                             \
    X(winch_ideal, CS_PART_WINCH, cs_winch_ideal_model_t, "winch")

#endif
