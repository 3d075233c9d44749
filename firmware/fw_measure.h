/* What the bench image (main.c) and the warehouse-floor image (floor_app.c) print per
 * measured call, in one place: the "fw-stack" / "fw-instr" lines that
 * firmware/fw_report.sh and firmware/bench.mk read, the measuring macro, and a
 * capacity error spelled as the host spells it ("sites: 824 needed, NSPP_MAX_SITES
 * 512"). Header-only: each image includes it once; the paper image (app.c) does not. */
#ifndef FW_MEASURE_H
#define FW_MEASURE_H

#include <nspp/planner.h>

#include "fw_io.h"

/* Set by the image once fw_icount_calibrate() says the counter is exact. */
static bool icount_ok;

/* Instruction count at the start of the call FW_MEASURE is measuring (after its stack
 * repaint), for phase figures taken inside that call. */
static uint64_t measure_t0;

__attribute__((unused)) static void report(const char *name, uint32_t stack, uint64_t instr)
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

/* "<what>: <needed> needed, <NAME> <value>" for the planner's last capacity error;
 * nothing when there was none. */
__attribute__((unused)) static void put_capacity(const nspp_capacity_info *c)
{
    if (c->limit == NSPP_LIMIT_NONE)
        return;
    fw_puts(nspp_limit_what(c->limit));
    fw_puts(": ");
    fw_put_i(c->needed);
    fw_puts(" needed, ");
    fw_puts(nspp_limit_name(c->limit));
    fw_putc(' ');
    fw_put_i((int32_t)nspp_limit_value(c->limit));
}

#endif
