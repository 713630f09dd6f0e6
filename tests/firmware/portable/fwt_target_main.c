/* The portable firmware tests on the emulated MCU: the same cases and the
 * same vector CRC as the host runner, then the time one cm_step takes,
 * measured with SysTick (under QEMU -icount the count is an instruction
 * count: 1 ns per instruction, so ticks / clock = instructions). */
#include "cablemgr/cablemgr.h"
#include "cm_target.h"
#include "semihost.h"
#include "fwt.h"
#include "fwt_script.h"

#ifndef CM_CPU_HZ
#error "CM_CPU_HZ: the emulated board's SysTick clock"
#endif

/* tension_mode: 0 the paper's law, 1 the tension mode (firmware/README.md
 * "At sea") over the same script. */
static void timing(int tension_mode)
{
    static cm_params_t p;
    static cm_ctrl_t c;
    fwt_script_params(&p);
    p.tension_mode = (uint16_t)tension_mode;
    if (cm_init(&c, &p) != CM_OK)
        return;
    fwt_script_t sc;
    fwt_script_init(&sc);
    uint64_t total = 0;
    uint32_t worst = 0;
    cm_systick_start(0xFFFFFFu, 0);
    for (uint32_t k = 0; k < FWT_SCRIPT_STEPS; k++) {
        cm_sensor_t s;
        cm_operator_t op;
        cm_command_t out;
        fwt_script_next(&sc, &s, &op);
        uint32_t t0 = cm_systick_now();
        cm_step(&c, &s, &op, &out);
        uint32_t dt = (t0 - cm_systick_now()) & 0xFFFFFFu;
        total += dt;
        if (dt > worst)
            worst = dt;
    }
    /* ticks at CM_CPU_HZ -> ns of virtual time = instructions under -icount 0 */
    char num[24];
    sh_print(tension_mode ? "timing: cm_step (tension mode) mean " : "timing: cm_step mean ");
    sh_print(fwt_fmt_i64(num, (int64_t)(total * 1000000000ull / CM_CPU_HZ / FWT_SCRIPT_STEPS)));
    sh_print(" insns, worst ");
    sh_print(fwt_fmt_i64(num, (int64_t)((uint64_t)worst * 1000000000ull / CM_CPU_HZ)));
    sh_print(" insns (SysTick resolution ");
    sh_print(fwt_fmt_i64(num, (int64_t)(1000000000ull / CM_CPU_HZ)));
    sh_print(")\n");
}

int main(void)
{
    unsigned failed = fwt_run_all(sh_print);
    timing(0);
    timing(1);
    return failed ? 1 : 0;
}
