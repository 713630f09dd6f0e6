# firmware: the controller core (C99 freestanding, integer only) and the
# Cortex-M images (make arm). The host port (port/host/build.mk) and the
# shared host library (port/hostlib/build.mk) have fragments of their own.

# Every .c under firmware/src (one level of subfolders too, e.g. the CAN
# codec in firmware/src/can/) is core: it joins libcablemgr and the ARM images.
FW_CORE_SRCS := $(sort $(wildcard firmware/src/*.c firmware/src/*/*.c))
FW_CORE_STD := -std=c99 -ffreestanding -Wpedantic -Wshadow -Wstrict-prototypes
$(call static_lib,cablemgr,$(FW_CORE_SRCS))
# -mgeneral-regs-only: a float or double anywhere in the core fails the host build too
$(call objs,rel,$(FW_CORE_SRCS)) $(call objs,san,$(FW_CORE_SRCS)): CSTD := $(FW_CORE_STD) -mgeneral-regs-only
# The core sees its own public headers only, on the host as on the target.
$(call area_includes,firmware/src,$(FW_INC))

include firmware/port/cortex-m/arm.mk
