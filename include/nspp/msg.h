/// @file msg.h
/// The peer message: what every robot broadcasts each control tick so that the other
/// robots can plan around it (docs/agent.md "Message format"), and its fixed wire format.
///
/// Wire format, version 1: NSPP_MSG_BYTES = 32 bytes, little-endian, fixed point.
///
/// | offset | size | field        | encoding                                   | range                     |
/// |-------:|-----:|--------------|--------------------------------------------|---------------------------|
/// |      0 |    1 | version      | NSPP_MSG_VERSION (1)                       | 1                         |
/// |      1 |    1 | flags        | bits 0-2 state, bit 3 yielding, 4-7 zero   | state < 6                 |
/// |      2 |    2 | priority     | u16                                        | 1 ... 65 535              |
/// |      4 |    4 | stamp        | u32, ms                                    | 0 ... 4 294 967.295 s     |
/// |      8 |    4 | x            | i32, 1/65 536 px (Q16.16)                  | (-32 768, 32 768) px      |
/// |     12 |    4 | y            | i32, 1/65 536 px                           | (-32 768, 32 768) px      |
/// |     16 |    2 | heading      | i16, pi/32 768 rad (-32 768 is +pi)        | (-pi, pi]                 |
/// |     18 |    2 | v            | i16, 1/32 px/s, rounded away from zero     | [-1 023.9, 1 023.9] px/s  |
/// |     20 |    2 | w            | i16, 1/1 024 rad/s, away from zero, clamped| [-31.99, 31.99] rad/s     |
/// |     22 |    2 | radius       | u16, 1/256 px                              | (0, 255.99] px            |
/// |     24 |    2 | waits_for    | u16 priority, 0 = none                     | 0 ... 65 535, != priority |
/// |     26 |    2 | legs_done    | u16                                        | 0 ... 65 535              |
/// |     28 |    2 | yield_left   | u16, ms                                    | 0 ... 65.535 s            |
/// |     30 |    2 | crc          | CRC-16/CCITT-FALSE of bytes 0 ... 29       |                           |
///
/// Speeds are rounded away from zero so that a robot that moves never reads as stopped;
/// w is clamped to its range; every other field is rounded to nearest. The CRC detects every single-bit flip and
/// every burst of up to 16 bits. Every float field of a float32 pose of an 880 px map is
/// carried within 2^-17 px (positions of 128 px and more exactly).
#ifndef NSPP_MSG_H
#define NSPP_MSG_H

#include <stddef.h>
#include <stdint.h>

#include <nspp/types.h>

/// Bytes of one encoded message.
#define NSPP_MSG_BYTES 32
/// Wire format version written in byte 0; any other version is rejected.
#define NSPP_MSG_VERSION 1
/// Largest |x|, |y| the message carries, px (exclusive).
#define NSPP_MSG_MAX_COORD_PX 32767.99f
/// Largest |v| the message carries, px/s.
#define NSPP_MSG_MAX_SPEED_PX_S 1023.96875f
/// Largest |w| the message carries, rad/s (a faster turn is sent as this: w only informs).
#define NSPP_MSG_MAX_RATE_RAD_S 31.999f
/// Largest radius the message carries, px.
#define NSPP_MSG_MAX_RADIUS_PX 255.996f
/// Largest time stamp, s.
#define NSPP_MSG_MAX_STAMP_S 4294967.0f
/// Largest remaining yield time, s.
#define NSPP_MSG_MAX_YIELD_S 65.535f

/// What a robot is doing after a step (broadcast in the flags byte).
typedef enum nspp_robot_state {
    NSPP_ROBOT_DRIVING = 0,   ///< forward mode (mode 2)
    NSPP_ROBOT_ROTATING,      ///< rotation mode (mode 1)
    NSPP_ROBOT_WAIT_SECTOR,   ///< stopped: a lower-priority robot is in its sector (Eq. 6)
    NSPP_ROBOT_WAIT_ROUTE,    ///< stopped: no route in its view this tick
    NSPP_ROBOT_YIELDING,      ///< resolving a waiting chain
    NSPP_ROBOT_ARRIVED        ///< all legs done
} nspp_robot_state;

/// Number of robot states (for tables).
#define NSPP_ROBOT_STATE_COUNT 6

/// Name of a robot state ("driving", "rotating", "wait-sector", ...). Never NULL.
const char *nspp_robot_state_str(nspp_robot_state s);

/// One robot's broadcast, decoded (floats in the units of the library).
typedef struct nspp_peer_msg {
    int priority;            ///< path priority of the sender, 1 = highest; 1 ... 65 535
    float stamp_s;           ///< sender's time of the pose, s (ms resolution)
    nspp_vec pos;            ///< centre, px
    float heading_rad;       ///< heading, rad, (-pi, pi]
    float v_px_s;            ///< forward speed (vr + vl) / 2 of its last wheels, px/s
    float w_rad_s;           ///< turn rate (vr - vl) / (2 l) of its last wheels, rad/s
    float radius_px;         ///< body radius, px (> 0)
    nspp_robot_state state;  ///< state after its last step
    bool yielding;           ///< resolving a waiting chain (its sector is a contact guard)
    int waits_for;           ///< priority of the robot it waits for (sector cause, or the nearest
                             ///< higher robot when it has no route); 0 = none
    int legs_done;           ///< legs finished (round trips: 2 per trip)
    float yield_left_s;      ///< time left of its current yield, s (0 when not yielding)
} nspp_peer_msg;

/// Encode m into buf[0 .. NSPP_MSG_BYTES-1] (the table above). buf_len >= NSPP_MSG_BYTES.
/// Returns NSPP_OK; NSPP_ERR_INVALID when a field is not finite or outside its range
/// (priority, state, waits_for == priority, ...) or buf_len is too small: buf unchanged.
/// m, buf non-NULL. O(NSPP_MSG_BYTES).
nspp_status nspp_msg_encode(const nspp_peer_msg *m, uint8_t *buf, size_t buf_len);

/// Decode buf[0 .. len-1]: exactly NSPP_MSG_BYTES bytes of version NSPP_MSG_VERSION with a
/// matching CRC and every field in range. Returns NSPP_OK; NSPP_ERR_INVALID for any other
/// bytes (wrong length, version, CRC, reserved bits, state, priority 0, radius 0, a robot
/// waiting for itself): *out unchanged. Never reads past len. out non-NULL; buf may be
/// NULL only when len is 0. O(NSPP_MSG_BYTES).
nspp_status nspp_msg_decode(const uint8_t *buf, size_t len, nspp_peer_msg *out);

/// CRC-16/CCITT-FALSE (polynomial 0x1021, initial value 0xFFFF, no reflection, no final
/// xor) of buf[0 .. len-1]; "123456789" gives 0x29B1. O(len).
uint16_t nspp_msg_crc16(const uint8_t *buf, size_t len);

#endif /* NSPP_MSG_H */
