/* QEMU's mps2-an500: Cortex-M7 with FPv5-D16 (double precision), on the
 * same memory map as mps2-an386: 4 MiB at 0, 4 MiB of RAM at 0x20000000. */
MEMORY
{
    FLASH (rx) : ORIGIN = 0x00000000, LENGTH = 4M
    RAM (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}
INCLUDE sections.ld
