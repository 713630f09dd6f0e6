/* Section layout shared by every Cortex-M board script (which defines the
 * FLASH and RAM regions and includes this file). The stack is a reserved
 * block at the top of RAM so that the RAM use of an image is data + bss +
 * stack, all visible to arm-none-eabi-size. */
ENTRY(Reset_Handler)

SECTIONS
{
    .text : {
        KEEP(*(.isr_vector))
        KEEP(*(.isr_vector_irq)) /* peripheral vectors, where an image has them */
        *(.text .text.*)
        *(.rodata .rodata.*)
        . = ALIGN(4);
    } > FLASH
    .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > FLASH
    _sidata = LOADADDR(.data);
    .data : {
        . = ALIGN(4);
        _sdata = .;
        *(.data .data.*)
        . = ALIGN(4);
        _edata = .;
    } > RAM AT > FLASH
    .bss (NOLOAD) : {
        . = ALIGN(4);
        _sbss = .;
        *(.bss .bss.* COMMON)
        . = ALIGN(4);
        _ebss = .;
    } > RAM
    .stack (NOLOAD) : {
        . = ALIGN(8);
        _sstack = .;
        . = . + STACK_SIZE;
        . = ALIGN(8);
        _estack = .;
    } > RAM
    /DISCARD/ : { *(.ARM.attributes.discard) }
}
