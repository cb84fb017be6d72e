/* The test firmware's pieces: semihosting beyond newlib's, the SysTick
 * instruction counter, the stack probe. */
#ifndef AMBC_QEMU_FIRMWARE_H
#define AMBC_QEMU_FIRMWARE_H

#include <stdint.h>

/* SYS_EXIT: 0 ends QEMU with status 0, anything else with status 1. */
void ambc_exit(int status) __attribute__((noreturn));
/* SYS_GET_CMDLINE: the -semihosting-config arg=... words, joined by spaces. */
int ambc_command_line(char* buffer, int size);

/* SysTick on the processor clock, wraps counted: ticks since ambc_counter_start. */
void SysTick_Handler(void);
void ambc_counter_start(void);
uint64_t ambc_counter_ticks(void);
/* 2 n + 1 instructions after the call (a counted loop in assembly, n >= 1): two
 * calls differ by exactly 2 (n2 - n1), which calibrates ticks to instructions. */
void ambc_known_instructions(uint32_t n);

/* Calls fn(in, out) with every word of [low, sp) painted first; returns the
 * stack pointer at the call, so that the deepest word no longer painted
 * tells the stack the call used. */
uintptr_t ambc_stack_probe(void (*fn)(const void*, void*), const void* in, void* out, uint32_t* low);
#define AMBC_STACK_PAINT 0xA5C3E1F7u

#endif
