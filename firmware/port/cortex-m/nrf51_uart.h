/* The nRF51 UART0 (QEMU -M microbit): just what the PIL image uses. QEMU
 * ignores the baud rate; the part needs ENABLE = 4 and the STARTRX/STARTTX
 * tasks, and EVENTS_RXDRDY must be cleared before RXD is read (reading RXD
 * raises the event again when the FIFO holds more). */
#ifndef NRF51_UART_H
#define NRF51_UART_H

#include <stdint.h>

#define NRF51_UART_REG(off) (*(volatile uint32_t *)(0x40002000u + (off)))
#define NRF51_UART_TASKS_STARTRX NRF51_UART_REG(0x000u)
#define NRF51_UART_TASKS_STARTTX NRF51_UART_REG(0x008u)
#define NRF51_UART_EVENTS_RXDRDY NRF51_UART_REG(0x108u)
#define NRF51_UART_EVENTS_TXDRDY NRF51_UART_REG(0x11Cu)
#define NRF51_UART_EVENTS_ERROR NRF51_UART_REG(0x124u)
#define NRF51_UART_INTENSET NRF51_UART_REG(0x304u)
#define NRF51_UART_ENABLE NRF51_UART_REG(0x500u)
#define NRF51_UART_RXD NRF51_UART_REG(0x518u)
#define NRF51_UART_TXD NRF51_UART_REG(0x51Cu)
#define NRF51_UART_BAUDRATE NRF51_UART_REG(0x524u)
#define NRF51_UART_INT_RXDRDY (1u << 2)
#define NRF51_UART0_IRQ 2u /* peripheral ID = (base >> 12) & 0x1F */

#define CM_NVIC_ISER (*(volatile uint32_t *)0xE000E100u)
#define CM_SCB_ICSR (*(volatile uint32_t *)0xE000ED04u)
#define CM_ICSR_PENDSTSET (1u << 26)

#define CM_PIL_UART_IRQ NRF51_UART0_IRQ

static inline void cm_pil_uart_init(void)
{
    NRF51_UART_BAUDRATE = 0x01D7E000u; /* 115200 on the part */
    NRF51_UART_ENABLE = 4u;
    NRF51_UART_EVENTS_RXDRDY = 0;
    NRF51_UART_EVENTS_TXDRDY = 0;
    NRF51_UART_TASKS_STARTTX = 1u;
    NRF51_UART_TASKS_STARTRX = 1u;
    NRF51_UART_INTENSET = NRF51_UART_INT_RXDRDY;
    CM_NVIC_ISER = 1u << NRF51_UART0_IRQ;
}

static inline void cm_pil_uart_putc(uint8_t c)
{
    NRF51_UART_TXD = c;
    while (!NRF51_UART_EVENTS_TXDRDY) {
    }
    NRF51_UART_EVENTS_TXDRDY = 0;
}

/* In the RX interrupt: every byte received (the event cleared before RXD). */
#define CM_PIL_UART_DRAIN(on_byte)                                                                           \
    do {                                                                                                     \
        while (NRF51_UART_EVENTS_RXDRDY) {                                                                   \
            NRF51_UART_EVENTS_RXDRDY = 0;                                                                    \
            on_byte((uint8_t)NRF51_UART_RXD);                                                                \
        }                                                                                                    \
        NRF51_UART_EVENTS_ERROR = 0;                                                                         \
    } while (0)

#endif
