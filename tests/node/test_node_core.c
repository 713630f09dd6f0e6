/* cablemgr-node's transport-independent rules around the real firmware core:
 * the seq cache, runs, out-of-order samples and the stale-sensor watchdog on
 * an explicit wall clock. References are fresh controllers fed the same
 * samples, never numbers this code printed. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <string.h>

#include "node_core.h"

#include "../common/test_io.h"

static cm_params_t params;

static cm_operator_t auto_mode(void)
{
    cm_operator_t op;
    memset(&op, 0, sizeof op);
    op.op_seq = 1;
    op.mode_request = CM_MODE_AUTO;
    return op;
}

static void init(node_core_t *nc, int64_t stale_ms)
{
    char err[128];
    assert_int_equal(node_core_init(nc, &params, stale_ms, NULL, err, sizeof err), 0);
}

/* Tension away from the goal, so the law's integrator moves every step. */
static int32_t tension_at(uint32_t k)
{
    return 36000 + (int32_t)(k % 7) * 100;
}

static void test_repeats_are_cached_and_do_not_step(void **state)
{
    (void)state;
    static node_core_t nc;
    static cm_ctrl_t ref;
    init(&nc, 1000);
    assert_int_equal(cm_init(&ref, &params), 0);
    const cm_operator_t op = auto_mode();
    for (uint32_t k = 0; k < 50; k++) {
        cm_sensor_t s = test_sensor_sample(k, tension_at(k));
        cm_command_t got, want, again;
        assert_int_equal(node_core_on_sensor(&nc, 42, &s, &op, (&nc)->params_digest, 10 * k, &got),
                         NODE_REPLY_NEW);
        cm_step(&ref, &s, &op, &want);
        test_assert_cmd_equal(&got, &want);
        /* Retransmissions, even with different contents, get the cached reply. */
        for (int r = 0; r < (int)(k % 3); r++) {
            cm_sensor_t s2 = test_sensor_sample(k, 1);
            assert_int_equal(node_core_on_sensor(&nc, 42, &s2, &op, (&nc)->params_digest, 10 * k + 1, &again),
                             NODE_REPLY_CACHED);
            test_assert_cmd_equal(&again, &want);
        }
    }
    assert_true(nc.last_reply.payout_rate_cmd_umps != 0); /* the law was really running */
    assert_int_equal(nc.n.steps, 50);
    assert_int_equal(nc.n.cached_replies, 49); /* sum of k % 3 over 0..49 */
}

static void test_old_samples_dropped_gaps_counted(void **state)
{
    (void)state;
    static node_core_t nc;
    init(&nc, 1000);
    const cm_operator_t op = auto_mode();
    cm_command_t out;
    cm_sensor_t s = test_sensor_sample(5, 31138);
    assert_int_equal(node_core_on_sensor(&nc, 1, &s, &op, (&nc)->params_digest, 0, &out), NODE_REPLY_NEW);
    s = test_sensor_sample(3, 31138);
    assert_int_equal(node_core_on_sensor(&nc, 1, &s, &op, (&nc)->params_digest, 1, &out), NODE_DROP_OLD);
    s = test_sensor_sample(9, 31138);
    assert_int_equal(node_core_on_sensor(&nc, 1, &s, &op, (&nc)->params_digest, 2, &out), NODE_REPLY_NEW);
    assert_int_equal(out.seq, 9);
    assert_int_equal(nc.n.dropped_old, 1);
    assert_int_equal(nc.n.skipped_seqs, 3);
    assert_int_equal(nc.n.steps, 2);
}

/* Issue reproducer: a well-formed sample with seq k+1000 locked the real peer
 * out until its seq caught up. Now it is dropped and counted while the run
 * is live (NODE_SEQ_WINDOW), the real k+1 is answered, and a jump is taken
 * only after the run has been silent for stale_ms. */
static void test_far_future_seq_does_not_lock_out_the_peer(void **state)
{
    (void)state;
    static node_core_t nc;
    init(&nc, 1000);
    const cm_operator_t op = auto_mode();
    cm_command_t out;
    cm_sensor_t s = test_sensor_sample(10, 31138);
    assert_int_equal(node_core_on_sensor(&nc, 1, &s, &op, nc.params_digest, 0, &out), NODE_REPLY_NEW);
    s = test_sensor_sample(1010, 31138);
    assert_int_equal(node_core_on_sensor(&nc, 1, &s, &op, nc.params_digest, 10, &out), NODE_DROP_FUTURE);
    s = test_sensor_sample(11, 31138);
    assert_int_equal(node_core_on_sensor(&nc, 1, &s, &op, nc.params_digest, 20, &out), NODE_REPLY_NEW);
    assert_int_equal(out.seq, 11);
    /* the edge of the window is still taken */
    s = test_sensor_sample(11 + NODE_SEQ_WINDOW, 31138);
    assert_int_equal(node_core_on_sensor(&nc, 1, &s, &op, nc.params_digest, 30, &out), NODE_REPLY_NEW);
    s = test_sensor_sample(12 + 2 * NODE_SEQ_WINDOW, 31138);
    assert_int_equal(node_core_on_sensor(&nc, 1, &s, &op, nc.params_digest, 30 + 999, &out),
                     NODE_DROP_FUTURE);
    /* silent for stale_ms: the ship side moved on, the jump is taken */
    assert_int_equal(node_core_on_sensor(&nc, 1, &s, &op, nc.params_digest, 30 + 1000, &out), NODE_REPLY_NEW);
    assert_int_equal(nc.n.dropped_future, 2);
}

/* Every node run has its own instance id (never 0) and the digest of its
 * parameters. */
static void test_identity(void **state)
{
    (void)state;
    static node_core_t a, b;
    init(&a, 1000);
    init(&b, 1000);
    assert_true(a.instance_id != 0 && b.instance_id != 0);
    assert_true(a.instance_id != b.instance_id);
    assert_int_equal(a.params_digest, b.params_digest);
}

static void test_new_run_reinitializes(void **state)
{
    (void)state;
    static node_core_t nc, fresh;
    init(&nc, 1000);
    init(&fresh, 1000);
    nc.exclusive_runs = 1;
    const cm_operator_t op = auto_mode();
    cm_command_t a, b;
    for (uint32_t k = 0; k < 30; k++) {
        cm_sensor_t s = test_sensor_sample(k, tension_at(k));
        node_core_on_sensor(&nc, 7, &s, &op, (&nc)->params_digest, k, &a);
    }
    /* Another run while this one is live is ignored... */
    cm_sensor_t s0 = test_sensor_sample(0, 31138);
    assert_int_equal(node_core_on_sensor(&nc, 8, &s0, &op, (&nc)->params_digest, 29 + 999, &a),
                     NODE_DROP_FOREIGN);
    assert_int_equal(nc.n.foreign, 1);
    /* ...and taken once this one has been quiet for stale_ms. seq 0 of the new
     * run is not a repeat: the controller starts over. */
    for (uint32_t k = 0; k < 10; k++) {
        cm_sensor_t s = test_sensor_sample(k, tension_at(k + 3));
        assert_int_equal(node_core_on_sensor(&nc, 8, &s, &op, (&nc)->params_digest, 29 + 1000 + k, &a),
                         NODE_REPLY_NEW);
        assert_int_equal(node_core_on_sensor(&fresh, 99, &s, &op, (&fresh)->params_digest, 29 + 1000 + k, &b),
                         NODE_REPLY_NEW);
        test_assert_cmd_equal(&a, &b);
    }
    assert_int_equal(nc.n.runs, 2);
    /* The old run is now the intruder. */
    cm_sensor_t s30 = test_sensor_sample(30, 31138);
    assert_int_equal(node_core_on_sensor(&nc, 7, &s30, &op, (&nc)->params_digest, 29 + 1010, &a),
                     NODE_DROP_FOREIGN);
    assert_int_equal(nc.n.foreign, 2);
}

static void test_without_exclusive_runs_a_new_run_starts_at_once(void **state)
{
    (void)state;
    static node_core_t nc;
    init(&nc, 1000);
    const cm_operator_t op = auto_mode();
    cm_command_t out;
    cm_sensor_t s = test_sensor_sample(7, 31138);
    node_core_on_sensor(&nc, 1, &s, &op, (&nc)->params_digest, 0, &out);
    s = test_sensor_sample(0, 31138);
    assert_int_equal(node_core_on_sensor(&nc, 2, &s, &op, (&nc)->params_digest, 1, &out), NODE_REPLY_NEW);
    assert_int_equal(nc.n.runs, 2);
    assert_int_equal(nc.n.foreign, 0);
}

static void test_watchdog_holds_winch_within_stale_periods(void **state)
{
    (void)state;
    static node_core_t nc;
    const int64_t stale_ms = 300;
    init(&nc, stale_ms);
    cm_command_t out, reply;
    assert_int_equal(node_core_next_deadline_ms(&nc), INT64_MAX); /* nothing to watch before a run */
    assert_int_equal(node_core_poll(&nc, 1000000, &out), 0);

    const cm_operator_t op = auto_mode();
    int64_t t = 1000;
    for (uint32_t k = 0; k < 20; k++, t += 100) {
        cm_sensor_t s = test_sensor_sample(k, tension_at(k));
        node_core_on_sensor(&nc, 3, &s, &op, (&nc)->params_digest, t, &reply);
    }
    const int64_t last = t - 100;
    assert_true(reply.payout_rate_cmd_umps != 0);
    assert_int_equal(node_core_next_deadline_ms(&nc), last + stale_ms);
    assert_int_equal(node_core_poll(&nc, last + stale_ms - 1, &out), 0);

    /* Stale: one step per control period from last + stale_ms on. */
    int held_at = -1;
    for (int i = 0; i < 20; i++) {
        int64_t now = last + stale_ms + (int64_t)i * CM_PERIOD_MS;
        assert_int_equal(node_core_next_deadline_ms(&nc), now);
        assert_int_equal(node_core_poll(&nc, now, &out), 1);
        assert_int_equal(node_core_poll(&nc, now + CM_PERIOD_MS - 1, &out), 0);
        if (held_at < 0 && out.payout_rate_cmd_umps == 0 && (out.status & CM_ST_SAFE_HOLD))
            held_at = i + 1;
        if (held_at > 0) {
            assert_int_equal(out.payout_rate_cmd_umps, 0);
            assert_true(out.status & CM_ST_TENSION_STALE);
        }
    }
    assert_true(held_at >= 1 && held_at <= params.stale_periods);
    assert_int_equal(nc.n.watchdog_steps, 20);
    assert_int_equal(nc.n.stale_episodes, 1);

    /* A retransmission of the last seq still gets the reply it got before. */
    cm_sensor_t s = test_sensor_sample(19, 1);
    assert_int_equal(node_core_on_sensor(&nc, 3, &s, &op, (&nc)->params_digest, t + 5000, &out),
                     NODE_REPLY_CACHED);
    test_assert_cmd_equal(&out, &reply);
    /* The stream resumes: the run goes on as if the silence had not been (a
     * reference controller never saw the watchdog's steps), and the watchdog
     * disarms until the next silence. */
    static cm_ctrl_t ref;
    cm_command_t want;
    assert_int_equal(cm_init(&ref, &params), 0);
    for (uint32_t k = 0; k < 20; k++) {
        cm_sensor_t r = test_sensor_sample(k, tension_at(k));
        cm_step(&ref, &r, &op, &want);
    }
    int64_t resume = t + 6000;
    for (uint32_t k = 20; k < 30; k++) {
        s = test_sensor_sample(k, tension_at(k));
        assert_int_equal(
            node_core_on_sensor(&nc, 3, &s, &op, (&nc)->params_digest, resume + 100 * (k - 20), &out),
            NODE_REPLY_NEW);
        cm_step(&ref, &s, &op, &want);
        test_assert_cmd_equal(&out, &want);
    }
    assert_true(out.payout_rate_cmd_umps != 0);
    assert_int_equal(nc.stale, 0);
    assert_int_equal(node_core_next_deadline_ms(&nc), resume + 900 + stale_ms);
}

static void test_watchdog_catches_up_after_a_late_poll(void **state)
{
    (void)state;
    static node_core_t nc;
    init(&nc, 200);
    const cm_operator_t op = auto_mode();
    cm_command_t out;
    cm_sensor_t s = test_sensor_sample(0, 31138);
    node_core_on_sensor(&nc, 1, &s, &op, (&nc)->params_digest, 0, &out);
    assert_int_equal(node_core_poll(&nc, 200, &out), 1);
    /* The host slept through several periods: one step now, the next a period later. */
    assert_int_equal(node_core_poll(&nc, 1000, &out), 1);
    assert_int_equal(node_core_next_deadline_ms(&nc), 1100);
}

static void test_bad_params_refused(void **state)
{
    (void)state;
    static node_core_t nc;
    cm_params_t bad = params;
    bad.stale_periods = 0;
    char err[128] = "";
    assert_true(node_core_init(&nc, &bad, 100, NULL, err, sizeof err) < 0);
    assert_true(strlen(err) > 0);
}

int main(void)
{
    cm_params_default(&params);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_repeats_are_cached_and_do_not_step),
        cmocka_unit_test(test_old_samples_dropped_gaps_counted),
        cmocka_unit_test(test_far_future_seq_does_not_lock_out_the_peer),
        cmocka_unit_test(test_identity),
        cmocka_unit_test(test_new_run_reinitializes),
        cmocka_unit_test(test_without_exclusive_runs_a_new_run_starts_at_once),
        cmocka_unit_test(test_watchdog_holds_winch_within_stale_periods),
        cmocka_unit_test(test_watchdog_catches_up_after_a_late_poll),
        cmocka_unit_test(test_bad_params_refused),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
