# firmware: the controller core (C99 freestanding, integer only), its host
# configuration library, and the Cortex-M images (make arm).

# Every .c under firmware/src (one level of subfolders too, e.g. the CAN
# codec in firmware/src/can/) is core: it joins libcablemgr and the ARM images.
FW_CORE_SRCS := $(sort $(wildcard firmware/src/*.c firmware/src/*/*.c))
FW_CORE_STD := -std=c99 -ffreestanding -Wpedantic -Wshadow -Wstrict-prototypes
$(call static_lib,cablemgr,$(FW_CORE_SRCS))
# -mgeneral-regs-only: a float or double anywhere in the core fails the host build too
$(call objs,rel,$(FW_CORE_SRCS)) $(call objs,san,$(FW_CORE_SRCS)): CSTD := $(FW_CORE_STD) -mgeneral-regs-only

# Host-only configuration (libinih): users link `cablemgr_host cablemgr` and -linih.
FW_HOST_SRCS := firmware/port/host/cm_config.c firmware/port/host/cm_ini.c
$(call static_lib,cablemgr_host,$(FW_HOST_SRCS))

include firmware/port/cortex-m/arm.mk
