/* The run's output folder: fresh, or replaced on request, and the summary
 * files written under temporary names with their space reserved at the start,
 * so that a full disk still gets the summary that says the disk was full. */
#ifndef CABLESIM_OUTDIR_H
#define CABLESIM_OUTDIR_H

#include <stddef.h>

/* Space held for each summary file from the start of the run: above the
 * largest summary a run can write (tests/sim_app/test_runlog.c,
 * test_worst_case_summary_fits_its_reserve: 4.4 kB and 32.5 kB). */
#define CS_SUMMARY_TXT_RESERVE 8192
#define CS_SUMMARY_JSON_RESERVE 40960

/* Makes dir (and its parents) if missing. An existing empty folder is used;
 * a non-empty one is refused unless force, which removes its contents first
 * (only from a folder that holds a cablesim output file, so a mistyped
 * --out cannot empty an unrelated folder). 0 ok, -1 with the path and the
 * errno text in err. */
int cs_outdir_prepare(const char *dir, int force, char *err, size_t err_len);

typedef struct {
    int fd_txt, fd_json; /* summary.txt.tmp, summary.json.tmp; -1 when closed */
    char dir[4096];
} cs_summary_files_t;

/* Creates the two temporary files and reserves their space. */
int cs_summary_files_open(cs_summary_files_t *f, const char *dir, char *err, size_t err_len);
/* Writes both texts into the temporary files, syncs them, then renames them
 * to summary.txt and summary.json. 0 ok, -1 with the path and errno text. */
int cs_summary_files_commit(cs_summary_files_t *f, const char *txt, const char *json, char *err,
                            size_t err_len);
/* Closes and removes the temporary files (a run that never started). */
void cs_summary_files_discard(cs_summary_files_t *f);

#endif
