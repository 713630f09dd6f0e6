/* The decode every C subscriber of CABLEMGR_STATE runs (the generated
 * cablemgr_state_t_decode, as its subscription's handler calls it) on one
 * message: the input is the datagram's payload. state_t is the one message of
 * variable length: its node arrays are sized by the message's own n_nodes.
 * Oracles (issue 23, "A hostile state_t decode"): no allocation larger than
 * the message itself, whatever its counts say; every allocation the decode
 * made is released, by the decode itself when it fails, by the cleanup when
 * it succeeds; an accepted message encodes back to its very bytes. */
#include <stdatomic.h>
#include <string.h>

#include "cablemgr_state_t.h"
#include "fuzz_util.h"

/* ASan's allocator hooks (gcc and clang): the decode's allocations, counted. */
int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void *, size_t),
                                              void (*free_hook)(const volatile void *));

static atomic_long live_allocs;
static atomic_size_t largest_alloc;
/* The hooks see every thread's allocations, libFuzzer's own background
 * threads' too (its RSS watcher wakes once a second), so only this thread's,
 * while it decodes, are counted: otherwise a stranger's malloc between the two
 * readings is "left behind" by the decode. */
static _Thread_local int counting;

static void on_malloc(const volatile void *p, size_t size)
{
    (void)p;
    if (!counting)
        return;
    atomic_fetch_add(&live_allocs, 1);
    size_t seen = atomic_load(&largest_alloc);
    while (size > seen && !atomic_compare_exchange_weak(&largest_alloc, &seen, size)) {
    }
}

static void on_free(const volatile void *p)
{
    if (p && counting)
        atomic_fetch_sub(&live_allocs, 1);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static int hooked;
    if (!hooked) {
        __sanitizer_install_malloc_and_free_hooks(on_malloc, on_free);
        hooked = 1;
    }
    if (size > INT32_MAX)
        return 0;
    cablemgr_state_t m;
    memset(&m, 0, sizeof m); /* as the generated subscription's handler does */
    atomic_store(&largest_alloc, 0);
    long before = atomic_load(&live_allocs);
    counting = 1;
    int r = cablemgr_state_t_decode(data, 0, (int)size, &m);
    counting = 0;
    size_t largest = atomic_load(&largest_alloc);
    FUZZ_CHECK(largest <= size, "a %zu-byte message made the decode allocate %zu bytes (n_nodes %d)", size,
               largest, (int)m.n_nodes);
    if (r < 0) {
        FUZZ_CHECK(atomic_load(&live_allocs) == before, "a refused message left %ld allocation(s) behind",
                   atomic_load(&live_allocs) - before);
        return 0;
    }
    FUZZ_CHECK(m.n_nodes >= 0 && (size_t)m.n_nodes * 3 * sizeof(double) <= size,
               "n_nodes %d accepted from %zu bytes", (int)m.n_nodes, size);
    int n = cablemgr_state_t_encoded_size(&m);
    FUZZ_CHECK(n == r, "decoded %d bytes, encodes to %d", r, n);
    uint8_t *again = malloc((size_t)n);
    FUZZ_CHECK(again != NULL, "out of memory");
    FUZZ_CHECK(cablemgr_state_t_encode(again, 0, n, &m) == n, "an accepted state_t does not encode");
    FUZZ_CHECK(memcmp(again, data, (size_t)n) == 0, "an accepted state_t does not encode back to its bytes");
    free(again);
    counting = 1;
    cablemgr_state_t_decode_cleanup(&m);
    counting = 0;
    FUZZ_CHECK(atomic_load(&live_allocs) == before, "the cleanup left %ld allocation(s) behind",
               atomic_load(&live_allocs) - before);
    return 0;
}
