# cablemgr: one non-recursive Makefile. Each area adds its sources and tests in
# its own fragment (firmware/build.mk, sim/build.mk, ...); this file holds the
# shared rules. Everything is built out of tree in $(BUILD).

.DEFAULT_GOAL := all
.DELETE_ON_ERROR:
.SUFFIXES:
SHELL := /bin/bash

BUILD   ?= build
BIN     := $(BUILD)/bin
VENV    := .venv
PY      := $(CURDIR)/$(VENV)/bin/python
LCMGEN  := $(CURDIR)/$(VENV)/bin/lcm-gen
STAMP   := $(BUILD)/.bootstrap-stamp

CC      ?= cc
WARN    := -Wall -Wextra -Werror
HOST_STD := -std=c11 -D_POSIX_C_SOURCE=200809L
CFLAGS_COMMON = -g $(WARN) -MMD -MP $(INCLUDES)
CFLAGS_rel := -O2
# -O2 as the plain build: the same checks, about 25 % less time than -O1 in the
# sanitized unit tests (user CPU of the seven longest, 94 s -> 71 s).
CFLAGS_san := -O2 -fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=all -fno-omit-frame-pointer
LDFLAGS_rel :=
LDFLAGS_san := -fsanitize=address,undefined,float-cast-overflow
VARIANTS := rel san

# ---- include folders: the areas (tools/areas.mk) say what their objects see
# The public include folders (an area's API) and the areas are declared once,
# in tools/areas.mk, which tools/check/check_includes.py reads too. An object sees
# no folder unless its area's row (or, for a test, its fragment with
# $(call area_includes,FOLDER,FLAGS)) names it: the sources under FOLDER (and
# its subfolders) are compiled with FLAGS, the deepest FOLDER given winning.
# Its own folder a source always sees through #include "...".
include tools/areas.mk
# $(call inc_of,NAMES): -I flags of the public folders named in tools/areas.mk
inc_of = $(foreach p,$(1),-I$(strip $(PUBLIC.$(p))))
FW_INC     := $(call inc_of,fw)
LCMGEN_INC := $(call inc_of,lcmgen)
CMHOST_INC := $(call inc_of,cmhost lcmgen)
CMPIL_INC  := $(call inc_of,cmpil)
SIM_INC    := $(call inc_of,sim)
# The app's own headers (sim/app/*.h): its tests see them, nothing of the product does.
CSAPP_INC  := -Isim/app
INCLUDES   :=
area_includes = $(foreach v,$(VARIANTS),$(eval $(BUILD)/$(v)/$(1)/%.o: INCLUDES := $(2)))
AREAS := $(sort $(patsubst AREA.%,%,$(filter AREA.%,$(.VARIABLES))))
$(foreach a,$(AREAS),$(call area_includes,$(a),$(call inc_of,$(AREA.$(a)))))
# cppcheck reads every file of the tree at once: the union.
LINT_INCLUDES := $(FW_INC) $(CMHOST_INC) $(CMPIL_INC) $(SIM_INC) $(CSAPP_INC) -Ifirmware/port/host -Ifirmware/port/cortex-m

# $(call objs,VARIANT,SRCS): the object files of SRCS in VARIANT
objs = $(patsubst %.c,$(BUILD)/$(1)/%.o,$(2))

# Areas append to these.
ALL_SRCS      :=
HOST_PROGRAMS :=
UNIT_TESTS_rel :=
UNIT_TESTS_san :=
TEST_GOALS    :=
BENCH_GOALS   :=
LINT_SRCS      = $(shell find firmware sim tests tools -name '*.[ch]' 2>/dev/null)
GEN_HEADERS   :=

# ---- bootstrap: apt packages and the pinned venv -------------------------
# The stamp goes stale when the lists change, when the venv is gone or when any
# Debian package is installed or removed (dpkg's status file changes), so a
# missing piece is noticed without running the (quick) check on every make.
DPKG_STATUS := $(wildcard /var/lib/dpkg/status)
$(STAMP): tools/bootstrap.sh tools/apt-packages.txt tools/requirements.txt $(VENV)/.requirements-hash $(DPKG_STATUS)
	@bash tools/bootstrap.sh
	@mkdir -p $(@D) && touch $@
$(VENV)/.requirements-hash:
	@bash tools/bootstrap.sh
.PHONY: bootstrap
bootstrap:
	@bash tools/bootstrap.sh
	@mkdir -p $(BUILD) && touch $(STAMP)

# ---- compile rules (one per variant) --------------------------------------
# CSTD can be overridden per object (the firmware core is C99 freestanding).
CSTD = $(HOST_STD)
define variant_rules
$(BUILD)/$(1)/%.o: %.c | $(STAMP) gen-headers
	@mkdir -p $$(@D)
	$$(CC) $$(CSTD) $$(CFLAGS_COMMON) $$(CFLAGS_$(1)) -c $$< -o $$@
	@printf '{"directory":"%s","file":"%s","command":"%s"},\n' "$$(CURDIR)" "$$<" \
	  "$$(CC) $$(CSTD) $$(CFLAGS_COMMON) $$(CFLAGS_$(1)) -c $$< -o $$@" > $$@.json
$(BUILD)/$(1)/gen/%.o: $(BUILD)/gen/%.c | $(STAMP) gen-headers
	@mkdir -p $$(@D)
	$$(CC) $$(HOST_STD) $$(CFLAGS_COMMON) $$(CFLAGS_$(1)) -c $$< -o $$@
endef
$(foreach v,$(VARIANTS),$(eval $(call variant_rules,$(v))))

# $(call static_lib,NAME,SRCS): lib$(NAME).a in each variant
define static_lib_tmpl
$(BUILD)/$(2)/lib$(1).a: $(call objs,$(2),$(3))
	@mkdir -p $$(@D)
	@rm -f $$@ # ar only adds: a source removed or renamed would linger in the archive
	$$(AR) rcs $$@ $$^
endef
static_lib = $(foreach v,$(VARIANTS),$(eval $(call static_lib_tmpl,$(1),$(v),$(2))))$(eval ALL_SRCS += $(2))

# $(call cmocka_test,NAME,SRCS,LIBS,LDLIBS): a CMocka test built plain and sanitized
define cmocka_test_tmpl
$(BUILD)/$(2)/tests/$(1): $(call objs,$(2),$(3)) $(foreach l,$(4),$(BUILD)/$(2)/lib$(l).a)
	@mkdir -p $$(@D)
	$$(CC) $$(LDFLAGS_$(2)) -o $$@ $$(filter %.o,$$^) $$(filter %.a,$$^) -lcmocka $(5) -lm
UNIT_TESTS_$(2) += $(BUILD)/$(2)/tests/$(1)
endef
cmocka_test = $(foreach v,$(VARIANTS),$(eval $(call cmocka_test_tmpl,$(1),$(v),$(2),$(3),$(4))))$(eval ALL_SRCS += $(2))

# $(call host_program,NAME,SRCS,LIBS,LDLIBS): $(BIN)/NAME from the plain variant
define host_program_tmpl
$(BIN)/$(1): $(call objs,rel,$(2)) $(foreach l,$(3),$(BUILD)/rel/lib$(l).a)
	@mkdir -p $$(@D)
	$$(CC) $$(LDFLAGS_rel) -o $$@ $$(filter %.o,$$^) $$(filter %.a,$$^) $(4) -lm
HOST_PROGRAMS += $(BIN)/$(1)
endef
host_program = $(eval $(call host_program_tmpl,$(1),$(2),$(3),$(4)))$(eval ALL_SRCS += $(2))

# ---- the areas -------------------------------------------------------------
# In this order, each folder's fragment after those of the libraries it links,
# so that it may use their variables (e.g. the links' CS_TRANSPORT_LIBS in
# sim/app); within one line, in path order.
FRAGMENT_ORDER := firmware/build.mk firmware/*/build.mk firmware/port/*/build.mk lcmtypes/build.mk \
  sim/build.mk sim/src/build.mk sim/src/*/build.mk sim/app/build.mk sim/bench/build.mk tests/build.mk tests/*/build.mk tools/build.mk
include $(foreach p,$(FRAGMENT_ORDER),$(sort $(wildcard $(p))))

.PHONY: gen-headers
gen-headers: $(GEN_HEADERS)

# No file under firmware/ or sim/ includes a header its area may not see
# (areas, public and internal headers: tools/check/check_includes.py).
.PHONY: test-includes
test-includes:
	python3 tools/check/check_includes.py
TEST_GOALS += test-includes

# ---- top-level goals --------------------------------------------------------
.PHONY: all test test-unit run bench lint clean arm compile-commands
all: $(HOST_PROGRAMS) $(UNIT_TESTS_rel) $(UNIT_TESTS_san) $(BUILD)/compile_commands.json

$(BUILD)/compile_commands.json: $(call objs,rel,$(ALL_SRCS))
	@mkdir -p $(@D)
	@f="$(addsuffix .json,$(call objs,rel,$(ALL_SRCS)))"; \
	  { echo '['; [ -z "$${f// }" ] || cat $$f | sed '$$ s/,$$//'; echo ']'; } > $@
compile-commands: $(BUILD)/compile_commands.json

# Every unit test runs plain and sanitized; a failure anywhere fails the goal,
# but all of them run so the summary is complete.
run_unit_tests = @fail=0; for t in $^; do echo "== $$t"; $$t || { echo "FAILED: $$t"; fail=1; }; done; \
	  [ $$fail -eq 0 ] || { echo "$@: some unit tests failed"; exit 1; }
test-unit: $(UNIT_TESTS_rel) $(UNIT_TESTS_san)

# make test runs the plain half and the sanitized half, the latter in two
# parts of about the same time (the cable and 3-D physics, the rest), as
# suites of their own, so that the lanes can balance them against the guest
# suite and the pytest suite.
UNIT_TESTS_san_cable := $(filter $(BUILD)/san/tests/test_sim_cable% $(BUILD)/san/tests/test_sim_3d%,$(UNIT_TESTS_san))
.PHONY: test-unit-plain test-unit-san test-unit-san-cable test-unit-san-other
test-unit-plain: $(UNIT_TESTS_rel)
test-unit-san: $(UNIT_TESTS_san)
test-unit-san-cable: $(UNIT_TESTS_san_cable)
test-unit-san-other: $(filter-out $(UNIT_TESTS_san_cable),$(UNIT_TESTS_san))
test-unit test-unit-plain test-unit-san test-unit-san-cable test-unit-san-other:
	$(run_unit_tests)

# make test: the build, then every suite, whatever another's result, in two
# lanes (CM_TEST_LANES=1: one after the other); the closing list gives each
# one's result and time and names each failed one (tools/run/run_suites.sh).
test: | $(STAMP)
	@MAKE="$(MAKE)" bash tools/run/run_suites.sh test-unit-san-cable test-unit-san-other test-unit-plain $(TEST_GOALS)
# Integration suites start the real programs.
$(TEST_GOALS): $(HOST_PROGRAMS)

bench: $(BENCH_GOALS)

lint: | $(STAMP)
	clang-format --dry-run -Werror $(sort $(LINT_SRCS))
	cppcheck --quiet --error-exitcode=1 --enable=warning,portability --inline-suppr \
	  --suppress=missingIncludeSystem $(LINT_INCLUDES) $(sort $(LINT_SRCS))

# The main job: a deployment run that writes CSV and plots to runs/deploy/.
run: all | $(STAMP)
	@bash tools/run/run_deploy.sh

clean:
	rm -rf $(BUILD)

-include $(shell find $(BUILD) -name '*.d' 2>/dev/null)
