/* The simulator's LCM receive path, as link_lcm.c's handler runs it on the
 * bytes of each CABLEMGR_COMMAND message: the generated decoder, the wire
 * mapping's validation (cm_lcm_command_from_msg) and the conversion to SI the
 * loop applies (cs_command_to_si). Input: records of [u16 length][bytes].
 * Oracles: an accepted message maps back to the very message; seq, status and
 * the watchdog flag fit cm_io.h; payout and vehicle speed inside the signal
 * ranges the CAN path enforces, mode <= 3, goals >= 0 (issue 11, "Out-of-range
 * LCM commands"); the SI values are finite. */
#include <math.h>
#include <string.h>

#include "cablemgr/cablemgr.h"
#include "cablesim/quantize.h"
#include "cmhost/cm_lcm.h"
#include "fuzz_util.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_in_t in = {data, size};
    while (fuzz_left(&in) >= 2) {
        size_t len = fuzz_u16(&in);
        if (len > fuzz_left(&in))
            len = fuzz_left(&in);
        const uint8_t *bytes = in.p;
        in.p += len;
        in.n -= len;
        cablemgr_command_t m;
        if (cablemgr_command_t_decode(bytes, 0, (int)len, &m) < 0)
            continue;
        uint64_t run_id;
        int watchdog;
        cm_can_ident_t ident;
        cm_command_t c;
        char err[160] = "";
        int r = cm_lcm_command_from_msg(&m, &run_id, &watchdog, &ident, &c, err, sizeof err);
        if (r != 0) {
            FUZZ_CHECK(err[0] != 0, "a refusal without a message");
            continue;
        }
        FUZZ_CHECK(watchdog == 0 || watchdog == 1, "watchdog %d", watchdog);
        cablemgr_command_t m2;
        cm_lcm_command_to_msg(run_id, watchdog, &ident, &c, &m2);
        FUZZ_CHECK(m2.run_id == m.run_id && m2.instance_id == m.instance_id &&
                       m2.params_digest == m.params_digest && m2.seq == m.seq && m2.watchdog == m.watchdog &&
                       m2.payout_rate_cmd_umps == m.payout_rate_cmd_umps &&
                       m2.vehicle_speed_cmd_umps == m.vehicle_speed_cmd_umps && m2.mode == m.mode &&
                       m2.status == m.status && m2.scope_goal_mm == m.scope_goal_mm &&
                       m2.tension_goal_cn == m.tension_goal_cn,
                   "an accepted command_t does not map back to itself");
        FUZZ_CHECK(c.payout_rate_cmd_umps >= CM_PAYOUT_RATE_MIN_UMPS &&
                       c.payout_rate_cmd_umps <= CM_PAYOUT_RATE_MAX_UMPS,
                   "payout %d accepted", c.payout_rate_cmd_umps);
        FUZZ_CHECK(c.vehicle_speed_cmd_umps >= CM_VEHICLE_SPEED_MIN_UMPS &&
                       c.vehicle_speed_cmd_umps <= CM_VEHICLE_SPEED_MAX_UMPS,
                   "vehicle speed %d accepted", c.vehicle_speed_cmd_umps);
        FUZZ_CHECK(c.mode <= CM_MODE_ESTOP, "mode %u accepted", c.mode);
        FUZZ_CHECK(c.scope_goal_mm >= 0 && c.tension_goal_cn >= 0, "negative goal accepted");
        cs_command_si_t si;
        cs_command_to_si(&c, &si);
        FUZZ_CHECK(isfinite(si.payout_rate_cmd_mps) && isfinite(si.vehicle_speed_cmd_mps) &&
                       isfinite(si.scope_goal_m) && isfinite(si.tension_goal_n),
                   "SI command not finite");
    }
    return 0;
}
