# LCM message types of the lockstep loop (package cablemgr). sensor_t,
# operator_t and command_t mirror the signal table (cm_signals.h): their .lcm
# files are written from it and their templates (lcmtypes/NAME.lcm.in,
# tools/gen/gen_lcm_types.py); state_t.lcm is written by hand. All of them land in
# $(LCM_GEN_DIR), the one folder to give lcm-gen for other languages. C and
# Python are generated into $(BUILD)/gen by the venv's lcm-gen (1.5.3: its C
# is clean under -Wextra); generated files are never committed.
LCM_GEN_DIR  := $(BUILD)/gen/lcm
LCM_NAMES    := $(sort $(patsubst lcmtypes/%.lcm.in,%,$(wildcard lcmtypes/*.lcm.in)) \
                       $(patsubst lcmtypes/%.lcm,%,$(wildcard lcmtypes/*.lcm)))
LCM_TYPES    := $(patsubst %,$(LCM_GEN_DIR)/%.lcm,$(LCM_NAMES))
LCM_GEN_C    := $(patsubst %,$(BUILD)/gen/c/cablemgr_%.c,$(LCM_NAMES))
LCM_GEN_H    := $(patsubst %,$(BUILD)/gen/c/cablemgr_%.h,$(LCM_NAMES))
LCM_GEN_PY   := $(BUILD)/gen/py/cablemgr/__init__.py
SIGNAL_TABLE := firmware/include/cablemgr/cm_signals.h

# A template and the table give a type; a hand-written type is copied (make
# takes the first of the two rules whose source exists).
$(LCM_GEN_DIR)/%.lcm: lcmtypes/%.lcm.in tools/gen/gen_lcm_types.py $(SIGNAL_TABLE)
	python3 tools/gen/gen_lcm_types.py $< $@ --signals $(SIGNAL_TABLE)
$(LCM_GEN_DIR)/%.lcm: lcmtypes/%.lcm
	@mkdir -p $(@D)
	cp $< $@
.PHONY: lcm-types
lcm-types: $(LCM_TYPES)

# Debian's liblcm-dev 1.3.1 (pkg-config needs glib for its cflags). Defined
# wherever first needed: fragments are read in path order.
ifndef LCM_LDLIBS
LCM_LDLIBS := $(or $(shell pkg-config --libs lcm 2>/dev/null),-llcm)
endif

# One lcm-gen run writes a type's .c and .h (a grouped pattern rule); the
# decode is then bounded by the message's size and frees on an error
# (tools/gen/bound_lcm_decode.py says why; lcmtypes/README.md, "Decoding hostile
# input"). The .c is written under a temporary name, so a failed edit leaves
# no unbounded decode behind.
$(BUILD)/gen/c/cablemgr_%.c $(BUILD)/gen/c/cablemgr_%.h: $(LCM_GEN_DIR)/%.lcm tools/gen/bound_lcm_decode.py | $(STAMP)
	@mkdir -p $(@D)/tmp-$*
	$(LCMGEN) -c --c-cpath $(@D)/tmp-$* --c-hpath $(@D) --use-quotes-for-includes $<
	python3 tools/gen/bound_lcm_decode.py $(@D)/tmp-$*/cablemgr_$*.c
	mv $(@D)/tmp-$*/cablemgr_$*.c $(@D)/cablemgr_$*.c && rmdir $(@D)/tmp-$*

# Python: all types in one run so __init__.py lists every one of them.
$(LCM_GEN_PY): $(LCM_TYPES) | $(STAMP)
	@rm -rf $(BUILD)/gen/py/cablemgr && mkdir -p $(BUILD)/gen/py
	$(LCMGEN) -p --ppath $(BUILD)/gen/py $(LCM_TYPES)

.PHONY: gen-py
gen-py: $(LCM_GEN_PY)
all: $(LCM_GEN_PY)

# Keep them: make would delete the .c files as intermediates.
.SECONDARY: $(LCM_GEN_C) $(LCM_GEN_H) $(LCM_TYPES)
GEN_HEADERS += $(LCM_GEN_H)
$(call static_lib,cablemgr_lcm,$(LCM_GEN_C))

# The generated types are checked against the table by a reader of their own
# (names, ranges that fit the LCM type, the table's order, no stray field;
# tools/check/check_lcm_signals.py), so a generator bug cannot pass unseen.
.PHONY: test-lcm-signals
test-lcm-signals: $(LCM_TYPES)
	python3 tools/check/check_lcm_signals.py --lcm-dir $(LCM_GEN_DIR)
TEST_GOALS += test-lcm-signals
