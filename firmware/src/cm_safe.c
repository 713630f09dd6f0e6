/* The one safe command (cablemgr.h cm_safe_command): what the core emits when
 * it cannot run, and what every link applies when it has no valid command. */
#include "cablemgr/cablemgr.h"
#include "cablemgr/cm_fixed.h"

void cm_safe_command(const cm_sensor_t *s, cm_command_t *out)
{
    uint16_t st = CM_ST_SAFE_HOLD;
    int32_t v = 0;
    if (s && s->ship_speed_mmps >= CM_SHIP_SPEED_MIN_MMPS && s->ship_speed_mmps <= CM_SHIP_SPEED_MAX_MMPS) {
        /* the ship speed input is wider than the output (cm_signals.h): the clamp is flagged */
        int32_t ship = cm_sat32((int64_t)s->ship_speed_mmps * 1000);
        v = cm_clamp32(ship, CM_VEHICLE_SPEED_MIN_UMPS, CM_VEHICLE_SPEED_MAX_UMPS);
        if (v != ship) {
            st |= CM_ST_OUTPUT_SAT;
        }
    }
    out->seq = s ? s->seq : 0;
    out->payout_rate_cmd_umps = 0;
    out->vehicle_speed_cmd_umps = v;
    out->mode = CM_MODE_OFF;
    out->status = st;
    out->scope_goal_mm = 0;
    out->tension_goal_cn = 0;
    out->sheave_tension_cmd_dn = 0; /* rate mode: the drive follows the held 0 */
    out->drive_tension_mode = 0;
    out->status_ext = 0;
}
