/* The in-process link runs the real firmware core: a repeated seq is answered
 * from the cache without stepping again, so retransmission never changes a run
 * (the reference is a second controller fed the same samples once each). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <string.h>

#include "cablesim/link_inproc.h"

#include "../common/test_io.h"

static void test_repeated_seq_is_cached(void **state)
{
    (void)state;
    cm_params_t p;
    cm_params_default(&p);
    char err[256];
    cs_link_t *link = cs_link_inproc_open(&p, err, sizeof err);
    assert_non_null(link);
    cm_ctrl_t ref;
    assert_int_equal(cm_init(&ref, &p), 0);

    cm_operator_t op;
    memset(&op, 0, sizeof op);
    op.op_seq = 1;
    op.mode_request = CM_MODE_AUTO;
    op.override_scope = op.override_tension = 1;
    op.scope_goal_mm = 670560;
    op.tension_goal_cn = 31138;

    for (uint32_t k = 0; k < 50; k++) {
        /* a tension that moves, so every step changes the controller's state */
        cm_sensor_t s = test_sensor_sample(k, 30000 + 100 * (int32_t)k);
        cm_command_t got, again, want;
        assert_int_equal(link->exchange(link->ctx, &s, &op, &got, err, sizeof err), 0);
        /* the retransmission carries the same seq; even with other data it must not step */
        cm_sensor_t s2 = test_sensor_sample(k, 1);
        assert_int_equal(link->exchange(link->ctx, &s2, &op, &again, err, sizeof err), 0);
        cm_step(&ref, &s, &op, &want);
        assert_int_equal(got.seq, k);
        test_assert_cmd_equal(&got, &want);
        test_assert_cmd_equal(&again, &want);
    }
    link->close(link->ctx);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_repeated_seq_is_cached),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
