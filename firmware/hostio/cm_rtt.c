#include "cmhost/cm_rtt.h"

#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>

void cm_rtt_record(cm_rtt_log_t *r, int64_t us)
{
    if (r->n == r->cap) {
        size_t cap = r->cap ? 2 * r->cap : 4096;
        uint32_t *p = realloc(r->us, cap * sizeof *p);
        if (!p) {
            return;
        }
        r->us = p;
        r->cap = cap;
    }
    r->us[r->n++] = us > UINT32_MAX ? UINT32_MAX : (uint32_t)us;
}

int cm_rtt_write(const cm_rtt_log_t *r, const char *path)
{
    FILE *f = fopen(path, "w");
    for (size_t i = 0; f && i < r->n; i++) {
        fprintf(f, "%" PRIu32 "\n", r->us[i]);
    }
    return (!f || fclose(f) != 0) ? -1 : 0;
}

void cm_rtt_free(cm_rtt_log_t *r)
{
    free(r->us);
    r->us = NULL;
    r->n = r->cap = 0;
}
