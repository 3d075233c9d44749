/* The shipped firmware image, the one `make firmware` measures against the flash budget:
 * startup + libnspp + the scenario in flash + a one-line result. It is what one AGV runs
 * (no profiler, no instruction counter, no stack painting: those live in the bench image,
 * main.c): robot 8 of Fig. 12b as one agent, the seven higher robots arriving as encoded
 * messages, for FW_TICKS ticks of the firmware loop
 *   read localisation -> decode the inbox -> step -> encode -> send -> drive
 * with the kinematic integrator standing in for localisation and wheels. The first
 * replan must detour around obstacle 6. Prints "nspp-fw: OK" (or "nspp-fw: FAILED
 * agent_init" or "... tick") and exits with 0 (or 1). The fleet is not linked: an AGV runs one agent. */
#include <nspp/agent.h>
#include <nspp/msg.h>

#include "fw_io.h"
#include "scenario.h"

#define FW_TICKS 6
#define FW_DT 0.038f

static nspp_agent agent;
static uint8_t inbox[FW_ROBOTS - 1][NSPP_MSG_BYTES];
static uint8_t outbox[NSPP_MSG_BYTES];

int main(void)
{
    const nspp_agent_def def = fw_scenario_agent_def(FW_ROBOTS - 1, NSPP_FW_CELL_PX);
    if (nspp_agent_init(&agent, &def, &fig12b) != NSPP_OK) {
        fw_puts("nspp-fw: FAILED agent_init\n");
        return 1;
    }
    nspp_vec pos = agent.pos;
    float heading = agent.heading_rad;
    int bad = 0;
    for (int t = 0; t < FW_TICKS; t++) {
        const float now = (float)t * FW_DT;
        /* The radio: this tick's broadcasts of robots 1-7, into the inbox. */
        for (int i = 0; i < FW_ROBOTS - 1; i++) {
            const nspp_peer_msg m = fw_scenario_peer(i, now);
            bad |= nspp_msg_encode(&m, inbox[i], NSPP_MSG_BYTES) != NSPP_OK;
        }
        /* Localisation, inbox, step. */
        for (int i = 0; i < FW_ROBOTS - 1; i++)
            bad |= nspp_agent_receive_bytes(&agent, inbox[i], NSPP_MSG_BYTES, now) != NSPP_OK;
        const nspp_agent_input in = {now, FW_DT, pos, heading, NULL, 0};
        nspp_wheels w;
        bad |= nspp_agent_step(&agent, &in, &w) != NSPP_OK;
        bad |= t == 0 && agent.path.n < 3; /* the first replan detours around obstacle 6 */
        /* Its own broadcast, then the wheels. */
        nspp_peer_msg m;
        nspp_agent_message(&agent, &m);
        bad |= nspp_msg_encode(&m, outbox, sizeof outbox) != NSPP_OK;
        nspp_control_integrate(&pos, &heading, w, agent.half_axle_px, FW_DT);
    }
    fw_puts(bad ? "nspp-fw: FAILED tick\n" : "nspp-fw: OK\n");
    return bad;
}
