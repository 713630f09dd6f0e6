/* The minimal target HAL of the Cortex-M images: the SysTick period timer,
 * the sample/command mailboxes and the end of a run. */
#ifndef CM_TARGET_H
#define CM_TARGET_H

#include <stdint.h>
#include "cablemgr/cm_io.h"
#include "cm_mailbox.h"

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

/* PRIMASK critical section: the task's short copies that an ISR reads. */
static inline uint32_t cm_irq_save(void)
{
    uint32_t primask;
    __asm volatile("mrs %0, primask\n\tcpsid i" : "=r"(primask)::"memory");
    return primask;
}

static inline void cm_irq_restore(uint32_t primask)
{
    __asm volatile("msr primask, %0" ::"r"(primask) : "memory");
}

/* The mailbox a transport (a CAN receive interrupt, a debugger) fills with
 * the latest sample and operator command (the sequence lock of cm_mailbox.h)
 * and reads the command from (written by the task under cm_irq_save). */
typedef struct {
    cm_mbox_t in;
    cm_command_t command;
    volatile uint32_t ticks;
} cm_mailbox_t;

/* Attempts of one mailbox read: the writer would have to preempt the ~50
 * instructions of a copy this many times in a row to make it fail. */
#define CM_MBOX_TRIES 8u

/* Ends a run: semihosting exit in the test images, a parked core otherwise. */
void cm_target_exit(int code) __attribute__((noreturn));

#endif
