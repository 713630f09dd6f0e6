/* One parameter set per run: a digest of the controller parameters that both
 * ends of a link exchange, and the canonical listing it is computed from (so
 * that a mismatch can be explained key by key).
 *
 * Canonical form: every item below as a 32-bit two's-complement integer,
 * little-endian, in this order: the rows of the parameter table (CM_PARAMS,
 * cm_params.h) in its order, the five goal table counts, then the used entries of speed_mmps,
 * depth_cm, lateral_dm, scope_mm and tension_cn. Padding, unused table slots,
 * the compiler and the byte order of the machine do not enter it. The digest
 * is CRC-32 (IEEE 802.3: reflected polynomial 0xEDB88320, init and xor-out
 * 0xFFFFFFFF) over those bytes. C99, freestanding. */
#ifndef CABLEMGR_CM_DIGEST_H
#define CABLEMGR_CM_DIGEST_H

#include <stdint.h>

#include "cablemgr/cm_params.h"

/* index passed for a scalar item */
#define CM_PARAMS_SCALAR 0xFFFFu

/* Called once per canonical item: name is the cm_params_t field ("kt_nmps_per_n",
 * "goal.scope_mm"), index its array index or CM_PARAMS_SCALAR. */
typedef void (*cm_params_visit_fn)(void *ctx, const char *name, unsigned index, int32_t value);

/* Visits the canonical items of p in order; returns their number. Counts
 * above a table's capacity are visited as given but only the capacity's
 * entries are read. */
unsigned cm_params_visit(const cm_params_t *p, cm_params_visit_fn fn, void *ctx);

/* CRC-32 of the canonical form of p. */
uint32_t cm_params_digest(const cm_params_t *p);

/* CRC-32 (IEEE) of len bytes, continuing from crc (start with 0). */
uint32_t cm_crc32(uint32_t crc, const uint8_t *bytes, uint32_t len);

#endif
