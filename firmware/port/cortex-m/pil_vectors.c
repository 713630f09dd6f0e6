/* The nRF51's 32 peripheral interrupt vectors, placed right after the system
 * vectors of startup.c (sections.ld: .isr_vector_irq). Only the PIL image
 * links this; the shipped image has no interrupt but SysTick. */
#include <stdint.h>

void Default_Handler(void);
void UART0_IRQHandler(void);

typedef void (*irq_vector_t)(void);
__attribute__((section(".isr_vector_irq"), used)) const irq_vector_t cm_irq_vectors[32] = {
    Default_Handler, Default_Handler, UART0_IRQHandler, Default_Handler, Default_Handler, Default_Handler,
    Default_Handler, Default_Handler, Default_Handler,  Default_Handler, Default_Handler, Default_Handler,
    Default_Handler, Default_Handler, Default_Handler,  Default_Handler, Default_Handler, Default_Handler,
    Default_Handler, Default_Handler, Default_Handler,  Default_Handler, Default_Handler, Default_Handler,
    Default_Handler, Default_Handler, Default_Handler,  Default_Handler, Default_Handler, Default_Handler,
    Default_Handler, Default_Handler,
};
