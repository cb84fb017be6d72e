/* Reset and exception handlers of the bare-metal test firmware (Cortex-M3,
 * M4F, M7 under QEMU). The reset handler enables the FPU before any code
 * that may touch a floating-point register, then does what a C runtime's
 * start-up does: .data copied from flash, .bss zeroed, constructors run
 * (__libc_init_array), semihosting's stdin/stdout/stderr opened
 * (initialise_monitor_handles, newlib's rdimon), main, exit. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "firmware.h"

extern uint32_t __data_load, __data_start, __data_end, __bss_start, __bss_end, __stack_top;
extern void __libc_init_array(void);
extern void initialise_monitor_handles(void);
extern int main(void);

/* With -nostartfiles nothing provides these; __libc_init_array calls _init. */
void _init(void) {}
void _fini(void) {}

/* Everything after the FPU is on: the compiler may use s0-s31 anywhere here. */
void ambc_start(void) __attribute__((noreturn, used));
void ambc_start(void) {
    const uint32_t* from = &__data_load;
    for (uint32_t* to = &__data_start; to < &__data_end;) *to++ = *from++;
    for (uint32_t* to = &__bss_start; to < &__bss_end;) *to++ = 0;
    __libc_init_array();
    initialise_monitor_handles();
    exit(main());
}

/* CPACR (0xE000ED88) bits 20-23: full access to CP10 and CP11, the FPU; on a
 * core without one (M3) the bits read back 0 and nothing changes. Written in
 * assembly so that no floating-point instruction can come first. */
__attribute__((naked, noreturn)) void Reset_Handler(void) {
    __asm volatile(
        "ldr r0, =0xE000ED88\n"
        "ldr r1, [r0]\n"
        "orr r1, r1, #(0xF << 20)\n"
        "str r1, [r0]\n"
        "dsb\n"
        "isb\n"
        "b ambc_start\n");
}

static void fault(const char* what) {
    /* Semihosting still works in a fault handler: say which, and fail. */
    fprintf(stderr, "firmware: %s\n", what);
    ambc_exit(1);
}
void NMI_Handler(void) { fault("NMI"); }
void HardFault_Handler(void) { fault("HardFault"); }
void MemManage_Handler(void) { fault("MemManage fault"); }
void BusFault_Handler(void) { fault("BusFault"); }
void UsageFault_Handler(void) { fault("UsageFault"); }
void Default_Handler(void) { fault("unexpected interrupt"); }

typedef void (*vector)(void);
/* The ARMv7-M vector table: initial stack pointer, then the exceptions;
 * SysTick (15) counts the counter's wraps (counter.c). */
__attribute__((section(".isr_vector"), used)) const vector vectors[16] = {
    (vector)(uintptr_t)&__stack_top,
    Reset_Handler,
    NMI_Handler,
    HardFault_Handler,
    MemManage_Handler,
    BusFault_Handler,
    UsageFault_Handler,
    0,
    0,
    0,
    0,
    Default_Handler, /* SVCall */
    Default_Handler, /* DebugMonitor */
    0,
    Default_Handler, /* PendSV */
    SysTick_Handler,
};
