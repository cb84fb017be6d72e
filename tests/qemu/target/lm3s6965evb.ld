/* QEMU's lm3s6965evb: Stellaris LM3S6965, Cortex-M3 without an FPU: 256 KiB
 * of flash at 0 and 64 KiB of SRAM at 0x20000000. Too small for the
 * power-optimal tables (244 KiB in float); the harness runs the specs that fit. */
MEMORY
{
    FLASH (rx) : ORIGIN = 0x00000000, LENGTH = 256K
    RAM (rwx) : ORIGIN = 0x20000000, LENGTH = 64K
}
INCLUDE sections.ld
