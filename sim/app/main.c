/* cablesim: command line, scenario, transport; the loop lives in loop.c. */
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cablemgr/cablemgr.h"
#include "envelope.h"
#include "goal_check.h"
#include "loop.h"
#include "scenario_ctrl.h"
#include "summary.h"
#include "cli.h"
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
               "       cablesim --help\n"
               "\n"
               "Simulates ship, winch, cable and vehicle with the cable management controller in the loop.\n"
               "Writes DIR/timeseries.csv, DIR/shapes.csv, DIR/summary.txt and DIR/summary.json.\n"
               "\n"
               "  SCENARIO         INI scenario file (see sim/scenarios/)\n"
               "  --out DIR        output folder: created if missing, must be empty otherwise\n"
               "  --force          replace an earlier run's folder: its files are removed first\n"
               "  --expect V       exit 3 unless the run completes with the verdict V (settled,\n"
               "                   not_settled, never_auto, command_rejected, fault)\n"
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
            "                   explicit reference; needs dt <= 0.02 s) (overrides [run] integrator)\n"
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

/* The long options of `cablesim run`: its own, then every transport's value
 * flags (checked against the chosen transport once all are read). */
enum {
    OPT_FORCE = 256, /* above every character getopt returns */
    OPT_STRICT,
    OPT_EXPECT,
    OPT_QUIET,
    OPT_REALTIME,
    OPT_TRANSPORT,
    OPT_N,
    OPT_DT,
    OPT_INTEGRATOR,
    OPT_DURATION,
    OPT_TRANSPORT_FLAG
};
#define N_RUN_OPTS 12
#define MAX_TRANSPORT_FLAGS 32

static void run_options(struct option *o, const char **flag_of)
{
    static const struct option own[N_RUN_OPTS] = {
        {"out", required_argument, NULL, 'o'},
        {"force", no_argument, NULL, OPT_FORCE},
        {"strict", no_argument, NULL, OPT_STRICT},
        {"expect", required_argument, NULL, OPT_EXPECT},
        {"quiet", no_argument, NULL, OPT_QUIET},
        {"realtime", no_argument, NULL, OPT_REALTIME},
        {"transport", required_argument, NULL, OPT_TRANSPORT},
        {"n", required_argument, NULL, OPT_N},
        {"dt", required_argument, NULL, OPT_DT},
        {"integrator", required_argument, NULL, OPT_INTEGRATOR},
        {"duration", required_argument, NULL, OPT_DURATION},
        {"help", no_argument, NULL, 'h'},
    };
    memcpy(o, own, sizeof own);
    int k = N_RUN_OPTS, f = 0;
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

int main(int argc, char **argv)
{
    if (argc >= 2 && (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h"))) {
        usage(stdout);
        return 0;
    }
    if (argc < 2)
        return cs_cli_bad(PROG, "no command given (expected 'run' or 'envelope')");
    if (!strcmp(argv[1], "envelope"))
        return cs_envelope_main(argc - 1, argv + 1);
    if (strcmp(argv[1], "run"))
        return cs_cli_bad(PROG, "unknown command '%s' (expected 'run' or 'envelope')", argv[1]);

    const char *transport_name = "inproc";
    const char *n_arg = NULL, *duration_arg = NULL, *dt_arg = NULL, *integrator_arg = NULL;
    int quiet = 0;
    /* output and verdict flags */
    int force = 0, strict = 0;
    const char *expect = NULL;
    cs_transport_args_t targs;
    memset(&targs, 0, sizeof targs);
    struct option longopts[N_RUN_OPTS + MAX_TRANSPORT_FLAGS + 1];
    const char *flag_of[MAX_TRANSPORT_FLAGS];
    run_options(longopts, flag_of);
    cs_cli_t cli = {.prog = PROG, .longopts = longopts, .usage = usage};
    cs_cli_begin(&cli, 2);
    int c;
    while ((c = cs_cli_next(&cli, argc, argv)) != CS_CLI_END) {
        switch (c) {
        case CS_CLI_EXIT:
            return cli.status;
        case OPT_QUIET:
            quiet = 1;
            break;
        case OPT_FORCE:
            force = 1;
            break;
        case OPT_STRICT:
            strict = 1;
            break;
        case OPT_EXPECT:
            expect = optarg;
            if (cs_verdict_parse(expect) < 0)
                return cs_cli_bad(PROG,
                                  "--expect '%s' is not a verdict (settled, not_settled, never_auto, "
                                  "command_rejected, fault)",
                                  expect);
            break;
        case OPT_TRANSPORT:
            transport_name = optarg;
            break;
        case OPT_N:
            n_arg = optarg;
            break;
        case OPT_DT:
            dt_arg = optarg;
            break;
        case OPT_INTEGRATOR:
            integrator_arg = optarg;
            break;
        case OPT_DURATION:
            duration_arg = optarg;
            break;
        case OPT_REALTIME: /* a transport option without a value (only the CAN and PIL links pace) */
        default:           /* a transport's value flag */
            if (targs.n_opts >= CS_TRANSPORT_MAX_OPTS)
                return cs_cli_bad(PROG, "too many transport options at '%s'", argv[optind - 1]);
            targs.opt_name[targs.n_opts] = c == OPT_REALTIME ? "--realtime" : flag_of[c - OPT_TRANSPORT_FLAG];
            targs.opt_value[targs.n_opts++] = c == OPT_REALTIME ? "1" : optarg;
            break;
        }
    }
    const char *scenario_path = cli.operand, *out_dir = cli.out;
    const cs_transport_t *tr = cs_transport_find(transport_name);
    if (!tr)
        return cs_cli_bad(PROG, "unknown transport '%s'", transport_name);
    for (int i = 0; i < targs.n_opts; i++) {
        int ok = !strcmp(targs.opt_name[i], "--realtime") &&
                 (!strcmp(tr->name, "can") || !strcmp(tr->name, "pil"));
        for (int j = 0; tr->flags[j]; j++)
            ok |= !strcmp(tr->flags[j], targs.opt_name[i]);
        if (!ok)
            return cs_cli_bad(PROG, "option '%s' does not apply to --transport %s", targs.opt_name[i],
                              tr->name);
    }

    static cs_scenario_t sc;
    cm_params_t params;
    char err[512];
    if (cs_scenario_load_all(scenario_path, &sc, &params, err, sizeof err) != 0) {
        fprintf(stderr, "cablesim: %s\n", err);
        return 1;
    }
    double v;
    if (n_arg) {
        /* range first: converting an out-of-range double to int is undefined */
        if (cs_cli_number(n_arg, &v) || !(v >= 1 && v <= 1000) || v != (int)v)
            return cs_cli_bad(PROG, "--n '%s' is not an integer in 1..1000", n_arg);
        sc.model.cable.n = (int)v;
    }
    if (dt_arg) {
        char dterr[200];
        if (cs_cli_number(dt_arg, &v))
            return cs_cli_bad(PROG, "--dt '%s' is not a time in s", dt_arg);
        if (cs_system_dt_check(v, &sc.model.dt_s, dterr, sizeof dterr) != 0)
            return cs_cli_bad(PROG, "--dt: %s", dterr);
    }
    if (integrator_arg) {
        int ig = cs_integrator_from_name(integrator_arg);
        if (ig < 0)
            return cs_cli_bad(PROG, "--integrator '%s' is not one of extrapolated, semi-implicit, rk4",
                              integrator_arg);
        sc.model.integrator = ig;
    }
    if (duration_arg) {
        if (cs_cli_number(duration_arg, &v) || !(v > 0 && v <= 1e6))
            return cs_cli_bad(PROG, "--duration '%s' is not a time in s in (0, 1e6]", duration_arg);
        sc.duration_s = v;
    }
    /* goals the controller will reject: warnings, errors under --strict */
    if (cs_scenario_check_goals(scenario_path, &sc, &params, strict, stderr, err, sizeof err) < 0) {
        fprintf(stderr, "cablesim: %s\n", err);
        return 1;
    }

    /* Every goal the run will command in AUTO, against the steady tow. */
    if (cs_goals_check(scenario_path, &sc, &params, stderr,
                       strict ? "cablesim: error: infeasible goal: "
                              : "cablesim: warning: infeasible goal: ") > 0 &&
        strict) {
        fprintf(stderr, "cablesim: nothing run (--strict)\n");
        return 1;
    }

    targs.params = &params;
    targs.params_source = scenario_path;
    targs.stop = &stop_signal;
    targs.out_dir = out_dir;
    cs_link_t *link = tr->open(&targs, err, sizeof err);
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

    const cs_loop_args_t args = {scenario_path, &sc, link, out_dir, quiet, &stop_signal, force, expect};
    int rc = cs_run_loop(&args);
    link->close(link->ctx);
    return rc;
}
