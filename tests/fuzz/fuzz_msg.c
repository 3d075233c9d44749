/* libFuzzer target: bytes -> nspp_msg_decode. A buffer that decodes has every field in
 * its stated range, re-encodes to the same bytes (the time stamp, carried as a float of
 * seconds, may round for stamps past 16 777 s) and is accepted by an agent's table. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <nspp/agent.h>

static nspp_agent agent;
static int ready;
static const nspp_map k_map = {{0, 0, 880, 880}, NSPP_WORLD_RECT, NULL, 0};

static void fail(const char *what)
{
    fprintf(stderr, "fuzz_msg: %s\n", what);
    abort();
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (!ready) {
        nspp_agent_def d = nspp_agent_def_default();
        d.robot.priority = 65535;
        d.robot.radius_px = 20.0f;
        d.robot.speed_px_s = 100.0f;
        d.robot.start.x = d.robot.start.y = 100.0f;
        d.robot.goal.x = d.robot.goal.y = 700.0f;
        if (nspp_agent_init(&agent, &d, &k_map) != NSPP_OK)
            fail("agent init");
        ready = 1;
    }
    nspp_peer_msg m;
    memset(&m, 0x5A, sizeof m);
    const nspp_peer_msg before = m;
    const nspp_status st = nspp_msg_decode(data, size, &m);
    if (st != NSPP_OK) {
        if (st != NSPP_ERR_INVALID)
            fail("undocumented status");
        if (memcmp(&m, &before, sizeof m) != 0)
            fail("a rejected buffer changed the output");
        return 0;
    }
    if (size != NSPP_MSG_BYTES || m.priority < 1 || m.priority > 65535 || (int)m.state < 0 ||
        (int)m.state >= NSPP_ROBOT_STATE_COUNT || !(m.radius_px > 0.0f) || m.waits_for == m.priority ||
        m.waits_for < 0 || m.legs_done < 0 || !(m.yield_left_s >= 0.0f))
        fail("decoded field out of range");
    if (m.stamp_s <= NSPP_MSG_MAX_STAMP_S) {
        uint8_t again[NSPP_MSG_BYTES];
        if (nspp_msg_encode(&m, again, sizeof again) != NSPP_OK)
            fail("a decoded message does not encode");
        if (memcmp(again, data, 4) != 0 || (m.stamp_s < 16777.0f && memcmp(again + 4, data + 4, 4) != 0) ||
            memcmp(again + 8, data + 8, 22) != 0)
            fail("decode -> encode changed the bytes");
    }
    if (m.priority != 65535) {
        const nspp_status rs = nspp_agent_receive(&agent, &m, 1.0f);
        if (rs != NSPP_OK && rs != NSPP_ERR_CAPACITY)
            fail("a decoded message was refused");
    }
    return 0;
}
