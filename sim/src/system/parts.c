/* The registry of the system's parts (sys_part.h), in the order of
 * sys_part_list.h, and the rows that choose which part plays each role. */
#include <stddef.h>

#include "cablesim/sys_part.h"

#define CS_PART_ENTRY(name, role, type, section) &cs_part_##name,
static const cs_part_t *const PARTS[] = {CS_PARTS(CS_PART_ENTRY)};
#undef CS_PART_ENTRY
#define N_PARTS (sizeof PARTS / sizeof PARTS[0])

size_t cs_parts_count(void)
{
    return N_PARTS;
}

const cs_part_t *cs_parts_at(size_t i)
{
    return i < N_PARTS ? PARTS[i] : NULL;
}

const cs_part_t *cs_part_of_role(int role, int index)
{
    for (size_t i = 0; i < N_PARTS; i++)
        if (PARTS[i]->role == role && index-- == 0)
            return PARTS[i];
    return NULL;
}

const cs_part_t *cs_part_of(const cs_system_model_t *m, int role)
{
    return role >= 0 && role < CS_PART_ROLES ? cs_part_of_role(role, m->part_model[role]) : NULL;
}

/* [section] model = <name of a part of that role>; the section is that of
 * the role's first part */
static const cs_key_row_t MODEL_ROWS[] = {
    {"ship", "model", CS_KEY_PART, offsetof(cs_system_model_t, part_model[CS_PART_SHIP]), 0, 0, 0,
     CS_PART_SHIP},
    {"uuv", "model", CS_KEY_PART, offsetof(cs_system_model_t, part_model[CS_PART_VEHICLE]), 0, 0, 0,
     CS_PART_VEHICLE},
    {"winch", "model", CS_KEY_PART, offsetof(cs_system_model_t, part_model[CS_PART_WINCH]), 0, 0, 0,
     CS_PART_WINCH},
};

size_t cs_parts_model_rows(const cs_key_row_t **rows)
{
    *rows = MODEL_ROWS;
    return sizeof MODEL_ROWS / sizeof MODEL_ROWS[0];
}
