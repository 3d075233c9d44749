/* Startup for the emulated Cortex-M4F (QEMU mps2-an386): vector table, reset handler,
 * fault handlers. Reset order matters: the FPU is enabled (CPACR CP10/CP11 full access)
 * in assembly before any C code runs, because the compiler may use FPU registers
 * anywhere in C (hard-float ABI); a float instruction with the FPU off faults.
 * Built twice: with FW_MINIMAL for the shipped image (app.c: no stack paint, no SysTick
 * handler, so none of the bench code in fw_io.c is linked), without it for the bench and
 * test images. */
#include <stddef.h>
#include <stdint.h>

#include "fw_io.h"

extern uint32_t __data_load[], __data_start[], __data_end[], __bss_start[], __bss_end[];
extern uint32_t __stack_limit[], __stack_top[];
extern void (*__init_array_start[])(void);
extern void (*__init_array_end[])(void);

int main(void);
void Reset_Handler(void);
void fw_c_start(void);
void Default_Handler(void);
void HardFault_Handler(void);
void fw_fault_report(const uint32_t *frame, uint32_t exc);
void SysTick_Handler(void);

/* Reset: FPU on, then C. Nothing here may touch a float register. */
__attribute__((naked, noreturn)) void Reset_Handler(void)
{
    __asm__ volatile(
        "ldr r0, =0xE000ED88\n" /* CPACR */
        "ldr r1, [r0]\n"
        "orr r1, r1, #(0xF << 20)\n" /* CP10, CP11: full access */
        "str r1, [r0]\n"
        "dsb\n"
        "isb\n"
        "ldr r0, =__stack_top\n"
        "mov sp, r0\n"
        "b fw_c_start\n");
}

/* .data copy, .bss zero, stack paint, constructors, main, exit with main's status. */
__attribute__((noreturn)) void fw_c_start(void)
{
    const uint32_t *src = __data_load;
    for (uint32_t *dst = __data_start; dst < __data_end;)
        *dst++ = *src++;
    for (uint32_t *dst = __bss_start; dst < __bss_end;)
        *dst++ = 0u;
#ifndef FW_MINIMAL
    fw_stack_repaint();
#endif
    for (void (**f)(void) = __init_array_start; f < __init_array_end; f++)
        (*f)();
    fw_exit(main());
}

/* The two C library routines the library's code calls (struct copies, zeroing): word
 * loops when both ends are word-aligned, else bytes: 118 B instead of newlib-nano's 472 B
 * (make firmware: "C run-time"). The empty asm in each loop keeps it a loop whatever the
 * flags: GCC would otherwise turn it into a call to memcpy / memset, that is itself, and
 * the image would never return (seen with `make FW_SIZE_FLAGS= bench-fw`, which drops
 * -fno-tree-loop-distribute-patterns). */
typedef uint32_t __attribute__((may_alias)) fw_word;
#define FW_KEEP_LOOP() __asm__ volatile("")

void *memcpy(void *restrict dst, const void *restrict src, size_t n)
{
    unsigned char *d = dst;
    const unsigned char *s = src;
    if ((((uintptr_t)d | (uintptr_t)s) & 3u) == 0)
        for (; n >= 4; n -= 4, d += 4, s += 4) {
            *(fw_word *)d = *(const fw_word *)s;
            FW_KEEP_LOOP();
        }
    while (n--) {
        *d++ = *s++;
        FW_KEEP_LOOP();
    }
    return dst;
}

void *memset(void *dst, int c, size_t n)
{
    unsigned char *d = dst;
    if (((uintptr_t)d & 3u) == 0) {
        const uint32_t w = 0x01010101u * (unsigned char)c;
        for (; n >= 4; n -= 4, d += 4) {
            *(fw_word *)d = w;
            FW_KEEP_LOOP();
        }
    }
    while (n--) {
        *d++ = (unsigned char)c;
        FW_KEEP_LOOP();
    }
    return dst;
}

/* Any fault: print where, exit 3 (the test runner reports it as a crash). */
void fw_fault_report(const uint32_t *frame, uint32_t exc)
{
    fw_flush();
    fw_puts("\nFAULT: exception ");
#ifdef FW_MINIMAL
    fw_put_hex(exc); /* the shipped image links no decimal formatting (fw_put_u64) */
#else
    fw_put_u(exc);
#endif
    fw_puts(" pc=");
    fw_put_hex(frame[6]);
    fw_puts(" lr=");
    fw_put_hex(frame[5]);
    fw_puts(" cfsr=");
    fw_put_hex(*(volatile uint32_t *)0xE000ED28u);
#ifdef FW_MINIMAL
    fw_putc('\n');
#else
    fw_puts(" (a failed NSPP_ASSERT is a udf trap: usage fault, cfsr bit 16)\n");
#endif
    fw_exit(3);
}

__attribute__((naked)) void HardFault_Handler(void)
{
    __asm__ volatile(
        "tst lr, #4\n"
        "ite eq\n"
        "mrseq r0, msp\n"
        "mrsne r0, psp\n"
        "mrs r1, ipsr\n"
        "b fw_fault_report\n");
}

void Default_Handler(void) { HardFault_Handler(); }

typedef void (*vector)(void);

/* Cortex-M4 core vectors; the board's interrupts are unused (all disabled at reset).
 * The shipped image (FW_MINIMAL) stops after HardFault: MemManage, BusFault and UsageFault
 * are disabled at reset and escalate to HardFault, and it raises none of the later ones
 * (no svc, no PendSV, SysTick and the debug monitor never enabled), so those words are
 * never fetched: 48 B of flash (make firmware). */
__attribute__((section(".vectors"), used)) static const vector vectors[] = {
    (vector)(uintptr_t)__stack_top, /* initial MSP */
    Reset_Handler,
    HardFault_Handler, /* NMI */
    HardFault_Handler,
#ifndef FW_MINIMAL
    HardFault_Handler, /* MemManage (escalates to HardFault while disabled) */
    HardFault_Handler, /* BusFault */
    HardFault_Handler, /* UsageFault */
    0, 0, 0, 0,
    Default_Handler, /* SVC */
    Default_Handler, /* DebugMon */
    0,
    Default_Handler, /* PendSV */
    SysTick_Handler,
#endif
};
