/* The simulated radio between the testbed's agents: every robot's broadcast goes out as
 * the 32 wire bytes (nspp_msg_encode) and reaches every other robot's agent through
 * nspp_agent_receive_bytes. Today it is ideal (no delay, no loss, exact poses): the one
 * place where latency, loss and noise can be injected. */
#ifndef TB_BUS_H
#define TB_BUS_H

#include <nspp/agent.h>

typedef struct tb_bus {
    long sent;        /* messages put on the bus */
    long delivered;   /* deliveries accepted by a receiver's table */
    long rejected;    /* deliveries a receiver refused (bytes that did not decode, a full table) */
    long unencodable; /* broadcasts that did not encode (a field out of the message's range) */
} tb_bus;

void tb_bus_init(tb_bus *b);

/* One round: every agent's current message (nspp_agent_message) to every other agent,
 * received at time now_s. Returns 0, or -1 when some message could not be sent or was
 * refused (counted). */
int tb_bus_exchange(tb_bus *b, nspp_agent *agents, int n, float now_s);

#endif
