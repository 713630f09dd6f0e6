# pytest integration tests: the real programs over real LCM (udpm on loopback)
# inside a private network namespace (tools/run/netns_run.sh).

# The interop peer uses the C types of Debian's lcm-gen 1.3.1, whose generated
# C has unused parameters: that (known) warning is allowed for these files only.
LCM131_GEN    := /usr/bin/lcm-gen
LCM131_DIR    := $(BUILD)/gen/c131
LCM131_C      := $(patsubst %,$(LCM131_DIR)/cablemgr_%.c,$(LCM_NAMES))
INTEROP_ECHO  := $(BUILD)/tests/lcm_interop_echo

$(LCM131_DIR)/cablemgr_%.c $(LCM131_DIR)/cablemgr_%.h: $(LCM_GEN_DIR)/%.lcm tools/gen/bound_lcm_decode.py | $(STAMP)
	@mkdir -p $(@D)
	cd $(@D) && $(LCM131_GEN) -c $(abspath $<)
	python3 tools/gen/bound_lcm_decode.py $(LCM131_DIR)/cablemgr_$*.c || { rm -f $(LCM131_DIR)/cablemgr_$*.c; exit 1; }
.SECONDARY: $(LCM131_C) $(LCM131_C:.c=.h)

$(INTEROP_ECHO): tests/py/lcm_interop_echo.c $(LCM131_C) | $(LCM131_C:.c=.h)
	@mkdir -p $(@D)
	$(CC) $(HOST_STD) -O2 $(WARN) -Wno-unused-parameter -I$(LCM131_DIR) -o $@ $(filter %.c,$^) $(LCM_LDLIBS)

.PHONY: test-py
test-py: all $(LCM_GEN_PY) $(INTEROP_ECHO)
	tools/run/netns_run.sh $(PY) -m pytest -v -p no:cacheprovider tests/py
TEST_GOALS += test-py

# Benchmark: lockstep round trip over LCM and the two-process real-time factor
# beside the in-process run.
.PHONY: bench-lcm
bench-lcm: all
	@tools/bench/bench_doc.sh 'make bench-lcm' lcm -- tools/bench/bench_lcm.sh
BENCH_GOALS += bench-lcm
