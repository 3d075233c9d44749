/* The NSPP firmware image for the emulated Cortex-M4F (QEMU mps2-an386), built with the
 * capacities of nspp_fw_config.h. A static scenario in flash (an 880 x 880 px map with
 * the nine obstacles of the paper's Fig. 12b, eight robots of radius 20 going from the
 * top to the bottom) drives:
 *   1. one planner: init (static layer) and one replan of robot 8, whose view holds the
 *      7 higher-priority robots as disks (the most expensive view of the fleet);
 *   2. the fleet step over all eight robots for a number of ticks (when src/fleet.c
 *      exists), with the kinematic integrator standing in for the wheels.
 * For every measured call it prints
 *   fw-stack <entry> <bytes>     stack used by the call (painted, see fw_io.h)
 *   fw-instr <entry> <count>     instructions (only under qemu -icount shift=0)
 * plus readable lines. bench/fw_report.sh (make firmware) reads fw-stack, and
 * bench/fw/bench.mk (make bench) runs it under -icount for fw-instr. Exit status 0 when
 * every call returned what the scenario expects. */
#include <nspp/types.h>

#include "fw_io.h"

#include <nspp/fleet.h>
#include <nspp/geom.h>
#include <nspp/planner.h>

static bool icount_ok;

/* Instruction count at the start of the call FW_MEASURE is measuring (after its stack
 * repaint), for phase figures taken inside that call. */
static uint64_t measure_t0;

/* Measure one call: stack painted below the call site, instructions around it. */
#define FW_MEASURE(name, call)                                  \
    do {                                                        \
        const uint32_t depth_ = FW_SP_DEPTH();                  \
        fw_stack_repaint();                                     \
        const uint64_t t0_ = fw_icount();                       \
        measure_t0 = t0_;                                       \
        call;                                                   \
        const uint64_t t1_ = fw_icount();                       \
        report((name), fw_stack_used_since(depth_), t1_ - t0_); \
    } while (0)

static void report(const char *name, uint32_t stack, uint64_t instr)
{
    fw_puts("fw-stack ");
    fw_puts(name);
    fw_putc(' ');
    fw_put_u(stack);
    fw_putc('\n');
    if (icount_ok) {
        fw_puts("fw-instr ");
        fw_puts(name);
        fw_putc(' ');
        fw_put_u64(instr);
        fw_putc('\n');
    }
}

static int failures;

static void expect(bool ok, const char *what)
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

/* One planner or one fleet at a time: they share the static workspace (the fleet holds
 * its own planner), so the RAM figure is the larger of the two, as on a real AGV. */
static union {
    nspp_planner planner;
    nspp_fleet fleet;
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

/* ---------------------------------------------------------------- fleet */
#define FW_TICKS 6
#define FW_DT 0.038f

static nspp_robot_def robot_defs[FW_ROBOTS];
static nspp_wheels wheels[FW_ROBOTS];

static void run_fleet(void)
{
    nspp_fleet *f = &ws.fleet;
    nspp_fleet_def def = fw_scenario_fleet_def(robot_defs, NSPP_FW_CELL_PX);
    nspp_status st = NSPP_OK;
    FW_MEASURE("nspp_fleet_init", st = nspp_fleet_init(f, &def));
    expect(st == NSPP_OK, "nspp_fleet_init");
    if (st != NSPP_OK)
        return;
    /* A few ticks of the whole fleet (8 replans each), poses from the integrator. The
     * first tick is reported as nspp_fleet_step; the rest give the mean and maximum. */
    uint64_t total = 0, worst = 0;
    uint32_t worst_stack = 0;
    for (int t = 0; t < FW_TICKS; t++) {
        const uint32_t depth = FW_SP_DEPTH();
        fw_stack_repaint();
        const uint64_t t0 = fw_icount();
        st = nspp_fleet_step(f, FW_DT, wheels);
        const uint64_t dt_instr = fw_icount() - t0;
        const uint32_t used = fw_stack_used_since(depth);
        expect(st == NSPP_OK, "nspp_fleet_step");
        total += dt_instr;
        worst = dt_instr > worst ? dt_instr : worst;
        worst_stack = used > worst_stack ? used : worst_stack;
        if (t == 0)
            FW_MEASURE("nspp_fleet_integrate", nspp_fleet_integrate(f, wheels, FW_DT));
        else
            nspp_fleet_integrate(f, wheels, FW_DT);
    }
    report("nspp_fleet_step", worst_stack, worst);
    if (icount_ok) {
        fw_puts("fw-instr fleet.step_mean ");
        fw_put_u64(total / FW_TICKS);
        fw_putc('\n');
    }
    const nspp_robot *r8 = nspp_fleet_robot(f, FW_ROBOTS - 1);
    fw_puts("fleet: ");
    fw_put_i(FW_TICKS);
    fw_puts(" ticks of 8 robots; robot 8 at (");
    fw_put_f(r8->pos.x, 1);
    fw_putc(',');
    fw_put_f(r8->pos.y, 1);
    fw_puts("), ");
    fw_puts(nspp_robot_state_str(r8->state));
    fw_puts(", plan ");
    fw_put_i(r8->path.n);
    fw_puts(" points\n");
}

int main(void)
{
    uint32_t calib = 0;
    fw_icount_start();
    icount_ok = fw_icount_calibrate(&calib);
    fw_puts("nspp firmware image (mps2-an386, Cortex-M4F; capacities nspp_fw_config.h): ");
    fw_puts(icount_ok ? "instruction counting on (qemu -icount shift=0)\n"
                      : "no -icount: stack only\n");
    fw_puts("sizeof(nspp_planner) ");
    fw_put_u((uint32_t)sizeof(nspp_planner));
    fw_puts(", sizeof(nspp_fleet) ");
    fw_put_u((uint32_t)sizeof(nspp_fleet));
    fw_puts(", static workspace ");
    fw_put_u((uint32_t)sizeof ws);
    fw_puts(" bytes\n");
    run_planner();
    run_fleet();
    fw_puts(failures ? "image: FAILED\n" : "image: OK\n");
    return failures;
}
