/* A Cortex-M4F part (e.g. 256 KiB flash / 64 KiB RAM). */
MEMORY
{
    FLASH (rx) : ORIGIN = 0x08000000, LENGTH = 256K
    RAM (rwx)  : ORIGIN = 0x20000000, LENGTH = 64K
}
STACK_SIZE = 1024;
INCLUDE sections.ld
