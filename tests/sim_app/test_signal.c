/* SIGINT/SIGTERM stop the real cablesim cleanly: it finishes the tick, exits
 * 130/143, and leaves a timeseries whose last row is complete and a summary
 * that says it was interrupted. Also: bad command lines exit 2 with a message. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <fcntl.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#ifndef CABLESIM
#define CABLESIM "build/bin/cablesim"
#endif
#define N_COLUMNS 18 /* the planar columns; the 3-D ones follow */

static char dir[64];
static char out[96]; /* the run's folder inside dir, beside stderr.txt (cablesim wants a fresh one) */

static void sleep_ms(int ms)
{
    struct timespec ts = {ms / 1000, (ms % 1000) * 1000000L};
    nanosleep(&ts, NULL);
}

static pid_t spawn(char *const argv[], const char *stderr_path)
{
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        int fd = open(stderr_path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        int null = open("/dev/null", O_WRONLY);
        if (fd < 0 || null < 0)
            _exit(127);
        dup2(null, 1);
        dup2(fd, 2);
        execv(argv[0], argv);
        _exit(127);
    }
    return pid;
}

/* Exit status, or -1 if it did not exit within timeout_ms (then it is killed). */
static int wait_exit(pid_t pid, int timeout_ms)
{
    int st;
    for (int waited = 0; waited < timeout_ms; waited += 10) {
        if (waitpid(pid, &st, WNOHANG) == pid)
            return WIFEXITED(st) ? WEXITSTATUS(st) : 1000 + WTERMSIG(st);
        sleep_ms(10);
    }
    kill(pid, SIGKILL);
    waitpid(pid, &st, 0);
    return -1;
}

static long count_lines(const char *path)
{
    FILE *f = fopen(path, "r");
    if (!f)
        return 0;
    long n = 0;
    int c;
    while ((c = fgetc(f)) != EOF)
        n += c == '\n';
    fclose(f);
    return n;
}

static void check_interrupted(int sig, int expect_status, const char *signame)
{
    strcpy(dir, "/tmp/test_signal_XXXXXX");
    assert_non_null(mkdtemp(dir));
    char errpath[128], ts[160], summary[160];
    snprintf(errpath, sizeof errpath, "%s/stderr.txt", dir);
    snprintf(out, sizeof out, "%s/out", dir);
    snprintf(ts, sizeof ts, "%s/timeseries.csv", out);
    snprintf(summary, sizeof summary, "%s/summary.txt", out);
    char *const argv[] = {
        CABLESIM, "run", "sim/scenarios/stationkeep.ini", "--out", out, "--n", "5", "--duration",
        "100000", NULL};
    pid_t pid = spawn(argv, errpath);
    /* let it run some ticks */
    int waited = 0;
    while (count_lines(ts) < 50 && waited < 20000) {
        sleep_ms(20);
        waited += 20;
    }
    assert_true(count_lines(ts) >= 50);
    assert_int_equal(kill(pid, sig), 0);
    assert_int_equal(wait_exit(pid, 10000), expect_status);

    /* the last row is complete: ends with a newline and has every column */
    FILE *f = fopen(ts, "r");
    assert_non_null(f);
    char line[1024], last[1024] = "", header[1024] = "";
    while (fgets(line, sizeof line, f)) {
        if (!header[0])
            strcpy(header, line);
        strcpy(last, line);
    }
    fclose(f);
    size_t len = strlen(last);
    assert_true(len > 0 && last[len - 1] == '\n');
    int commas = 0, header_commas = 0;
    for (size_t i = 0; i < len; i++)
        commas += last[i] == ',';
    for (size_t i = 0; header[i]; i++)
        header_commas += header[i] == ',';
    /* every column of the header (the planar 18 and the 3-D ones after them) */
    assert_true(header_commas >= N_COLUMNS - 1);
    assert_int_equal(commas, header_commas);

    f = fopen(summary, "r");
    assert_non_null(f);
    char text[4096];
    size_t n = fread(text, 1, sizeof text - 1, f);
    text[n] = '\0';
    fclose(f);
    char want[64];
    snprintf(want, sizeof want, "INTERRUPTED by %s", signame);
    if (!strstr(text, want))
        fail_msg("summary lacks '%s': %s", want, text);
    /* nothing lost: one row per tick up to the time the summary says it
     * stopped at, and that is the last row's time */
    double stop_t_s = -1;
    const char *at = strstr(text, " at t = ");
    assert_non_null(at);
    assert_int_equal(sscanf(at, " at t = %lf s", &stop_t_s), 1);
    const long rows = count_lines(ts) - 1;
    assert_int_equal(rows, lround(stop_t_s / 0.1) + 1);
    double last_t_s = -1;
    assert_int_equal(sscanf(last, "%lf,", &last_t_s), 1);
    assert_true(fabs(last_t_s - stop_t_s) < 0.05 + 1e-9);

    char cmd[160];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    assert_int_equal(system(cmd), 0);
}

static void test_sigint(void **state)
{
    (void)state;
    check_interrupted(SIGINT, 130, "SIGINT");
}

static void test_sigterm(void **state)
{
    (void)state;
    check_interrupted(SIGTERM, 143, "SIGTERM");
}

/* A signal while the steady initial state is being found stops it there:
 * exit 130, no tick logged, the summary says so. The deployment's own start
 * takes milliseconds (the shooting lands on the rods' equilibrium), so the
 * case is one the shooting cannot take directly and relaxes for seconds: 3
 * rods, the vehicle at 70 m, a 1 ms step. */
static void test_sigint_during_initial_state(void **state)
{
    (void)state;
    strcpy(dir, "/tmp/test_signal_XXXXXX");
    assert_non_null(mkdtemp(dir));
    char errpath[128], ts[160], summary[160];
    snprintf(errpath, sizeof errpath, "%s/stderr.txt", dir);
    snprintf(out, sizeof out, "%s/out", dir);
    snprintf(ts, sizeof ts, "%s/timeseries.csv", out);
    snprintf(summary, sizeof summary, "%s/summary.txt", out);
    char slow[160], cmd0[400];
    snprintf(slow, sizeof slow, "%s.ini", dir);
    snprintf(cmd0, sizeof cmd0,
             "sed 's/^dt_s = .*/dt_s = 0.001/; s/^depth_cmd_m = .*/depth_cmd_m = 70/' "
             "sim/scenarios/deploy.ini > '%s'",
             slow);
    assert_int_equal(system(cmd0), 0);
    char *const argv[] = {CABLESIM, "run", slow, "--n", "3", "--out", out, "--quiet", NULL};
    pid_t pid = spawn(argv, errpath);
    /* The header is written once the signal handlers are in place and before
     * the initial state is sought (a fixed 300 ms could land before the
     * handlers on a busy machine, which the signal then kills); paused there,
     * the search cannot end before the signal, whatever the machine's speed. */
    for (int waited = 0; count_lines(ts) < 1 && waited < 60000; waited += 10)
        sleep_ms(10);
    assert_int_equal(kill(pid, SIGSTOP), 0);
    const long lines_at_signal = count_lines(ts);
    const int summary_at_signal = access(summary, F_OK) == 0;
    assert_int_equal(kill(pid, SIGINT), 0);
    assert_int_equal(kill(pid, SIGCONT), 0);
    assert_int_equal(lines_at_signal, 1); /* the header: the search was under way */
    assert_false(summary_at_signal);      /* and had not ended */
    assert_int_equal(wait_exit(pid, 10000), 130);
    assert_int_equal(count_lines(ts), 1); /* the header, no tick */
    FILE *f = fopen(summary, "r");
    assert_non_null(f);
    char text[4096];
    size_t n = fread(text, 1, sizeof text - 1, f);
    text[n] = '\0';
    fclose(f);
    if (!strstr(text, "INTERRUPTED by SIGINT") || !strstr(text, "No control tick was completed"))
        fail_msg("%s", text);
    char cmd[400];
    snprintf(cmd, sizeof cmd, "rm -rf '%s' '%s'", dir, slow);
    assert_int_equal(system(cmd), 0);
}

static void expect_usage_error(char *const argv[], const char *words)
{
    char errpath[] = "/tmp/test_signal_err_XXXXXX";
    int fd = mkstemp(errpath);
    assert_true(fd >= 0);
    close(fd);
    pid_t pid = spawn(argv, errpath);
    int st = wait_exit(pid, 10000);
    FILE *f = fopen(errpath, "r");
    char text[1024];
    size_t n = fread(text, 1, sizeof text - 1, f);
    text[n] = '\0';
    fclose(f);
    unlink(errpath);
    if (st != 2 || !strstr(text, words))
        fail_msg("status %d, stderr '%s', wanted 2 and '%s'", st, text, words);
}

static void test_bad_command_lines(void **state)
{
    (void)state;
    char *const a1[] = {CABLESIM, "run", "sim/scenarios/deploy.ini", NULL};
    expect_usage_error(a1, "--out");
    char *const a2[] = {CABLESIM, "run", "sim/scenarios/deploy.ini", "--out", "/tmp/x", "--n", "0", NULL};
    expect_usage_error(a2, "--n '0'");
    /* range-checked before the conversion to int (1e30 would overflow it) */
    char *const a2b[] = {CABLESIM, "run", "sim/scenarios/deploy.ini", "--out", "/tmp/x", "--n", "1e30", NULL};
    expect_usage_error(a2b, "--n '1e30'");
    char *const a3[] = {CABLESIM, "run", "sim/scenarios/deploy.ini", "--out", "/tmp/x", "--transport",
                        "smoke",  NULL};
    expect_usage_error(a3, "unknown transport 'smoke'");
    char *const a4[] = {CABLESIM, "run", "sim/scenarios/deploy.ini", "--out", "/tmp/x", "--frobnicate", NULL};
    expect_usage_error(a4, "unknown option '--frobnicate'");
    char *const a5[] = {CABLESIM, "run", "sim/scenarios/deploy.ini", "--out", NULL};
    expect_usage_error(a5, "needs a value");
    char *const a6[] = {CABLESIM, "walk", NULL};
    expect_usage_error(a6, "unknown command 'walk'");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sigint),
        cmocka_unit_test(test_sigterm),
        cmocka_unit_test(test_sigint_during_initial_state),
        cmocka_unit_test(test_bad_command_lines),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
