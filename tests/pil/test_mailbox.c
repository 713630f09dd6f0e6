/* The MCU mailbox's sequence lock (firmware/port/cortex-m/cm_mailbox.h) under
 * a writer that preempts the reader at every access: the reader is built with
 * a hook between its accesses, and the hook runs the writer (as the receive
 * interrupt would). Every sample the writer publishes is a function of one
 * number, so a copy mixing two publications is recognised field by field.
 * The same preemption on the old copy (struct fields one by one, no lock)
 * must tear: the check can fail. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

static void hook(unsigned pos);
#define CM_MBOX_READ_HOOK(i) hook(i)
#include "cm_mailbox.h"

static cm_mbox_t mbox;
static uint32_t published;        /* number of the latest sample written */
static int preempt_at;            /* hook position that runs the writer; -1 none, -2 every one */
static unsigned preempt_attempts; /* attempts left on which the writer runs */
static unsigned hook_calls;

/* Every field differs with n, inside its cm_io.h range. */
static cm_mbox_sample_t sample_of(uint32_t n)
{
    cm_mbox_sample_t s;
    memset(&s, 0, sizeof s);
    s.sensor.seq = n;
    s.sensor.tension_cn = (int32_t)(31138u + n);
    s.sensor.tension_valid = (uint8_t)(n & 1u);
    s.sensor.tension_fresh = (uint8_t)((n >> 1) & 1u);
    s.sensor.scope_mm = (int32_t)(487680u + 3u * n);
    s.sensor.ship_speed_mmps = (int32_t)(1829u - (n % 1000u));
    s.sensor.vehicle_depth_cm = (int32_t)(5000u + 7u * (n % 5000u));
    s.sensor.lateral_offset_dm = -(int32_t)(n % 30000u);
    s.op.op_seq = n + 1000u;
    s.op.mode_request = (uint8_t)(n % 4u);
    s.op.override_scope = (uint8_t)((n >> 2) & 1u);
    s.op.override_tension = (uint8_t)((n >> 3) & 1u);
    s.op.fault_reset = (uint8_t)((n >> 4) & 1u);
    s.op.scope_goal_mm = (int32_t)(670560u + 11u * n);
    s.op.tension_goal_cn = (int32_t)(31138u + 13u * n);
    s.op.manual_payout_umps = -(int32_t)(17u * n);
    return s;
}

/* 1 if every field of s belongs to one publication. */
static int consistent(const cm_mbox_sample_t *s)
{
    cm_mbox_sample_t want = sample_of(s->sensor.seq);
    const cm_sensor_t *a = &s->sensor, *b = &want.sensor;
    const cm_operator_t *o = &s->op, *p = &want.op;
    return a->tension_cn == b->tension_cn && a->tension_valid == b->tension_valid &&
           a->tension_fresh == b->tension_fresh && a->scope_mm == b->scope_mm &&
           a->ship_speed_mmps == b->ship_speed_mmps && a->vehicle_depth_cm == b->vehicle_depth_cm &&
           a->lateral_offset_dm == b->lateral_offset_dm && o->op_seq == p->op_seq &&
           o->mode_request == p->mode_request && o->override_scope == p->override_scope &&
           o->override_tension == p->override_tension && o->fault_reset == p->fault_reset &&
           o->scope_goal_mm == p->scope_goal_mm && o->tension_goal_cn == p->tension_goal_cn &&
           o->manual_payout_umps == p->manual_payout_umps;
}

static void publish_next(void)
{
    cm_mbox_sample_t s = sample_of(++published);
    cm_mbox_write(&mbox, &s);
}

/* The reader's hook: the interrupt arrives here. Position 0 is after the
 * first seq read, position CM_MBOX_WORDS after the last word. */
static void hook(unsigned pos)
{
    hook_calls++;
    if (pos == 0 && preempt_attempts == 0) {
        preempt_at = -1;
    }
    if (pos == 0 && preempt_attempts > 0) {
        preempt_attempts--;
    }
    if (preempt_at == -2 || (preempt_at >= 0 && (unsigned)preempt_at == pos)) {
        publish_next();
    }
}

static int setup(void **state)
{
    (void)state;
    memset(&mbox, 0, sizeof mbox);
    published = 0;
    preempt_at = -1;
    preempt_attempts = 0;
    hook_calls = 0;
    publish_next();
    return 0;
}

/* One preemption at each position of the copy: the read retries and returns
 * the newest sample, whole. */
static void test_preempted_once_at_every_word(void **state)
{
    for (unsigned pos = 0; pos <= CM_MBOX_WORDS; pos++) {
        setup(state);
        preempt_at = (int)pos;
        preempt_attempts = 1;
        cm_mbox_sample_t got;
        uint32_t seq = 0;
        assert_int_equal(cm_mbox_read(&mbox, &got, &seq, 4), 0);
        assert_true(consistent(&got));
        assert_int_equal(got.sensor.seq, 2);         /* the sample written during the first attempt */
        assert_int_equal(seq, 4);                    /* two publications: seq 2 per sample */
        assert_true(hook_calls > CM_MBOX_WORDS + 1); /* it did retry */
    }
}

/* The writer at every access of the first k attempts; k < tries succeeds with
 * the newest sample, k >= tries fails and leaves *out untouched. */
static void test_preempted_at_every_access(void **state)
{
    for (unsigned k = 0; k <= 6; k++) {
        setup(state);
        preempt_at = -2;
        preempt_attempts = k;
        cm_mbox_sample_t got = sample_of(777777);
        uint32_t seq = 12345;
        int r = cm_mbox_read(&mbox, &got, &seq, 5);
        if (k < 5) {
            assert_int_equal(r, 0);
            assert_true(consistent(&got));
            assert_int_equal(got.sensor.seq, published);
            assert_int_equal(seq, 2u * published);
        } else {
            assert_int_equal(r, -1);
            assert_int_equal(got.sensor.seq, 777777); /* untouched */
            assert_int_equal(seq, 12345);
        }
    }
}

/* Many reads with the writer at pseudo-random positions: no torn sample is
 * ever returned, and a read reports fresh (a new seq) exactly when the writer
 * published since the previous read, always with the newest sample. */
static void test_random_preemption_never_torn_never_loses_freshness(void **state)
{
    setup(state);
    uint32_t rng = 12345u, last_seq = 2, last_published = 1; /* the setup's sample, read */
    unsigned fresh_reads = 0;
    for (int i = 0; i < 20000; i++) {
        rng = rng * 1103515245u + 12345u;
        unsigned r = (rng >> 16) % (3u * (CM_MBOX_WORDS + 1u));
        preempt_at = r <= CM_MBOX_WORDS ? (int)r : -1; /* a third of the reads are preempted */
        preempt_attempts = (rng >> 8) % 3u;
        cm_mbox_sample_t got;
        uint32_t seq = 0;
        assert_int_equal(cm_mbox_read(&mbox, &got, &seq, 4), 0);
        assert_true(consistent(&got));
        assert_int_equal(got.sensor.seq, seq / 2u);
        preempt_at = -1;
        /* the writer runs only inside reads here, so each read ends with the
         * newest sample, and is fresh exactly when there was a new one */
        assert_int_equal(got.sensor.seq, published);
        assert_int_equal(seq != last_seq, got.sensor.seq != last_published);
        fresh_reads += seq != last_seq;
        last_published = got.sensor.seq;
        last_seq = seq;
    }
    assert_true(fresh_reads > 1000);
}

/* A writer caught half way (seq odd: only another core could show this) is
 * never read. */
static void test_odd_seq_is_never_used(void **state)
{
    setup(state);
    mbox.seq |= 1u;
    cm_mbox_sample_t got = sample_of(5);
    uint32_t seq = 9;
    assert_int_equal(cm_mbox_read(&mbox, &got, &seq, 3), -1);
    assert_int_equal(got.sensor.seq, 5);
}

/* The copy main.c made before the lock: fields one by one, then "fresh"
 * cleared. Under the same preemption it tears: the check above would see it. */
static void test_unlocked_copy_tears_under_the_same_preemption(void **state)
{
    unsigned torn = 0;
    for (unsigned pos = 1; pos < CM_MBOX_WORDS; pos++) {
        setup(state);
        cm_mbox_buf_t b;
        for (unsigned i = 0; i < CM_MBOX_WORDS; i++) {
            b.w[i] = mbox.w[i];
            if (i + 1 == pos) {
                publish_next();
            }
        }
        torn += !consistent(&b.s);
    }
    assert_true(torn >= CM_MBOX_WORDS - 2);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_preempted_once_at_every_word, setup),
        cmocka_unit_test_setup(test_preempted_at_every_access, setup),
        cmocka_unit_test_setup(test_random_preemption_never_torn_never_loses_freshness, setup),
        cmocka_unit_test_setup(test_odd_seq_is_never_used, setup),
        cmocka_unit_test_setup(test_unlocked_copy_tears_under_the_same_preemption, setup),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
