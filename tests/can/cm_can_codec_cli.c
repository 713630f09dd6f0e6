/* The firmware CAN codec over stdin/stdout, one request per line, so a test in
 * another language can check it against the DBC. The numbers are the cm_io.h
 * fields in the signal table's order (cm_signals.h, tools/can/cmcan.py's
 * SENSOR_FIELDS, OPERATOR_FIELDS, COMMAND_FIELDS):
 *   PS <sensor fields> <operator fields>
 *      -> "OK ID:HEX ..." (the frames of the tick) or "ERR range"
 *   PC <command fields> rej0..rej5
 *      -> "OK ID:HEX ..." (the controller's frames) or "ERR range"
 *   US ID:HEX ...   frames into a fresh controller receiver
 *      -> "TICK <the numbers of PS>" or "REJ <kind> <frame index>" or "NONE"
 *   UC ID:HEX ...   frames into a fresh ship receiver
 *      -> "TICK <command fields> HB r0..r5" or "REJ ..." or "NONE"
 *   DG FILE         a node config or scenario file read by cm_config_load
 *      -> "DIGEST xxxxxxxx" (cm_params_digest) or "ERR <the loader's message>"
 * A frame of another length is written ID:HEX with fewer or more bytes. The
 * numbers are the signal table's fields in its order (cm_signals.h; the test's
 * side is tools/can/cmcan.py's, read from the same table), so a new signal needs
 * nothing here. */
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cablemgr/cm_can.h"
#include "cablemgr/cm_digest.h"
#include "cmhost/cm_config.h"

/* The number of rows of a struct's list, and one row's value in or out. */
#define ONE(k, f, ...) +1
#define N_SIM (0 CM_SENSOR_SIGNALS(ONE) CM_OPERATOR_SIGNALS(ONE))
#define N_CMD (0 CM_COMMAND_SIGNALS(ONE))
#define TAKE(k, f, ...) k##_p->f = (__typeof__(k##_p->f))v[n++];
#define SHOW(k, f, ...) printf(" %lld", (long long)k##_p->f);

static const char *kind_name[CM_CAN_REJ_KINDS] = {"dlc", "crc", "counter", "range", "stale", "unknown"};

static int parse_ll(char **save, long long *v)
{
    char *tok = strtok_r(NULL, " \t\n", save);
    char *end;
    if (!tok) {
        return -1;
    }
    *v = strtoll(tok, &end, 0);
    return *end ? -1 : 0;
}

static int parse_frame(const char *tok, cm_can_frame_t *f)
{
    char *end;
    size_t n;
    unsigned long id = strtoul(tok, &end, 16);
    if (*end != ':' || id > 0x7FF) {
        return -1;
    }
    end++;
    n = strlen(end);
    if (n % 2 || n > 16) {
        return -1;
    }
    memset(f, 0, sizeof *f);
    f->id = (uint16_t)id;
    f->dlc = (uint8_t)(n / 2);
    for (size_t i = 0; i < n / 2; i++) {
        unsigned b;
        if (sscanf(end + 2 * i, "%2x", &b) != 1) {
            return -1;
        }
        f->data[i] = (uint8_t)b;
    }
    return 0;
}

static void print_frames(const cm_can_frame_t *f, unsigned n)
{
    printf("OK");
    for (unsigned i = 0; i < n; i++) {
        printf(" %03X:", f[i].id);
        for (unsigned b = 0; b < f[i].dlc; b++) {
            printf("%02X", f[i].data[b]);
        }
    }
    printf("\n");
}

int main(void)
{
    char line[1024];
    while (fgets(line, sizeof line, stdin)) {
        char *save;
        char *cmd = strtok_r(line, " \t\n", &save);
        long long v[N_SIM > N_CMD + CM_CAN_REJ_KINDS ? N_SIM : N_CMD + CM_CAN_REJ_KINDS];
        int n = 0;
        if (!cmd) {
            continue;
        }
        if (!strcmp(cmd, "PS") || !strcmp(cmd, "PC")) {
            int want = !strcmp(cmd, "PS") ? N_SIM : N_CMD + CM_CAN_REJ_KINDS;
            cm_can_tx_t tx;
            while (n < want && parse_ll(&save, &v[n]) == 0) {
                n++;
            }
            if (n != want) {
                printf("ERR syntax\n");
            } else if (!strcmp(cmd, "PS")) {
                cm_sensor_t s, *sensor_p = &s;
                cm_operator_t op, *operator_p = &op;
                n = 0;
                CM_SENSOR_SIGNALS(TAKE)
                CM_OPERATOR_SIGNALS(TAKE)
                cm_can_frame_t f[CM_CAN_SIM_FRAMES];
                cm_can_tx_init(&tx);
                if (cm_can_encode_sim(&tx, &s, &op, 0u, f) != 0) {
                    printf("ERR range\n");
                } else {
                    print_frames(f, CM_CAN_SIM_FRAMES);
                }
            } else {
                cm_command_t c, *command_p = &c;
                n = 0;
                CM_COMMAND_SIGNALS(TAKE)
                uint32_t rej[CM_CAN_REJ_KINDS];
                /* tools/can/cmcan.py's defaults for a scripted controller */
                const cm_can_ident_t ident = {0x00C0FFEEu, 0u};
                cm_can_frame_t f[CM_CAN_CTRL_FRAMES];
                for (int k = 0; k < CM_CAN_REJ_KINDS; k++) {
                    rej[k] = (uint32_t)v[N_CMD + k];
                }
                cm_can_tx_init(&tx);
                if (cm_can_encode_ctrl(&tx, &c, 0, &ident, rej, f) != 0) {
                    printf("ERR range\n");
                } else {
                    print_frames(f, CM_CAN_CTRL_FRAMES);
                }
            }
        } else if (!strcmp(cmd, "US") || !strcmp(cmd, "UC")) {
            int ctrl = !strcmp(cmd, "US");
            cm_can_ctrl_rx_t crx;
            cm_can_sim_rx_t srx;
            cm_sensor_t s;
            cm_operator_t op;
            cm_command_t c;
            int result = 0, idx = 0, bad = 0, got_cmd = 0;
            enum cm_can_reject why = CM_CAN_REJ_KINDS;
            char *tok;
            cm_can_ctrl_rx_init(&crx);
            cm_can_sim_rx_init(&srx);
            while ((tok = strtok_r(NULL, " \t\n", &save)) != NULL) {
                cm_can_frame_t f;
                if (parse_frame(tok, &f) != 0) {
                    bad = 1;
                    break;
                }
                result = ctrl ? cm_can_ctrl_rx(&crx, &f, &s, &op, &why) : cm_can_sim_rx(&srx, &f, &c, &why);
                if (result == CM_CAN_RX_REJECTED) {
                    break;
                }
                got_cmd |= !ctrl && result == CM_CAN_RX_TICK;
                idx++;
                if (result == CM_CAN_RX_TICK && ctrl) {
                    break;
                }
            }
            if (bad) {
                printf("ERR syntax\n");
            } else if (result == CM_CAN_RX_REJECTED) {
                printf("REJ %s %d\n", kind_name[why], idx);
            } else if (ctrl && result == CM_CAN_RX_TICK) {
                const cm_sensor_t *sensor_p = &s;
                const cm_operator_t *operator_p = &op;
                printf("TICK");
                CM_SENSOR_SIGNALS(SHOW)
                CM_OPERATOR_SIGNALS(SHOW)
                printf("\n");
            } else if (!ctrl && got_cmd) {
                const cm_command_t *command_p = &c;
                printf("TICK");
                CM_COMMAND_SIGNALS(SHOW)
                printf(" HB");
                for (int k = 0; k < CM_CAN_REJ_KINDS; k++) {
                    printf(" %u", srx.peer_rejects[k]);
                }
                printf("\n");
            } else {
                printf("NONE\n");
            }
        } else if (!strcmp(cmd, "DG")) {
            char *path = strtok_r(NULL, "\n", &save);
            cm_params_t p = CM_PARAMS_DEFAULT;
            char err[512];
            if (!path || cm_config_load(path, &p, err, sizeof err) != 0) {
                printf("ERR %s\n", path ? err : "no file");
            } else {
                printf("DIGEST %08" PRIx32 "\n", cm_params_digest(&p));
            }
        } else {
            printf("ERR syntax\n");
        }
        fflush(stdout);
    }
    return 0;
}
