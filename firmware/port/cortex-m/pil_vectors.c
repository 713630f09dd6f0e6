/* The peripheral interrupt vectors, placed right after the system vectors of
 * startup.c (sections.ld: .isr_vector_irq), with the UART receive interrupt
 * at its board's number (nRF51 UART0: 2, CMSDK UART0 RX: 0). Only the PIL
 * images link this; the shipped images have no interrupt but SysTick. */
#include <stdint.h>

#ifdef CM_PIL_CMSDK
#include "cmsdk_uart.h"
#else
#include "nrf51_uart.h"
#endif

void Default_Handler(void);
void cm_pil_uart_irq(void);

typedef void (*irq_vector_t)(void);
#define D Default_Handler
#define IRQ(n) ((n) == CM_PIL_UART_IRQ ? cm_pil_uart_irq : D)
__attribute__((section(".isr_vector_irq"), used)) const irq_vector_t cm_irq_vectors[32] = {
    IRQ(0),  IRQ(1),  IRQ(2),  IRQ(3),  IRQ(4),  IRQ(5),  IRQ(6),  IRQ(7),  IRQ(8),  IRQ(9),  IRQ(10),
    IRQ(11), IRQ(12), IRQ(13), IRQ(14), IRQ(15), IRQ(16), IRQ(17), IRQ(18), IRQ(19), IRQ(20), IRQ(21),
    IRQ(22), IRQ(23), IRQ(24), IRQ(25), IRQ(26), IRQ(27), IRQ(28), IRQ(29), IRQ(30), IRQ(31),
};
