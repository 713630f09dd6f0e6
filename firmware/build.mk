# firmware: the controller core (C99 freestanding, integer only), its host
# configuration library, and the Cortex-M images (make arm).

# The CAN pack/unpack, generated from the DBC by cantools at build time
# (never committed; tools/gen_can_codec.py says why it post-processes).
# cm_dbc.h is a generated header: every compile waits for it (gen-headers).
CAN_GEN_DIR := $(BUILD)/gen/can
CAN_GEN_H := $(CAN_GEN_DIR)/cm_dbc.h
CAN_GEN_C := $(CAN_GEN_DIR)/cm_dbc.c
$(CAN_GEN_H) $(CAN_GEN_C) &: firmware/can/cablemgr.dbc tools/gen_can_codec.py | $(STAMP)
	$(PY) tools/gen_can_codec.py $< $(CAN_GEN_DIR)
GEN_HEADERS += $(CAN_GEN_H)

# Every .c under firmware/src (one level of subfolders too, e.g. the CAN
# codec in firmware/src/can/) is core, and so is the generated CAN code: they
# join libcablemgr and the ARM images.
FW_CORE_SRCS := $(sort $(wildcard firmware/src/*.c firmware/src/*/*.c)) $(CAN_GEN_C)
FW_CORE_STD := -std=c99 -ffreestanding -Wpedantic -Wshadow -Wstrict-prototypes
$(call static_lib,cablemgr,$(FW_CORE_SRCS))
# -mgeneral-regs-only: a float or double anywhere in the core fails the host build too
$(call objs,rel,$(FW_CORE_SRCS)) $(call objs,san,$(FW_CORE_SRCS)): CSTD := $(FW_CORE_STD) -mgeneral-regs-only -I$(CAN_GEN_DIR)

# Host-only configuration (libinih): users link `cablemgr_host cablemgr` and -linih.
FW_HOST_SRCS := firmware/port/host/cm_config.c
$(call static_lib,cablemgr_host,$(FW_HOST_SRCS))

include firmware/port/cortex-m/arm.mk
