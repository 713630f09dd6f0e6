# firmware: the controller core (C99 freestanding, integer only) and the
# Cortex-M images (make arm). The host port (port/host/build.mk) and the
# shared host library (hostio/build.mk) have fragments of their own.

# The CAN pack/unpack, generated from the DBC by cantools at build time
# (never committed; tools/gen/gen_can_codec.py says why it post-processes).
# cm_dbc.h is a generated header: every compile waits for it (gen-headers).
CAN_GEN_DIR := $(strip $(PUBLIC.cangen))
CAN_GEN_H := $(CAN_GEN_DIR)/cm_dbc.h
CAN_GEN_C := $(CAN_GEN_DIR)/cm_dbc.c
$(CAN_GEN_H) $(CAN_GEN_C) &: firmware/can/cablemgr.dbc tools/gen/gen_can_codec.py | $(STAMP)
	$(PY) tools/gen/gen_can_codec.py $< $(CAN_GEN_DIR)
GEN_HEADERS += $(CAN_GEN_H)

# Every .c under firmware/src (one level of subfolders too, e.g. the CAN
# codec in firmware/src/can/) is core, and so is the generated CAN code: they
# join libcablemgr and the ARM images.
FW_CORE_SRCS := $(sort $(wildcard firmware/src/*.c firmware/src/*/*.c)) $(CAN_GEN_C)
FW_CORE_STD := -std=c99 -ffreestanding -Wpedantic -Wshadow -Wstrict-prototypes
$(call static_lib,cablemgr,$(FW_CORE_SRCS))
# -mgeneral-regs-only: a float or double anywhere in the core fails the host build too
$(call objs,rel,$(FW_CORE_SRCS)) $(call objs,san,$(FW_CORE_SRCS)): CSTD := $(FW_CORE_STD) -mgeneral-regs-only
# The core sees its own public headers only, on the host as on the target,
# and the generated CAN code's header (its row in tools/areas.mk); the
# generated source finds that in its own folder.
CAN_GEN_INC := -I$(CAN_GEN_DIR)
$(call area_includes,$(CAN_GEN_DIR),$(FW_INC))

include firmware/port/cortex-m/arm.mk
