#include "goal_check.h"

#include <math.h>
#include <string.h>

#include "cablesim/sys_parts.h"
#include "feasible.h"

#define FT_M 0.3048
#define LBF_N 4.448222

int cs_goals_in_auto(const cs_scenario_t *sc, const cm_params_t *p, cs_goal_use_t *out, int max)
{
    int mode = CM_MODE_OFF, ovs = 0, ovt = 0, count = 0;
    double scope = 0.0, tension = 0.0, speed = sc->ship_speed_cmd_mps, depth = sc->vehicle_depth_cmd_m,
           offset = 0.0;
    for (int i = 0; i < sc->n_events; i++) {
        const cs_op_event_t *ev = &sc->events[i];
        if (ev->have & CS_OP_MODE)
            mode = ev->mode;
        if (ev->have & CS_OP_SCOPE_GOAL) {
            ovs = ev->scope_override;
            scope = ev->scope_goal_m;
        }
        if (ev->have & CS_OP_TENSION_GOAL) {
            ovt = ev->tension_override;
            tension = ev->tension_goal_n;
        }
        if (ev->have & CS_OP_SHIP_SPEED)
            speed = ev->ship_speed_mps;
        if (ev->have & CS_OP_VEHICLE_DEPTH)
            depth = ev->vehicle_depth_m;
        if (ev->have & CS_OP_VEHICLE_OFFSET)
            offset = ev->vehicle_offset_m;
        /* the state after the last line of this instant */
        if (i + 1 < sc->n_events && sc->events[i + 1].t_s <= ev->t_s + 1e-9)
            continue;
        if (mode != CM_MODE_AUTO)
            continue;
        cs_goal_use_t g = {.t_s = ev->t_s,
                           .line = ev->line,
                           .ship_speed_mps = speed,
                           .depth_m = depth,
                           .lateral_offset_m = offset};
        cm_goal_t tg = cm_goal_lookup(&p->goal, (int32_t)lround(speed * 1000.0),
                                      (int32_t)lround(depth * 100.0), (int32_t)lround(offset * 10.0));
        g.scope_from_table = !ovs;
        g.tension_from_table = !ovt;
        g.scope_goal_m = ovs ? scope : tg.scope_mm * 1e-3;
        g.tension_goal_n = ovt ? tension : tg.tension_cn * 1e-2;
        int dup = 0;
        for (int k = 0; k < count && k < max && !dup; k++)
            dup = out[k].ship_speed_mps == g.ship_speed_mps && out[k].depth_m == g.depth_m &&
                  out[k].lateral_offset_m == g.lateral_offset_m && out[k].scope_goal_m == g.scope_goal_m &&
                  out[k].tension_goal_n == g.tension_goal_n;
        if (dup)
            continue;
        if (count < max)
            out[count] = g;
        count++;
    }
    return count;
}

int cs_goals_check(const char *path, const cs_scenario_t *sc, const cm_params_t *p, FILE *f,
                   const char *prefix)
{
    cs_goal_use_t g[CS_SCENARIO_MAX_EVENTS];
    int n = cs_goals_in_auto(sc, p, g, CS_SCENARIO_MAX_EVENTS), bad = 0;
    for (int i = 0; i < n && i < CS_SCENARIO_MAX_EVENTS; i++) {
        cs_steady_req_t rq = {.ship_speed_mps = g[i].ship_speed_mps,
                              .depth_m = g[i].depth_m,
                              .scope_m = g[i].scope_goal_m,
                              .tension_n = g[i].tension_goal_n,
                              .lateral_offset_m = g[i].lateral_offset_m};
        cs_steady_result_t r;
        if (cs_steady_solve(&sc->model, &rq, &r) == 0 && r.feasible)
            continue;
        bad++;
        if (!f)
            continue;
        fprintf(f,
                "%s%s:%d: goal %.2f m (%.1f ft)%s and %.2f N (%.2f lb)%s at %.3f m/s (%.2f ft/s), "
                "%.1f m deep, in AUTO from t = %.1f s: %s\n",
                prefix, path, g[i].line, g[i].scope_goal_m, g[i].scope_goal_m / FT_M,
                g[i].scope_from_table ? " [table]" : "", g[i].tension_goal_n, g[i].tension_goal_n / LBF_N,
                g[i].tension_from_table ? " [table]" : "", g[i].ship_speed_mps, g[i].ship_speed_mps / FT_M,
                g[i].depth_m, g[i].t_s, r.reason);
        /* and the nearest goals that hold, on the next line */
        cs_feasible_limits_t lim;
        cs_feasible_limits_from(p, &lim);
        cs_feasible_answer_t a;
        char what[768];
        if (cs_feasible_nearest(&sc->model, &rq, &lim, &a) == 0 && !a.feasible) {
            cs_feasible_format(&a, &rq, what, sizeof what);
            fprintf(f, "    %s:%d: %s\n", path, g[i].line, what);
        }
    }
    return bad;
}

int cs_turns_check(const char *path, const cs_scenario_t *sc, const cm_params_t *p, FILE *f,
                   const char *prefix)
{
    const double deg = 180.0 / 3.14159265358979323846;
    double speed = sc->ship_speed_cmd_mps, depth = sc->vehicle_depth_cmd_m, scope = 0.0, tension = 0.0;
    double rate_dps = sc->model.ship.max_turn_rate_rps * deg, heading = sc->model.ship.heading0_rad * deg;
    int ovs = 0, ovt = 0, warned = 0;
    for (int i = 0; i < sc->n_events; i++) {
        const cs_op_event_t *ev = &sc->events[i];
        if (ev->have & CS_OP_SCOPE_GOAL)
            ovs = ev->scope_override, scope = ev->scope_goal_m;
        if (ev->have & CS_OP_TENSION_GOAL)
            ovt = ev->tension_override, tension = ev->tension_goal_n;
        if (ev->have & CS_OP_SHIP_SPEED)
            speed = ev->ship_speed_mps;
        if (ev->have & CS_OP_VEHICLE_DEPTH)
            depth = ev->vehicle_depth_m;
        if (ev->have & CS_OP_SHIP_TURN_RATE)
            rate_dps = ev->ship_turn_rate_dps;
        if (!(ev->have & CS_OP_SHIP_HEADING) || ev->ship_heading_deg == heading)
            continue;
        heading = ev->ship_heading_deg;
        /* the turn's radius against the vehicle's distance ahead of the tow
         * point in the steady tow on the goals in force */
        const cm_goal_t tg =
            cm_goal_lookup(&p->goal, (int32_t)lround(speed * 1000.0), (int32_t)lround(depth * 100.0), 0);
        cs_steady_req_t rq = {.ship_speed_mps = speed,
                              .depth_m = depth,
                              .scope_m = ovs ? scope : tg.scope_mm * 1e-3,
                              .tension_n = ovt ? tension : tg.tension_cn * 1e-2};
        cs_steady_result_t r;
        const double radius_m = fabs(speed) / (rate_dps / deg);
        if (cs_steady_solve(&sc->model, &rq, &r) != 0 || !r.exists || !(radius_m < r.standoff_m))
            continue;
        warned++;
        if (f)
            fprintf(
                f,
                "%s%s:%d: a turn at %.3g deg/s and %.3f m/s has a radius of %.1f m, inside the vehicle's "
                "%.1f m stand-off: the vehicle cuts across the ship's turn and the tension swings; %.3g "
                "deg/s or less keeps the radius beyond it ([ship] max_turn_rate_dps, or ship_turn_rate_dps= "
                "on the line), or the vehicle holds the chord through it ([uuv] chord_radius_ratio, with "
                "[controller] turn_speed_margin_mps)\n",
                prefix, path, ev->line, rate_dps, speed, radius_m, r.standoff_m,
                fabs(speed) / r.standoff_m * deg);
    }
    return warned;
}
