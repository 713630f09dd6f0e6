/* The firmware image: the control task at CM_PERIOD_MS on SysTick, reading
 * the mailbox and writing the command back. A CAN driver (or a debugger)
 * owns the other side of the mailbox: it publishes with cm_mbox_write from
 * its receive interrupt and reads cm_mailbox.command with the task's copy
 * made under a PRIMASK critical section (cm_mailbox.h). */
#include "cablemgr/cablemgr.h"
#include "cm_target.h"

#ifndef CM_CPU_HZ
#define CM_CPU_HZ 16000000u
#endif

/* Port-level state (the core itself holds none); the parameters live in
 * flash. */
static const cm_params_t params = CM_PARAMS_DEFAULT;
static cm_ctrl_t ctrl;
cm_mailbox_t cm_mailbox;

void SysTick_Handler(void)
{
    cm_mailbox.ticks++;
}

void cm_target_exit(int code)
{
    (void)code;
    for (;;)
        __asm volatile("wfi");
}

int main(void)
{
    if (cm_init(&ctrl, &params) != CM_OK)
        return 1;
    /* 100 ms at CM_CPU_HZ needs a prescaled SysTick on fast parts: count
     * 10 ms ticks (within the 24-bit reload up to 1.6 GHz) */
    cm_systick_start(CM_CPU_HZ / 100u - 1u, 1);
    uint32_t next = 0, last_seq = 0;
    cm_mbox_sample_t in = {0};
    for (;;) {
        while ((int32_t)(cm_mailbox.ticks - next) < 0)
            __asm volatile("wfi");
        next += CM_PERIOD_MS / 10;
        /* A new publication is a fresh sample; a read the writer kept
         * preempting leaves the previous one, not fresh. */
        uint32_t seq = last_seq;
        if (cm_mbox_read(&cm_mailbox.in, &in, &seq, CM_MBOX_TRIES) != 0)
            seq = last_seq;
        /* in place: a second cm_sensor_t would cost the M0+ image's stack
         * its size; both flags are set again every period */
        in.sensor.tension_fresh = (uint8_t)(seq != last_seq);
        in.sensor.sheave_tension_fresh = (uint8_t)(in.sensor.sheave_tension_fresh && seq != last_seq);
        last_seq = seq;
        cm_command_t out;
        cm_step(&ctrl, &in.sensor, &in.op, &out);
        uint32_t primask = cm_irq_save();
        cm_mailbox.command = out;
        cm_irq_restore(primask);
    }
}
