/* A small Cortex-M0+ part (e.g. 32 KiB flash / 8 KiB RAM); the image's own
 * budget is 8 KiB text and 1 KiB RAM. */
MEMORY
{
    FLASH (rx) : ORIGIN = 0x08000000, LENGTH = 32K
    RAM (rwx)  : ORIGIN = 0x20000000, LENGTH = 8K
}
STACK_SIZE = 696;
INCLUDE sections.ld
