/* SLCAN lines and the PIL diagnostic frame (cm_pil_proto.h). */
#include "cmpil/cm_pil_proto.h"

static const char hex[] = "0123456789ABCDEF";

static int nibble(char c)
{
    if (c >= '0' && c <= '9') {
        return c - '0';
    }
    if (c >= 'A' && c <= 'F') {
        return c - 'A' + 10;
    }
    if (c >= 'a' && c <= 'f') {
        return c - 'a' + 10;
    }
    return -1;
}

unsigned cm_slcan_format(const cm_can_frame_t *f, char out[CM_SLCAN_FRAME_LEN])
{
    unsigned n = 0, i, dlc = f->dlc > 8u ? 8u : f->dlc;
    out[n++] = 't';
    out[n++] = hex[(f->id >> 8) & 0x7u];
    out[n++] = hex[(f->id >> 4) & 0xFu];
    out[n++] = hex[f->id & 0xFu];
    out[n++] = (char)('0' + dlc);
    for (i = 0; i < dlc; i++) {
        out[n++] = hex[f->data[i] >> 4];
        out[n++] = hex[f->data[i] & 0xFu];
    }
    out[n++] = '\r';
    return n;
}

int cm_slcan_parse(const char *line, unsigned len, cm_can_frame_t *f)
{
    unsigned i, dlc;
    int id = 0;
    if (len < 5u || line[0] != 't') {
        return -1;
    }
    for (i = 1; i < 4u; i++) {
        int v = nibble(line[i]);
        if (v < 0) {
            return -1;
        }
        id = id * 16 + v;
    }
    if (id > 0x7FF || line[4] < '0' || line[4] > '8') {
        return -1;
    }
    dlc = (unsigned)(line[4] - '0');
    if (len != 5u + 2u * dlc) {
        return -1;
    }
    for (i = 0; i < 8u; i++) {
        f->data[i] = 0;
    }
    for (i = 0; i < dlc; i++) {
        int hi = nibble(line[5u + 2u * i]), lo = nibble(line[6u + 2u * i]);
        if (hi < 0 || lo < 0) {
            return -1;
        }
        f->data[i] = (uint8_t)(hi * 16 + lo);
    }
    f->id = (uint16_t)id;
    f->dlc = (uint8_t)dlc;
    return 0;
}

static uint32_t sat(uint32_t v, uint32_t max)
{
    return v > max ? max : v;
}

void cm_pil_diag_encode(const cm_pil_diag_t *d, uint8_t *counter, cm_can_frame_t *f)
{
    unsigned i;
    for (i = 0; i < 8u; i++) {
        f->data[i] = 0;
    }
    f->id = CM_PIL_ID_DIAG;
    f->dlc = CM_CAN_DLC;
    cm_can_put_bits(f->data, 8, 4, *counter);
    cm_can_put_bits(f->data, 12, 4, d->seq & 0xFu);
    cm_can_put_bits(f->data, 16, 24, sat(d->step_ticks, 0xFFFFFFu));
    cm_can_put_bits(f->data, 40, 16, sat(d->line_rejects, 0xFFFFu));
    cm_can_put_bits(f->data, 56, 8, sat(d->watchdog_episodes, 0xFFu));
    *counter = (uint8_t)((*counter + 1u) & 0xFu);
    f->data[0] = cm_can_frame_crc(f);
}

int cm_pil_diag_decode(const cm_can_frame_t *f, cm_pil_diag_t *d)
{
    if (f->id != CM_PIL_ID_DIAG || f->dlc != CM_CAN_DLC || cm_can_frame_crc(f) != f->data[0]) {
        return -1;
    }
    d->seq = cm_can_get_bits(f->data, 12, 4);
    d->step_ticks = cm_can_get_bits(f->data, 16, 24);
    d->line_rejects = cm_can_get_bits(f->data, 40, 16);
    d->watchdog_episodes = cm_can_get_bits(f->data, 56, 8);
    return 0;
}
