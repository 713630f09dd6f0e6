#include "runlog.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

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

static int csv_open(cs_csv_t *c, const char *dir, const char *name, char *err, size_t err_len)
{
    snprintf(c->path, sizeof c->path, "%s/%s", dir, name);
    c->good_bytes = 0;
    c->fd = open(c->path, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (c->fd < 0) {
        snprintf(err, err_len, "%s: cannot create: %s", c->path, strerror(errno));
        return -1;
    }
    return 0;
}

/* One checked write of whole rows; on a failure part-way, the file is cut
 * back to the last complete row. */
static int csv_write(cs_runlog_t *log, cs_csv_t *c, const char *data, size_t n)
{
    size_t done = 0;
    while (done < n) {
        ssize_t k = write(c->fd, data + done, n - done);
        if (k < 0 && errno == EINTR)
            continue;
        if (k <= 0) {
            const int e = k < 0 ? errno : EIO;
            int cut = 0;
            if (done > 0)
                cut = ftruncate(c->fd, (off_t)c->good_bytes) != 0 ||
                      lseek(c->fd, (off_t)c->good_bytes, SEEK_SET) < 0;
            snprintf(log->err, sizeof log->err, "%s: cannot write: %s%s", c->path, strerror(e),
                     cut ? " (and the partial row could not be cut off)" : "");
            errno = e;
            return -1;
        }
        done += (size_t)k;
    }
    c->good_bytes += (long long)n;
    return 0;
}

int cs_runlog_open(cs_runlog_t *log, const char *dir, unsigned columns, char *err, size_t err_len)
{
    static const char *const headers[4] = {
        CS_TIMESERIES_HEADER "\n",
        CS_TIMESERIES_HEADER CS_TIMESERIES_ELASTIC_COLUMNS "\n",
        CS_TIMESERIES_HEADER CS_TIMESERIES_DRIVE_HEADER "\n",
        CS_TIMESERIES_HEADER CS_TIMESERIES_ELASTIC_COLUMNS CS_TIMESERIES_DRIVE_HEADER "\n",
    };
    memset(log, 0, sizeof *log);
    log->timeseries.fd = log->shapes.fd = -1;
    log->columns = columns & (CS_RUNLOG_COLS_ELASTIC | CS_RUNLOG_COLS_DRIVE);
    const char *header = headers[log->columns];
    if (cs_mkdir_p(dir) != 0) {
        snprintf(err, err_len, "%s: cannot create the output directory: %s", dir, strerror(errno));
        return -1;
    }
    if (csv_open(&log->timeseries, dir, "timeseries.csv", err, err_len) != 0 ||
        csv_open(&log->shapes, dir, "shapes.csv", err, err_len) != 0 ||
        csv_write(log, &log->timeseries, header, strlen(header)) != 0 ||
        csv_write(log, &log->shapes, CS_SHAPES_HEADER "\n", strlen(CS_SHAPES_HEADER "\n")) != 0) {
        if (log->err[0])
            snprintf(err, err_len, "%s", log->err);
        cs_runlog_close(log);
        return -1;
    }
    return 0;
}

int cs_runlog_row(cs_runlog_t *log, const cs_row_t *r)
{
    char line[1024];
    int k =
        snprintf(line, sizeof line,
                 "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%d,%d,%u,"
                 "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n",
                 r->t_s, r->scope_m, r->scope_cmd_m, r->tension_n, r->tension_cmd_n, r->payout_rate_mps,
                 r->payout_rate_cmd_mps, r->ship_x_m, r->ship_speed_mps, r->uuv_x_m, r->uuv_y_m, r->uuv_z_m,
                 r->uuv_speed_mps, r->vehicle_speed_cmd_mps, r->constraint_error_m, r->lambda_iterations,
                 r->mode, r->status, r->ship_y_m, r->ship_heading_deg, r->uuv_heading_deg, r->cross_track_m,
                 r->tow_x_m, r->tow_y_m, r->tow_z_m, r->wave_elevation_m, r->tow_tension_n);
    /* the optional groups, each over the newline and with its own */
    if (k > 0 && (size_t)k < sizeof line && (log->columns & CS_RUNLOG_COLS_ELASTIC)) {
        const int e = snprintf(line + k - 1, sizeof line - (size_t)(k - 1), ",%.9g\n", r->stretched_length_m);
        k = e < 0 ? -1 : k - 1 + e;
    }
    if (k > 0 && (size_t)k < sizeof line && (log->columns & CS_RUNLOG_COLS_DRIVE)) {
        const int e = snprintf(line + k - 1, sizeof line - (size_t)(k - 1), ",%.9g,%d,%u\n",
                               r->sheave_tension_cmd_n, r->drive_tension_mode, r->status_ext);
        k = e < 0 ? -1 : k - 1 + e;
    }
    if (k < 0 || (size_t)k >= sizeof line) {
        snprintf(log->err, sizeof log->err, "%s: a row does not fit its buffer", log->timeseries.path);
        errno = EOVERFLOW;
        return -1;
    }
    return csv_write(log, &log->timeseries, line, (size_t)k);
}

#define SHAPE_ROW_MAX 160 /* "%.9g,%d,%.9g,%.9g,%.9g\n" is at most ~85 characters */

int cs_runlog_shape(cs_runlog_t *log, double t_s, int n_nodes, const double *p)
{
    const size_t need = (size_t)(n_nodes > 0 ? n_nodes : 0) * SHAPE_ROW_MAX + 1;
    if (need > log->buf_len) {
        char *b = realloc(log->buf, need);
        if (!b) {
            snprintf(log->err, sizeof log->err, "%s: no memory for a snapshot", log->shapes.path);
            errno = ENOMEM;
            return -1;
        }
        log->buf = b;
        log->buf_len = need;
    }
    size_t n = 0;
    for (int i = 0; i < n_nodes; i++) {
        int k = snprintf(log->buf + n, log->buf_len - n, "%.9g,%d,%.9g,%.9g,%.9g\n", t_s, i, p[3 * i],
                         p[3 * i + 1], p[3 * i + 2]);
        if (k < 0 || (size_t)k >= log->buf_len - n) {
            snprintf(log->err, sizeof log->err, "%s: a row does not fit its buffer", log->shapes.path);
            errno = EOVERFLOW;
            return -1;
        }
        n += (size_t)k;
    }
    return csv_write(log, &log->shapes, log->buf, n);
}

static int csv_close(cs_runlog_t *log, cs_csv_t *c)
{
    if (c->fd < 0)
        return 0;
    int r = close(c->fd);
    c->fd = -1;
    if (r != 0 && !log->err[0])
        snprintf(log->err, sizeof log->err, "%s: cannot write: %s", c->path, strerror(errno));
    return r != 0 ? -1 : 0;
}

int cs_runlog_close(cs_runlog_t *log)
{
    int r = csv_close(log, &log->timeseries);
    r |= csv_close(log, &log->shapes);
    free(log->buf);
    log->buf = NULL;
    log->buf_len = 0;
    return r ? -1 : 0;
}
