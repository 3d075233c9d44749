/* The simulated radio (see bus.h). */
#include "bus.h"

#include <string.h>

#include <nspp/msg.h>

void tb_bus_init(tb_bus *b)
{
    memset(b, 0, sizeof *b);
}

int tb_bus_exchange(tb_bus *b, nspp_agent *agents, int n, float now_s)
{
    int rc = 0;
    for (int j = 0; j < n; j++) {
        nspp_peer_msg m;
        uint8_t wire[NSPP_MSG_BYTES];
        nspp_agent_message(&agents[j], &m);
        if (nspp_msg_encode(&m, wire, sizeof wire) != NSPP_OK) {
            b->unencodable++;
            rc = -1;
            continue;
        }
        b->sent++;
        for (int i = 0; i < n; i++) {
            if (i == j)
                continue;
            if (nspp_agent_receive_bytes(&agents[i], wire, sizeof wire, now_s) == NSPP_OK) {
                b->delivered++;
            } else {
                b->rejected++;
                rc = -1;
            }
        }
    }
    return rc;
}
