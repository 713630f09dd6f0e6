/* Bit fields and the CRC of the CAN codec. */
#include "cablemgr/cm_can.h"

/* Total on any (start, len), for the tools and tests that call these with
 * their own fields: a field is at most 32 bits (the value's width), and the
 * bits past bit 63 of the frame are neither read (they read as 0) nor
 * written. */
#define FIELD_MAX_BITS 32u
#define FRAME_BITS 64u

uint32_t cm_can_get_bits(const uint8_t data[8], unsigned start, unsigned len)
{
    uint32_t v = 0;
    unsigned i;
    for (i = 0; i < len && i < FIELD_MAX_BITS && start < FRAME_BITS - i; i++) {
        unsigned b = start + i;
        v |= (uint32_t)((data[b >> 3] >> (b & 7u)) & 1u) << i;
    }
    return v;
}

int32_t cm_can_get_sbits(const uint8_t data[8], unsigned start, unsigned len)
{
    uint32_t v = cm_can_get_bits(data, start, len);
    uint32_t sign;
    if (len == 0u) {
        return 0;
    }
    sign = (uint32_t)1 << ((len < FIELD_MAX_BITS ? len : FIELD_MAX_BITS) - 1u);
    /* Two's complement sign extension without implementation-defined
     * conversions: v - 2 sign = -(~v & (sign - 1)) - 1, whose negated part is
     * below 2^31 (a 32-bit field holding INT32_MIN included). */
    if (v & sign) {
        return -(int32_t)(~v & (sign - 1u)) - 1;
    }
    return (int32_t)v;
}

void cm_can_put_bits(uint8_t data[8], unsigned start, unsigned len, uint32_t value)
{
    unsigned i;
    for (i = 0; i < len && i < FIELD_MAX_BITS && start < FRAME_BITS - i; i++) {
        unsigned b = start + i;
        uint8_t m = (uint8_t)(1u << (b & 7u));
        if ((value >> i) & 1u) {
            data[b >> 3] = (uint8_t)(data[b >> 3] | m);
        } else {
            data[b >> 3] = (uint8_t)(data[b >> 3] & (uint8_t)~m);
        }
    }
}

uint8_t cm_can_crc8(const uint8_t *bytes, uint32_t len)
{
    uint8_t crc = 0xFFu;
    uint32_t i;
    for (i = 0; i < len; i++) {
        unsigned bit;
        crc = (uint8_t)(crc ^ bytes[i]);
        for (bit = 0; bit < 8u; bit++) {
            crc = (crc & 0x80u) ? (uint8_t)((crc << 1) ^ 0x1Du) : (uint8_t)(crc << 1);
        }
    }
    return (uint8_t)(crc ^ 0xFFu);
}

uint8_t cm_can_frame_crc(const cm_can_frame_t *f)
{
    uint8_t buf[9];
    unsigned i;
    /* The identifier is part of the protected data (E2E Data ID), so a frame
     * delivered under the wrong ID fails the CRC. */
    buf[0] = (uint8_t)(f->id & 0xFFu);
    buf[1] = (uint8_t)(f->id >> 8);
    for (i = 1; i < 8u; i++) {
        buf[i + 1u] = f->data[i];
    }
    return cm_can_crc8(buf, 9u);
}
