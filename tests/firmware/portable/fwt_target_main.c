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

/* mode: 0 the paper's law, 1 the tension mode (firmware/README.md "At
 * sea"), 2 the turn mode (margin 0.7 m/s, "Turns") with the formation bent
 * by 45 deg throughout, over the same script. */
static void timing(int mode)
{
    static cm_params_t p;
    static cm_ctrl_t c;
    static const char *const name[] = {"timing: cm_step mean ", "timing: cm_step (tension mode) mean ",
                                       "timing: cm_step (turn mode) mean "};
    fwt_script_params(&p);
    p.tension_mode = (uint16_t)(mode == 1);
    p.turn_margin_mmps = (uint16_t)(mode == 2 ? 700 : 0);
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
        if (mode == 2)
            s.vehicle_bend_cdeg = 4500;
        uint32_t t0 = cm_systick_now();
        cm_step(&c, &s, &op, &out);
        uint32_t dt = (t0 - cm_systick_now()) & 0xFFFFFFu;
        total += dt;
        if (dt > worst)
            worst = dt;
    }
    /* ticks at CM_CPU_HZ -> ns of virtual time = instructions under -icount 0 */
    char num[24];
    sh_print(name[mode]);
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
    timing(2);
    return failed ? 1 : 0;
}
