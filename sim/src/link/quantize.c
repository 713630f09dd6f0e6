#include "cablesim/quantize.h"

#include <math.h>
#include <stdio.h>

int cs_quantize(double x, double lsb, long lo, long hi, int32_t *out)
{
    if (!isfinite(x))
        return -1;
    double q = round(x / lsb);
    if (q < (double)lo || q > (double)hi)
        return -1;
    *out = (int32_t)q;
    return 0;
}

static int field(const char *name, double x, double lsb, long lo, long hi, int32_t *out, char *err,
                 size_t err_len)
{
    if (cs_quantize(x, lsb, lo, hi, out) == 0)
        return 0;
    snprintf(err, err_len, "sensor %s: %.9g is outside the sensor's range [%.9g, %.9g]", name, x, lo * lsb,
             hi * lsb);
    return -1;
}

int cs_quantize_sensor(const cs_system_obs_t *obs, uint32_t seq, cm_sensor_t *s, char *err, size_t err_len)
{
    s->seq = seq;
    s->tension_fresh = 1;
    s->tension_valid = 1;
    if (!isfinite(obs->tension_n)) {
        snprintf(err, err_len, "sensor tension: %.9g is not a number", obs->tension_n);
        return -1;
    }
    if (cs_quantize(obs->tension_n, 0.01, 0, 16777215, &s->tension_cn) != 0) {
        s->tension_valid = 0;
        s->tension_cn = obs->tension_n < 0 ? 0 : 16777215;
    }
    if (field("scope", obs->scope_m, 0.001, 0, 8388607, &s->scope_mm, err, err_len) ||
        field("ship speed", obs->ship_speed_mps, 0.001, -32768, 32767, &s->ship_speed_mmps, err, err_len) ||
        field("vehicle depth", -obs->uuv_pos_m[2], 0.01, 0, 65535, &s->vehicle_depth_cm, err, err_len) ||
        field("lateral offset", obs->lateral_offset_m, 0.1, -32768, 32767, &s->lateral_offset_dm, err,
              err_len))
        return -1;
    return 0;
}

void cs_command_to_si(const cm_command_t *c, cs_command_si_t *si)
{
    si->payout_rate_cmd_mps = c->payout_rate_cmd_umps * 1e-6;
    si->vehicle_speed_cmd_mps = c->vehicle_speed_cmd_umps * 1e-6;
    si->scope_goal_m = c->scope_goal_mm * 1e-3;
    si->tension_goal_n = c->tension_goal_cn * 1e-2;
}
