/* The two semihosting calls newlib's rdimon does not wrap for us. */
#include "firmware.h"

static int semihost(int operation, void* argument) {
    register int r0 __asm__("r0") = operation;
    register void* r1 __asm__("r1") = argument;
    __asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

void ambc_exit(int status) {
    /* ADP_Stopped_ApplicationExit, or ADP_Stopped_RunTimeErrorUnknown. */
    semihost(0x18, (void*)(status == 0 ? 0x20026 : 0x20023));
    for (;;) {
    }
}

int ambc_command_line(char* buffer, int size) {
    struct {
        char* buffer;
        int size;
    } block = {buffer, size};
    return semihost(0x15, &block) == 0 ? block.size : -1;
}
