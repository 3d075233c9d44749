/* Cortex-M4F port of the message tests: round trip at the range ends, every single-bit
 * flip and every truncation rejected with the output unchanged (same bytes on both
 * targets: little-endian by construction, not by the host's layout). */
#include <string.h>

#include <nspp/msg.h>

#include "fw_test.h"

static nspp_peer_msg base(void)
{
    nspp_peer_msg m;
    memset(&m, 0, sizeof m);
    m.priority = 8;
    m.stamp_s = 1.52f;
    m.pos = (nspp_vec){782.0f, 60.25f};
    m.heading_rad = 0.5f * NSPP_PI;
    m.v_px_s = 100.0f;
    m.w_rad_s = -5.0f;
    m.radius_px = 20.0f;
    m.state = NSPP_ROBOT_YIELDING;
    m.yielding = true;
    m.waits_for = 3;
    m.legs_done = 1;
    m.yield_left_s = 2.962f;
    return m;
}

static void test_msg_round_trip_and_layout(void)
{
    nspp_peer_msg m = base(), out;
    uint8_t b[NSPP_MSG_BYTES];
    FW_CHECK_STATUS(nspp_msg_encode(&m, b, sizeof b), NSPP_OK);
    FW_CHECK_EQ(b[0], NSPP_MSG_VERSION);
    FW_CHECK_EQ(b[2], 8);
    FW_CHECK_EQ(b[10], 0x0E); /* x = 782 px = 0x030E0000 in Q16.16 */
    FW_CHECK_EQ(b[11], 0x03);
    FW_CHECK_STATUS(nspp_msg_decode(b, sizeof b, &out), NSPP_OK);
    FW_CHECK(out.pos.x == m.pos.x && out.pos.y == m.pos.y);
    FW_CHECK_EQ(out.priority, 8);
    FW_CHECK_EQ(out.state, NSPP_ROBOT_YIELDING);
    FW_CHECK_EQ(out.waits_for, 3);
    FW_CHECK_NEAR(out.heading_rad, m.heading_rad, 1e-4f);
    FW_CHECK_NEAR(out.v_px_s, 100.0f, 1.0f / 32.0f);
    FW_CHECK_NEAR(out.yield_left_s, 2.962f, 0.001f);
    m.priority = 65535;
    m.pos = (nspp_vec){-NSPP_MSG_MAX_COORD_PX, NSPP_MSG_MAX_COORD_PX};
    m.v_px_s = -NSPP_MSG_MAX_SPEED_PX_S;
    m.radius_px = NSPP_MSG_MAX_RADIUS_PX;
    m.heading_rad = -NSPP_PI;
    FW_CHECK_STATUS(nspp_msg_encode(&m, b, sizeof b), NSPP_OK);
    FW_CHECK_STATUS(nspp_msg_decode(b, sizeof b, &out), NSPP_OK);
    FW_CHECK_EQ(out.priority, 65535);
    FW_CHECK_NEAR(out.pos.x, -NSPP_MSG_MAX_COORD_PX, 0.01f);
    FW_CHECK_NEAR(out.v_px_s, -NSPP_MSG_MAX_SPEED_PX_S, 0.04f);
    FW_CHECK_NEAR(out.heading_rad, NSPP_PI, 1e-4f);
    m.priority = 0;
    FW_CHECK_STATUS(nspp_msg_encode(&m, b, sizeof b), NSPP_ERR_INVALID);
}

static void test_msg_flips_and_truncations_rejected(void)
{
    const nspp_peer_msg m = base();
    uint8_t b[NSPP_MSG_BYTES];
    FW_CHECK_STATUS(nspp_msg_encode(&m, b, sizeof b), NSPP_OK);
    nspp_peer_msg out, before;
    memset(&out, 0x33, sizeof out);
    memcpy(&before, &out, sizeof out);
    int rejected = 0;
    for (int bit = 0; bit < 8 * NSPP_MSG_BYTES; bit++) {
        b[bit / 8] ^= (uint8_t)(1u << (bit % 8));
        rejected += nspp_msg_decode(b, sizeof b, &out) == NSPP_ERR_INVALID;
        b[bit / 8] ^= (uint8_t)(1u << (bit % 8));
    }
    FW_CHECK_EQ(rejected, 8 * NSPP_MSG_BYTES);
    for (size_t len = 0; len < NSPP_MSG_BYTES; len++)
        FW_CHECK_STATUS(nspp_msg_decode(b, len, &out), NSPP_ERR_INVALID);
    FW_CHECK(memcmp(&out, &before, sizeof out) == 0);
    FW_CHECK_STATUS(nspp_msg_decode(b, sizeof b, &out), NSPP_OK);
    const uint8_t check[9] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
    FW_CHECK_EQ(nspp_msg_crc16(check, 9), 0x29B1);
}

int main(void)
{
    static const fw_test tests[] = {
        FW_TEST(test_msg_round_trip_and_layout),
        FW_TEST(test_msg_flips_and_truncations_rejected),
    };
    return fw_run("msg", tests, FW_COUNT(tests));
}
