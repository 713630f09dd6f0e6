/* The in-process link: the firmware core linked into the simulator, the
 * embedded default when no network is wanted. A repeated seq is answered from
 * the cached reply without stepping the controller again, as every transport's
 * controller end does. */
#ifndef CABLESIM_LINK_INPROC_H
#define CABLESIM_LINK_INPROC_H

#include <stddef.h>

#include "cablemgr/cablemgr.h"
#include "cablesim/link.h"

/* NULL (message in err) if the controller refuses the parameters. Free with
 * link->close(link->ctx). */
cs_link_t *cs_link_inproc_open(const cm_params_t *params, char *err, size_t err_len);

#endif
