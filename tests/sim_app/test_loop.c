/* The control loop, in process, on the shipped station-keeping scenario with
 * the real system and the real firmware core: every tick sends seq = tick with
 * the logged measurements quantized to the nearest LSB, logs one complete row,
 * and a link that answers with another seq stops the run with an error. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cablesim/link_inproc.h"
#include "loop.h"
#include "scenario_ctrl.h"

#define MAX_TICKS 64

/* Wraps the in-process link and records what the loop sent. */
typedef struct {
    cs_link_t link;
    cs_link_t *inner;
    int n;
    cm_sensor_t sent[MAX_TICKS];
    int corrupt_at; /* answer this tick with a wrong seq; -1 never */
} recorder_t;

static int rec_exchange(void *ctx, const cm_sensor_t *s, const cm_operator_t *op, cm_command_t *cmd,
                        char *err, size_t err_len)
{
    recorder_t *r = ctx;
    if (r->n < MAX_TICKS)
        r->sent[r->n] = *s;
    int rc = r->inner->exchange(r->inner->ctx, s, op, cmd, err, err_len);
    if (r->n == r->corrupt_at)
        cmd->seq = s->seq + 1;
    r->n++;
    return rc;
}

static cs_scenario_t sc;
static cm_params_t params;
static char dir[64];
/* When > 0: the step and rod count instead of the scenario's. */
static double dt_override_s;
static int n_override;
static int rk4_override;
/* When > 0: [run] diverged_constraint_m instead of the scenario's. */
static double diverged_override_m;

static int run(recorder_t *r, double duration_s, int corrupt_at)
{
    char err[512];
    if (cs_scenario_load_all("sim/scenarios/stationkeep.ini", &sc, &params, err, sizeof err) != 0)
        fail_msg("%s", err);
    sc.model.cable.n = n_override > 0 ? n_override : 5;
    if (dt_override_s > 0)
        sc.model.dt_s = dt_override_s;
    if (rk4_override)
        sc.model.integrator = CS_INTEGRATOR_RK4;
    if (diverged_override_m > 0)
        sc.diverged_constraint_m = diverged_override_m;
    sc.duration_s = duration_s;
    memset(r, 0, sizeof *r);
    r->inner = cs_link_inproc_open(&params, err, sizeof err);
    assert_non_null(r->inner);
    r->link.ctx = r;
    r->link.exchange = rec_exchange;
    r->corrupt_at = corrupt_at;
    strcpy(dir, "/tmp/test_loop_XXXXXX");
    assert_non_null(mkdtemp(dir));
    static volatile sig_atomic_t stop;
    stop = 0;
    const cs_loop_args_t a = {"stationkeep.ini", &sc, &r->link, dir, 1, &stop, 0, NULL, NULL};
    int rc = cs_run_loop(&a);
    r->inner->close(r->inner->ctx);
    return rc;
}

static void cleanup(void)
{
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    assert_int_equal(system(cmd), 0);
}

static void test_ticks_and_quantization(void **state)
{
    (void)state;
    recorder_t r;
    assert_int_equal(run(&r, 2.0, -1), 0);
    assert_int_equal(r.n, 21); /* ticks 0..20 for 2 s */
    char path[128];
    snprintf(path, sizeof path, "%s/timeseries.csv", dir);
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    char line[1024];
    assert_non_null(fgets(line, sizeof line, f)); /* header */
    int k = 0;
    while (fgets(line, sizeof line, f)) {
        double t, scope, scope_cmd, tension, tension_cmd, rate, rate_cmd, ship_x, ship_v, ux, uy, uz;
        assert_int_equal(sscanf(line, "%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf", &t, &scope,
                                &scope_cmd, &tension, &tension_cmd, &rate, &rate_cmd, &ship_x, &ship_v, &ux,
                                &uy, &uz),
                         12);
        assert_true(k < r.n);
        const cm_sensor_t *s = &r.sent[k];
        assert_int_equal(s->seq, (uint32_t)k);
        assert_true(fabs(t - 0.1 * k) < 1e-9);
        /* the logged values (9 significant digits) quantize to what was sent */
        assert_true(fabs(s->scope_mm - scope * 1e3) <= 0.5 + 1e-3);
        assert_true(fabs(s->tension_cn - tension * 1e2) <= 0.5 + 1e-3);
        assert_true(fabs(s->ship_speed_mmps - ship_v * 1e3) <= 0.5 + 1e-3);
        assert_true(fabs(s->vehicle_depth_cm + uz * 1e2) <= 0.5 + 1e-3);
        assert_int_equal(s->tension_valid, 1);
        /* the goals in force are the scenario's 1600 ft and 70 lb */
        assert_true(fabs(scope_cmd - 487.68) < 1e-9 && fabs(tension_cmd - 311.38) < 1e-9);
        k++;
    }
    fclose(f);
    assert_int_equal(k, 21);
    cleanup();
}

static void test_wrong_seq_stops(void **state)
{
    (void)state;
    recorder_t r;
    assert_int_equal(run(&r, 2.0, 7), 1);
    assert_int_equal(r.n, 8);
    char path[128], text[4096];
    snprintf(path, sizeof path, "%s/summary.txt", dir);
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    size_t n = fread(text, 1, sizeof text - 1, f);
    text[n] = '\0';
    fclose(f);
    if (!strstr(text, "STOPPED BY AN ERROR") || !strstr(text, "seq 7"))
        fail_msg("%s", text);
    /* the rows before the bad reply are all there */
    snprintf(path, sizeof path, "%s/timeseries.csv", dir);
    f = fopen(path, "r");
    int lines = 0, c;
    while ((c = fgetc(f)) != EOF)
        lines += c == '\n';
    fclose(f);
    assert_int_equal(lines, 1 + 7);
    cleanup();
}

static void read_summary(char *text, size_t len)
{
    char path[128];
    snprintf(path, sizeof path, "%s/summary.txt", dir);
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    size_t n = fread(text, 1, len - 1, f);
    text[n] = '\0';
    fclose(f);
}

/* A step far past RK4's stiffness limit (0.1 s with 50 rods) blows the state
 * up until the lambda solve fails: the run stops, and its summary counts
 * that failure and says the state diverged. */
/* The stationkeeping start at n = 50 under explicit RK4 at 0.1 s, far past
 * its stiffness limit: the state blows up within seconds. diverged_m > 0
 * replaces the scenario's divergence limit. The run must stop with an error;
 * its summary goes to text. */
static void run_rk4_blowup(double diverged_m, char *text, size_t text_len)
{
    recorder_t r;
    dt_override_s = 0.1;
    n_override = 50;
    rk4_override = 1;
    diverged_override_m = diverged_m;
    int rc = run(&r, 6.0, -1);
    dt_override_s = 0;
    n_override = 0;
    rk4_override = 0;
    diverged_override_m = 0;
    assert_int_equal(rc, 1);
    read_summary(text, text_len);
}

/* Past the divergence check, the blow-up reaches the lambda solve, whose
 * failure is counted. */
static void test_failed_lambda_solve_is_counted(void **state)
{
    (void)state;
    char text[4096];
    run_rk4_blowup(1e6, text, sizeof text);
    if (!strstr(text, "STOPPED BY AN ERROR") || !strstr(text, "lambda solve") ||
        !strstr(text, ", 1 failures.") || !strstr(text, "DIVERGED"))
        fail_msg("%s", text);
    cleanup();
}

/* With the scenario's divergence limit (1 m) the run stops at the first tick
 * whose tip is that far off, before any solve fails, and says the
 * integration diverged. */
static void test_divergence_stops_the_run(void **state)
{
    (void)state;
    char text[4096];
    run_rk4_blowup(0, text, sizeof text);
    if (!strstr(text, "STOPPED BY AN ERROR") || !strstr(text, "the integration diverged at t = ") ||
        !strstr(text, ", 0 failures."))
        fail_msg("%s", text);
    cleanup();
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_ticks_and_quantization),
        cmocka_unit_test(test_wrong_seq_stops),
        cmocka_unit_test(test_failed_lambda_solve_is_counted),
        cmocka_unit_test(test_divergence_stops_the_run),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
