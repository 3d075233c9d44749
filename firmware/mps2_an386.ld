/* Linker script for the QEMU mps2-an386 board (ARM MPS2 FPGA image AN386, Cortex-M4F).
 * Memory map (as QEMU 7.2's `info mtree` shows it for this board):
 *   0x00000000  4 MiB  ZBT SSRAM1   code ("flash": vector table, .text, .rodata, .data image)
 *   0x20000000  4 MiB  ZBT SSRAM2/3 data (.data, .bss, heap-free, stack at the top)
 * The budgets (32 KiB text, 64 KiB RAM, 4 KiB stack) are checked by firmware/fw_report.sh,
 * not here: the board has more memory than the budget so that over-budget builds still
 * run and can be measured.
 * FW_STACK_SIZE: bytes reserved for the main stack (painted by startup.c, measured). */
ENTRY(Reset_Handler)

FW_STACK_SIZE = DEFINED(FW_STACK_SIZE) ? FW_STACK_SIZE : 0x8000;

MEMORY
{
    FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
    RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

SECTIONS
{
    .text :
    {
        KEEP(*(.vectors))
        *(.text .text.*)
        *(.rodata .rodata.*)
        . = ALIGN(4);
    } > FLASH

    .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > FLASH
    .ARM.exidx : { __exidx_start = .; *(.ARM.exidx*) __exidx_end = .; } > FLASH

    .init_array :
    {
        __init_array_start = .;
        KEEP(*(SORT(.init_array.*)))
        KEEP(*(.init_array))
        __init_array_end = .;
    } > FLASH

    . = ALIGN(4);
    __data_load = .;
    .data : AT(__data_load)
    {
        __data_start = .;
        *(.data .data.*)
        . = ALIGN(4);
        __data_end = .;
    } > RAM

    .bss (NOLOAD) :
    {
        __bss_start = .;
        *(.bss .bss.*)
        *(COMMON)
        . = ALIGN(8);
        __bss_end = .;
    } > RAM

    /* Main stack: its own section so that `size -A` shows it; grows down from __stack_top. */
    .stack (NOLOAD) :
    {
        . = ALIGN(8);
        __stack_limit = .;
        . = . + FW_STACK_SIZE;
        . = ALIGN(8);
        __stack_top = .;
    } > RAM

    /* Emulator-only buffers (the sampling profile of fw_io.c): not part of the image's
     * RAM budget, never on a real board. */
    .fwbench (NOLOAD) :
    {
        . = ALIGN(4);
        *(.fwbench .fwbench.*)
    } > RAM

    /* newlib's sbrk must never be linked: no heap. */
    PROVIDE(end = .);

    /DISCARD/ : { *(.ARM.attributes.discard) }
}
