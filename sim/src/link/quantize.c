#include "cablesim/quantize.h"

#include <math.h>
#include <stdio.h>

#include "cablemgr/cm_signals.h"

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

/* Quantizes x into a field of the signal table's row (cm_signals.h). */
#define FIELD(name, x, row, out, err, err_len)                                                               \
    field(name, x, CM_SIG_LSB_SI(row), CM_SIG_MIN(row), CM_SIG_MAX(row), out, err, err_len)

static int field(const char *name, double x, double lsb, long lo, long hi, int32_t *out, char *err,
                 size_t err_len)
{
    if (cs_quantize(x, lsb, lo, hi, out) == 0)
        return 0;
    snprintf(err, err_len, "sensor %s: %.9g is outside the sensor's range [%.9g, %.9g]", name, x, lo * lsb,
             hi * lsb);
    return -1;
}

/* x quantized, at the nearer end of [lo, hi] when beyond it (0 if not a
 * number). */
static int32_t saturated(double x, double lsb, long lo, long hi)
{
    int32_t q;
    if (cs_quantize(x, lsb, lo, hi, &q) == 0)
        return q;
    if (isnan(x))
        return 0;
    return (int32_t)(x < 0 ? lo : hi);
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
    if (cs_quantize(obs->tension_n, CM_SIG_LSB_SI(CM_SIG_TENSION_CN), CM_SIG_MIN(CM_SIG_TENSION_CN),
                    CM_SIG_MAX(CM_SIG_TENSION_CN), &s->tension_cn) != 0) {
        s->tension_valid = 0;
        s->tension_cn = obs->tension_n < 0 ? CM_SIG_MIN(CM_SIG_TENSION_CN) : CM_SIG_MAX(CM_SIG_TENSION_CN);
    }
    if (FIELD("scope", obs->scope_m, CM_SIG_SCOPE_MM, &s->scope_mm, err, err_len) ||
        FIELD("ship speed", obs->ship_speed_mps, CM_SIG_SHIP_SPEED_MMPS, &s->ship_speed_mmps, err, err_len) ||
        FIELD("vehicle depth", -obs->uuv_pos_m[2], CM_SIG_VEHICLE_DEPTH_CM, &s->vehicle_depth_cm, err,
              err_len) ||
        FIELD("lateral offset", obs->lateral_offset_m, CM_SIG_LATERAL_OFFSET_DM, &s->lateral_offset_dm, err,
              err_len))
        return -1;
    /* The sheave's load cell (the ship end), as the vehicle's: out of its
     * range or not a number it flags the sample invalid. */
    s->sheave_tension_fresh = 1;
    s->sheave_tension_valid = 1;
    if (CS_QUANTIZE(obs->tow_tension_n, CM_SIG_SHEAVE_TENSION_DN, &s->sheave_tension_dn) != 0) {
        s->sheave_tension_valid = 0;
        s->sheave_tension_dn = obs->tow_tension_n < 0 || !isfinite(obs->tow_tension_n)
                                   ? CM_SIG_MIN(CM_SIG_SHEAVE_TENSION_DN)
                                   : CM_SIG_MAX(CM_SIG_SHEAVE_TENSION_DN);
    }
    /* The drive: its measured payout rate and the power it puts into the
     * cable (> 0 hauling in against the tension at the sheave). A drive's
     * telemetry saturates at its range: a value beyond it (a run blowing up)
     * is sent at the range end, and the run's own checks name the cause. */
    double power_w = -obs->tow_tension_n * obs->payout_rate_mps;
    s->drive_rate_umps = saturated(obs->payout_rate_mps, CM_SIG_LSB_SI(CM_SIG_DRIVE_RATE_UMPS),
                                   CM_SIG_MIN(CM_SIG_DRIVE_RATE_UMPS), CM_SIG_MAX(CM_SIG_DRIVE_RATE_UMPS));
    s->drive_power_w = saturated(power_w, CM_SIG_LSB_SI(CM_SIG_DRIVE_POWER_W),
                                 CM_SIG_MIN(CM_SIG_DRIVE_POWER_W), CM_SIG_MAX(CM_SIG_DRIVE_POWER_W));
    /* The vehicle's heading less the ship's, wrapped to [-180, 180] deg. */
    const double pi = 3.14159265358979323846;
    double bend_deg = remainder(obs->uuv_heading_rad - obs->ship_heading_rad, 2.0 * pi) * (180.0 / pi);
    if (FIELD("vehicle bend", bend_deg, CM_SIG_VEHICLE_BEND_CDEG, &s->vehicle_bend_cdeg, err, err_len))
        return -1;
    return 0;
}

void cs_command_to_si(const cm_command_t *c, cs_command_si_t *si)
{
    si->payout_rate_cmd_mps = c->payout_rate_cmd_umps * CM_SIG_LSB_SI(CM_SIG_PAYOUT_RATE_CMD_UMPS);
    si->vehicle_speed_cmd_mps = c->vehicle_speed_cmd_umps * CM_SIG_LSB_SI(CM_SIG_VEHICLE_SPEED_CMD_UMPS);
    si->scope_goal_m = c->scope_goal_mm * CM_SIG_LSB_SI(CM_SIG_CMD_SCOPE_GOAL_MM);
    si->tension_goal_n = c->tension_goal_cn * CM_SIG_LSB_SI(CM_SIG_CMD_TENSION_GOAL_CN);
    si->sheave_tension_cmd_n = c->sheave_tension_cmd_dn * CM_SIG_LSB_SI(CM_SIG_SHEAVE_TENSION_CMD_DN);
    si->drive_tension_mode = c->drive_tension_mode;
}
