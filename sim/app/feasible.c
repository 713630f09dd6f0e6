/* What would work for an infeasible goal: one-variable searches on the
 * steady-tow solver, each bracketing the feasible set from the goal and
 * bisecting its edge. */
#include "feasible.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "goal_check.h"
#include "scenario_ctrl.h"
#include "cablemgr/cm_signals.h"
#include "cli.h"

#define FT_M 0.3048
#define LBF_N 4.448222
#define EDGE_REL 1e-3 /* the edges to 0.1 % */
#define EDGE_STEPS 10
#define SCOPE_SCAN 16

enum var { VAR_TENSION, VAR_SPEED, VAR_SCOPE };

typedef struct {
    const cs_system_model_t *m;
    cs_steady_req_t rq;
    double thrust_limit_n;
} probe_t;

/* The goal with one variable set to x: feasible, and within the usable thrust. */
static int probe(const probe_t *p, enum var v, double x)
{
    cs_steady_req_t q = p->rq;
    if (v == VAR_TENSION)
        q.tension_n = x;
    else if (v == VAR_SPEED)
        q.ship_speed_mps = x;
    else
        q.scope_m = x;
    cs_steady_result_t r;
    if (cs_steady_solve(p->m, &q, &r) != 0)
        return 0;
    return r.feasible && r.thrust_n <= p->thrust_limit_n;
}

/* The feasible end of [ok, bad] (ok feasible, bad not), to EDGE_REL. */
static double edge(const probe_t *p, enum var v, double ok, double bad)
{
    for (int i = 0; i < EDGE_STEPS && fabs(bad - ok) > EDGE_REL * fabs(ok); i++) {
        const double mid = 0.5 * (ok + bad);
        if (probe(p, v, mid))
            ok = mid;
        else
            bad = mid;
    }
    return ok;
}

/* From a feasible x, outward by factor f until infeasible or past the bound:
 * the edge on that side (the bound itself if feasible throughout). */
static double extend(const probe_t *p, enum var v, double x, double f, double bound)
{
    for (;;) {
        double next = x * f;
        const int past = f > 1.0 ? next >= bound : next <= bound;
        if (past)
            next = bound;
        if (!probe(p, v, next))
            return edge(p, v, x, next);
        if (past)
            return bound;
        x = next;
    }
}

/* The feasible tensions at the goal's speed, depth and scope: from the goal's
 * tension, geometric steps down and up in turn until one holds; then both
 * edges. */
static int tension_range(const probe_t *p, double t_max_n, double *lo, double *hi)
{
    const double T = p->rq.tension_n, f = 0.7, t_min_n = 1.0;
    double down = T, up = T;
    while (down > t_min_n || up < t_max_n) {
        if (down > t_min_n) {
            const double prev = down;
            down = fmax(down * f, t_min_n);
            if (probe(p, VAR_TENSION, down)) {
                *hi = edge(p, VAR_TENSION, down, prev);
                *lo = extend(p, VAR_TENSION, down, f, t_min_n);
                return 1;
            }
        }
        if (up < t_max_n) {
            const double prev = up;
            up = fmin(up / f, t_max_n);
            if (probe(p, VAR_TENSION, up)) {
                *lo = edge(p, VAR_TENSION, up, prev);
                *hi = extend(p, VAR_TENSION, up, 1.0 / f, t_max_n);
                return 1;
            }
        }
    }
    return 0;
}

/* The highest speed toward 0 from the goal's (same sign) that holds. */
static int speed_max(const probe_t *p, double *v_out)
{
    const double V = p->rq.ship_speed_mps;
    if (V == 0.0)
        return 0;
    double prev = V;
    for (int k = 1; k <= 12; k++) {
        const double v = V * pow(0.8, k);
        if (probe(p, VAR_SPEED, v)) {
            *v_out = edge(p, VAR_SPEED, v, prev);
            return 1;
        }
        prev = v;
    }
    return 0;
}

/* The scope nearest the goal's that holds, from just below the vehicle's
 * depth up to the payout counter's range: geometric steps down and up in
 * turn, then the edge. It may lie outside the controller's window (the
 * answer then says so). */
static int scope_nearest(const probe_t *p, double *s_out)
{
    const double lo = fmax(p->rq.depth_m + p->m->ship.tow_point_m[2], 0.0) + 1.0;
    const double hi = CM_SIG_MAX_SI(CM_SIG_SCOPE_MM), f = 1.12;
    /* both walks start at the goal's scope */
    double down = p->rq.scope_m;
    double up = down;
    while (down > lo || up < hi) {
        if (down > lo) {
            const double prev = down;
            down = fmax(down / f, lo);
            if (probe(p, VAR_SCOPE, down)) {
                *s_out = edge(p, VAR_SCOPE, down, prev);
                return 1;
            }
        }
        if (up < hi) {
            const double prev = up;
            up = fmin(up * f, hi);
            if (probe(p, VAR_SCOPE, up)) {
                *s_out = edge(p, VAR_SCOPE, up, prev);
                return 1;
            }
        }
    }
    return 0;
}

int cs_feasible_nearest(const cs_system_model_t *m, const cs_steady_req_t *goal,
                        const cs_feasible_limits_t *lim, cs_feasible_answer_t *a)
{
    memset(a, 0, sizeof *a);
    probe_t p = {m, *goal, lim->thrust_limit_n > 0.0 ? lim->thrust_limit_n : m->uuv.max_thrust_n};
    p.rq.rod_guess = NULL;
    p.rq.rod_dir = NULL;
    cs_steady_result_t r;
    if (cs_steady_solve(m, &p.rq, &r) != 0) {
        snprintf(a->reason, sizeof a->reason, "%s", r.reason);
        return -1;
    }
    snprintf(a->reason, sizeof a->reason, "%s", r.reason);
    a->feasible = r.feasible && r.thrust_n <= p.thrust_limit_n;
    if (a->feasible)
        return 0;
    /* the shape was found and the thrust computed (cs_steady_solve fills it
     * before its limit checks): what the goal takes */
    if (r.thrust_n > p.thrust_limit_n) {
        a->have_thrust = 1;
        a->thrust_needed_n = r.thrust_n;
    }
    a->have_tension = tension_range(&p, lim->tension_max_n, &a->tension_lo_n, &a->tension_hi_n);
    a->have_speed = speed_max(&p, &a->speed_max_mps);
    a->have_scope = scope_nearest(&p, &a->scope_m);
    a->scope_window_m[0] = lim->scope_min_m;
    a->scope_window_m[1] = lim->scope_max_m;
    return 0;
}

void cs_feasible_format(const cs_feasible_answer_t *a, const cs_steady_req_t *g, char *buf, size_t len)
{
    buf[0] = '\0';
    if (a->feasible || len == 0)
        return;
    size_t n = 0;
#define PUT(...)                                                                                             \
    do {                                                                                                     \
        int w_ = snprintf(buf + n, len - n, __VA_ARGS__);                                                    \
        if (w_ < 0 || (size_t)w_ >= len - n)                                                                 \
            return;                                                                                          \
        n += (size_t)w_;                                                                                     \
    } while (0)
    PUT("what would work at %.3f m/s (%.2f ft/s), %.1f m deep: ", g->ship_speed_mps, g->ship_speed_mps / FT_M,
        g->depth_m);
    if (a->have_tension)
        PUT("a tension goal of %.2f..%.2f N (%.2f..%.2f lb) on the %.2f m scope", a->tension_lo_n,
            a->tension_hi_n, a->tension_lo_n / LBF_N, a->tension_hi_n / LBF_N, g->scope_m);
    else
        PUT("no tension goal on the %.2f m scope", g->scope_m);
    if (a->have_speed)
        PUT("; at %.2f N, a ship speed of at most %.3f m/s (%.2f ft/s)", g->tension_n, a->speed_max_mps,
            a->speed_max_mps / FT_M);
    else
        PUT("; at %.2f N, no lower ship speed", g->tension_n);
    if (a->have_scope)
        PUT("; at %.2f N, a scope of at %s %.2f m (%.1f ft)%s", g->tension_n,
            a->scope_m > g->scope_m ? "least" : "most", a->scope_m, a->scope_m / FT_M,
            a->scope_m > a->scope_window_m[1]   ? " (beyond [controller] scope_max_m)"
            : a->scope_m < a->scope_window_m[0] ? " (below [controller] scope_min_m)"
                                                : "");
    else
        PUT("; at %.2f N, no scope reaches it", g->tension_n);
    if (a->have_thrust)
        PUT("; or a vehicle with %.1f N of thrust ([uuv] max_thrust_n)", a->thrust_needed_n);
#undef PUT
}

/* ---- the command ---------------------------------------------------------- */

#define PROG "cablesim feasible"

static void usage(FILE *f)
{
    fprintf(f, "usage: cablesim feasible SCENARIO\n"
               "\n"
               "Every goal the scenario commands in AUTO (explicit, or the goal table's at each commanded\n"
               "ship speed and vehicle depth), checked with the steady-tow solver of the run's start; for\n"
               "each the vehicle cannot hold, what would work: the tension goals it can hold at that speed\n"
               "and scope, the highest ship speed at that tension, the shortest scope at that tension (in\n"
               "the controller's scope window), and the thrust the goal needs.\n"
               "\n"
               "Exit status: 0 every goal feasible, 3 one is not, 1 error, 2 bad command line.\n");
}

void cs_feasible_limits_from(const cm_params_t *params, cs_feasible_limits_t *lim)
{
    memset(lim, 0, sizeof *lim);
    lim->scope_min_m = params->scope_min_mm * 1e-3;
    lim->scope_max_m = params->scope_max_mm * 1e-3;
    lim->tension_max_n = (params->render_cn - params->render_hyst_cn - 1) * 0.01;
}

int cs_feasible_main(int argc, char **argv)
{
    static const struct option longopts[] = {{"help", no_argument, NULL, 'h'}, {NULL, 0, NULL, 0}};
    cs_cli_t cli = {.prog = PROG, .longopts = longopts, .usage = usage, .no_out = 1};
    cs_cli_begin(&cli, 1);
    int c;
    while ((c = cs_cli_next(&cli, argc, argv)) != CS_CLI_END)
        if (c == CS_CLI_EXIT)
            return cli.status;
    static cs_scenario_t sc;
    cm_params_t params;
    char err[512];
    if (cs_scenario_load_all(cli.operand, &sc, &params, err, sizeof err) != 0) {
        fprintf(stderr, "%s: %s\n", PROG, err);
        return 1;
    }
    cs_feasible_limits_t lim;
    cs_feasible_limits_from(&params, &lim);
    cs_goal_use_t g[CS_SCENARIO_MAX_EVENTS];
    const int n = cs_goals_in_auto(&sc, &params, g, CS_SCENARIO_MAX_EVENTS);
    int bad = 0;
    for (int i = 0; i < n && i < CS_SCENARIO_MAX_EVENTS; i++) {
        const cs_steady_req_t rq = {.ship_speed_mps = g[i].ship_speed_mps,
                                    .depth_m = g[i].depth_m,
                                    .scope_m = g[i].scope_goal_m,
                                    .tension_n = g[i].tension_goal_n,
                                    .lateral_offset_m = g[i].lateral_offset_m};
        cs_feasible_answer_t a;
        if (cs_feasible_nearest(&sc.model, &rq, &lim, &a) != 0) {
            fprintf(stderr, "%s: %s:%d: %s\n", PROG, cli.operand, g[i].line, a.reason);
            return 1;
        }
        char what[768];
        cs_feasible_format(&a, &rq, what, sizeof what);
        printf("%s:%d: goal %.2f m%s and %.2f N%s at %.3f m/s, %.1f m deep, from t = %.1f s: %s%s%s\n",
               cli.operand, g[i].line, rq.scope_m, g[i].scope_from_table ? " [table]" : "", rq.tension_n,
               g[i].tension_from_table ? " [table]" : "", rq.ship_speed_mps, rq.depth_m, g[i].t_s,
               a.feasible ? "feasible" : a.reason, a.feasible ? "" : "\n  ", what);
        bad += !a.feasible;
    }
    if (n == 0)
        printf("%s: no goal is commanded in AUTO\n", cli.operand);
    else
        printf("%d of %d goals feasible\n", n - bad, n);
    return bad ? 3 : 0;
}
