# Fuzzing (tests/fuzz/README.md): the core-overflow regressions (CMocka), the
# libFuzzer harnesses (make fuzz), and their replay in make test. The
# libFuzzer build compiles the code under test itself (with coverage), from
# wherever it lives; the replay links the san variant's libraries.
FUZZ_INCLUDES := $(FW_INC) $(CMHOST_INC) $(SIM_INC) $(CSAPP_INC) $(CMPIL_INC) -Ifirmware/port/host
$(call area_includes,tests/fuzz,$(FUZZ_INCLUDES))
$(call cmocka_test,test_core_overflow,tests/fuzz/test_core_overflow.c,cablemgr_host cablemgr,-linih)

FUZZ_HARNESSES := can_ctrl_rx can_sim_rx pil_line lcm_node lcm_sim lcm_state ini_config ini_scenario core
FUZZ_SECONDS ?= 60
# The INI harnesses write each input to a file: on tmpfs that is ~30x faster.
FUZZ_TMP := $(if $(wildcard /dev/shm/.),/dev/shm,$(CURDIR)/$(BUILD))

# Per harness: the code under test, as sources (the libFuzzer build compiles
# them with coverage) and as the libraries of the san variant (the replay).
FUZZ_SRCS_can_ctrl_rx := $(FW_CORE_SRCS)
FUZZ_SRCS_can_sim_rx := $(FW_CORE_SRCS)
FUZZ_SRCS_core := $(FW_CORE_SRCS)
FUZZ_SRCS_pil_line := $(FW_CORE_SRCS) firmware/port/cortex-m/cm_pil_proto.c
FUZZ_SRCS_lcm_node := $(FW_CORE_SRCS) firmware/hostio/cm_lcm.c firmware/port/host/node_core.c $(LCM_GEN_C)
FUZZ_SRCS_lcm_sim := $(FW_CORE_SRCS) firmware/hostio/cm_lcm.c sim/src/link/quantize.c $(LCM_GEN_C)
FUZZ_SRCS_lcm_state := $(LCM_GEN_C)
FUZZ_SRCS_ini_config := $(FW_CORE_SRCS) $(CMHOST_CONFIG_SRCS)
FUZZ_SRCS_ini_scenario := $(FW_CORE_SRCS) $(CMHOST_CONFIG_SRCS) sim/app/scenario.c sim/app/scenario_ctrl.c \
  $(SIM_SYS_SRCS) $(CABLE_SRCS)
FUZZ_LIBS_can_ctrl_rx := cablemgr
FUZZ_LIBS_can_sim_rx := cablemgr
FUZZ_LIBS_core := cablemgr
FUZZ_LIBS_pil_line := cablemgr_pilproto cablemgr
FUZZ_LIBS_lcm_node := cablemgr_node cablemgr_lcmwire cablemgr_lcm cablemgr
FUZZ_LIBS_lcm_sim := cablemgr_lcmwire cablemgr_lcm cablesim_link cablemgr
FUZZ_LIBS_lcm_state := cablemgr_lcm
FUZZ_LIBS_ini_config := cablemgr_host cablemgr
FUZZ_LIBS_ini_scenario := cablesim_app cablemgr_host cablemgr cablesim_sys cablesim_cable
FUZZ_LDLIBS_lcm_node := $(LCM_LDLIBS)
FUZZ_LDLIBS_lcm_sim := $(LCM_LDLIBS)
FUZZ_LDLIBS_lcm_state := $(LCM_LDLIBS)
FUZZ_LDLIBS_ini_config := -linih
FUZZ_LDLIBS_ini_scenario := -linih

# ---- libFuzzer (clang): build/fuzz/bin/fuzz_NAME ---------------------------
FUZZ_CC ?= clang
FUZZ_SAN := -fsanitize=address,undefined -fno-sanitize-recover=all
FUZZ_CFLAGS := -g -O1 -MMD -MP -fno-omit-frame-pointer $(FUZZ_SAN) -fsanitize=fuzzer-no-link -Wall -Wextra $(FUZZ_INCLUDES) \
  $(CAN_GEN_INC)
FUZZ_DIR := $(BUILD)/fuzz
$(FUZZ_DIR)/obj/%.o: %.c | $(STAMP) gen-headers
	@mkdir -p $(@D)
	$(FUZZ_CC) $(HOST_STD) $(FUZZ_CFLAGS) -c $< -o $@
$(FUZZ_DIR)/obj/gen/%.o: $(BUILD)/gen/%.c | $(STAMP) gen-headers
	@mkdir -p $(@D)
	$(FUZZ_CC) $(HOST_STD) $(FUZZ_CFLAGS) -c $< -o $@
fuzz_obj = $(patsubst $(BUILD)/gen/%.c,$(FUZZ_DIR)/obj/gen/%.o,$(patsubst %.c,$(FUZZ_DIR)/obj/%.o,$(1)))

define fuzz_harness_tmpl
$(FUZZ_DIR)/bin/fuzz_$(1): $(call fuzz_obj,tests/fuzz/fuzz_$(1).c $(FUZZ_SRCS_$(1)))
	@mkdir -p $$(@D)
	$(FUZZ_CC) $(FUZZ_SAN) -fsanitize=fuzzer -o $$@ $$^ $(FUZZ_LDLIBS_$(1)) -lm
# the replay driver (gcc, ASan/UBSan: the san variant's libraries)
$(BUILD)/san/tests/fuzz_replay_$(1): $(call objs,san,tests/fuzz/fuzz_$(1).c tests/fuzz/replay_main.c $(FUZZ_EXTRA_$(1))) \
  $(foreach l,$(FUZZ_LIBS_$(1)),$(BUILD)/san/lib$(l).a)
	@mkdir -p $$(@D)
	$$(CC) $$(LDFLAGS_san) -o $$@ $$(filter %.o,$$^) $$(filter %.a,$$^) $(FUZZ_LDLIBS_$(1)) -lm
ALL_SRCS += tests/fuzz/fuzz_$(1).c
endef
$(foreach h,$(FUZZ_HARNESSES),$(eval $(call fuzz_harness_tmpl,$(h))))
ALL_SRCS += tests/fuzz/replay_main.c
FUZZ_BINS := $(addprefix $(FUZZ_DIR)/bin/fuzz_,$(FUZZ_HARNESSES))
FUZZ_REPLAYS := $(addprefix $(BUILD)/san/tests/fuzz_replay_,$(FUZZ_HARNESSES))
all: $(FUZZ_REPLAYS)

# make fuzz [FUZZ_SECONDS=N] [FUZZ_HARNESSES="a b"]: each harness in turn
# (one fuzzer process at a time), new inputs into build/fuzz/work/NAME, the
# committed corpus and regression inputs read as seeds, crashes kept in
# build/fuzz/artifacts/NAME/. The last lines of each run are its stats.
.PHONY: fuzz fuzz-build fuzz-merge test-fuzz-replay
fuzz-build: $(FUZZ_BINS)
fuzz: $(FUZZ_BINS)
	@fail=0; for h in $(FUZZ_HARNESSES); do \
	  mkdir -p $(FUZZ_DIR)/work/$$h $(FUZZ_DIR)/artifacts/$$h tests/fuzz/corpus/$$h tests/fuzz/regress/$$h; \
	  echo "== fuzz_$$h: $(FUZZ_SECONDS) s"; \
	  TMPDIR=$(FUZZ_TMP) nice $(FUZZ_DIR)/bin/fuzz_$$h -max_total_time=$(FUZZ_SECONDS) -print_final_stats=1 \
	    $$(case $$h in ini_*) echo -dict=tests/fuzz/ini.dict;; esac) \
	    -artifact_prefix=$(FUZZ_DIR)/artifacts/$$h/ $(FUZZ_DIR)/work/$$h tests/fuzz/corpus/$$h tests/fuzz/regress/$$h \
	    > $(FUZZ_DIR)/fuzz_$$h.log 2>&1 || { tail -40 $(FUZZ_DIR)/fuzz_$$h.log; fail=1; }; \
	  grep -E '^#[0-9]+.*(DONE|cov:)' $(FUZZ_DIR)/fuzz_$$h.log | tail -1; \
	  grep -E '^stat::number_of_executed_units' $(FUZZ_DIR)/fuzz_$$h.log; \
	done; [ $$fail -eq 0 ] || { echo "fuzz: a harness failed (inputs in $(FUZZ_DIR)/artifacts/)"; exit 1; }

# What a campaign grew, minimised with the committed corpus into a fresh one:
# the seeds (seed_*) kept, then the greedy set cover of the rest by
# libFuzzer's features (-set_cover_merge=1), which keeps it to a few hundred
# small files per harness.
fuzz-merge: $(FUZZ_BINS)
	@set -e; for h in $(FUZZ_HARNESSES); do \
	  m=$(FUZZ_DIR)/merge/$$h; rm -rf $$m; mkdir -p $$m/new $$m/old $(FUZZ_DIR)/work/$$h; \
	  cp tests/fuzz/corpus/$$h/* $$m/old/; cp tests/fuzz/corpus/$$h/seed_* $$m/new/; \
	  TMPDIR=$(FUZZ_TMP) nice $(FUZZ_DIR)/bin/fuzz_$$h -set_cover_merge=1 $$m/new $$m/old $(FUZZ_DIR)/work/$$h \
	    > $(FUZZ_DIR)/merge_$$h.log 2>&1 || { tail -20 $(FUZZ_DIR)/merge_$$h.log; exit 1; }; \
	  rm -f tests/fuzz/corpus/$$h/*; cp $$m/new/* tests/fuzz/corpus/$$h/; \
	  echo "fuzz_$$h: $$(ls tests/fuzz/corpus/$$h | wc -l) corpus files, $$(cat tests/fuzz/corpus/$$h/* | wc -c) bytes"; \
	done

# make test: every committed corpus and regression input through its harness
# (gcc, ASan/UBSan, no libFuzzer needed).
test-fuzz-replay: $(FUZZ_REPLAYS)
	@set -e; for h in $(FUZZ_HARNESSES); do \
	  TMPDIR=$(FUZZ_TMP) ASAN_OPTIONS=abort_on_error=1 UBSAN_OPTIONS=abort_on_error=1:print_stacktrace=1 \
	    $(BUILD)/san/tests/fuzz_replay_$$h tests/fuzz/corpus/$$h $$(ls -d tests/fuzz/regress/$$h 2>/dev/null); \
	done
TEST_GOALS += test-fuzz-replay

# make test: every libFuzzer harness built with clang and run for a second
# (FUZZ_SMOKE_SECONDS) from the committed inputs, so a missing compiler
# runtime or a harness that no longer builds with clang fails the suite, not
# the first make fuzz. New inputs go to a scratch folder, never the corpus.
FUZZ_SMOKE_SECONDS ?= 1
.PHONY: test-fuzz-smoke
test-fuzz-smoke: $(FUZZ_BINS)
	@fail=0; for h in $(FUZZ_HARNESSES); do \
	  w=$(FUZZ_DIR)/smoke/$$h; rm -rf $$w; mkdir -p $$w/new $$w/artifacts; \
	  TMPDIR=$(FUZZ_TMP) $(FUZZ_DIR)/bin/fuzz_$$h -max_total_time=$(FUZZ_SMOKE_SECONDS) -print_final_stats=1 \
	    -artifact_prefix=$$w/artifacts/ $$w/new tests/fuzz/corpus/$$h $$(ls -d tests/fuzz/regress/$$h 2>/dev/null) \
	    > $$w/log 2>&1 \
	    && echo "fuzz_$$h: $$(grep -o '^stat::number_of_executed_units: [0-9]*' $$w/log | grep -o '[0-9]*$$') executions" \
	    || { tail -30 $$w/log; echo "FAILED: fuzz_$$h (log $$w/log)"; fail=1; }; \
	done; [ $$fail -eq 0 ]
TEST_GOALS += test-fuzz-smoke

# The seeds made by the real encoders (committed; make fuzz-seeds rewrites them).
$(call host_program,fuzz_gen_seeds,tests/fuzz/gen_seeds.c,cablemgr_lcmwire cablemgr_lcm cablemgr,$(LCM_LDLIBS))
.PHONY: fuzz-seeds
fuzz-seeds: $(BIN)/fuzz_gen_seeds
	$(BIN)/fuzz_gen_seeds tests/fuzz/corpus
	cp sim/scenarios/deploy.ini tests/fuzz/corpus/ini_scenario/seed_deploy.ini
	cp sim/scenarios/stationkeep.ini tests/fuzz/corpus/ini_scenario/seed_stationkeep.ini
	cp sim/scenarios/deploy.ini tests/fuzz/corpus/ini_config/seed_deploy.ini
