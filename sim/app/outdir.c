#define _XOPEN_SOURCE 700
#include "outdir.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <ftw.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "runlog.h"

/* Files only cablesim writes: one of them marks a folder as a run's. */
static const char *const RUN_FILES[] = {"timeseries.csv", "shapes.csv",      "summary.txt",
                                        "summary.json",   "summary.txt.tmp", "summary.json.tmp"};

static int remove_entry(const char *path, const struct stat *st, int flag, struct FTW *ftw)
{
    (void)st;
    (void)ftw;
    return (flag == FTW_DP ? rmdir(path) : unlink(path)) != 0 ? -1 : 0;
}

int cs_outdir_prepare(const char *dir, int force, char *err, size_t err_len)
{
    if (cs_mkdir_p(dir) != 0) {
        snprintf(err, err_len, "%s: cannot create the output folder: %s", dir, strerror(errno));
        return -1;
    }
    DIR *d = opendir(dir);
    if (!d) {
        snprintf(err, err_len, "%s: cannot read the output folder: %s", dir, strerror(errno));
        return -1;
    }
    char first[256] = "";
    int n = 0, ours = 0;
    for (struct dirent *e; (e = readdir(d));) {
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, ".."))
            continue;
        if (!n++)
            snprintf(first, sizeof first, "%s", e->d_name);
        for (size_t i = 0; i < sizeof RUN_FILES / sizeof RUN_FILES[0]; i++)
            ours |= !strcmp(e->d_name, RUN_FILES[i]);
    }
    closedir(d);
    if (n == 0)
        return 0;
    if (!force) {
        snprintf(err, err_len,
                 "%s: the output folder is not empty (it holds '%s'%s): give a fresh folder, or --force to "
                 "replace its contents",
                 dir, first, n > 1 ? " and more" : "");
        return -1;
    }
    if (!ours) {
        snprintf(
            err, err_len,
            "%s: --force replaces only an earlier run's folder (one holding timeseries.csv, shapes.csv or "
            "summary.txt), and this one holds none ('%s'%s): not removing it",
            dir, first, n > 1 ? " and more" : "");
        return -1;
    }
    /* remove every entry, depth first, never following a symbolic link */
    d = opendir(dir);
    if (!d) {
        snprintf(err, err_len, "%s: cannot read the output folder: %s", dir, strerror(errno));
        return -1;
    }
    int rc = 0;
    for (struct dirent *e; rc == 0 && (e = readdir(d));) {
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, ".."))
            continue;
        char path[4096];
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        if (nftw(path, remove_entry, 16, FTW_DEPTH | FTW_PHYS) != 0) {
            snprintf(err, err_len, "%s: cannot remove the earlier run's file: %s", path, strerror(errno));
            rc = -1;
        }
    }
    closedir(d);
    return rc;
}

static int reserve(const char *dir, const char *name, off_t size, int *fd, char *err, size_t err_len)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    *fd = open(path, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (*fd < 0) {
        snprintf(err, err_len, "%s: cannot create: %s", path, strerror(errno));
        return -1;
    }
    int e = posix_fallocate(*fd, 0, size);
    if (e) {
        snprintf(err, err_len, "%s: cannot reserve %ld bytes for the summary: %s", path, (long)size,
                 strerror(e));
        return -1;
    }
    return 0;
}

int cs_summary_files_open(cs_summary_files_t *f, const char *dir, char *err, size_t err_len)
{
    f->fd_txt = f->fd_json = -1;
    snprintf(f->dir, sizeof f->dir, "%s", dir);
    if (reserve(dir, "summary.txt.tmp", CS_SUMMARY_TXT_RESERVE, &f->fd_txt, err, err_len) != 0 ||
        reserve(dir, "summary.json.tmp", CS_SUMMARY_JSON_RESERVE, &f->fd_json, err, err_len) != 0) {
        cs_summary_files_discard(f);
        return -1;
    }
    return 0;
}

/* Into the reserved space from offset 0, cut to the text, synced, closed. */
static int write_one(int *fd, const char *dir, const char *name, const char *text, char *err, size_t err_len)
{
    char tmp[4200];
    snprintf(tmp, sizeof tmp, "%s/%s.tmp", dir, name);
    const size_t n = strlen(text);
    size_t done = 0;
    while (done < n) {
        ssize_t k = pwrite(*fd, text + done, n - done, (off_t)done);
        if (k < 0 && errno == EINTR)
            continue;
        if (k <= 0) {
            snprintf(err, err_len, "%s: cannot write: %s", tmp, strerror(k < 0 ? errno : EIO));
            return -1;
        }
        done += (size_t)k;
    }
    if (ftruncate(*fd, (off_t)n) != 0 || fdatasync(*fd) != 0) {
        snprintf(err, err_len, "%s: cannot write: %s", tmp, strerror(errno));
        return -1;
    }
    int c = close(*fd);
    *fd = -1;
    if (c != 0) {
        snprintf(err, err_len, "%s: cannot write: %s", tmp, strerror(errno));
        return -1;
    }
    return 0;
}

static int rename_one(const char *dir, const char *name, char *err, size_t err_len)
{
    char tmp[4200], final[4200];
    snprintf(tmp, sizeof tmp, "%s/%s.tmp", dir, name);
    snprintf(final, sizeof final, "%s/%s", dir, name);
    if (rename(tmp, final) != 0) {
        snprintf(err, err_len, "%s: cannot rename %s.tmp to it: %s", final, name, strerror(errno));
        unlink(tmp);
        return -1;
    }
    return 0;
}

/* Both written before either is renamed: a reader finds both summaries or
 * (when a write fails) neither. */
int cs_summary_files_commit(cs_summary_files_t *f, const char *txt, const char *json, char *err,
                            size_t err_len)
{
    if (f->fd_txt < 0 || f->fd_json < 0) {
        snprintf(err, err_len, "%s: the summary files were not opened", f->dir);
        return -1;
    }
    if (write_one(&f->fd_txt, f->dir, "summary.txt", txt, err, err_len) != 0 ||
        write_one(&f->fd_json, f->dir, "summary.json", json, err, err_len) != 0 ||
        rename_one(f->dir, "summary.txt", err, err_len) != 0 ||
        rename_one(f->dir, "summary.json", err, err_len) != 0)
        return -1;
    return 0;
}

void cs_summary_files_discard(cs_summary_files_t *f)
{
    const char *names[2] = {"summary.txt.tmp", "summary.json.tmp"};
    int *fds[2] = {&f->fd_txt, &f->fd_json};
    for (int i = 0; i < 2; i++) {
        if (*fds[i] >= 0) {
            close(*fds[i]);
            *fds[i] = -1;
        }
        char path[4200];
        snprintf(path, sizeof path, "%s/%s", f->dir, names[i]);
        unlink(path); /* a temporary file is never left to look like a run's summary */
    }
}
