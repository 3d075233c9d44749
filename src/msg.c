/* The peer message and its 32-byte wire format (see include/nspp/msg.h). */
#include <math.h>

#include <nspp/msg.h>

#include "nspp_math.h"

/* Fixed-point scales of the wire fields (msg.h table). */
#define MSG_POS_SCALE 65536.0f                  /* Q16.16 px */
#define MSG_HEADING_SCALE (32768.0f / NSPP_PI)  /* i16 per rad */
#define MSG_SPEED_SCALE 32.0f                   /* 1/32 px/s */
#define MSG_RATE_SCALE 1024.0f                  /* 1/1024 rad/s */
#define MSG_RADIUS_SCALE 256.0f                 /* 1/256 px */
#define MSG_MS_SCALE 1000.0f                    /* ms */

#define MSG_FLAG_STATE 0x07u
#define MSG_FLAG_YIELDING 0x08u
#define MSG_FLAG_RESERVED 0xF0u

const char *nspp_robot_state_str(nspp_robot_state s)
{
    switch (s) {
    case NSPP_ROBOT_DRIVING: return "driving";
    case NSPP_ROBOT_ROTATING: return "rotating";
    case NSPP_ROBOT_WAIT_SECTOR: return "wait-sector";
    case NSPP_ROBOT_WAIT_ROUTE: return "wait-route";
    case NSPP_ROBOT_YIELDING: return "yielding";
    case NSPP_ROBOT_ARRIVED: return "arrived";
    }
    return "unknown";
}

uint16_t nspp_msg_crc16(const uint8_t *buf, size_t len)
{
    uint16_t crc = 0xFFFFu;
    for (size_t k = 0; k < len; k++) {
        crc = (uint16_t)((uint32_t)crc ^ ((uint32_t)buf[k] << 8));
        for (int b = 0; b < 8; b++)
            crc = (crc & 0x8000u) ? (uint16_t)(((uint32_t)crc << 1) ^ 0x1021u) : (uint16_t)((uint32_t)crc << 1);
    }
    return crc;
}

/* |x| <= lim; false for NaN. */
static bool within(float x, float lim)
{
    return fabsf(x) <= lim;
}

static void put_u16(uint8_t *b, uint32_t v)
{
    b[0] = (uint8_t)(v & 0xFFu);
    b[1] = (uint8_t)((v >> 8) & 0xFFu);
}

static uint32_t get_u16(const uint8_t *b)
{
    return (uint32_t)b[0] | ((uint32_t)b[1] << 8);
}

static uint32_t get_u32(const uint8_t *b)
{
    return get_u16(b) | (get_u16(b + 2) << 16);
}

/* Two's complement of a 16/32-bit field without implementation-defined conversions. */
static int32_t s16_of(uint32_t u)
{
    return u >= 0x8000u ? (int32_t)u - 65536 : (int32_t)u;
}

static int32_t s32_of(uint32_t u)
{
    return u >= 0x80000000u ? -(int32_t)(~u) - 1 : (int32_t)u;
}

/* x in units of 1/scale, rounded to nearest. */
static int32_t fixed(float x, float scale)
{
    return nspp_roundi(x * scale);
}

/* Magnitude rounded up: a speed that is not zero never encodes as zero. */
static int32_t away_from_zero(float x, float scale)
{
    const int32_t q = nspp_ceili(fabsf(x) * scale);
    return x < 0.0f ? -q : q;
}

nspp_status nspp_msg_encode(const nspp_peer_msg *m, uint8_t *buf, size_t buf_len)
{
    NSPP_ASSERT(m != NULL);
    NSPP_ASSERT(buf != NULL);
    if (buf_len < NSPP_MSG_BYTES)
        return NSPP_ERR_INVALID;
    /* Every comparison is false for NaN, and an infinity is out of every range. */
    if (m->priority < 1 || m->priority > 65535 || (unsigned)m->waits_for > 65535u || m->waits_for == m->priority ||
        (unsigned)m->legs_done > 65535u || (unsigned)m->state >= (unsigned)NSPP_ROBOT_STATE_COUNT)
        return NSPP_ERR_INVALID;
    if (!within(m->pos.x, NSPP_MSG_MAX_COORD_PX) || !within(m->pos.y, NSPP_MSG_MAX_COORD_PX) ||
        !within(m->heading_rad, NSPP_PI) || !within(m->v_px_s, NSPP_MSG_MAX_SPEED_PX_S) || !(m->w_rad_s == m->w_rad_s) ||
        !(m->radius_px > 0.0f && m->radius_px <= NSPP_MSG_MAX_RADIUS_PX) ||
        !(m->stamp_s >= 0.0f && m->stamp_s <= NSPP_MSG_MAX_STAMP_S) ||
        !(m->yield_left_s >= 0.0f && m->yield_left_s <= NSPP_MSG_MAX_YIELD_S))
        return NSPP_ERR_INVALID;
    const int32_t radius = fixed(m->radius_px, MSG_RADIUS_SCALE);
    if (radius < 1)
        return NSPP_ERR_INVALID;
    int32_t heading = fixed(m->heading_rad, MSG_HEADING_SCALE);
    if (heading > 32767) /* +pi */
        heading = -32768;
    if (heading < -32768)
        heading = -32768;

    /* Fully checked: write. */
    buf[0] = NSPP_MSG_VERSION;
    buf[1] = (uint8_t)(((uint32_t)m->state & MSG_FLAG_STATE) | (m->yielding ? MSG_FLAG_YIELDING : 0u));
    const uint32_t stamp = (uint32_t)(m->stamp_s * MSG_MS_SCALE + 0.5f);
    const uint32_t x = (uint32_t)fixed(m->pos.x, MSG_POS_SCALE), y = (uint32_t)fixed(m->pos.y, MSG_POS_SCALE);
    const float w = nspp_maxf(-NSPP_MSG_MAX_RATE_RAD_S, nspp_minf(NSPP_MSG_MAX_RATE_RAD_S, m->w_rad_s));
    /* Bytes 2 ... 29 as 16-bit words, little-endian (a 32-bit field low word first):
     * one store loop instead of one inlined store pair per field. */
    const uint32_t word[14] = {(uint32_t)m->priority,
                               stamp,
                               stamp >> 16,
                               x,
                               x >> 16,
                               y,
                               y >> 16,
                               (uint32_t)heading,
                               (uint32_t)away_from_zero(m->v_px_s, MSG_SPEED_SCALE),
                               (uint32_t)away_from_zero(w, MSG_RATE_SCALE),
                               (uint32_t)radius,
                               (uint32_t)m->waits_for,
                               (uint32_t)m->legs_done,
                               (uint32_t)fixed(m->yield_left_s, MSG_MS_SCALE)};
    for (int k = 0; k < 14; k++)
        put_u16(buf + 2 + 2 * k, word[k] & 0xFFFFu);
    put_u16(buf + 30, nspp_msg_crc16(buf, NSPP_MSG_BYTES - 2));
    return NSPP_OK;
}

nspp_status nspp_msg_decode(const uint8_t *buf, size_t len, nspp_peer_msg *out)
{
    NSPP_ASSERT(out != NULL);
    NSPP_ASSERT(buf != NULL || len == 0);
    if (len != NSPP_MSG_BYTES || buf[0] != NSPP_MSG_VERSION)
        return NSPP_ERR_INVALID;
    if (get_u16(buf + 30) != nspp_msg_crc16(buf, NSPP_MSG_BYTES - 2))
        return NSPP_ERR_INVALID;
    const uint32_t flags = buf[1];
    const uint32_t state = flags & MSG_FLAG_STATE;
    const uint32_t priority = get_u16(buf + 2), waits_for = get_u16(buf + 24), radius = get_u16(buf + 22);
    if ((flags & MSG_FLAG_RESERVED) != 0 || state >= NSPP_ROBOT_STATE_COUNT || priority == 0 || radius == 0 ||
        waits_for == priority)
        return NSPP_ERR_INVALID;
    const int32_t heading = s16_of(get_u16(buf + 16));

    nspp_peer_msg m;
    m.priority = (int)priority;
    m.stamp_s = (float)get_u32(buf + 4) / MSG_MS_SCALE;
    m.pos.x = (float)s32_of(get_u32(buf + 8)) / MSG_POS_SCALE;
    m.pos.y = (float)s32_of(get_u32(buf + 12)) / MSG_POS_SCALE;
    m.heading_rad = heading == -32768 ? NSPP_PI : (float)heading / MSG_HEADING_SCALE;
    m.v_px_s = (float)s16_of(get_u16(buf + 18)) / MSG_SPEED_SCALE;
    m.w_rad_s = (float)s16_of(get_u16(buf + 20)) / MSG_RATE_SCALE;
    m.radius_px = (float)radius / MSG_RADIUS_SCALE;
    m.state = (nspp_robot_state)state;
    m.yielding = (flags & MSG_FLAG_YIELDING) != 0;
    m.waits_for = (int)waits_for;
    m.legs_done = (int)get_u16(buf + 26);
    m.yield_left_s = (float)get_u16(buf + 28) / MSG_MS_SCALE;
    *out = m;
    return NSPP_OK;
}
