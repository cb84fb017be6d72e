/* QEMU's mps2-an386: Cortex-M4 with FPv4-SP (the AN386 FPGA image for the
 * MPS2 board): 4 MiB of code memory at 0 and 4 MiB of RAM at 0x20000000. */
MEMORY
{
    FLASH (rx) : ORIGIN = 0x00000000, LENGTH = 4M
    RAM (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}
INCLUDE sections.ld
