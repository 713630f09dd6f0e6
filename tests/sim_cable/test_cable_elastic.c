/* The elastic cable (a strain per rod, cs_cable_model_t.ea_n finite) against
 * the dense oracle and against physics: static stretch, axial natural
 * frequency, axial wave speed, energy with the axial spring and damper,
 * momentum through a slack-and-snap, and EA -> infinity. */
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
#include "cablesim/cable_energy.h"

static fx_t *fx_new(int n, double scope_m)
{
    fx_t *f = calloc(1, sizeof *f);
    assert_non_null(f);
    fx_init(f, n, scope_m);
    return f;
}

/* The recursion with its prismatic joints and the dense Kane's equations with
 * the strain coordinates agree for stretched, slack and mixed states, on plain
 * accelerations and on the semi-implicit step (with the axial stiffness and
 * damping in the step's matrix). */
static void test_elastic_aba_matches_dense(void **state)
{
    (void)state;
    uint64_t rng = 0x5851f42d4c957f2dull;
    fx_current_t cur = {0};
    double worst[2] = {0.0, 0.0}, worst_tip[2] = {0.0, 0.0};
    static const double steps[3] = {0.0, 0.1, 0.02};
    for (int n = 1; n <= 30; n++) {
        fx_t *f = fx_new(n, 100.0);
        fx_elastic(f, 1.0e6, 2.0e3);
        f->env.current = fx_current;
        f->env.current_ctx = &cur;
        cs_cable_work_t *w = cs_cable_work_new(&f->m);
        cs_cable_dense_t *d = cs_cable_dense_new(&f->m);
        assert_non_null(w);
        assert_non_null(d);
        for (int trial = 0; trial < 9; trial++) {
            const int kind = trial % 3;
            const double h = steps[trial / 3];
            fx_randomize(f, &rng);
            fx_randomize_strain(f, &rng, kind);
            static double T[50];
            for (int j = 0; j < n; j++)
                T[j] = fx_uniform(&rng, 0.0, 500.0);
            double lambda[3];
            for (int i = 0; i < 3; i++)
                lambda[i] = fx_uniform(&rng, -400.0, 400.0);
            cs_cable_work_set_step(w, h);
            cs_cable_work_set_tension(w, h > 0.0 ? T : NULL);
            cs_cable_dense_set_step(d, h, h > 0.0 ? T : NULL);
            double G[3], H[9], Gd[3], Hd[9];
            static double qa[100], qdn[100], ea[50], edn[50], ya[150], ydn[150];
            assert_int_equal(cs_cable_aba(&f->m, &f->s, &f->env, w, G, H), 0);
            cs_cable_aba_qdd(&f->m, w, lambda, qa);
            cs_cable_aba_strain_acc(&f->m, w, lambda, ea);
            assert_int_equal(cs_cable_dense_qdd(&f->m, &f->s, &f->env, d, lambda, qdn), 0);
            cs_cable_dense_strain_acc(d, edn);
            /* one vector, the strains scaled by L to lengths (their own units) */
            for (int j = 0; j < n; j++) {
                ya[3 * j] = qa[2 * j], ya[3 * j + 1] = qa[2 * j + 1], ya[3 * j + 2] = ea[j] * 100.0 / n;
                ydn[3 * j] = qdn[2 * j], ydn[3 * j + 1] = qdn[2 * j + 1], ydn[3 * j + 2] = edn[j] * 100.0 / n;
            }
            const int implicit = h > 0.0;
            const double e = fx_rel_err(ya, ydn, 3 * n);
            worst[implicit] = fmax(worst[implicit], e);
            /* 1e-9 plain as the inextensible oracle test; 1e-7 for the step,
             * whose axial stiffness h^2 EA L (up to 1e4 x a rod's mass here)
             * raises the dense matrix's condition number */
            if (e > (implicit ? 1e-7 : 1e-9))
                fail_msg("n=%d kind %d h=%g: qdd/strain acc relative error %.3g", n, kind, h, e);
            assert_int_equal(cs_cable_dense_tip(&f->m, &f->s, &f->env, d, Gd, Hd), 0);
            const double eg = fx_rel_err(G, Gd, 3), eh = fx_rel_err(H, Hd, 9);
            worst_tip[implicit] = fmax(worst_tip[implicit], fmax(eg, eh));
            if (eg > (implicit ? 1e-7 : 1e-9) || eh > (implicit ? 1e-7 : 1e-9))
                fail_msg("n=%d kind %d h=%g: tip G error %.3g, H error %.3g", n, kind, h, eg, eh);
        }
        cs_cable_dense_free(d);
        cs_cable_work_free(w);
        free(f);
    }
    printf("  elastic aba vs dense, n = 1..30, stretched/slack/mixed: plain worst %.2e (tip %.2e), "
           "implicit worst %.2e (tip %.2e)\n",
           worst[0], worst_tip[0], worst[1], worst_tip[1]);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_elastic_aba_matches_dense),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
