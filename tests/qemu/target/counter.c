/* Instructions counted with SysTick. Under `qemu-system-arm -icount shift=0`
 * every instruction advances the virtual clock by exactly 1 ns, and SysTick
 * on the processor clock (CLKSOURCE = 1; 25 MHz on the mps2 boards, 12.5 MHz
 * on lm3s6965evb) decrements once every 40 (80) of them, identically from
 * run to run. The firmware calibrates ticks to instructions with
 * ambc_known_instructions rather than assuming the board's clock. QEMU 7.2
 * has no DWT cycle counter (CYCCNT reads 0). */
#include "firmware.h"

#define SYST_CSR (*(volatile uint32_t*)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t*)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t*)0xE000E018u)
#define RELOAD 0x00FFFFFFu

static volatile uint32_t wraps;

void SysTick_Handler(void) { ++wraps; }

void ambc_counter_start(void) {
    SYST_CSR = 0;
    SYST_RVR = RELOAD;
    SYST_CVR = 0; /* any write clears it; it reloads on the next tick */
    wraps = 0;
    SYST_CSR = 7; /* processor clock, interrupt on wrap, enabled */
    /* QEMU raises the wrap interrupt once as the counter first loads from
     * 0, a few instructions later: wait a few ticks past the reload, so that
     * this spurious wrap lands here and not inside a measurement. */
    while (SYST_CVR == 0 || SYST_CVR > RELOAD - 4u) {
    }
    wraps = 0;
}

uint64_t ambc_counter_ticks(void) {
    uint32_t before, value;
    do {
        before = wraps;
        value = SYST_CVR;
    } while (before != wraps);
    return (uint64_t)before * (RELOAD + 1u) + (RELOAD - value);
}

__attribute__((naked)) void ambc_known_instructions(uint32_t n) {
    (void)n;
    __asm volatile(
        "1: subs r0, r0, #1\n"
        "   bne 1b\n"
        "   bx lr\n");
}

/* r0 fn, r1 in, r2 out, r3 low. Uses no stack of its own below the pushed
 * pair until fn is called, so every painted word fn's call leaves dirty is
 * fn's (and its callees'). */
__attribute__((naked)) uintptr_t ambc_stack_probe(void (*fn)(const void*, void*), const void* in, void* out,
                                                  uint32_t* low) {
    (void)fn;
    (void)in;
    (void)out;
    (void)low;
    __asm volatile(
        "   push {r4, r5, r6, lr}\n"
        "   mov r4, sp\n"
        "   ldr r5, =0xA5C3E1F7\n"
        "1: cmp r3, r4\n"
        "   bhs 2f\n"
        "   str r5, [r3], #4\n"
        "   b 1b\n"
        "2: mov r6, r0\n"
        "   mov r0, r1\n"
        "   mov r1, r2\n"
        "   blx r6\n"
        "   mov r0, r4\n"
        "   pop {r4, r5, r6, pc}\n");
}
