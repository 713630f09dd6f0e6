/* cablemgr-node: the firmware core (the same code as on the winch MCU) as a
 * host process answering a simulator, or a test harness, in lockstep. */
#include <errno.h>
#include <getopt.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cablemgr/cm_digest.h"
#include "cmhost/cm_config.h"
#include "node_transport.h"

/* Above the simulator's resend intervals (LCM 250 ms, CAN 500 ms) with a
 * margin of at least one more interval: one lost frame and its resend never
 * put the node into its watchdog. */
#define DEFAULT_STALE_MS 1000

static const struct {
    const char *name;
    node_transport_run_fn run;
} transports[] = {
    {"lcm", node_lcm_run},
    {"can", node_can_run},
};

static volatile sig_atomic_t stop_requested;

static void on_signal(int sig)
{
    (void)sig;
    stop_requested = 1;
}

static void usage(FILE *f)
{
    fprintf(f,
            "usage: cablemgr-node [--scenario FILE] [--transport lcm|can] [--lcm-url URL] [--can-if IF]\n"
            "                     [--free-run] [--stale-ms MS] | --version\n"
            "\n"
            "Runs the cable management controller and answers sensor samples with commands in\n"
            "lockstep (a repeated sample gets the same reply). Stops on SIGINT/SIGTERM.\n"
            "\n"
            "  --scenario FILE   take the controller parameters from the [controller] and\n"
            "                    [goal_table] sections of this scenario file (default: the paper's)\n"
            "  --transport NAME  lcm (default) or can (SocketCAN, firmware/can/cablemgr.dbc)\n"
            "  --lcm-url URL     LCM provider URL (default: $LCM_DEFAULT_URL, else %s)\n"
            "  --can-if IF       SocketCAN interface for --transport can, e.g. vcan0\n"
            "  --free-run        (--transport can) step every control period on this process's own\n"
            "                    timer with the latest valid sample, as the winch MCU does; for\n"
            "                    cablesim --realtime\n"
            "  --stale-ms MS     after MS ms without a sensor sample (1..600000, default %d: keep it\n"
            "                    at least twice cablesim's resend interval, 250 ms LCM, 500 ms CAN), step\n"
            "                    the controller every control period with tension_fresh=0 so\n"
            "                    that it holds the winch (after [controller] stale_periods, default 5,\n"
            "                    such periods), publish those commands flagged as watchdog, and log it\n"
            "  --help            this text\n",
            "udpm://239.255.76.67:7667?ttl=0", DEFAULT_STALE_MS);
}

static int parse_ms(const char *s, long *out)
{
    char *end;
    errno = 0;
    long v = strtol(s, &end, 10);
    if (errno || end == s || *end || v < 1 || v > 600000)
        return -1;
    *out = v;
    return 0;
}

#ifndef CS_COMMIT
#define CS_COMMIT "unknown"
#endif

int main(int argc, char **argv)
{
    static const struct option longopts[] = {
        {"scenario", required_argument, NULL, 's'},
        {"transport", required_argument, NULL, 't'},
        {"lcm-url", required_argument, NULL, 'u'},
        {"stale-ms", required_argument, NULL, 'w'},
        {"can-if", required_argument, NULL, 'c'},
        {"free-run", no_argument, NULL, 'f'},
        {"help", no_argument, NULL, 'h'},
        {"version", no_argument, NULL, 'V'},
        {NULL, 0, NULL, 0},
    };
    const char *scenario = NULL, *transport = "lcm";
    node_opts_t opts = {0};
    long stale_ms = DEFAULT_STALE_MS;
    int c;
    opterr = 0;
    while ((c = getopt_long(argc, argv, "", longopts, NULL)) != -1) {
        switch (c) {
        case 's':
            scenario = optarg;
            break;
        case 't':
            transport = optarg;
            break;
        case 'u':
            if (!*optarg) {
                fprintf(stderr, "cablemgr-node: --lcm-url needs a URL\n");
                return 2;
            }
            opts.lcm_url = optarg;
            break;
        case 'c':
            if (!*optarg) {
                fprintf(stderr, "cablemgr-node: --can-if needs an interface name\n");
                return 2;
            }
            opts.can_if = optarg;
            break;
        case 'f':
            opts.free_run = 1;
            break;
        case 'w':
            if (parse_ms(optarg, &stale_ms) < 0) {
                fprintf(stderr, "cablemgr-node: --stale-ms '%s': need an integer 1..600000\n", optarg);
                return 2;
            }
            break;
        case 'h':
            usage(stdout);
            return 0;
        case 'V': { /* the build's commit and the default parameters' digest */
            cm_params_t dp;
            cm_params_default(&dp);
            printf("cablemgr-node %s; controller parameters (defaults) digest 0x%08x\n", CS_COMMIT,
                   (unsigned)cm_params_digest(&dp));
            return 0;
        }
        default:
            fprintf(stderr, "cablemgr-node: unknown or incomplete option '%s' (see --help)\n",
                    argv[optind - 1]);
            return 2;
        }
    }
    if (optind < argc) {
        fprintf(stderr, "cablemgr-node: unexpected argument '%s' (see --help)\n", argv[optind]);
        return 2;
    }
    node_transport_run_fn run = NULL;
    for (size_t i = 0; i < sizeof transports / sizeof transports[0]; i++)
        if (strcmp(transport, transports[i].name) == 0)
            run = transports[i].run;
    if (!run) {
        fprintf(stderr, "cablemgr-node: unknown transport '%s' (have:", transport);
        for (size_t i = 0; i < sizeof transports / sizeof transports[0]; i++)
            fprintf(stderr, " %s", transports[i].name);
        fprintf(stderr, ")\n");
        return 2;
    }
    if (opts.lcm_url && strcmp(transport, "lcm") != 0) {
        fprintf(stderr, "cablemgr-node: --lcm-url only applies to --transport lcm\n");
        return 2;
    }
    if (opts.can_if && strcmp(transport, "can") != 0) {
        fprintf(stderr, "cablemgr-node: --can-if only applies to --transport can\n");
        return 2;
    }
    if (opts.free_run && strcmp(transport, "can") != 0) {
        fprintf(stderr, "cablemgr-node: --free-run only applies to --transport can\n");
        return 2;
    }
    if (!opts.can_if && strcmp(transport, "can") == 0) {
        fprintf(stderr, "cablemgr-node: --transport can needs --can-if IF (e.g. vcan0)\n");
        return 2;
    }

    cm_params_t params;
    cm_params_default(&params);
    char err[256];
    if (scenario && cm_config_load(scenario, &params, err, sizeof err) != 0) {
        /* err starts with "FILE:LINE:"; the node does not run on the defaults */
        fprintf(stderr, "cablemgr-node: %s\n", err);
        return 2;
    }
    static node_core_t core; /* large (the goal table); not on the stack */
    if (node_core_init(&core, &params, stale_ms, stderr, err, sizeof err) < 0) {
        fprintf(stderr, "cablemgr-node: %s%s%s\n", scenario ? scenario : "", scenario ? ": " : "", err);
        return 2;
    }
    if (scenario)
        core.params_source = scenario;

    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal; /* no SA_RESTART: a blocking wait returns at once */
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);

    int rc = run(&core, &opts, &stop_requested);
    if (rc == 0 || core.n.runs)
        node_core_report(&core, stderr);
    return rc < 0 ? 1 : 0;
}
