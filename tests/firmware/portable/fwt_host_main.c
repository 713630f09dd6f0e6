/* Host runner of the portable tests: the same output the MCU prints, so
 * `make test-target` can compare them line for line. */
#include <stdio.h>
#include "fwt.h"

static void print(const char *s)
{
    fputs(s, stdout);
}

int main(void)
{
    unsigned failed = fwt_run_all(print);
    fflush(stdout);
    return failed ? 1 : 0;
}
