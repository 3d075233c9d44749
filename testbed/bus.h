/* The simulated radio between the testbed's agents: every robot's broadcast goes out as
 * the 32 wire bytes (nspp_msg_encode) and reaches every other robot's agent through
 * nspp_agent_receive_bytes. Ideal by default (no delay, no loss); with faults
 * (faults.h, docs/faults.md) every delivery arrives latency_s late and is lost with
 * probability loss, drawn from the seed, and a stalled robot broadcasts nothing. */
#ifndef TB_BUS_H
#define TB_BUS_H

#include <stdint.h>
#include <nspp/agent.h>
#include <nspp/msg.h>

#include "faults.h"

typedef struct tb_bus_slot {
    float sent_s;   /* time it was sent */
    long seq;       /* sender's message number */
    uint8_t wire[NSPP_MSG_BYTES];
} tb_bus_slot;

typedef struct tb_bus {
    long sent;        /* messages put on the bus */
    long delivered;   /* deliveries accepted by a receiver's table */
    long rejected;    /* deliveries a receiver refused (bytes that did not decode, a full table) */
    long unencodable; /* broadcasts that did not encode (a field out of the message's range) */
    long lost;        /* deliveries dropped by the loss fault */
    /* Faulty radio only (NULL when ideal): per sender a ring of its recent messages, per
     * receiver and sender the last message number delivered. */
    const tb_fault_sim *faults;
    int n, cap;
    tb_bus_slot *ring;  /* n * cap */
    int *head;          /* n: next slot to write */
    long *seq;          /* n: messages sent */
    long *last;         /* n * n: last seq delivered (receiver * n + sender), -1 none */
} tb_bus;

void tb_bus_init(tb_bus *b);

/* Make the radio faulty for n agents at tick dt (fs outlives the bus). Returns 0, -1 out
 * of memory. */
int tb_bus_faulty(tb_bus *b, const tb_fault_sim *fs, int n, float dt);
void tb_bus_free(tb_bus *b);

/* One round: every agent's current message (nspp_agent_message) is sent, and every
 * delivery due by now_s is received at now_s (ideal: all of this round's). Returns 0, or
 * -1 when some message could not be sent or was refused (counted). */
int tb_bus_exchange(tb_bus *b, nspp_agent *agents, int n, float now_s);

/* The round before the agents step: on a faulty radio only the deliveries due by now_s
 * (a robot broadcasts the estimate it stepped on, not its raw localisation fix); on the
 * ideal one a full exchange, so everyone hears everyone's present pose. */
int tb_bus_deliver(tb_bus *b, nspp_agent *agents, int n, float now_s);

#endif
