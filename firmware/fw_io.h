/* Minimal board support for the emulated Cortex-M4F (QEMU mps2-an386): semihosted text
 * output and exit code, an instruction counter built on SysTick under `-icount shift=0`,
 * and stack painting. No newlib stdio: the firmware images link no printf. */
#ifndef FW_IO_H
#define FW_IO_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

/* Output goes to a line buffer flushed with one SYS_WRITE0 per line (or when full). */
void fw_puts(const char *s);           /* text as is */
void fw_putc(char c);
void fw_put_u(uint32_t v);             /* decimal */
void fw_put_i(int32_t v);
void fw_put_u64(uint64_t v);
void fw_put_hex(uint32_t v);           /* 0x%08x */
void fw_put_f(float v, int decimals);  /* fixed point, decimals 0..6; nan/inf spelled out */
void fw_put_pad(const char *s, int width); /* left-aligned, padded with spaces */
void fw_put_u_w(uint32_t v, int width);    /* right-aligned decimal */
void fw_flush(void);

/* Exit QEMU with `code` (semihosting SYS_EXIT_EXTENDED): the exit status of qemu. */
_Noreturn void fw_exit(int code);

/* Instruction counting. Under `qemu -icount shift=0` one instruction takes 1 ns of
 * virtual time; SysTick counts the 25 MHz processor clock, i.e. one tick per 40
 * instructions. fw_icount_start() programs SYST_RVR = 0xFFFFFF, SYST_CSR = 7 (processor
 * clock, interrupt, enable); the SysTick handler counts wraps, so spans of any length are
 * measured. fw_icount() returns instructions since fw_icount_start() (resolution 40).
 * Without -icount the figure is wall-clock noise: fw_icount_calibrate() tells them apart
 * (a fixed loop must take the same count twice, within the 40-instruction resolution,
 * and the runner must pass "icount" on the semihosting command line:
 * `-semihosting-config enable=on,target=native,arg=fw,arg=icount`). */
void fw_icount_start(void);
uint64_t fw_icount(void);
bool fw_icount_calibrate(uint32_t *loop_instr);

/* Sampling profile (under -icount: deterministic): SysTick interrupts every
 * `period_instr` instructions and counts the interrupted PC; fw_profile_stop() prints
 * "fw-prof <pc> <samples>" lines and restarts the instruction counter (fw_icount is
 * meaningless while profiling). */
void fw_profile_start(uint32_t period_instr);
void fw_profile_stop(void);

/* True when the semihosting command line (SYS_GET_CMDLINE) contains `word`. */
bool fw_cmdline_has(const char *word);

/* Stack painting. startup.c paints the whole stack with FW_STACK_PAINT before main;
 * fw_stack_repaint() re-paints everything below the caller's stack pointer,
 * fw_stack_peak() returns the deepest use, in bytes, since the last paint, counted from
 * the top of the stack, and fw_stack_sp_depth() the current depth (FW_SP_DEPTH() the
 * depth right where it is written, without a call). */
#define FW_SP_DEPTH() __extension__({ uint32_t sp_; __asm__ volatile("mov %0, sp" : "=r"(sp_)); \
    (uint32_t)((uintptr_t)fw_stack_top() - sp_); })
uintptr_t fw_stack_top(void);
#define FW_STACK_PAINT 0xC5C5C5C5u
void fw_stack_repaint(void);
uint32_t fw_stack_peak(void);
uint32_t fw_stack_sp_depth(void);
uint32_t fw_stack_size(void);

/* Stack bytes used by one call since `depth_before` = FW_SP_DEPTH() at the call site,
 * after a fw_stack_repaint() there. */
uint32_t fw_stack_used_since(uint32_t depth_before);

#endif
