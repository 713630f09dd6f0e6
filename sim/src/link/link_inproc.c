#include "cablesim/link_inproc.h"

#include <stdio.h>
#include <stdlib.h>

typedef struct {
    cs_link_t link;
    cm_ctrl_t ctrl;
    cm_command_t last;
    int have_last;
} inproc_t;

static int inproc_exchange(void *ctx, const cm_sensor_t *sensor, const cm_operator_t *op, cm_command_t *cmd,
                           char *err, size_t err_len)
{
    inproc_t *l = ctx;
    (void)err;
    (void)err_len;
    if (!(l->have_last && sensor->seq == l->last.seq)) {
        cm_step(&l->ctrl, sensor, op, &l->last);
        l->have_last = 1;
    }
    *cmd = l->last;
    return 0;
}

static void inproc_close(void *ctx)
{
    free(ctx);
}

cs_link_t *cs_link_inproc_open(const cm_params_t *params, char *err, size_t err_len)
{
    inproc_t *l = calloc(1, sizeof *l);
    if (!l) {
        snprintf(err, err_len, "in-process controller: out of memory");
        return NULL;
    }
    int r = cm_init(&l->ctrl, params);
    if (r < 0) {
        snprintf(err, err_len, "in-process controller: cm_init refused the controller parameters (%d)", r);
        free(l);
        return NULL;
    }
    l->link.ctx = l;
    l->link.exchange = inproc_exchange;
    l->link.publish_state = NULL;
    l->link.close = inproc_close;
    return &l->link;
}
