/* The template scenario (`cablesim template`, sim/scenarios/template.ini):
 * every key of the scenario table with its unit, range and default. */
#ifndef CABLESIM_APP_TEMPLATE_H
#define CABLESIM_APP_TEMPLATE_H

#include <stdio.h>

void cs_template_write(FILE *f);

/* 1 with the first key of the table that has no unit and meaning in
 * template.c (section and key set), 0 when every key has them. */
int cs_template_undocumented(const char **section, const char **key);

#endif
