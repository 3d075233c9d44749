#include "check.h"
#include <math.h>
#include <string.h>

#include <nspp/msg.h>

static nspp_peer_msg base_msg(void)
{
    nspp_peer_msg m;
    memset(&m, 0, sizeof m);
    m.priority = 3;
    m.stamp_s = 12.345f;
    m.pos.x = 431.25f;
    m.pos.y = 610.5f;
    m.heading_rad = 1.25f;
    m.v_px_s = 87.5f;
    m.w_rad_s = -2.5f;
    m.radius_px = 20.0f;
    m.state = NSPP_ROBOT_WAIT_SECTOR;
    m.yielding = true;
    m.waits_for = 5;
    m.legs_done = 7;
    m.yield_left_s = 1.5f;
    return m;
}

static nspp_peer_msg round_trip(const nspp_peer_msg *m)
{
    uint8_t buf[NSPP_MSG_BYTES];
    nspp_peer_msg out;
    assert_int_equal(nspp_msg_encode(m, buf, sizeof buf), NSPP_OK);
    assert_int_equal(nspp_msg_decode(buf, sizeof buf, &out), NSPP_OK);
    return out;
}

/* Every field within its stated resolution (msg.h table). */
static void assert_close(const nspp_peer_msg *a, const nspp_peer_msg *b)
{
    assert_int_equal(a->priority, b->priority);
    assert_float_equal(a->stamp_s, b->stamp_s, 0.0005f * (1.0f + a->stamp_s * 1e-3f));
    assert_float_equal(a->pos.x, b->pos.x, 1.0f / 131072.0f + fabsf(a->pos.x) * 1e-7f);
    assert_float_equal(a->pos.y, b->pos.y, 1.0f / 131072.0f + fabsf(a->pos.y) * 1e-7f);
    float dh = fabsf(a->heading_rad - b->heading_rad);
    if (dh > NSPP_PI)
        dh = 2.0f * NSPP_PI - dh; /* -pi and +pi are one heading */
    assert_true(dh <= NSPP_PI / 32768.0f);
    assert_true(fabsf(a->v_px_s - b->v_px_s) <= 1.0f / 32.0f);
    assert_true(fabsf(a->w_rad_s - b->w_rad_s) <= 1.0f / 1024.0f);
    assert_float_equal(a->radius_px, b->radius_px, 1.0f / 512.0f);
    assert_int_equal(a->state, b->state);
    assert_int_equal(a->yielding, b->yielding);
    assert_int_equal(a->waits_for, b->waits_for);
    assert_int_equal(a->legs_done, b->legs_done);
    assert_float_equal(a->yield_left_s, b->yield_left_s, 0.0005f);
}

static void test_msg_crc16_check_value(void **state)
{
    (void)state;
    const uint8_t s[] = "123456789";
    assert_int_equal(nspp_msg_crc16(s, 9), 0x29B1);
    assert_int_equal(nspp_msg_crc16(s, 0), 0xFFFF);
}

static void test_msg_layout_is_little_endian_with_version_and_crc(void **state)
{
    (void)state;
    nspp_peer_msg m = base_msg();
    m.priority = 0x1234;
    m.pos.x = 1.0f;
    uint8_t buf[NSPP_MSG_BYTES + 4];
    memset(buf, 0xAA, sizeof buf);
    assert_int_equal(nspp_msg_encode(&m, buf, sizeof buf), NSPP_OK);
    assert_int_equal(buf[0], NSPP_MSG_VERSION);
    assert_int_equal(buf[1], NSPP_ROBOT_WAIT_SECTOR | 0x08);
    assert_int_equal(buf[2], 0x34);
    assert_int_equal(buf[3], 0x12);
    /* x = 1 px = 0x00010000 in Q16.16 */
    assert_int_equal(buf[8], 0x00);
    assert_int_equal(buf[9], 0x00);
    assert_int_equal(buf[10], 0x01);
    assert_int_equal(buf[11], 0x00);
    /* radius 20 px = 5120 = 0x1400 */
    assert_int_equal(buf[22], 0x00);
    assert_int_equal(buf[23], 0x14);
    const uint16_t crc = nspp_msg_crc16(buf, NSPP_MSG_BYTES - 2);
    assert_int_equal(buf[30], crc & 0xFF);
    assert_int_equal(buf[31], crc >> 8);
    assert_int_equal(buf[NSPP_MSG_BYTES], 0xAA); /* nothing past the message */
    assert_true(NSPP_MSG_BYTES <= 32);
}

static void test_msg_round_trip_every_field_at_its_range_ends(void **state)
{
    (void)state;
    const nspp_peer_msg b = base_msg();
    nspp_peer_msg m, out;
    /* One field at a time at each end of its range. */
    for (int end = 0; end < 2; end++) {
        const bool hi = end == 1;
        m = b;
        m.priority = hi ? 65535 : 1;
        m.waits_for = hi ? 1 : 0;
        out = round_trip(&m);
        assert_close(&m, &out);
        m = b;
        m.stamp_s = hi ? NSPP_MSG_MAX_STAMP_S : 0.0f;
        out = round_trip(&m);
        assert_close(&m, &out);
        m = b;
        m.pos.x = hi ? NSPP_MSG_MAX_COORD_PX : -NSPP_MSG_MAX_COORD_PX;
        m.pos.y = hi ? -NSPP_MSG_MAX_COORD_PX : NSPP_MSG_MAX_COORD_PX;
        out = round_trip(&m);
        assert_close(&m, &out);
        m = b;
        m.heading_rad = hi ? NSPP_PI : -NSPP_PI;
        out = round_trip(&m);
        assert_close(&m, &out);
        assert_float_equal(out.heading_rad, NSPP_PI, 1e-6f); /* (-pi, pi]: -pi reads as +pi */
        m = b;
        m.v_px_s = hi ? NSPP_MSG_MAX_SPEED_PX_S : -NSPP_MSG_MAX_SPEED_PX_S;
        m.w_rad_s = hi ? NSPP_MSG_MAX_RATE_RAD_S : -NSPP_MSG_MAX_RATE_RAD_S;
        out = round_trip(&m);
        assert_close(&m, &out);
        m = b;
        m.radius_px = hi ? NSPP_MSG_MAX_RADIUS_PX : 1.0f / 256.0f;
        out = round_trip(&m);
        assert_close(&m, &out);
        m = b;
        m.state = hi ? NSPP_ROBOT_ARRIVED : NSPP_ROBOT_DRIVING;
        m.yielding = hi;
        out = round_trip(&m);
        assert_close(&m, &out);
        m = b;
        m.waits_for = hi ? 65535 : 0;
        out = round_trip(&m);
        assert_close(&m, &out);
        m = b;
        m.legs_done = hi ? 65535 : 0;
        out = round_trip(&m);
        assert_close(&m, &out);
        m = b;
        m.yield_left_s = hi ? NSPP_MSG_MAX_YIELD_S : 0.0f;
        out = round_trip(&m);
        assert_close(&m, &out);
    }
}

static void test_msg_positions_of_a_map_are_exact(void **state)
{
    (void)state;
    /* Every float from 128 px up is a multiple of 2^-16 px: carried exactly; below, within 2^-17. */
    uint32_t seed = 12345u;
    for (int k = 0; k < 2000; k++) {
        seed = seed * 1664525u + 1013904223u;
        nspp_peer_msg m = base_msg();
        m.pos.x = 128.0f + (float)(seed >> 8) * (752.0f / 16777216.0f);
        seed = seed * 1664525u + 1013904223u;
        m.pos.y = (float)(seed >> 8) * (128.0f / 16777216.0f);
        const nspp_peer_msg out = round_trip(&m);
        assert_true(out.pos.x == m.pos.x);
        assert_true(fabsf(out.pos.y - m.pos.y) <= 1.0f / 131072.0f);
    }
}

static void test_msg_speeds_round_away_from_zero(void **state)
{
    (void)state;
    nspp_peer_msg m = base_msg();
    m.v_px_s = 1e-4f;
    m.w_rad_s = -1e-5f;
    nspp_peer_msg out = round_trip(&m);
    assert_true(out.v_px_s > 0.0f);
    assert_true(out.w_rad_s < 0.0f);
    m.v_px_s = -1e-4f;
    m.w_rad_s = 0.0f;
    out = round_trip(&m);
    assert_true(out.v_px_s < 0.0f);
    assert_true(out.w_rad_s == 0.0f);
    m.w_rad_s = 100.0f; /* faster turns are clamped, not rejected */
    out = round_trip(&m);
    assert_float_equal(out.w_rad_s, 32767.0f / 1024.0f, 1e-6f);
}

static void test_msg_encode_rejects_out_of_range_and_leaves_the_buffer(void **state)
{
    (void)state;
    nspp_peer_msg bad[20];
    int n = 0;
    const nspp_peer_msg b = base_msg();
    for (int k = 0; k < 20; k++)
        bad[k] = b;
    bad[n++].priority = 0;
    bad[n++].priority = 65536;
    bad[n].waits_for = bad[n].priority; n++;
    bad[n++].waits_for = -1;
    bad[n++].legs_done = 65536;
    bad[n++].state = (nspp_robot_state)NSPP_ROBOT_STATE_COUNT;
    bad[n++].pos.x = 32768.0f;
    bad[n++].pos.y = NAN;
    bad[n++].heading_rad = 3.2f;
    bad[n++].v_px_s = 1024.0f;
    bad[n++].v_px_s = INFINITY;
    bad[n++].w_rad_s = NAN;
    bad[n++].radius_px = 0.0f;
    bad[n++].radius_px = 256.0f;
    bad[n++].radius_px = 1.0f / 1024.0f; /* rounds to 0 */
    bad[n++].stamp_s = -1.0f;
    bad[n++].yield_left_s = 66.0f;
    bad[n++].yield_left_s = -0.5f;
    for (int k = 0; k < n; k++) {
        uint8_t buf[NSPP_MSG_BYTES];
        memset(buf, 0x5A, sizeof buf);
        assert_int_equal(nspp_msg_encode(&bad[k], buf, sizeof buf), NSPP_ERR_INVALID);
        for (int i = 0; i < NSPP_MSG_BYTES; i++)
            assert_int_equal(buf[i], 0x5A);
    }
    uint8_t small[NSPP_MSG_BYTES - 1];
    memset(small, 0x5A, sizeof small);
    assert_int_equal(nspp_msg_encode(&b, small, sizeof small), NSPP_ERR_INVALID);
    assert_int_equal(small[0], 0x5A);
}

static void assert_rejected_unchanged(const uint8_t *buf, size_t len)
{
    nspp_peer_msg out;
    memset(&out, 0x77, sizeof out);
    nspp_peer_msg before;
    memcpy(&before, &out, sizeof out);
    assert_int_equal(nspp_msg_decode(buf, len, &out), NSPP_ERR_INVALID);
    assert_memory_equal(&out, &before, sizeof out);
}

static void test_msg_every_single_bit_flip_is_rejected(void **state)
{
    (void)state;
    const nspp_peer_msg msgs[3] = {base_msg(), base_msg(), base_msg()};
    for (int v = 0; v < 3; v++) {
        nspp_peer_msg m = msgs[v];
        if (v == 1) {
            m.state = NSPP_ROBOT_DRIVING;
            m.yielding = false;
            m.waits_for = 0;
            m.pos.x = 0.0f;
        } else if (v == 2) {
            m.priority = 65535;
            m.heading_rad = -NSPP_PI;
        }
        uint8_t buf[NSPP_MSG_BYTES];
        assert_int_equal(nspp_msg_encode(&m, buf, sizeof buf), NSPP_OK);
        for (int bit = 0; bit < 8 * NSPP_MSG_BYTES; bit++) {
            buf[bit / 8] ^= (uint8_t)(1u << (bit % 8));
            assert_rejected_unchanged(buf, sizeof buf);
            buf[bit / 8] ^= (uint8_t)(1u << (bit % 8));
        }
        nspp_peer_msg out;
        assert_int_equal(nspp_msg_decode(buf, sizeof buf, &out), NSPP_OK); /* restored */
    }
}

static void test_msg_every_truncation_and_extension_is_rejected(void **state)
{
    (void)state;
    const nspp_peer_msg m = base_msg();
    uint8_t buf[NSPP_MSG_BYTES + 8];
    memset(buf, 0, sizeof buf);
    assert_int_equal(nspp_msg_encode(&m, buf, sizeof buf), NSPP_OK);
    for (size_t len = 0; len < NSPP_MSG_BYTES; len++)
        assert_rejected_unchanged(buf, len);
    assert_rejected_unchanged(NULL, 0);
    for (size_t len = NSPP_MSG_BYTES + 1; len <= sizeof buf; len++)
        assert_rejected_unchanged(buf, len);
}

/* Bytes with a correct CRC but a bad version or field are still rejected. */
static void test_msg_bad_fields_with_good_crc_are_rejected(void **state)
{
    (void)state;
    const nspp_peer_msg m = base_msg();
    uint8_t good[NSPP_MSG_BYTES];
    assert_int_equal(nspp_msg_encode(&m, good, sizeof good), NSPP_OK);
    struct {
        int off;
        uint8_t val;
    } edits[] = {
        {0, 0}, {0, 2}, {0, 0xFF},              /* version */
        {1, 0x10}, {1, 0x80}, {1, 6}, {1, 7},   /* reserved bits, state 6 and 7 */
    };
    for (size_t k = 0; k < sizeof edits / sizeof edits[0]; k++) {
        uint8_t b[NSPP_MSG_BYTES];
        memcpy(b, good, sizeof b);
        b[edits[k].off] = edits[k].val;
        const uint16_t crc = nspp_msg_crc16(b, NSPP_MSG_BYTES - 2);
        b[30] = (uint8_t)(crc & 0xFF);
        b[31] = (uint8_t)(crc >> 8);
        assert_rejected_unchanged(b, sizeof b);
    }
    /* priority 0, radius 0, a robot waiting for itself */
    const int offs[3][2] = {{2, 3}, {22, 23}, {24, 25}};
    for (int k = 0; k < 3; k++) {
        uint8_t b[NSPP_MSG_BYTES];
        memcpy(b, good, sizeof b);
        if (k == 2) {
            b[24] = b[2];
            b[25] = b[3];
        } else {
            b[offs[k][0]] = 0;
            b[offs[k][1]] = 0;
        }
        const uint16_t crc = nspp_msg_crc16(b, NSPP_MSG_BYTES - 2);
        b[30] = (uint8_t)(crc & 0xFF);
        b[31] = (uint8_t)(crc >> 8);
        assert_rejected_unchanged(b, sizeof b);
    }
}

static void test_msg_state_names(void **state)
{
    (void)state;
    assert_string_equal(nspp_robot_state_str(NSPP_ROBOT_WAIT_SECTOR), "wait-sector");
    assert_string_equal(nspp_robot_state_str(NSPP_ROBOT_ARRIVED), "arrived");
    assert_string_equal(nspp_robot_state_str((nspp_robot_state)99), "unknown");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_msg_crc16_check_value),
        cmocka_unit_test(test_msg_layout_is_little_endian_with_version_and_crc),
        cmocka_unit_test(test_msg_round_trip_every_field_at_its_range_ends),
        cmocka_unit_test(test_msg_positions_of_a_map_are_exact),
        cmocka_unit_test(test_msg_speeds_round_away_from_zero),
        cmocka_unit_test(test_msg_encode_rejects_out_of_range_and_leaves_the_buffer),
        cmocka_unit_test(test_msg_every_single_bit_flip_is_rejected),
        cmocka_unit_test(test_msg_every_truncation_and_extension_is_rejected),
        cmocka_unit_test(test_msg_bad_fields_with_good_crc_are_rejected),
        cmocka_unit_test(test_msg_state_names),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
