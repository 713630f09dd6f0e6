/* The CMSDK APB UART0 of QEMU -M mps2-an385/an386: just what the PIL image
 * uses. A one-byte receive register (about 50 us a byte host to guest under
 * QEMU); RX interrupt 0, cleared in INTCLEAR. */
#ifndef CMSDK_UART_H
#define CMSDK_UART_H

#include <stdint.h>

#define CMSDK_UART_REG(off) (*(volatile uint32_t *)(0x40004000u + (off)))
#define CMSDK_UART_DATA CMSDK_UART_REG(0x00u)
#define CMSDK_UART_STATE CMSDK_UART_REG(0x04u)
#define CMSDK_UART_CTRL CMSDK_UART_REG(0x08u)
#define CMSDK_UART_INTCLEAR CMSDK_UART_REG(0x0Cu)
#define CMSDK_UART_BAUDDIV CMSDK_UART_REG(0x10u)
#define CMSDK_UART_STATE_TXFULL (1u << 0)
#define CMSDK_UART_STATE_RXFULL (1u << 1)
#define CMSDK_UART_CTRL_TX_EN (1u << 0)
#define CMSDK_UART_CTRL_RX_EN (1u << 1)
#define CMSDK_UART_CTRL_RX_INTEN (1u << 3)
#define CMSDK_UART_INT_RX (1u << 1)
#define CMSDK_UART0_RX_IRQ 0u

#define CM_NVIC_ISER (*(volatile uint32_t *)0xE000E100u)
#define CM_SCB_ICSR (*(volatile uint32_t *)0xE000ED04u)
#define CM_ICSR_PENDSTSET (1u << 26)

#define CM_PIL_UART_IRQ CMSDK_UART0_RX_IRQ

static inline void cm_pil_uart_init(void)
{
    CMSDK_UART_BAUDDIV = 16u; /* the smallest valid divider; QEMU ignores the rate */
    CMSDK_UART_CTRL = CMSDK_UART_CTRL_TX_EN | CMSDK_UART_CTRL_RX_EN | CMSDK_UART_CTRL_RX_INTEN;
    CM_NVIC_ISER = 1u << CMSDK_UART0_RX_IRQ;
}

static inline void cm_pil_uart_putc(uint8_t c)
{
    while (CMSDK_UART_STATE & CMSDK_UART_STATE_TXFULL) {
    }
    CMSDK_UART_DATA = c;
}

/* In the RX interrupt: every byte received, then the interrupt cleared. */
#define CM_PIL_UART_DRAIN(on_byte)                                                                           \
    do {                                                                                                     \
        CMSDK_UART_INTCLEAR = CMSDK_UART_INT_RX;                                                             \
        while (CMSDK_UART_STATE & CMSDK_UART_STATE_RXFULL)                                                   \
            on_byte((uint8_t)CMSDK_UART_DATA);                                                               \
    } while (0)

#endif
