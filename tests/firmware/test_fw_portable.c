/* CMocka wrapper of the portable firmware tests (the same cases run on the
 * emulated MCUs by make test-target). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <cmocka.h>

#include "portable/fwt.h"

static void print(const char *s)
{
    fputs(s, stderr);
}

static void run_case(void **state)
{
    const fwt_case_t *c = *state;
    fwt_t t = {c->name, 0, 0, print};
    c->fn(&t);
    assert_true(t.checks > 0);
    assert_int_equal(t.failures, 0);
}

int main(void)
{
    struct CMUnitTest tests[40];
    size_t n = 0;
    for (unsigned i = 0; i < fwt_n_cases && n < 40; i++) {
        struct CMUnitTest u = {fwt_cases[i].name, run_case, NULL, NULL, (void *)&fwt_cases[i]};
        tests[n++] = u;
    }
    return _cmocka_run_group_tests("firmware_portable", tests, n, NULL, NULL);
}
