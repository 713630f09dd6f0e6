/* cablesim envelope: the steady tow over a (ship speed, vehicle depth) grid
 * and the goals a policy picks there, from the one steady-tow solver. */
#include "envelope.h"

#include <errno.h>
#include <stddef.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "runlog.h"
#include "scenario_ctrl.h"
#include "cablesim/sys_parts.h"
#include "cli.h"
#include "cmhost/cm_config.h"

/* The options' bounds: the signals' ranges (cm_signals.h). */
#define DEPTH_MIN_M CM_SIG_MIN_SI(CM_SIG_VEHICLE_DEPTH_CM)
#define DEPTH_MAX_M CM_SIG_MAX_SI(CM_SIG_VEHICLE_DEPTH_CM)
#define TENSION_MAX_N CM_SIG_MAX_SI(CM_SIG_TENSION_CN)
#define SCOPE_MAX_M CM_SIG_MAX_SI(CM_SIG_SCOPE_MM)
#define SHIP_SPEED_MAX_MPS CM_SIG_MAX_SI(CM_SIG_SHIP_SPEED_MMPS)

#define FT_M 0.3048
#define LBF_N 4.448222
#define EDGE_BISECTIONS 6

typedef struct {
    const cs_system_model_t *m;
    const cs_envelope_policy_t *pol;
    double V, depth;
} ctx_t;

/* A tension is usable when the steady tow exists, clears the ship and
 * leaves the thrust margin. */
static int usable(const ctx_t *c, double S, double T, cs_steady_result_t *r)
{
    cs_steady_req_t rq = {.ship_speed_mps = c->V,
                          .depth_m = c->depth,
                          .scope_m = S,
                          .tension_n = T,
                          .min_ship_angle_deg = c->pol->min_ship_angle_deg};
    if (cs_steady_solve(c->m, &rq, r) != 0)
        return 0;
    const double limit = (1.0 - c->pol->thrust_margin) * c->m->uuv.max_thrust_n;
    if (r->feasible && r->thrust_n > limit) {
        r->feasible = 0;
        snprintf(r->reason, sizeof r->reason,
                 "holding %.1f N at %.3f m/s (%.2f ft/s) needs %.1f N of thrust; %.0f %% of the vehicle's "
                 "%.1f N is %.1f N",
                 T, c->V, c->V / FT_M, r->thrust_n, 100.0 * (1.0 - c->pol->thrust_margin),
                 c->m->uuv.max_thrust_n, limit);
    }
    return r->feasible;
}

/* The usable tension range at scope S. The thrust bounds it from above
 * (nearly linear in the tension: a secant finds where it meets the margin);
 * below that the clearance and the reach bound it: geometric steps down from
 * there to the first usable tension and on to the last, both edges bisected.
 * 0 when none (why in reason). */
static int tension_range(const ctx_t *c, double S, double *lo, double *hi, char *reason, size_t rlen)
{
    const cs_uuv_model_t *u = &c->m->uuv;
    const double limit = (1.0 - c->pol->thrust_margin) * u->max_thrust_n;
    double top = limit - u->drag_coeff_n_per_mps2 * c->V * fabs(c->V);
    cs_steady_result_t r;
    reason[0] = '\0';
    if (!(top > 1.0)) {
        snprintf(reason, rlen,
                 "the vehicle's thrust (%.1f N, %.0f %% usable) is spent on its hull drag at %.3f m/s",
                 u->max_thrust_n, 100.0 * (1.0 - c->pol->thrust_margin), c->V);
        return 0;
    }
    cs_steady_req_t rq = {.ship_speed_mps = c->V, .depth_m = c->depth, .scope_m = S};
    for (int it = 0; it < 8; it++) {
        rq.tension_n = top;
        if (cs_steady_solve(c->m, &rq, &r) != 0 || !isfinite(r.thrust_n) || r.thrust_n == 0.0)
            break;
        double cosv = r.lambda_n[0] / top, d = (limit - r.thrust_n) / (cosv > 0.1 ? cosv : 0.1);
        if (d <= 0.0 && d > -0.05)
            break;
        top += d > 0.0 ? d - 0.01 : d - 0.01;
        if (top > c->pol->tension_max_n)
            top = c->pol->tension_max_n;
        if (!(top > 1.0)) {
            top = 1.0;
            break;
        }
    }
    const double step = 0.8, bottom = 1.0;
    double T = top, prev = NAN, best_dep = -1.0;
    int found = 0;
    for (; T >= bottom; prev = T, T *= step) {
        int ok = usable(c, S, T, &r);
        if (ok) {
            found = 1;
            break;
        }
        if (!reason[0] || (r.exists && r.ship_depression_deg > best_dep)) {
            snprintf(reason, rlen, "%s", r.reason);
            if (r.exists)
                best_dep = r.ship_depression_deg;
        }
    }
    if (!found) {
        char why[240];
        snprintf(why, sizeof why, "no usable tension in %.0f..%.1f N: %s", bottom, top, reason);
        snprintf(reason, rlen, "%s", why);
        return 0;
    }
    double a = T, b = isfinite(prev) ? prev : T;
    for (int i = 0; i < EDGE_BISECTIONS && b > a; i++) {
        double mid = sqrt(a * b);
        if (usable(c, S, mid, &r))
            a = mid;
        else
            b = mid;
    }
    *hi = floor(a * 100.0) / 100.0;
    if (!usable(c, S, *hi, &r))
        *hi = T;
    double okT = T;
    for (T = okT * step; T >= bottom && usable(c, S, T, &r); T *= step)
        okT = T;
    a = okT;
    b = T >= bottom ? T : okT;
    for (int i = 0; i < EDGE_BISECTIONS && b < a; i++) {
        double mid = sqrt(a * b);
        if (usable(c, S, mid, &r))
            a = mid;
        else
            b = mid;
    }
    *lo = ceil(a * 100.0) / 100.0;
    return 1;
}

/* The scope whose stand-off is X at tension T (secant; stand-off grows with
 * scope). */
static double scope_for_standoff(const ctx_t *c, double X, double T)
{
    const double b = c->depth + c->m->ship.tow_point_m[2];
    double s0 = sqrt(X * X + b * b) + 1.0, s1 = s0 * 1.02, f0 = NAN, f1 = NAN;
    cs_steady_result_t r;
    cs_steady_req_t rq = {.ship_speed_mps = c->V, .depth_m = c->depth, .tension_n = T};
    for (int it = 0; it < 30; it++) {
        if (!isfinite(f0)) {
            rq.scope_m = s0;
            if (cs_steady_solve(c->m, &rq, &r) != 0 || !r.exists)
                return s0;
            f0 = r.standoff_m - X;
        }
        rq.scope_m = s1;
        if (cs_steady_solve(c->m, &rq, &r) != 0 || !r.exists)
            return s0;
        f1 = r.standoff_m - X;
        if (fabs(f1) < 1e-3 || f1 == f0)
            return s1;
        double s2 = s1 - f1 * (s1 - s0) / (f1 - f0);
        if (!(s2 > b))
            s2 = 0.5 * (s1 + b);
        s0 = s1;
        f0 = f1;
        s1 = s2;
    }
    return s1;
}

void cs_envelope_point(const cs_system_model_t *m, const cs_envelope_policy_t *pol, double V, double depth,
                       cs_envelope_point_t *pt)
{
    memset(pt, 0, sizeof *pt);
    pt->ship_speed_mps = V;
    pt->depth_m = depth;
    const ctx_t c = {m, pol, V, depth};
    double S = pol->fixed_scope ? pol->scope_m : 0.0, lo = 0.0, hi = 0.0;
    char why[240] = "";
    if (!pol->fixed_scope) {
        /* the tension decides the shape, the shape the scope: once round */
        double S0 = sqrt(pol->standoff_m * pol->standoff_m + depth * depth) + 1.0;
        double T0 = pol->fixed_tension ? pol->tension_n : 0.0;
        if (!pol->fixed_tension && tension_range(&c, S0, &lo, &hi, why, sizeof why))
            T0 = hi;
        S = T0 > 0.0 ? scope_for_standoff(&c, pol->standoff_m, T0) : S0;
    }
    pt->scope_goal_m = S;
    int have_range = tension_range(&c, S, &lo, &hi, why, sizeof why);
    pt->tension_min_n = have_range ? lo : 0.0;
    pt->tension_max_n = have_range ? hi : 0.0;
    double T = pol->fixed_tension ? pol->tension_n : (have_range ? hi : 0.0);
    if (!pol->fixed_tension && have_range && pol->tension_cap_n > 0.0 && T > pol->tension_cap_n)
        T = pol->tension_cap_n; /* below the cap only slack tensions fail: none usable when cap < lo */
    cs_steady_result_t r;
    if (T > 0.0) {
        pt->feasible = usable(&c, S, T, &r);
        snprintf(pt->reason, sizeof pt->reason, "%s", r.reason);
    } else {
        memset(&r, 0, sizeof r);
        snprintf(pt->reason, sizeof pt->reason, "%s", why);
        /* the table still needs a value: the tension the thrust margin would give on a straight cable */
        T = (1.0 - pol->thrust_margin) * m->uuv.max_thrust_n - m->uuv.drag_coeff_n_per_mps2 * V * fabs(V);
        if (T < 1.0)
            T = 1.0;
    }
    pt->tension_goal_n = T;
    pt->have_state = r.exists;
    pt->standoff_m = r.standoff_m;
    pt->lateral_m = r.lateral_m;
    pt->thrust_n = r.thrust_n;
    pt->vertical_force_n = r.vertical_force_n;
    pt->tip_angle_deg = r.tip_angle_deg;
    pt->ship_angle_deg = r.ship_angle_deg;
    pt->ship_depression_deg = r.ship_depression_deg;
    pt->tow_tension_n = r.tow_tension_n;
}

/* ---- the command ---------------------------------------------------------- */

static void usage(FILE *f)
{
    fprintf(f,
            "usage: cablesim envelope SCENARIO --out DIR [--speeds V,V,...] [--depths D,D,...]\n"
            "                         [--tension N | --thrust-margin F [--tension-cap N]]\n"
            "                         [--scope M | --standoff M]\n"
            "                         [--min-ship-angle DEG] [--no-plot] [--strict]\n"
            "\n"
            "The steady tow at every (ship speed, vehicle depth) of the grid, from the scenario's cable,\n"
            "vehicle, ship and current (the solver of the steady start), and the goals a policy picks.\n"
            "Writes DIR/envelope.csv, DIR/goal_table.ini (a [goal_table] the controller loads as it is)\n"
            "and DIR/envelope.png (tools/plot/plot_envelope.py).\n"
            "\n"
            "  --speeds LIST      ship speeds, m/s (default 2..8 ft/s in 1 ft/s steps)\n"
            "  --depths LIST      vehicle depths, m (default 10,25,50,75,90: the built-in table's grid)\n"
            "                     at most 8 of each and 36 points (the controller's table)\n"
            "  --tension N        the same tension goal everywhere, N\n"
            "  --thrust-margin F  fraction of the vehicle's thrust kept in reserve, 0..0.9 (default 0.13,\n"
            "                     the paper's operating point); without --tension the goal is the largest\n"
            "                     tension that keeps it\n"
            "  --tension-cap N    with the thrust margin: the largest usable tension, at most N\n"
            "  --scope M          the same scope goal everywhere, m (default: the scenario's initial scope)\n"
            "  --standoff M       the scope that puts the vehicle M ahead of the tow point\n"
            "  --min-ship-angle D the cable must leave the tow point at least D deg below the horizontal\n"
            "                     (forward: under the keel; aft: the propellers), default %.1f\n"
            "  --no-plot          no envelope.png\n"
            "  --strict           exit 3 when a point is infeasible (the files are still written)\n"
            "\n"
            "The vehicle holds its track with its sway force (within [uuv] max_sway_force_n): the steady\n"
            "tow has it on the ship's track, crabbed into the current (envelope.csv, lateral_offset_m:\n"
            "0; without a cross-track loop, where the current puts it). The table has one lateral point.\n"
            "goal_table.ini holds feasible goals only: the largest block of contiguous speeds and depths\n"
            "whose every point is feasible (none for an infeasible point; envelope.csv has every point).\n"
            "Exit status: 0 written (infeasible points are listed on stderr), 1 error or no point feasible,\n"
            "2 bad command line, 3 (--strict) written, and a point is infeasible.\n",
            CS_STEADY_MIN_SHIP_ANGLE_DEG);
}

#define PROG "cablesim envelope"

static int parse_list(const char *s, double *out, int max, int *n)
{
    char buf[512];
    if (strlen(s) >= sizeof buf)
        return -1;
    strcpy(buf, s);
    *n = 0;
    char *save = NULL;
    for (char *t = strtok_r(buf, ",", &save); t; t = strtok_r(NULL, ",", &save)) {
        if (*n >= max || cs_cli_number(t, &out[*n]))
            return -1;
        if (*n > 0 && !(out[*n] > out[*n - 1]))
            return -1;
        (*n)++;
    }
    return *n > 0 ? 0 : -1;
}

/* tools/plot/plot_envelope.py next to the program's tree (build/bin/../../tools),
 * with the tree's venv Python when there is one. */
static int plot(const char *csv, const char *png, char *err, size_t err_len)
{
    char exe[PATH_MAX], root[PATH_MAX], script[PATH_MAX + 64], py[PATH_MAX + 64];
    ssize_t k = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (k <= 0) {
        snprintf(err, err_len, "cannot find the program's own path");
        return -1;
    }
    exe[k] = '\0';
    snprintf(root, sizeof root, "%s", exe);
    for (int up = 0; up < 3; up++) {
        char *sl = strrchr(root, '/');
        if (sl)
            *sl = '\0';
    }
    snprintf(script, sizeof script, "%s/tools/plot/plot_envelope.py", root);
    snprintf(py, sizeof py, "%s/.venv/bin/python", root);
    const char *python = getenv("CABLESIM_PYTHON");
    if (!python)
        python = access(py, X_OK) == 0 ? py : "python3";
    if (access(script, R_OK) != 0) {
        snprintf(err, err_len, "%.300s: %s", script, strerror(errno));
        return -1;
    }
    pid_t pid = fork();
    if (pid < 0) {
        snprintf(err, err_len, "fork: %s", strerror(errno));
        return -1;
    }
    if (pid == 0) {
        execl(python, python, script, csv, png, (char *)NULL);
        execlp(python, python, script, csv, png, (char *)NULL);
        fprintf(stderr, "cablesim envelope: cannot run %s: %s\n", python, strerror(errno));
        _exit(127);
    }
    int st;
    while (waitpid(pid, &st, 0) < 0)
        if (errno != EINTR) {
            snprintf(err, err_len, "waitpid: %s", strerror(errno));
            return -1;
        }
    if (!WIFEXITED(st) || WEXITSTATUS(st) != 0) {
        snprintf(err, err_len, "%.200s %.200s failed (status %d)", python, script,
                 WIFEXITED(st) ? WEXITSTATUS(st) : -1);
        return -1;
    }
    return 0;
}

static void write_list(FILE *f, const char *key, const double *v, int n, const char *fmt)
{
    fprintf(f, "%s = ", key);
    for (int i = 0; i < n; i++) {
        fprintf(f, fmt, v[i]);
        fputs(i + 1 < n ? ", " : "\n", f);
    }
}

/* Row-major, speed slowest: one line per speed (inih lines hold 199
 * characters); speeds s0..s1, depths d0..d1 of the nd-wide grid. */
static void write_grid(FILE *f, const char *key, const cs_envelope_point_t *pts, int nd, int s0, int s1,
                       int d0, int d1, int tension)
{
    fprintf(f, "%s =", key);
    for (int i = s0; i <= s1; i++) {
        fputs(i > s0 ? "    " : " ", f);
        for (int j = d0; j <= d1; j++) {
            const cs_envelope_point_t *p = &pts[i * nd + j];
            fprintf(f, tension ? "%.2f" : "%.3f", tension ? p->tension_goal_n : p->scope_goal_m);
            fputs(j < d1 ? ", " : (i < s1 ? ",\n" : "\n"), f);
        }
    }
}

/* The table the controller may be given: the largest block of contiguous
 * speeds x contiguous depths whose every point is feasible (the controller
 * interpolates between neighbours and holds the edge's goal beyond the grid,
 * so a left-out row inside the block would still command it). 0 if none. */
static int feasible_block(const cs_envelope_point_t *pts, int ns, int nd, int *s0, int *s1, int *d0, int *d1)
{
    int best = 0;
    for (int a = 0; a < ns; a++)
        for (int b = a; b < ns; b++)
            for (int c = 0; c < nd; c++)
                for (int d = c; d < nd; d++) {
                    const int area = (b - a + 1) * (d - c + 1);
                    if (area <= best)
                        continue;
                    int ok = 1;
                    for (int i = a; i <= b && ok; i++)
                        for (int j = c; j <= d && ok; j++)
                            ok = pts[i * nd + j].feasible;
                    if (ok)
                        best = area, *s0 = a, *s1 = b, *d0 = c, *d1 = d;
                }
    return best;
}

static void csv_text(FILE *f, const char *s)
{
    fputc('"', f);
    for (; *s; s++) {
        if (*s == '"')
            fputc('"', f);
        fputc(*s, f);
    }
    fputc('"', f);
}

/* DIR/envelope.csv: every point, feasible or not, with its reason. 0 or 1. */
static int write_csv(const char *path, const cs_envelope_point_t *pts, int n)
{
    FILE *f = fopen(path, "w");
    if (!f) {
        fprintf(stderr, "cablesim envelope: %s: cannot write: %s\n", path, strerror(errno));
        return 1;
    }
    fprintf(
        f, "ship_speed_mps,depth_m,lateral_offset_m,feasible,scope_goal_m,tension_goal_n,standoff_m,thrust_n,"
           "reason,tension_min_n,tension_max_n,vertical_force_n,tip_angle_deg,ship_angle_deg,"
           "ship_depression_deg,tow_tension_n\n");
    for (int k = 0; k < n; k++) {
        const cs_envelope_point_t *p = &pts[k];
        /* no steady tow at the goal: no stand-off, thrust or angles to report */
        const double nan = NAN, *v = p->have_state ? NULL : &nan;
        fprintf(f, "%.4f,%.2f,%.3f,%d,%.3f,%.2f,%.3f,%.2f,", p->ship_speed_mps, p->depth_m,
                v ? *v : p->lateral_m, p->feasible, p->scope_goal_m, p->tension_goal_n,
                v ? *v : p->standoff_m, v ? *v : p->thrust_n);
        csv_text(f, p->feasible ? "" : p->reason);
        fprintf(f, ",%.2f,%.2f,%.2f,%.3f,%.3f,%.3f,%.2f\n", p->tension_min_n, p->tension_max_n,
                v ? *v : p->vertical_force_n, v ? *v : p->tip_angle_deg, v ? *v : p->ship_angle_deg,
                v ? *v : p->ship_depression_deg, v ? *v : p->tow_tension_n);
    }
    if (fclose(f) != 0) {
        fprintf(stderr, "cablesim envelope: %s: cannot write: %s\n", path, strerror(errno));
        return 1;
    }
    return 0;
}

/* DIR/goal_table.ini: the policy in its header, then the feasible block
 * (block: first and last speed, first and last depth). 0 or 1. */
static int write_goal_table(const char *ini, int argc, char **argv, const char *scenario,
                            const cs_envelope_policy_t *policy, const cs_envelope_point_t *pts,
                            const double *speeds, const double *depths, int ns, int nd, int infeasible,
                            const int block[4])
{
    const cs_envelope_policy_t pol = *policy;
    const int s0 = block[0], s1 = block[1], d0 = block[2], d1 = block[3];
    FILE *f = fopen(ini, "w");
    if (!f) {
        fprintf(stderr, "cablesim envelope: %s: cannot write: %s\n", ini, strerror(errno));
        return 1;
    }
    fprintf(f, "; Generated by: cablesim");
    int col = 24;
    for (int i = 0; i < argc; i++) {
        if (col + strlen(argv[i]) > 150) {
            fprintf(f, "\n;  ");
            col = 3;
        }
        col += fprintf(f, " %s", argv[i]);
    }
    fprintf(f, "\n; from the steady tow of %s (cs_steady_solve).\n; Policy: ", scenario);
    if (pol.fixed_tension)
        fprintf(f, "tension %.2f N", pol.tension_n);
    else
        fprintf(f, "the largest tension leaving %.0f %% of the thrust", 100 * pol.thrust_margin);
    if (!pol.fixed_tension && pol.tension_cap_n > 0.0)
        fprintf(f, ", at most %.2f N", pol.tension_cap_n);
    if (pol.fixed_scope)
        fprintf(f, ", scope %.3f m", pol.scope_m);
    else
        fprintf(f, ", the scope for a %.1f m stand-off", pol.standoff_m);
    fprintf(f, ";\n; clearance: the cable leaves the tow point at least %.1f deg below the horizontal.\n",
            pol.min_ship_angle_deg);
    const int kept = (s1 - s0 + 1) * (d1 - d0 + 1);
    if (kept < ns * nd) {
        fprintf(f,
                "; Only feasible goals are written: the speeds %.3f..%.3f m/s and depths %.2f..%.2f m of the "
                "grid\n; (%d of %d points). Left out: %d infeasible, %d feasible outside the block",
                speeds[s0], speeds[s1], depths[d0], depths[d1], kept, ns * nd, infeasible,
                ns * nd - kept - infeasible);
        fprintf(f, ".\n; Beyond the table the controller holds its edge's goal: envelope.csv has each "
                   "point's reason.\n");
        fprintf(stderr,
                "cablesim envelope: goal_table.ini holds the feasible block %.3f..%.3f m/s x %.2f..%.2f m "
                "(%d of %d points); no goal is written for an infeasible point\n",
                speeds[s0], speeds[s1], depths[d0], depths[d1], kept, ns * nd);
    }
    fprintf(f, "[goal_table]\n");
    write_list(f, "speed_mps", speeds + s0, s1 - s0 + 1, "%.3f");
    write_list(f, "depth_m", depths + d0, d1 - d0 + 1, "%.2f");
    write_grid(f, "scope_m", pts, nd, s0, s1, d0, d1, 0);
    write_grid(f, "tension_n", pts, nd, s0, s1, d0, d1, 1);
    if (fclose(f) != 0) {
        fprintf(stderr, "cablesim envelope: %s: cannot write: %s\n", ini, strerror(errno));
        return 1;
    }
    return 0;
}

/* The policy's number flags: one row each (its range, what it is for the
 * message, its field). Adding one is a row here and a line in usage(). */
enum { F_TENSION, F_TENSION_CAP, F_MARGIN, F_SCOPE, F_STANDOFF, F_MIN_ANGLE, N_NUM_FLAGS };
static const struct {
    const char *name;
    double lo, hi;
    char lo_bracket, hi_bracket; /* '(' / ')': the bound itself is outside */
    const char *what;
    size_t field; /* a double of cs_envelope_policy_t */
} NUM_FLAGS[N_NUM_FLAGS] = {
    [F_TENSION] = {"tension", 0, TENSION_MAX_N, '(', ']', "a tension in N",
                   offsetof(cs_envelope_policy_t, tension_n)},
    [F_TENSION_CAP] = {"tension-cap", 0, TENSION_MAX_N, '(', ']', "a tension in N",
                       offsetof(cs_envelope_policy_t, tension_cap_n)},
    [F_MARGIN] = {"thrust-margin", 0, 0.9, '[', ']', "a fraction",
                  offsetof(cs_envelope_policy_t, thrust_margin)},
    [F_SCOPE] = {"scope", 0, SCOPE_MAX_M, '(', ']', "a scope in m", offsetof(cs_envelope_policy_t, scope_m)},
    [F_STANDOFF] = {"standoff", 0, 8000, '(', ']', "a stand-off in m",
                    offsetof(cs_envelope_policy_t, standoff_m)},
    [F_MIN_ANGLE] = {"min-ship-angle", 0, 90, '(', ')', "an angle in deg",
                     offsetof(cs_envelope_policy_t, min_ship_angle_deg)},
};
enum { O_SPEEDS = 256 /* above every character getopt returns */, O_DEPTHS, O_NO_PLOT, O_STRICT, O_NUM };

/* A number flag's value into the policy; 0, or the exit status of a bad command line. */
static int set_num_flag(int f, const char *v, cs_envelope_policy_t *pol)
{
    double x;
    const double lo = NUM_FLAGS[f].lo, hi = NUM_FLAGS[f].hi;
    const int lo_ok = NUM_FLAGS[f].lo_bracket == '[', hi_ok = NUM_FLAGS[f].hi_bracket == ']';
    if (cs_cli_number(v, &x) || !(lo_ok ? x >= lo : x > lo) || !(hi_ok ? x <= hi : x < hi))
        return cs_cli_bad(PROG, "--%s '%s' is not %s in %c%.9g, %.9g%c", NUM_FLAGS[f].name, v,
                          NUM_FLAGS[f].what, NUM_FLAGS[f].lo_bracket, lo, hi, NUM_FLAGS[f].hi_bracket);
    memcpy((unsigned char *)pol + NUM_FLAGS[f].field, &x, sizeof x);
    return 0;
}

int cs_envelope_main(int argc, char **argv)
{
    double speeds[16], depths[16];
    int ns = 7, nd = 5, no_plot = 0, strict = 0, given[N_NUM_FLAGS] = {0};
    for (int i = 0; i < ns; i++)
        speeds[i] = (2 + i) * FT_M;
    const double dd[5] = {10, 25, 50, 75, 90};
    memcpy(depths, dd, sizeof dd);
    cs_envelope_policy_t pol = {.thrust_margin = 0.13, .min_ship_angle_deg = CS_STEADY_MIN_SHIP_ANGLE_DEG};
    struct option longopts[N_NUM_FLAGS + 7] = {
        {"out", required_argument, NULL, 'o'},         {"speeds", required_argument, NULL, O_SPEEDS},
        {"depths", required_argument, NULL, O_DEPTHS}, {"no-plot", no_argument, NULL, O_NO_PLOT},
        {"strict", no_argument, NULL, O_STRICT},       {"help", no_argument, NULL, 'h'},
    };
    for (int f = 0; f < N_NUM_FLAGS; f++)
        longopts[6 + f] = (struct option){NUM_FLAGS[f].name, required_argument, NULL, O_NUM + f};
    cs_cli_t cli = {.prog = PROG, .longopts = longopts, .usage = usage};
    cs_cli_begin(&cli, 1);
    int c;
    while ((c = cs_cli_next(&cli, argc, argv)) != CS_CLI_END) {
        const char *v = optarg;
        if (c == CS_CLI_EXIT)
            return cli.status;
        if (c == O_NO_PLOT)
            no_plot = 1;
        else if (c == O_STRICT)
            strict = 1;
        else if (c == O_SPEEDS && parse_list(v, speeds, 16, &ns))
            return cs_cli_bad(PROG, "--speeds '%s' is not a strictly increasing list of speeds in m/s", v);
        else if (c == O_DEPTHS &&
                 (parse_list(v, depths, 16, &nd) || depths[0] < DEPTH_MIN_M || depths[nd - 1] > DEPTH_MAX_M))
            return cs_cli_bad(
                PROG, "--depths '%s' is not a strictly increasing list of depths in m in [%.9g, %.9g]", v,
                DEPTH_MIN_M, DEPTH_MAX_M);
        else if (c >= O_NUM && c < O_NUM + N_NUM_FLAGS) {
            if (set_num_flag(c - O_NUM, v, &pol))
                return 2;
            given[c - O_NUM] = 1;
        }
    }
    const int have_tension = given[F_TENSION], have_margin = given[F_MARGIN], have_scope = given[F_SCOPE],
              have_standoff = given[F_STANDOFF];
    pol.fixed_tension = have_tension;
    pol.fixed_scope = have_scope;
    const char *scenario = cli.operand, *out = cli.out;
    if (have_scope && have_standoff)
        return cs_cli_bad(PROG, "--scope and --standoff are two scope policies: give one");
    if (have_tension && !have_margin)
        pol.thrust_margin = 0.0;
    if (have_tension && pol.tension_cap_n > 0.0)
        return cs_cli_bad(PROG, "--tension-cap goes with the thrust-margin policy, not --tension");
    if (ns > CM_GOAL_MAX_AXIS || nd > CM_GOAL_MAX_AXIS || ns * nd > CM_GOAL_MAX_POINTS) {
        return cs_cli_bad(
            PROG, "%d speeds x %d depths: the controller's table holds at most %d per axis and %d points", ns,
            nd, CM_GOAL_MAX_AXIS, CM_GOAL_MAX_POINTS);
    }
    for (int i = 0; i < ns; i++)
        if (fabs(speeds[i]) > SHIP_SPEED_MAX_MPS)
            return cs_cli_bad(PROG, "--speeds: the list has a speed outside the sensor's +-%.9g m/s",
                              SHIP_SPEED_MAX_MPS);

    static cs_scenario_t sc;
    cm_params_t params;
    char err[512];
    if (cs_scenario_load_all(scenario, &sc, &params, err, sizeof err) != 0) {
        fprintf(stderr, "cablesim envelope: %s\n", err);
        return 1;
    }
    if (!have_scope && !have_standoff) {
        pol.fixed_scope = 1;
        pol.scope_m = sc.initial_scope_m;
    } else if (have_standoff)
        pol.fixed_scope = 0;
    pol.tension_max_n = (params.render_cn - params.render_hyst_cn - 1) * 0.01;
    const double smin = params.scope_min_mm * 1e-3, smax = params.scope_max_mm * 1e-3;

    if (cs_mkdir_p(out) != 0) {
        fprintf(stderr, "cablesim envelope: %s: cannot create: %s\n", out, strerror(errno));
        return 1;
    }
    cs_envelope_point_t pts[CM_GOAL_MAX_POINTS];
    int infeasible = 0;
    for (int i = 0; i < ns; i++)
        for (int j = 0; j < nd; j++) {
            cs_envelope_point_t *p = &pts[i * nd + j];
            cs_envelope_point(&sc.model, &pol, speeds[i], depths[j], p);
            if (p->scope_goal_m < smin || p->scope_goal_m > smax) {
                if (p->feasible || !p->reason[0])
                    snprintf(p->reason, sizeof p->reason,
                             "scope goal %.2f m outside the controller's window %.1f..%.1f m",
                             p->scope_goal_m, smin, smax);
                p->feasible = 0;
                p->scope_goal_m = p->scope_goal_m < smin ? smin : smax;
            }
            if (p->tension_goal_n > pol.tension_max_n) {
                p->feasible = 0;
                snprintf(p->reason, sizeof p->reason,
                         "tension goal %.1f N at or above the render release %.1f N", p->tension_goal_n,
                         pol.tension_max_n + 0.01);
                p->tension_goal_n = pol.tension_max_n;
            }
            if (!p->feasible) {
                infeasible++;
                fprintf(stderr, "cablesim envelope: infeasible at %.3f m/s (%.2f ft/s), %.1f m deep: %s\n",
                        speeds[i], speeds[i] / FT_M, depths[j], p->reason);
            }
        }

    char path[PATH_MAX];
    snprintf(path, sizeof path, "%s/envelope.csv", out);
    if (write_csv(path, pts, ns * nd) != 0)
        return 1;

    /* Only feasible points go into the table: the largest block of them. */
    char ini[PATH_MAX];
    snprintf(ini, sizeof ini, "%s/goal_table.ini", out);
    int s0 = 0, s1 = -1, d0 = 0, d1 = -1;
    if (!feasible_block(pts, ns, nd, &s0, &s1, &d0, &d1)) {
        fprintf(stderr,
                "cablesim envelope: no point is feasible: no goal table written (%s has the reasons)\n",
                path);
        return 1;
    }
    if (write_goal_table(ini, argc, argv, scenario, &pol, pts, speeds, depths, ns, nd, infeasible,
                         (int[4]){s0, s1, d0, d1}) != 0)
        return 1;
    /* The controller's own loader must take it as it is. */
    cm_params_t check = params;
    if (cm_config_load(ini, &check, err, sizeof err) != 0) {
        fprintf(stderr, "cablesim envelope: the written table does not load: %s\n", err);
        return 1;
    }
    if (!no_plot) {
        char png[PATH_MAX];
        snprintf(png, sizeof png, "%s/envelope.png", out);
        if (plot(path, png, err, sizeof err) != 0) {
            fprintf(stderr, "cablesim envelope: envelope.png not written: %s\n", err);
            return 1;
        }
    }
    printf("cablesim envelope: %d of %d points feasible; wrote %s, %s%s\n", ns * nd - infeasible, ns * nd,
           path, ini, no_plot ? "" : " and envelope.png");
    if (strict && infeasible) {
        fprintf(stderr, "cablesim envelope: %d infeasible point%s (--strict)\n", infeasible,
                infeasible == 1 ? "" : "s");
        return 3;
    }
    return 0;
}
