/* cablesim: command line, scenario, transport; the loop lives in loop.c. */
#include <signal.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cablemgr/cablemgr.h"
#include "cablemgr/cm_digest.h"
#include "envelope.h"
#include "goal_check.h"
#include "loop.h"
#include "scenario_ctrl.h"
#include "summary.h"
#include "step_rule.h"
#include "template.h"
#include "cli.h"
#include "feasible.h"
#include "transport.h"

static volatile sig_atomic_t stop_signal;

static void on_signal(int sig)
{
    stop_signal = sig;
}

static void usage(FILE *f)
{
    fprintf(f, "usage: cablesim run SCENARIO --out DIR [--force] [--expect VERDICT] [--strict]\n"
               "                    [--transport NAME] [--n N] [--dt S] [--integrator NAME] [--duration S]\n"
               "                    [--quiet] [--realtime]\n"
               "       cablesim envelope SCENARIO --out DIR [options]   (cablesim envelope --help)\n"
               "       cablesim feasible SCENARIO   what would make each goal feasible (--help)\n"
               "       cablesim template            the template scenario, every key with its unit,\n"
               "                                    range and default, to stdout\n"
               "       cablesim --help | --version\n"
               "\n"
               "Simulates ship, winch, cable and vehicle with the cable management controller in the loop.\n"
               "Writes DIR/timeseries.csv, DIR/shapes.csv, DIR/summary.txt and DIR/summary.json.\n"
               "\n"
               "  SCENARIO         INI scenario file (see sim/scenarios/)\n"
               "  --out DIR        output folder: created if missing, must be empty otherwise\n"
               "  --force          replace an earlier run's folder: its files are removed first\n"
               "  --expect V       exit 3 unless the run completes with the verdict V (settled,\n"
               "                   not_settled, too_short, never_auto, command_rejected, fault)\n"
               "  --strict         goals the controller will reject, or that the vehicle cannot hold in\n"
               "                   a steady tow, are errors (nothing is run), not warnings\n"
               "  --transport T    how the controller is reached:\n");
    for (int i = 0; i < CS_N_TRANSPORTS; i++) {
        fprintf(f, "                     %-8s %s\n", CS_TRANSPORTS[i].name, CS_TRANSPORTS[i].help);
        for (int j = 0; CS_TRANSPORTS[i].flags[j]; j++)
            fprintf(f, "                       %s %s\n", CS_TRANSPORTS[i].flags[j],
                    CS_TRANSPORTS[i].flag_help[j]);
    }
    fprintf(f,
            "  --n N            number of cable rods, 1..1000 (overrides [run] n)\n"
            "  --dt S           integration step in s, %g..%g, dividing the %g s control period\n"
            "                   (overrides [run] dt_s)\n"
            "  --integrator I   extrapolated (default: stiff-stable at any n up to dt = %g s, second\n"
            "                   order), semi-implicit (its first-order step, 3x cheaper) or rk4 (the\n"
            "                   explicit reference; needs dt <= 0.02 s and dt <= 0.7 L/c, L the rods'\n"
            "                   length and c the cable's wave speed: checked, the bound named)\n"
            "                   (overrides [run] integrator)\n"
            "  --duration S     simulated time in s, > 0 (overrides [run] duration_s)\n"
            "  --quiet          no progress line and no summary on stdout\n"
            "  --realtime       (--transport can, pil) pace the run to the wall clock at the control\n"
            "                   period, as a real winch controller on its own timer needs: use the\n"
            "                   latest valid command at each tick; count late, missing and\n"
            "                   rejected commands and overruns (on stderr at the end)\n"
            "\n"
            "Exit status: 0 done, 1 error, 2 bad command line, 3 not the --expect verdict,\n"
            "4 summary not written (its text on stderr), 130/143 stopped by SIGINT/SIGTERM.\n",
            CS_DT_MIN_S, CS_DT_MAX_S, CS_TICK_S, CS_DT_MAX_S);
}

#define PROG "cablesim"

/* `cablesim run`'s command line, read into one place. */
typedef struct {
    const char *scenario, *out;
    const char *transport, *n, *dt, *integrator, *duration, *expect; /* NULL: not given */
    int quiet, force, strict;
    cs_transport_args_t targs; /* the transport's own flags, checked once the transport is known */
} run_args_t;

/* The run's own options, one row each: a string value or a flag (offsets
 * into run_args_t; NONE for the other). Adding one is a row here, a field
 * above and a line in usage(). --out and --help are cs_cli's. */
#define NONE ((size_t)-1)
static const struct {
    const char *name;
    size_t value, flag;
} RUN_OPTS[] = {
    {"force", NONE, offsetof(run_args_t, force)},
    {"strict", NONE, offsetof(run_args_t, strict)},
    {"quiet", NONE, offsetof(run_args_t, quiet)},
    {"expect", offsetof(run_args_t, expect), NONE},
    {"transport", offsetof(run_args_t, transport), NONE},
    {"n", offsetof(run_args_t, n), NONE},
    {"dt", offsetof(run_args_t, dt), NONE},
    {"integrator", offsetof(run_args_t, integrator), NONE},
    {"duration", offsetof(run_args_t, duration), NONE},
};
#define N_OWN (sizeof RUN_OPTS / sizeof RUN_OPTS[0])
/* codes above every character getopt returns: the rows above, --realtime
 * (a transport flag without a value), then the transports' value flags */
enum { OPT_OWN = 256, OPT_REALTIME = OPT_OWN + (int)N_OWN, OPT_TRANSPORT_FLAG };
#define MAX_TRANSPORT_FLAGS 32
#define MAX_RUN_OPTS (N_OWN + 3 + MAX_TRANSPORT_FLAGS + 1)

static void run_options(struct option *o, const char **flag_of)
{
    int k = 0, f = 0;
    o[k++] = (struct option){"out", required_argument, NULL, 'o'};
    o[k++] = (struct option){"help", no_argument, NULL, 'h'};
    o[k++] = (struct option){"realtime", no_argument, NULL, OPT_REALTIME};
    for (size_t i = 0; i < N_OWN; i++)
        o[k++] =
            (struct option){RUN_OPTS[i].name, RUN_OPTS[i].value != NONE ? required_argument : no_argument,
                            NULL, OPT_OWN + (int)i};
    for (int t = 0; t < CS_N_TRANSPORTS; t++)
        for (int j = 0; CS_TRANSPORTS[t].flags[j] && f < MAX_TRANSPORT_FLAGS; j++) {
            const char *flag = CS_TRANSPORTS[t].flags[j];
            int seen = 0; /* a flag two transports share is one option */
            for (int i = 0; i < f; i++)
                seen |= !strcmp(flag_of[i], flag);
            if (seen)
                continue;
            flag_of[f] = flag;
            o[k++] = (struct option){flag + 2, required_argument, NULL, OPT_TRANSPORT_FLAG + f};
            f++;
        }
    o[k] = (struct option){NULL, 0, NULL, 0};
}

/* argv into ra; 0, or the exit status (after --help or a bad command line). */
static int parse_run(int argc, char **argv, run_args_t *ra)
{
    memset(ra, 0, sizeof *ra);
    ra->transport = "inproc";
    struct option longopts[MAX_RUN_OPTS];
    const char *flag_of[MAX_TRANSPORT_FLAGS];
    run_options(longopts, flag_of);
    cs_cli_t cli = {.prog = PROG, .longopts = longopts, .usage = usage};
    cs_cli_begin(&cli, 2);
    int c;
    while ((c = cs_cli_next(&cli, argc, argv)) != CS_CLI_END) {
        if (c == CS_CLI_EXIT)
            return cli.status ? cli.status : -1;
        if (c >= OPT_OWN && c < OPT_REALTIME) {
            unsigned char *base = (unsigned char *)ra;
            const size_t i = (size_t)(c - OPT_OWN);
            if (RUN_OPTS[i].value != NONE)
                memcpy(base + RUN_OPTS[i].value, &optarg, sizeof optarg);
            else
                memcpy(base + RUN_OPTS[i].flag, &(int){1}, sizeof(int));
            continue;
        }
        /* --realtime or a transport's value flag */
        cs_transport_args_t *t = &ra->targs;
        if (t->n_opts >= CS_TRANSPORT_MAX_OPTS)
            return cs_cli_bad(PROG, "too many transport options at '%s'", argv[optind - 1]);
        t->opt_name[t->n_opts] = c == OPT_REALTIME ? "--realtime" : flag_of[c - OPT_TRANSPORT_FLAG];
        t->opt_value[t->n_opts++] = c == OPT_REALTIME ? "1" : optarg;
    }
    ra->scenario = cli.operand;
    ra->out = cli.out;
    if (ra->expect && cs_verdict_parse(ra->expect) < 0)
        return cs_cli_bad(
            PROG,
            "--expect '%s' is not a verdict (settled, not_settled, too_short, never_auto, command_rejected, "
            "fault)",
            ra->expect);
    return 0;
}

/* The transport named, with only its own flags given; NULL after the message (exit 2). */
static const cs_transport_t *chosen_transport(const run_args_t *ra)
{
    const cs_transport_t *tr = cs_transport_find(ra->transport);
    if (!tr) {
        char names[128];
        cs_transport_names(names, sizeof names);
        cs_cli_bad(PROG, "unknown transport '%s' (one of %s)", ra->transport, names);
        return NULL;
    }
    for (int i = 0; i < ra->targs.n_opts; i++) {
        const char *name = ra->targs.opt_name[i];
        int ok = !strcmp(name, "--realtime") && (!strcmp(tr->name, "can") || !strcmp(tr->name, "pil"));
        for (int j = 0; tr->flags[j]; j++)
            ok |= !strcmp(tr->flags[j], name);
        if (!ok) {
            cs_cli_bad(PROG, "option '%s' does not apply to --transport %s", name, tr->name);
            return NULL;
        }
    }
    return tr;
}

/* --n, --dt, --integrator, --duration over the scenario's; 0 or 2. */
static int apply_overrides(const run_args_t *ra, cs_scenario_t *sc)
{
    double v;
    char why[200];
    if (ra->n) {
        /* range first: converting an out-of-range double to int is undefined */
        if (cs_cli_number(ra->n, &v) || !(v >= 1 && v <= 1000) || v != (int)v)
            return cs_cli_bad(PROG, "--n '%s' is not an integer in 1..1000", ra->n);
        sc->model.cable.n = (int)v;
    }
    if (ra->dt) {
        if (cs_cli_number(ra->dt, &v))
            return cs_cli_bad(PROG, "--dt '%s' is not a time in s", ra->dt);
        if (cs_system_dt_check(v, &sc->model.dt_s, why, sizeof why) != 0)
            return cs_cli_bad(PROG, "--dt: %s", why);
    }
    if (ra->integrator) {
        int ig = cs_integrator_from_name(ra->integrator);
        if (ig < 0)
            return cs_cli_bad(PROG, "--integrator '%s' is not one of extrapolated, semi-implicit, rk4",
                              ra->integrator);
        sc->model.integrator = ig;
    }
    if (ra->duration) {
        if (cs_cli_number(ra->duration, &v) || !(v > 0 && v <= 1e6))
            return cs_cli_bad(PROG, "--duration '%s' is not a time in s in (0, 1e6]", ra->duration);
        if (cs_duration_check(v, why, sizeof why) != 0)
            return cs_cli_bad(PROG, "--duration: %s", why);
        sc->duration_s = v;
    }
    return 0;
}

/* The load-time checks of the goals and turns: 0 go on, 1 stop (--strict). */
static int check_goals(const run_args_t *ra, const cs_scenario_t *sc, const cm_params_t *params)
{
    char err[512];
    /* goals the controller will reject: warnings, errors under --strict */
    if (cs_scenario_check_goals(ra->scenario, sc, params, ra->strict, stderr, err, sizeof err) < 0) {
        fprintf(stderr, "cablesim: %s\n", err);
        return 1;
    }
    /* every goal the run will command in AUTO, against the steady tow */
    if (cs_goals_check(ra->scenario, sc, params, stderr,
                       ra->strict ? "cablesim: error: infeasible goal: "
                                  : "cablesim: warning: infeasible goal: ") > 0 &&
        ra->strict) {
        fprintf(stderr, "cablesim: nothing run (--strict)\n");
        return 1;
    }
    /* a turn tighter than the vehicle's distance: a warning (the run shows what it does) */
    cs_turns_check(ra->scenario, sc, params, stderr, "cablesim: warning: ");
    return 0;
}

#ifndef CS_COMMIT
#define CS_COMMIT "unknown"
#endif

/* The build's commit and the digest of the controller parameters it runs
 * by default (a scenario's own: its summary and the link's handshake). */
static int version(void)
{
    cm_params_t p;
    cm_params_default(&p);
    printf("cablesim %s; controller parameters (defaults) digest 0x%08x\n", CS_COMMIT,
           (unsigned)cm_params_digest(&p));
    return fflush(stdout) == 0 ? 0 : 1;
}

int main(int argc, char **argv)
{
    if (argc >= 2 && (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h"))) {
        usage(stdout);
        return 0;
    }
    if (argc == 2 && !strcmp(argv[1], "--version"))
        return version();
    if (argc < 2)
        return cs_cli_bad(PROG, "no command given (expected 'run', 'envelope', 'feasible' or 'template')");
    if (!strcmp(argv[1], "envelope"))
        return cs_envelope_main(argc - 1, argv + 1);
    if (!strcmp(argv[1], "feasible"))
        return cs_feasible_main(argc - 1, argv + 1);
    if (!strcmp(argv[1], "template")) {
        if (argc > 2)
            return cs_cli_bad(PROG,
                              "template takes no arguments (it writes the template scenario to stdout)");
        const char *sec, *key;
        if (cs_template_undocumented(&sec, &key))
            fprintf(stderr, "cablesim: warning: [%s] %s has no unit and meaning in sim/app/template.c\n", sec,
                    key);
        cs_template_write(stdout);
        return fflush(stdout) == 0 && !ferror(stdout) ? 0 : 1;
    }
    if (strcmp(argv[1], "run"))
        return cs_cli_bad(PROG, "unknown command '%s' (expected 'run', 'envelope', 'feasible' or 'template')",
                          argv[1]);

    static run_args_t ra;
    int rc = parse_run(argc, argv, &ra);
    if (rc)
        return rc < 0 ? 0 : rc;
    const cs_transport_t *tr = chosen_transport(&ra);
    if (!tr)
        return 2;
    static cs_scenario_t sc;
    cm_params_t params;
    char err[512];
    if (cs_scenario_load_all(ra.scenario, &sc, &params, err, sizeof err) != 0) {
        fprintf(stderr, "cablesim: %s\n", err);
        return 1;
    }
    if ((rc = apply_overrides(&ra, &sc)) != 0)
        return rc;
    /* the integrator's step rule, on the step and rods in force */
    if (cs_step_rule_check(&sc, &params, err, sizeof err) != 0) {
        if (ra.n || ra.dt || ra.integrator)
            return cs_cli_bad(PROG, "%s", err);
        fprintf(stderr, "cablesim: %s: [run] %s\n", ra.scenario, err);
        return 1;
    }
    if (check_goals(&ra, &sc, &params))
        return 1;

    cs_transport_args_t *targs = &ra.targs;
    targs->params = &params;
    targs->params_source = ra.scenario;
    targs->stop = &stop_signal;
    targs->out_dir = ra.out;
    cs_link_t *link = tr->open(targs, err, sizeof err);
    if (!link) {
        fprintf(stderr, "cablesim: transport %s: %s\n", tr->name, err);
        return 1;
    }

    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    /* a file-size limit is an I/O error (EFBIG) that the run reports, not a kill */
    signal(SIGXFSZ, SIG_IGN);

    const cs_loop_args_t args = {ra.scenario,  &sc,      link,      ra.out, ra.quiet,
                                 &stop_signal, ra.force, ra.expect, &params};
    rc = cs_run_loop(&args);
    link->close(link->ctx);
    /* stopped by the user: where the partial run is (stderr: after the
     * summary on stdout, the last thing a terminal shows) */
    if (rc == 128 + SIGINT || rc == 128 + SIGTERM)
        fprintf(stderr,
                "cablesim: stopped by %s: the partial results are in %s/ (timeseries.csv and shapes.csv "
                "up to the last tick, summary.txt and summary.json say where it stopped)\n",
                rc == 128 + SIGINT ? "SIGINT" : "SIGTERM", ra.out);
    return rc;
}
