/* Transports of cablemgr-node: node_lcm.c (--transport lcm, the default) and
 * node_can.c (--transport can). Each runs the node's loop on its wire until
 * *stop is set, feeding node_core; node_main.c picks one by name from its
 * table and refuses the options of the others. A new one adds its options
 * here, its run function below and an entry in that table. (Processor in the
 * loop needs no node transport: the Cortex-M image is the controller.) */
#ifndef CABLEMGR_NODE_TRANSPORT_H
#define CABLEMGR_NODE_TRANSPORT_H

#include <signal.h>

#include "node_core.h"

typedef struct {
    const char *lcm_url; /* NULL: $LCM_DEFAULT_URL or LCM's default */
    const char *can_if;  /* --transport can: the SocketCAN interface */
    int free_run;        /* --free-run (CAN only): step on the node's own timer, not on each sample */
} node_opts_t;

/* 0 after a clean stop; < 0 on a transport failure (already reported). */
typedef int (*node_transport_run_fn)(node_core_t *nc, const node_opts_t *o, volatile sig_atomic_t *stop);

int node_lcm_run(node_core_t *nc, const node_opts_t *o, volatile sig_atomic_t *stop);
int node_can_run(node_core_t *nc, const node_opts_t *o, volatile sig_atomic_t *stop);

#endif
