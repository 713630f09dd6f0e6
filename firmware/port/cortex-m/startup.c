/* Reset handler and vector table for every Cortex-M image: copy .data,
 * clear .bss, enable the FPU where there is one, run main. The stack is the
 * linker script's reserved block (newlib's rdimon startup would place it
 * outside these boards' RAM). */
#include <stdint.h>
#include "cm_target.h"

/* linker-script symbols: addresses only */
extern uint32_t _sidata[], _sdata[], _edata[], _sbss[], _ebss[], _estack[];
int main(void);

void Reset_Handler(void);
void Default_Handler(void);
void SysTick_Handler(void) __attribute__((weak, alias("Default_Handler")));

void Reset_Handler(void)
{
    uintptr_t n_data = ((uintptr_t)_edata - (uintptr_t)_sdata) / sizeof(uint32_t);
    uintptr_t n_bss = ((uintptr_t)_ebss - (uintptr_t)_sbss) / sizeof(uint32_t);
    for (uintptr_t i = 0; i < n_data; i++)
        _sdata[i] = _sidata[i];
    for (uintptr_t i = 0; i < n_bss; i++)
        _sbss[i] = 0;
#if defined(__ARM_FP)
    /* CP10/CP11 full access: the core's integer code needs no FPU, but the
     * hard-float ABI may still save FP registers */
    *(volatile uint32_t *)0xE000ED88u |= 0xFu << 20;
    __asm volatile("dsb\n\tisb");
#endif
    cm_target_exit(main());
}

/* Faults end the run: in a test image with a failure code, on hardware in a
 * parked loop. */
void Default_Handler(void)
{
    cm_target_exit(0x7f);
}

typedef void (*vector_t)(void);
__attribute__((section(".isr_vector"), used)) const vector_t cm_vectors[16] = {
    (vector_t)(uintptr_t)_estack, /* initial stack pointer */
    Reset_Handler,
    Default_Handler, /* NMI */
    Default_Handler, /* HardFault */
    Default_Handler, /* MemManage (v7-M) */
    Default_Handler, /* BusFault (v7-M) */
    Default_Handler, /* UsageFault (v7-M) */
    0,
    0,
    0,
    0,
    Default_Handler, /* SVCall */
    Default_Handler, /* DebugMon */
    0,
    Default_Handler, /* PendSV */
    SysTick_Handler,
};
