/* In its own translation unit, so that no caller sees it is empty. */
#include "ambc_qemu.h"

void ambc_qemu_empty(const void* inputs, void* outputs) {
    (void)inputs;
    (void)outputs;
}
