/* The minimal target HAL of the Cortex-M images: the SysTick period timer,
 * the sample/command mailboxes and the end of a run. */
#ifndef CM_TARGET_H
#define CM_TARGET_H

#include <stdint.h>
#include "cablemgr/cm_io.h"

#define CM_SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define CM_SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define CM_SYST_CVR (*(volatile uint32_t *)0xE000E018u)

/* SysTick from the processor clock, counting down from reload (24 bit). */
static inline void cm_systick_start(uint32_t reload, int irq)
{
    CM_SYST_CSR = 0;
    CM_SYST_RVR = reload & 0xFFFFFFu;
    CM_SYST_CVR = 0;
    CM_SYST_CSR = 5u | (irq ? 2u : 0u); /* CLKSOURCE = core, ENABLE, TICKINT */
}

static inline uint32_t cm_systick_now(void)
{
    return CM_SYST_CVR & 0xFFFFFFu;
}

/* The mailbox a transport (a CAN receive interrupt, a debugger) fills with
 * the latest sample and operator command and reads the command from; `fresh`
 * tells the control task a new sample is there. */
typedef struct {
    volatile uint32_t fresh;
    cm_sensor_t sensor;
    cm_operator_t op;
    cm_command_t command;
    volatile uint32_t ticks;
} cm_mailbox_t;

/* Ends a run: semihosting exit in the test images, a parked core otherwise. */
void cm_target_exit(int code) __attribute__((noreturn));

#endif
