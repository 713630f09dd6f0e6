/* ARM semihosting for the test images under QEMU: output to the ":tt"
 * handle (stdout; SYS_WRITE0 would land on stderr) and the exit code. */
#include <stdint.h>
#include "cm_target.h"
#include "semihost.h"

static int32_t sh_call(uint32_t op, const void *arg)
{
    register uint32_t r0 __asm("r0") = op;
    register const void *r1 __asm("r1") = arg;
    __asm volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
    return (int32_t)r0;
}

static int32_t tt = -1;

void sh_print(const char *s)
{
    uint32_t n = 0;
    while (s[n])
        n++;
    if (tt < 0) {
        uint32_t open_args[3] = {(uint32_t)(uintptr_t) ":tt", 4 /* "w" */, 3};
        tt = sh_call(0x01 /* SYS_OPEN */, open_args);
    }
    uint32_t write_args[3] = {(uint32_t)tt, (uint32_t)(uintptr_t)s, n};
    sh_call(0x05 /* SYS_WRITE */, write_args);
}

void cm_target_exit(int code)
{
    /* SYS_EXIT_EXTENDED: ADP_Stopped_ApplicationExit with the exit code */
    uint32_t block[2] = {0x20026u, (uint32_t)code};
    sh_call(0x20, block);
    for (;;) {
    }
}
