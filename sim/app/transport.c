#include "transport.h"

#include <string.h>

#include "cablesim/link_inproc.h"

static cs_link_t *open_inproc(const cs_transport_args_t *a, char *err, size_t err_len)
{
    return cs_link_inproc_open(a->params, err, err_len);
}

/* Add a transport here: its name, help, value flags and open function. */
const cs_transport_t CS_TRANSPORTS[] = {
    {"inproc", "the firmware core linked into this process (default)", {NULL}, {NULL}, open_inproc},
};
const int CS_N_TRANSPORTS = sizeof CS_TRANSPORTS / sizeof CS_TRANSPORTS[0];

const cs_transport_t *cs_transport_find(const char *name)
{
    for (int i = 0; i < CS_N_TRANSPORTS; i++)
        if (!strcmp(CS_TRANSPORTS[i].name, name))
            return &CS_TRANSPORTS[i];
    return NULL;
}

const char *cs_transport_opt(const cs_transport_args_t *a, const char *flag)
{
    for (int i = 0; i < a->n_opts; i++)
        if (!strcmp(a->opt_name[i], flag))
            return a->opt_value[i];
    return NULL;
}
