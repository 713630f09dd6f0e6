/* The cable dynamics checked against the dense oracle and against physics. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cable_fixture.h"

static fx_t *fx_new(int n, double scope_m)
{
    fx_t *f = calloc(1, sizeof *f);
    assert_non_null(f);
    fx_init(f, n, scope_m);
    return f;
}

/* The recursion and the dense Kane's equations give the same hinge
 * accelerations, tip bias G and tip mobility H, every force on. */
static void test_aba_matches_dense(void **state)
{
    (void)state;
    uint64_t rng = 0x9e3779b97f4a7c15ull;
    fx_current_t cur = {0};
    double worst = 0.0, worst_tip = 0.0;
    for (int n = 1; n <= 50; n++) {
        fx_t *f = fx_new(n, 100.0);
        f->env.current = fx_current;
        f->env.current_ctx = &cur;
        cs_cable_work_t *w = cs_cable_work_new(&f->m);
        cs_cable_dense_t *d = cs_cable_dense_new(&f->m);
        assert_non_null(w);
        assert_non_null(d);
        for (int trial = 0; trial < 3; trial++) {
            fx_randomize(f, &rng);
            double lambda[3];
            for (int i = 0; i < 3; i++)
                lambda[i] = fx_uniform(&rng, -400.0, 400.0);
            double G[3], H[9], Gd[3], Hd[9];
            static double qa[2000], qdn[2000];
            cs_cable_aba(&f->m, &f->s, &f->env, w, G, H);
            cs_cable_aba_qdd(&f->m, w, lambda, qa);
            assert_int_equal(cs_cable_dense_qdd(&f->m, &f->s, &f->env, d, lambda, qdn), 0);
            const double e = fx_rel_err(qa, qdn, 2 * n);
            if (e > worst)
                worst = e;
            if (e > 1e-9)
                fail_msg("n=%d trial %d: qdd relative error %.3g", n, trial, e);
            assert_int_equal(cs_cable_dense_tip(&f->m, &f->s, &f->env, d, Gd, Hd), 0);
            const double eg = fx_rel_err(G, Gd, 3), eh = fx_rel_err(H, Hd, 9);
            worst_tip = fmax(worst_tip, fmax(eg, eh));
            if (eg > 1e-9 || eh > 1e-9)
                fail_msg("n=%d trial %d: tip G error %.3g, H error %.3g", n, trial, eg, eh);
        }
        cs_cable_dense_free(d);
        cs_cable_work_free(w);
        free(f);
    }
    printf("  aba vs dense, n = 1..50: worst qdd rel err %.2e, tip G/H %.2e\n", worst, worst_tip);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_aba_matches_dense),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
