/* The PIL line layer both ends run (firmware/port/cortex-m/cm_pil_proto.c:
 * the image's receive interrupt and the simulator's link_pil.c read the same
 * SLCAN lines through it) on any byte stream: split at "\r" as both ends do
 * (a line over CM_SLCAN_LINE_MAX is dropped whole), each line through
 * cm_slcan_parse, an accepted frame into both CAN receivers (the image's
 * cm_can_ctrl_rx, the link's cm_can_sim_rx) and, for PilDiag, through
 * cm_pil_diag_decode. Oracles: a line is accepted exactly when it is the
 * canonical formatting of its frame (hex digits in either case), so a frame
 * formatted and parsed again is the same frame; a decoded PilDiag encodes
 * back (same counter) to the very frame; the receivers stay within their
 * documented results. */
#include <ctype.h>
#include <string.h>

#include "cablemgr/cm_can.h"
#include "cmpil/cm_pil_proto.h"
#include "fuzz_util.h"

static int same_ignoring_case(const char *a, const char *b, unsigned n)
{
    for (unsigned i = 0; i < n; i++)
        if (toupper((unsigned char)a[i]) != toupper((unsigned char)b[i]))
            return 0;
    return 1;
}

static void one_line(const char *line, unsigned len, cm_can_ctrl_rx_t *crx, cm_can_sim_rx_t *srx)
{
    cm_can_frame_t f;
    memset(&f, 0xA5, sizeof f);
    if (cm_slcan_parse(line, len, &f) != 0)
        return;
    FUZZ_CHECK(f.id <= 0x7FFu && f.dlc <= 8u, "parsed id 0x%x dlc %u", f.id, f.dlc);
    char again[CM_SLCAN_FRAME_LEN];
    unsigned n = cm_slcan_format(&f, again);
    FUZZ_CHECK(n == len + 1u && again[n - 1] == '\r' && same_ignoring_case(again, line, len),
               "an accepted line of %u bytes is not its frame's formatting", len);
    cm_can_frame_t g;
    FUZZ_CHECK(cm_slcan_parse(again, n - 1u, &g) == 0 && g.id == f.id && g.dlc == f.dlc &&
                   memcmp(g.data, f.data, f.dlc) == 0,
               "a formatted frame does not parse back to itself");
    if (f.id == CM_PIL_ID_DIAG) {
        cm_pil_diag_t d;
        if (cm_pil_diag_decode(&f, &d) == 0) {
            uint8_t counter = (uint8_t)(f.data[1] & 0x0Fu);
            cm_can_frame_t e;
            cm_pil_diag_encode(&d, &counter, &e);
            FUZZ_CHECK(e.id == f.id && e.dlc == f.dlc && memcmp(e.data, f.data, 8) == 0,
                       "a decoded PilDiag does not encode back to its frame");
        }
        return;
    }
    cm_sensor_t s;
    cm_operator_t op;
    cm_command_t c;
    int r = cm_can_ctrl_rx(crx, &f, &s, &op, NULL);
    FUZZ_CHECK(r == CM_CAN_RX_TICK || r == CM_CAN_RX_ACCEPTED || r == CM_CAN_RX_REJECTED, "ctrl rx %d", r);
    r = cm_can_sim_rx(srx, &f, &c, NULL);
    FUZZ_CHECK(r == CM_CAN_RX_TICK || r == CM_CAN_RX_ACCEPTED || r == CM_CAN_RX_REJECTED, "sim rx %d", r);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static cm_can_ctrl_rx_t crx; /* as the image holds it: static */
    static cm_can_sim_rx_t srx;
    cm_can_ctrl_rx_init(&crx);
    cm_can_sim_rx_init(&srx);
    char line[CM_SLCAN_LINE_MAX];
    unsigned len = 0;
    int overflow = 0;
    for (size_t i = 0; i < size; i++) {
        const char b = (char)data[i];
        if (b == '\r') {
            if (!overflow)
                one_line(line, len, &crx, &srx);
            len = 0;
            overflow = 0;
        } else if (len < sizeof line) {
            line[len++] = b;
        } else {
            overflow = 1;
        }
    }
    return 0;
}
