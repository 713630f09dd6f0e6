/* QEMU -M mps2-an385 / mps2-an386 (Cortex-M3 / M4): 4 MiB SSRAM1 at 0 for
 * code, SSRAM2/3 at 0x20000000 for data. */
MEMORY
{
    FLASH (rx) : ORIGIN = 0x00000000, LENGTH = 4096K
    RAM (rwx)  : ORIGIN = 0x20000000, LENGTH = 4096K
}
STACK_SIZE = 16384;
INCLUDE sections.ld
