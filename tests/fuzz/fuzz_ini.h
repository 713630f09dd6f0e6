/* The INI harnesses' common part: the input as a file (both loaders read a
 * path), and the oracle on their error messages. */
#ifndef CABLEMGR_FUZZ_INI_H
#define CABLEMGR_FUZZ_INI_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "fuzz_util.h"

/* One file per process, rewritten for each input. */
static const char *fuzz_ini_write(const uint8_t *data, size_t size)
{
    static char path[64];
    if (!path[0]) {
        const char *dir = getenv("TMPDIR");
        snprintf(path, sizeof path, "%s/cmfuzz-%ld.ini", dir && *dir && strlen(dir) < 40 ? dir : "/tmp",
                 (long)getpid());
    }
    FILE *f = fopen(path, "wb");
    FUZZ_CHECK(f != NULL, "cannot write %s", path);
    FUZZ_CHECK(fwrite(data, 1, size, f) == size && fclose(f) == 0, "cannot write %s", path);
    return path;
}

/* Lines of the file as a text editor counts them. */
static long fuzz_ini_lines(const uint8_t *data, size_t size)
{
    long n = 0;
    for (size_t i = 0; i < size; i++)
        n += data[i] == '\n';
    return n + (size > 0 && data[size - 1] != '\n');
}

/* Every error starts with "FILE:LINE: " naming a line of the file (an empty
 * file has none: "FILE:0: " or "FILE: "). */
static void fuzz_ini_check_error(const char *err, const char *path, const uint8_t *data, size_t size)
{
    size_t n = strlen(path);
    FUZZ_CHECK(strncmp(err, path, n) == 0 && err[n] == ':', "error without the file name: '%s'", err);
    if (size == 0 && err[n + 1] == ' ')
        return; /* "FILE: the file is empty": it has no line to name */
    char *end;
    long line = strtol(err + n + 1, &end, 10);
    FUZZ_CHECK(end != err + n + 1 && end[0] == ':' && end[1] == ' ', "error without FILE:LINE: '%s'", err);
    long lines = fuzz_ini_lines(data, size);
    FUZZ_CHECK(line >= (lines ? 1 : 0) && line <= lines, "error names line %ld of a %ld-line file: '%s'",
               line, lines, err);
}

/* A NUL byte is no text: a loader that accepted it dropped what followed. */
static void fuzz_ini_check_accepted(const uint8_t *data, size_t size)
{
    FUZZ_CHECK(memchr(data, 0, size) == NULL, "a file with a NUL byte accepted");
}

#endif
