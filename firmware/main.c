/* The NSPP firmware image for the emulated Cortex-M4F (QEMU mps2-an386), built with the
 * capacities of nspp_fw_config.h. A static scenario in flash (an 880 x 880 px map with
 * the nine obstacles of the paper's Fig. 12b, eight robots of radius 20 going from the
 * top to the bottom) drives:
 *   1. one planner: init (static layer) and one replan of robot 8, whose view holds the
 *      7 higher-priority robots as disks (the most expensive view of the fleet);
 *   2. robot 8 as one agent (when src/agent.c and src/msg.c exist): init, then a number
 *      of full ticks (decode the 7 higher robots' messages, step: chain rule, view,
 *      replan with the previous path, wheel law, sector; encode its own message), with
 *      the kinematic integrator standing in for the wheels.
 * For every measured call it prints
 *   fw-stack <entry> <bytes>     stack used by the call (painted, see fw_io.h)
 *   fw-instr <entry> <count>     instructions (only under qemu -icount shift=0)
 * plus readable lines. firmware/fw_report.sh (make firmware) reads fw-stack, and
 * firmware/bench.mk (make bench) runs it under -icount for fw-instr. Exit status 0 when
 * every call returned what the scenario expects. */
#include <nspp/types.h>

#include "fw_io.h"

#include <nspp/geom.h>
#include <nspp/planner.h>
#include <nspp/agent.h>
#include <nspp/msg.h>

#include "fw_measure.h"

static int failures;

__attribute__((unused)) static void expect(bool ok, const char *what)
{
    if (!ok) {
        fw_puts("FAILED: ");
        fw_puts(what);
        fw_putc('\n');
        failures++;
    }
}

#include "scenario.h"

/* Phase boundaries of one plan (planner phase hook). */
typedef struct phase_log {
    uint64_t at[NSPP_PHASE_COUNT];
    bool seen[NSPP_PHASE_COUNT];
} phase_log;

static void on_phase(void *ctx, nspp_planner_phase ph)
{
    phase_log *l = ctx;
    l->at[ph] = fw_icount();
    l->seen[ph] = true;
}

static const char *const phase_names[NSPP_PHASE_COUNT] = {
    "plan.sites", "plan.voronoi", "plan.prune", "plan.attach", "plan.dijkstra", "plan.shortcut", "plan.done",
};

/* One planner or one agent at a time: they share the static workspace (the agent holds
 * its own planner), so the RAM figure is the larger of the two, as on a real AGV. */
static union {
    nspp_planner planner;
    nspp_agent agent;
} ws;
static nspp_path path;
static phase_log plog;

static void put_path(const nspp_path *p)
{
    for (int i = 0; i < p->n; i++) {
        fw_puts(i ? " > (" : "(");
        fw_put_i(p->p[i].x);
        fw_putc(',');
        fw_put_i(p->p[i].y);
        fw_putc(')');
    }
}

static void run_planner(void)
{
    nspp_planner *pl = &ws.planner;
    nspp_planner_def def = nspp_planner_def_default();
    def.radius_px = 20.0f;
    def.cell_px = NSPP_FW_CELL_PX;
    nspp_status st = NSPP_OK;
    FW_MEASURE("nspp_planner_init", st = nspp_planner_init(pl, &def, &fig12b));
    expect(st == NSPP_OK, "nspp_planner_init");

    /* The replan: robot 8 with 7 disks. */
    nspp_view view = {view_disks, FW_ROBOTS - 1, NULL};
    pl->def.phase_hook = on_phase;
    pl->def.hook_ctx = &plog;
    FW_MEASURE("nspp_planner_plan", st = nspp_planner_plan(pl, &view, starts[7], goals[7], &path));
    const uint64_t t1 = fw_icount();
    pl->def.phase_hook = NULL;
    expect(st == NSPP_OK && path.n >= 3, "replan of robot 8 (expects a detour)");
    const nspp_planner_stats *ps = nspp_planner_stats_get(pl);
    fw_puts("replan robot 8 of 8 (fig12b, 7 disks): ");
    fw_puts(nspp_status_str(st));
    fw_puts(", sites ");
    fw_put_i(ps->n_sites);
    fw_puts(" (static ");
    fw_put_i(ps->n_static_sites);
    fw_puts("/");
    fw_put_i(NSPP_MAX_SITES);
    fw_puts("), vertices ");
    fw_put_i(ps->n_vertices);
    fw_puts(", edges ");
    fw_put_i(ps->n_edges);
    fw_puts(", GVD links ");
    fw_put_i(ps->n_kept);
    fw_puts(", segment tests ");
    fw_put_i(ps->n_tests);
    fw_puts("\n  path ");
    put_path(&path);
    fw_puts(", ");
    fw_put_f(ps->path_len_px, 1);
    fw_puts(" px\n");
    if (icount_ok) {
        /* Per phase: from its start to the next phase's start (the hook's own cost is
         * a few dozen instructions and lands in the phase it starts). */
        for (int ph = 0; ph < NSPP_PHASE_DONE; ph++) {
            if (!plog.seen[ph])
                continue;
            uint64_t end = t1;
            for (int q = ph + 1; q < NSPP_PHASE_COUNT; q++)
                if (plog.seen[q]) {
                    end = plog.at[q];
                    break;
                }
            fw_puts("fw-instr ");
            fw_puts(phase_names[ph]);
            fw_putc(' ');
            fw_put_u64(end - plog.at[ph]);
            fw_putc('\n');
        }
        if (plog.seen[NSPP_PHASE_SITES]) {
            fw_puts("fw-instr plan.setup ");
            fw_put_u64(plog.at[NSPP_PHASE_SITES] - measure_t0);
            fw_putc('\n');
        }
    }

    /* The same plan again (a replan with nothing changed: the typical tick). */
    nspp_path prev = path;
    view.prev = &prev;
    FW_MEASURE("nspp_planner_plan.again", st = nspp_planner_plan(pl, &view, starts[7], goals[7], &path));
    expect(st == NSPP_OK, "second replan of robot 8");

    /* Where the replan's instructions go: a sampled profile of one more replan
     * (`make bench` maps the PCs to functions). */
    if (icount_ok && fw_cmdline_has("profile")) {
        fw_profile_start(4000u);
        st = nspp_planner_plan(pl, &view, starts[7], goals[7], &path);
        fw_profile_stop();
    }

    /* Robot 1: nothing in its view but the static map. */
    nspp_view empty = {NULL, 0, NULL};
    FW_MEASURE("nspp_planner_plan.robot1", st = nspp_planner_plan(pl, &empty, starts[0], goals[0], &path));
    expect(st == NSPP_OK, "plan of robot 1");
}

/* ---------------------------------------------------------------- agent */
#define FW_TICKS 6
#define FW_DT 0.038f

static uint8_t inbox[FW_ROBOTS - 1][NSPP_MSG_BYTES];
static uint8_t outbox[NSPP_MSG_BYTES];
static nspp_vec agent_pos;
static float agent_heading;
static nspp_wheels agent_wheels;
static nspp_status tick_status;

/* The seven messages of one tick as they arrive (encoded outside the measurement: they
 * are the other robots' work). */
static void fill_inbox(float now)
{
    for (int i = 0; i < FW_ROBOTS - 1; i++) {
        const nspp_peer_msg m = fw_scenario_peer(i, now);
        expect(nspp_msg_encode(&m, inbox[i], NSPP_MSG_BYTES) == NSPP_OK, "peer encode");
    }
}

/* One full tick of robot 8's controller: decode 7 messages, step, encode. */
static void agent_tick(nspp_agent *a, float now)
{
    nspp_status st = NSPP_OK;
    for (int i = 0; i < FW_ROBOTS - 1; i++) {
        const nspp_status rs = nspp_agent_receive_bytes(a, inbox[i], NSPP_MSG_BYTES, now);
        if (rs != NSPP_OK)
            st = rs;
    }
    const nspp_agent_input in = {now, FW_DT, agent_pos, agent_heading, NULL, 0};
    const nspp_status ss = nspp_agent_step(a, &in, &agent_wheels);
    if (ss != NSPP_OK)
        st = ss;
    nspp_peer_msg m;
    nspp_agent_message(a, &m);
    const nspp_status es = nspp_msg_encode(&m, outbox, sizeof outbox);
    if (es != NSPP_OK)
        st = es;
    tick_status = st;
}

static void run_agent(void)
{
    nspp_agent *a = &ws.agent;
    const nspp_agent_def def = fw_scenario_agent_def(FW_ROBOTS - 1, NSPP_FW_CELL_PX);
    nspp_status st = NSPP_OK;
    FW_MEASURE("nspp_agent_init", st = nspp_agent_init(a, &def, &fig12b));
    expect(st == NSPP_OK, "nspp_agent_init");
    if (st != NSPP_OK)
        return;
    agent_pos = a->pos;
    agent_heading = a->heading_rad;
    /* Parts of the first tick, measured on their own. */
    fill_inbox(0.0f);
    FW_MEASURE("nspp_agent_receive_bytes", st = nspp_agent_receive_bytes(a, inbox[0], NSPP_MSG_BYTES, 0.0f));
    expect(st == NSPP_OK, "nspp_agent_receive_bytes");
    nspp_peer_msg m = fw_scenario_peer(0, 0.0f);
    FW_MEASURE("nspp_msg_encode", st = nspp_msg_encode(&m, outbox, sizeof outbox));
    FW_MEASURE("nspp_msg_decode", st = nspp_msg_decode(outbox, sizeof outbox, &m));
    expect(st == NSPP_OK, "nspp_msg_decode");
    /* Full ticks: the first is reported as agent.tick.first, the worst as agent.tick. */
    uint64_t total = 0, worst = 0;
    uint32_t worst_stack = 0;
    int detour = 0;
    for (int t = 0; t < FW_TICKS; t++) {
        const float now = (float)t * FW_DT;
        fill_inbox(now);
        const uint32_t depth = FW_SP_DEPTH();
        fw_stack_repaint();
        const uint64_t t0 = fw_icount();
        agent_tick(a, now);
        const uint64_t n = fw_icount() - t0;
        const uint32_t used = fw_stack_used_since(depth);
        expect(tick_status == NSPP_OK, "agent tick");
        if (t == 0) {
            report("agent.tick.first", used, n);
            detour = a->path.n;
        }
        total += n;
        worst = n > worst ? n : worst;
        worst_stack = used > worst_stack ? used : worst_stack;
        nspp_control_integrate(&agent_pos, &agent_heading, agent_wheels, a->half_axle_px, FW_DT);
    }
    /* The painted stack of the tick is nspp_agent_step's (the decode and encode are shallow). */
    fw_puts("fw-stack nspp_agent_step ");
    fw_put_u(worst_stack);
    fw_putc('\n');
    if (icount_ok) {
        fw_puts("fw-instr agent.tick ");
        fw_put_u64(worst);
        fw_puts("\nfw-instr agent.tick_mean ");
        fw_put_u64(total / FW_TICKS);
        fw_putc('\n');
    }
    expect(detour >= 3, "first replan of robot 8 (expects a detour)");
    expect(a->peers.n == FW_ROBOTS - 1, "peer table of robot 8");
    fw_puts("agent: robot 8, ");
    fw_put_i(FW_TICKS);
    fw_puts(" ticks, ");
    fw_put_i(a->peers.n);
    fw_puts(" peers heard; at (");
    fw_put_f(a->pos.x, 1);
    fw_putc(',');
    fw_put_f(a->pos.y, 1);
    fw_puts("), ");
    fw_puts(nspp_robot_state_str(a->state));
    fw_puts(", plan ");
    fw_put_i(a->path.n);
    fw_puts(" points, message ");
    fw_put_i(NSPP_MSG_BYTES);
    fw_puts(" bytes\n");
}

int main(void)
{
    uint32_t calib = 0;
    fw_icount_start();
    icount_ok = fw_icount_calibrate(&calib);
#ifdef NSPP_FW_REAL_CONFIG_H
    fw_puts("nspp firmware image (mps2-an386, Cortex-M4F; nspp_fw_real_config.h: real-floor switches on): ");
#else
    fw_puts("nspp firmware image (mps2-an386, Cortex-M4F; capacities nspp_fw_config.h): ");
#endif
    fw_puts(icount_ok ? "instruction counting on (qemu -icount shift=0)\n"
                      : "no -icount: stack only\n");
    fw_puts("sizeof(nspp_planner) ");
    fw_put_u((uint32_t)sizeof(nspp_planner));
    fw_puts(", sizeof(nspp_agent) ");
    fw_put_u((uint32_t)sizeof(nspp_agent));
    fw_puts(", static workspace ");
    fw_put_u((uint32_t)sizeof ws);
    fw_puts(" bytes\n");
    run_planner();
    run_agent();
    fw_puts(failures ? "image: FAILED\n" : "image: OK\n");
    return failures;
}
