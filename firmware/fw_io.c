/* Board support for QEMU mps2-an386: see fw_io.h. */
#include "fw_io.h"

/* ---------------------------------------------------------------- semihosting */
#define SYS_WRITE0 0x04
#define SYS_EXIT 0x18
#define SYS_EXIT_EXTENDED 0x20
#define ADP_STOPPED_APPLICATION_EXIT 0x20026

static int semihost(int op, const void *arg)
{
    register int r0 __asm__("r0") = op;
    register const void *r1 __asm__("r1") = arg;
    __asm__ volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

static char line[160];
static size_t line_n;

void fw_flush(void)
{
    if (line_n == 0)
        return;
    line[line_n] = '\0';
    (void)semihost(SYS_WRITE0, line);
    line_n = 0;
}

void fw_putc(char c)
{
    line[line_n++] = c;
    if (c == '\n' || line_n == sizeof line - 1)
        fw_flush();
}

void fw_puts(const char *s)
{
    while (*s)
        fw_putc(*s++);
}

void fw_put_u64(uint64_t v)
{
    char buf[24];
    int n = 0;
    /* Above 32 bits: long division by 10 in 16-bit digits (each partial dividend is
     * < 10 * 2^16, so the hardware 32-bit UDIV does it; no libgcc 64-bit division). */
    while (v > 0xFFFFFFFFu) {
        const uint32_t hi = (uint32_t)(v >> 32), lo = (uint32_t)v;
        const uint32_t qh = hi / 10u, r1 = hi % 10u;
        const uint32_t m = (r1 << 16) | (lo >> 16), qm = m / 10u, r2 = m % 10u;
        const uint32_t l = (r2 << 16) | (lo & 0xFFFFu), ql = l / 10u;
        buf[n++] = (char)('0' + (int)(l % 10u));
        v = ((uint64_t)qh << 32) | (uint64_t)((qm << 16) | ql);
    }
    uint32_t w = (uint32_t)v;
    do {
        buf[n++] = (char)('0' + (int)(w % 10u));
        w /= 10u;
    } while (w != 0u);
    while (n > 0)
        fw_putc(buf[--n]);
}

void fw_put_u(uint32_t v) { fw_put_u64(v); }

void fw_put_i(int32_t v)
{
    if (v < 0) {
        fw_putc('-');
        fw_put_u64((uint64_t)(-(int64_t)v));
    } else {
        fw_put_u64((uint64_t)v);
    }
}

void fw_put_hex(uint32_t v)
{
    static const char digits[] = "0123456789abcdef";
    fw_puts("0x");
    for (int s = 28; s >= 0; s -= 4)
        fw_putc(digits[(v >> s) & 0xFu]);
}

void fw_put_f(float v, int decimals)
{
    if (v != v) {
        fw_puts("nan");
        return;
    }
    if (v < 0.0f) {
        fw_putc('-');
        v = -v;
    }
    uint32_t scale = 1u;
    for (int i = 0; i < decimals; i++)
        scale *= 10u;
    /* Float to 32-bit integer only (vcvt): a float-to-64-bit conversion would link
     * libgcc's __fixunssfdi, which is written with soft-double arithmetic. */
    const float scaled = v * (float)scale + 0.5f;
    if (!(scaled < 4.0e9f)) {
        fw_puts(v < 4.0e9f ? "(too many digits)" : "inf");
        return;
    }
    const uint32_t fixed = (uint32_t)scaled;
    fw_put_u(fixed / scale);
    if (decimals > 0) {
        fw_putc('.');
        uint32_t frac = fixed % scale;
        for (uint32_t d = scale / 10u; d > 0u; d /= 10u) {
            fw_putc((char)('0' + (int)(frac / d)));
            frac %= d;
        }
    }
}

void fw_put_pad(const char *s, int width)
{
    int n = 0;
    while (s[n])
        fw_putc(s[n++]);
    for (; n < width; n++)
        fw_putc(' ');
}

void fw_put_u_w(uint32_t v, int width)
{
    int digits = 1;
    for (uint32_t t = v; t >= 10u; t /= 10u)
        digits++;
    for (; digits < width; digits++)
        fw_putc(' ');
    fw_put_u(v);
}

_Noreturn void fw_exit(int code)
{
    fw_flush();
    uint32_t block[2] = {ADP_STOPPED_APPLICATION_EXIT, (uint32_t)code};
    (void)semihost(SYS_EXIT_EXTENDED, block);
    /* Old hosts without SYS_EXIT_EXTENDED: plain exit (status 0 or 1). */
    (void)semihost(SYS_EXIT, (const void *)(uintptr_t)(code == 0 ? ADP_STOPPED_APPLICATION_EXIT : 0x20024));
    for (;;)
        __asm__ volatile("wfi");
}

/* ---------------------------------------------------------------- SysTick */
#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)
#define SYST_RELOAD 0xFFFFFFu
#define INSTR_PER_TICK 40u

static volatile uint32_t systick_wraps;

/* Sampling profile: when on, SysTick fires every `period` ticks and the interrupted PC
 * is counted in a small open-addressing table. */
#define PROF_SLOTS 2048
#define PROF_PROBES 8
static volatile bool prof_on;
/* Emulator-only memory (section .fwbench, outside the RAM budget; see the linker script). */
__attribute__((section(".fwbench"))) static uint32_t prof_pc[PROF_SLOTS], prof_n[PROF_SLOTS];
static uint32_t prof_lost;

void SysTick_Handler(void);
void fw_systick_c(const uint32_t *frame);

/* The exception frame is on the main stack (the image never uses the process stack). */
__attribute__((naked)) void SysTick_Handler(void)
{
    __asm__ volatile("mrs r0, msp\n"
                     "b fw_systick_c\n");
}

void fw_systick_c(const uint32_t *frame)
{
    if (!prof_on) {
        systick_wraps++;
        return;
    }
    const uint32_t pc = frame[6];
    uint32_t h = (pc >> 1) * 2654435761u;
    for (uint32_t k = 0; k < PROF_PROBES; k++) {
        const uint32_t i = (h + k) % PROF_SLOTS;
        if (prof_n[i] == 0u || prof_pc[i] == pc) {
            prof_pc[i] = pc;
            prof_n[i]++;
            return;
        }
    }
    prof_lost++;
}

void fw_profile_start(uint32_t period_instr)
{
    for (uint32_t i = 0; i < PROF_SLOTS; i++)
        prof_n[i] = 0u;
    prof_lost = 0u;
    SYST_CSR = 0u;
    SYST_RVR = period_instr / 40u - 1u;
    SYST_CVR = 0u;
    prof_on = true;
    SYST_CSR = 7u;
}

void fw_profile_stop(void)
{
    SYST_CSR = 0u;
    prof_on = false;
    for (uint32_t i = 0; i < PROF_SLOTS; i++) {
        if (prof_n[i] == 0u)
            continue;
        fw_puts("fw-prof ");
        fw_put_hex(prof_pc[i]);
        fw_putc(' ');
        fw_put_u(prof_n[i]);
        fw_putc('\n');
    }
    if (prof_lost) {
        fw_puts("fw-prof lost ");
        fw_put_u(prof_lost);
        fw_putc('\n');
    }
    fw_icount_start();
}

void fw_icount_start(void)
{
    SYST_CSR = 0u;
    SYST_RVR = SYST_RELOAD;
    SYST_CVR = 0u; /* any write clears the counter; it reloads on the next clock */
    systick_wraps = 0u;
    SYST_CSR = 7u; /* CLKSOURCE = processor, TICKINT, ENABLE */
    /* The counter reads 0 until the first clock reloads it (that reload raises no
     * interrupt): wait for it so that the first reading is not a phantom wrap. */
    while (SYST_CVR == 0u) {
    }
}

uint64_t fw_icount(void)
{
    uint32_t w0, w1, cvr;
    do { /* a wrap between the two reads: read again */
        w0 = systick_wraps;
        cvr = SYST_CVR;
        w1 = systick_wraps;
    } while (w0 != w1);
    uint64_t ticks = (uint64_t)w0 * (SYST_RELOAD + 1u) + (SYST_RELOAD - cvr);
    return ticks * INSTR_PER_TICK;
}

/* A loop of known shape; its instruction count must be identical on two runs when
 * -icount is on (and is almost never identical on wall-clock time). */
static __attribute__((noinline)) void calib_loop(uint32_t n)
{
    for (volatile uint32_t i = 0; i < n; i++) {
    }
}

bool fw_icount_calibrate(uint32_t *loop_instr)
{
    uint64_t a[3];
    for (int k = 0; k < 3; k++) {
        uint64_t t0 = fw_icount();
        calib_loop(20000u);
        a[k] = fw_icount() - t0;
    }
    *loop_instr = (uint32_t)a[2];
    /* Counts are quantised to 40 instructions: two runs of the loop agree within 2 ticks
     * under -icount; the runner also says so on the semihosting command line. */
    const uint64_t d = a[1] > a[2] ? a[1] - a[2] : a[2] - a[1];
    return d <= 2u * INSTR_PER_TICK && a[2] > 0u && fw_cmdline_has("icount");
}

#define SYS_GET_CMDLINE 0x15

bool fw_cmdline_has(const char *word)
{
    static char cmd[128];
    struct {
        char *buf;
        int len;
    } block = {cmd, (int)sizeof cmd - 1};
    if (semihost(SYS_GET_CMDLINE, &block) != 0)
        return false;
    cmd[block.len >= 0 && block.len < (int)sizeof cmd ? block.len : 0] = '\0';
    for (const char *p = cmd; *p; p++) {
        const char *a = p, *b = word;
        while (*a && *b && *a == *b) {
            a++;
            b++;
        }
        if (*b == '\0')
            return true;
    }
    return false;
}

/* ---------------------------------------------------------------- stack */
extern uint32_t __stack_limit[], __stack_top[];

static uint32_t sp_now(void)
{
    uint32_t sp;
    __asm__ volatile("mov %0, sp" : "=r"(sp));
    return sp;
}

/* Paints every word from the stack limit up to the caller's stack pointer: naked and
 * register-only, so nothing of its own lies below sp, and a measured call's use starts
 * exactly at the caller's sp. (Exception frames land below sp at any time and are dead
 * once popped, so painting over them is harmless.) */
__attribute__((naked)) void fw_stack_repaint(void)
{
    __asm__ volatile(
        "ldr r0, =__stack_limit\n"
        "mov r1, sp\n"
        "ldr r2, =0xC5C5C5C5\n"
        "1: cmp r0, r1\n"
        "bhs 2f\n"
        "str r2, [r0], #4\n"
        "b 1b\n"
        "2: bx lr\n");
}

uint32_t fw_stack_peak(void)
{
    const volatile uint32_t *p = __stack_limit;
    while (p < __stack_top && *p == FW_STACK_PAINT)
        p++;
    return (uint32_t)((uintptr_t)__stack_top - (uintptr_t)p);
}

uint32_t fw_stack_sp_depth(void) { return (uint32_t)((uintptr_t)__stack_top - sp_now()); }

uint32_t fw_stack_size(void) { return (uint32_t)((uintptr_t)__stack_top - (uintptr_t)__stack_limit); }

uintptr_t fw_stack_top(void) { return (uintptr_t)__stack_top; }

uint32_t fw_stack_used_since(uint32_t depth_before)
{
    const uint32_t peak = fw_stack_peak();
    return peak > depth_before ? peak - depth_before : 0u;
}
