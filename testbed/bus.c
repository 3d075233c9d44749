/* The simulated radio (see bus.h). */
#include "bus.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void tb_bus_init(tb_bus *b)
{
    memset(b, 0, sizeof *b);
}

int tb_bus_faulty(tb_bus *b, const tb_fault_sim *fs, int n, float dt)
{
    b->faults = fs;
    b->n = n;
    /* Two rounds a tick; keep every message that can still fall due, plus slack. */
    b->cap = 2 * (int)ceilf(fs->f.latency_s / dt) + 4;
    b->ring = calloc((size_t)(n * b->cap), sizeof *b->ring);
    b->head = calloc((size_t)n, sizeof *b->head);
    b->seq = calloc((size_t)n, sizeof *b->seq);
    b->last = malloc(sizeof *b->last * (size_t)(n * n > 0 ? n * n : 1));
    if (!b->ring || !b->head || !b->seq || !b->last) {
        tb_bus_free(b);
        return -1;
    }
    for (int k = 0; k < n * n; k++)
        b->last[k] = -1;
    for (int k = 0; k < n * b->cap; k++)
        b->ring[k].seq = -1; /* never written */
    return 0;
}

void tb_bus_free(tb_bus *b)
{
    free(b->ring);
    free(b->head);
    free(b->seq);
    free(b->last);
    b->ring = NULL;
    b->head = NULL;
    b->seq = NULL;
    b->last = NULL;
    b->faults = NULL;
}

static int deliver(tb_bus *b, nspp_agent *to, const uint8_t *wire, float now_s)
{
    if (nspp_agent_receive_bytes(to, wire, NSPP_MSG_BYTES, now_s) == NSPP_OK) {
        b->delivered++;
        return 0;
    }
    b->rejected++;
    return -1;
}

/* Delivery (sender j, message seq, receiver i) is lost: a draw from the seed and the
 * triple alone, so it does not depend on the order anything else is drawn in. */
static int lost(const tb_bus *b, int j, long seq, int i)
{
    const tb_faults *f = &b->faults->f;
    if (f->loss <= 0.0f)
        return 0;
    uint64_t st = tb_fault_mix(f->seed ^ tb_fault_mix(((uint64_t)(unsigned)j << 48) ^ ((uint64_t)(unsigned)i << 32) ^
                                                     (uint64_t)seq));
    return tb_fault_uniform(&st) < (double)f->loss;
}

static int exchange_faulty(tb_bus *b, nspp_agent *agents, int n, float now_s, int send)
{
    int rc = 0;
    const tb_faults *f = &b->faults->f;
    for (int j = 0; send && j < n; j++) {
        if (tb_fault_sim_stalled(b->faults, j, now_s))
            continue; /* a stalled robot is silent */
        nspp_peer_msg m;
        nspp_agent_message(&agents[j], &m);
        tb_bus_slot *sl = &b->ring[j * b->cap + b->head[j]];
        if (nspp_msg_encode(&m, sl->wire, sizeof sl->wire) != NSPP_OK) {
            b->unencodable++;
            rc = -1;
            continue;
        }
        sl->sent_s = now_s;
        sl->seq = b->seq[j]++;
        b->head[j] = (b->head[j] + 1) % b->cap;
        b->sent++;
    }
    /* Deliver, per receiver and sender, every due message not yet delivered, oldest first. */
    const float due = now_s - f->latency_s + 1e-4f;
    for (int j = 0; j < n; j++)
        for (int k = 0; k < b->cap; k++) {
            const tb_bus_slot *sl = &b->ring[j * b->cap + (b->head[j] + k) % b->cap];
            if (sl->seq < 0 || sl->sent_s > due)
                continue;
            for (int i = 0; i < n; i++) {
                if (i == j || b->last[i * n + j] >= sl->seq)
                    continue;
                b->last[i * n + j] = sl->seq;
                if (lost(b, j, sl->seq, i)) {
                    b->lost++;
                    continue;
                }
                if (deliver(b, &agents[i], sl->wire, now_s))
                    rc = -1;
            }
        }
    return rc;
}

int tb_bus_exchange(tb_bus *b, nspp_agent *agents, int n, float now_s)
{
    if (b->faults)
        return exchange_faulty(b, agents, n, now_s, 1);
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
            if (deliver(b, &agents[i], wire, now_s))
                rc = -1;
        }
    }
    return rc;
}

int tb_bus_deliver(tb_bus *b, nspp_agent *agents, int n, float now_s)
{
    if (b->faults)
        return exchange_faulty(b, agents, n, now_s, 0);
    return tb_bus_exchange(b, agents, n, now_s);
}
