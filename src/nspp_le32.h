/* Internal helpers of the library's blobs (the compiled roadmap in src/roadmap.c, the
 * compiled floor in src/planner.c; not installed, not public API): 32-bit little-endian
 * words and the bit patterns of floats, whatever the host's byte order. */
#ifndef NSPP_LE32_H
#define NSPP_LE32_H

#include <stdint.h>

static inline void nspp_le32_put(uint8_t *b, uint32_t v)
{
    b[0] = (uint8_t)v;
    b[1] = (uint8_t)(v >> 8);
    b[2] = (uint8_t)(v >> 16);
    b[3] = (uint8_t)(v >> 24);
}

static inline uint32_t nspp_le32_get(const uint8_t *b)
{
    return (uint32_t)b[0] | (uint32_t)b[1] << 8 | (uint32_t)b[2] << 16 | (uint32_t)b[3] << 24;
}

static inline uint32_t nspp_f32_bits(float f)
{
    union { float f; uint32_t u; } c = {f};
    return c.u;
}

static inline float nspp_bits_f32(uint32_t u)
{
    union { uint32_t u; float f; } c = {u};
    return c.f;
}

#endif
