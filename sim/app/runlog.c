#include "cablesim/runlog.h"

#include <errno.h>
#include <limits.h>
#include <string.h>
#include <sys/stat.h>

int cs_mkdir_p(const char *dir)
{
    char buf[PATH_MAX];
    size_t n = strlen(dir);
    if (n == 0 || n >= sizeof buf) {
        errno = ENAMETOOLONG;
        return -1;
    }
    memcpy(buf, dir, n + 1);
    for (size_t i = 1; i <= n; i++) {
        if (buf[i] != '/' && buf[i] != '\0')
            continue;
        char c = buf[i];
        buf[i] = '\0';
        if (mkdir(buf, 0777) != 0 && errno != EEXIST)
            return -1;
        buf[i] = c;
    }
    struct stat st;
    if (stat(dir, &st) != 0)
        return -1;
    if (!S_ISDIR(st.st_mode)) {
        errno = ENOTDIR;
        return -1;
    }
    return 0;
}

static FILE *open_csv(const char *dir, const char *name, const char *header, char *err, size_t err_len)
{
    char path[PATH_MAX];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "w");
    if (!f) {
        snprintf(err, err_len, "%s: cannot create: %s", path, strerror(errno));
        return NULL;
    }
    if (fprintf(f, "%s\n", header) < 0 || fflush(f) != 0) {
        snprintf(err, err_len, "%s: cannot write: %s", path, strerror(errno));
        fclose(f);
        return NULL;
    }
    return f;
}

int cs_runlog_open(cs_runlog_t *log, const char *dir, char *err, size_t err_len)
{
    log->timeseries = log->shapes = NULL;
    if (cs_mkdir_p(dir) != 0) {
        snprintf(err, err_len, "%s: cannot create the output directory: %s", dir, strerror(errno));
        return -1;
    }
    log->timeseries = open_csv(dir, "timeseries.csv", CS_TIMESERIES_HEADER, err, err_len);
    if (!log->timeseries)
        return -1;
    log->shapes = open_csv(dir, "shapes.csv", CS_SHAPES_HEADER, err, err_len);
    if (!log->shapes) {
        fclose(log->timeseries);
        log->timeseries = NULL;
        return -1;
    }
    return 0;
}

int cs_runlog_row(cs_runlog_t *log, const cs_row_t *r)
{
    int k = fprintf(log->timeseries,
                    "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%d,%d,%u\n",
                    r->t_s, r->scope_m, r->scope_cmd_m, r->tension_n, r->tension_cmd_n, r->payout_rate_mps,
                    r->payout_rate_cmd_mps, r->ship_x_m, r->ship_speed_mps, r->uuv_x_m, r->uuv_y_m,
                    r->uuv_z_m, r->uuv_speed_mps, r->vehicle_speed_cmd_mps, r->constraint_error_m,
                    r->lambda_iterations, r->mode, r->status);
    if (k < 0 || fflush(log->timeseries) != 0)
        return -1;
    return 0;
}

int cs_runlog_shape(cs_runlog_t *log, double t_s, int n_nodes, const double *p)
{
    for (int i = 0; i < n_nodes; i++)
        if (fprintf(log->shapes, "%.9g,%d,%.9g,%.9g,%.9g\n", t_s, i, p[3 * i], p[3 * i + 1], p[3 * i + 2]) <
            0)
            return -1;
    return fflush(log->shapes) != 0 ? -1 : 0;
}

int cs_runlog_close(cs_runlog_t *log)
{
    int r = 0;
    if (log->timeseries && fclose(log->timeseries) != 0)
        r = -1;
    if (log->shapes && fclose(log->shapes) != 0)
        r = -1;
    log->timeseries = log->shapes = NULL;
    return r;
}
