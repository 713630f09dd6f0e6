# Cortex-M images (make arm), the PIL wire codec's host library, and the
# image template the portable tests' target images use (tests/firmware/build.mk).
# Objects: build/arm/<config>/<path>.o.

ARM_CC   := arm-none-eabi-gcc
ARM_SIZE := arm-none-eabi-size
ARM_NM   := arm-none-eabi-nm
ARM_DIR  := $(BUILD)/arm
CM_PORT  := firmware/port/cortex-m
ARM_CFLAGS := -std=c99 -ffreestanding -Os -g -Wall -Wextra -Werror -Wpedantic -Wshadow \
  -ffunction-sections -fdata-sections -fstack-usage -fcallgraph-info=su -MMD -MP
# What an object sees (per config below): the port's own folders and the
# firmware's public headers; the core only the latter.
ARM_PORT_INC := $(FW_INC) -I$(CM_PORT) $(CMPIL_INC)
ARM_LDFLAGS := -nostdlib -nostartfiles -Wl,--gc-sections -Wl,--no-warn-rwx-segments -L$(CM_PORT)
CPU_m0plus := -mcpu=cortex-m0plus -mthumb -mfloat-abi=soft
CPU_m4f    := -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16
CPU_m0     := -mcpu=cortex-m0 -mthumb -mfloat-abi=soft
CPU_m3     := -mcpu=cortex-m3 -mthumb -mfloat-abi=soft

FW_IMAGE_SRCS := $(FW_CORE_SRCS) $(addprefix $(CM_PORT)/,startup.c main.c libc_min.c)

# The PIL wire codec (SLCAN lines, include/cmpil/cm_pil_proto.h) is the
# image's and the simulator's PIL link's: the host build of it is a library.
$(call static_lib,cablemgr_pilproto,$(CM_PORT)/cm_pil_proto.c)

# $(call arm_includes,CONFIG): the port's objects see ARM_PORT_INC, the core's FW_INC
define arm_includes_tmpl
$(ARM_DIR)/$(1)/%.o: ARM_INC := $(ARM_PORT_INC)
$(ARM_DIR)/$(1)/firmware/src/%.o: ARM_INC := $(FW_INC) $(CAN_GEN_INC)
$(ARM_DIR)/$(1)/$(CAN_GEN_DIR)/%.o: ARM_INC := $(FW_INC)
endef
arm_includes = $(eval $(call arm_includes_tmpl,$(1)))

# $(call arm_image,CONFIG,CPU,LDSCRIPT,SRCS,EXTRA_CFLAGS): $(ARM_DIR)/CONFIG/cablemgr.elf
define arm_image_tmpl
$(call arm_includes,$(1))
$(ARM_DIR)/$(1)/%.o: %.c | $(STAMP)
	@mkdir -p $$(@D)
	$(ARM_CC) $(ARM_CFLAGS) $$(ARM_INC) $(CPU_$(2)) $(5) -c $$< -o $$@
$(ARM_DIR)/$(1)/cablemgr.elf: $$(patsubst %.c,$(ARM_DIR)/$(1)/%.o,$$($(4))) $(CM_PORT)/$(3) $(CM_PORT)/sections.ld
	$(ARM_CC) $(CPU_$(2)) $(ARM_LDFLAGS) -T$(3) -Wl,-Map=$$@.map -o $$@ $$(filter %.o,$$^) -lgcc
	@sh $(CM_PORT)/check_symbols.sh $(ARM_NM) $$@ || { rm -f $$@; exit 1; }
endef
arm_image = $(eval $(call arm_image_tmpl,$(1),$(2),$(3),$(4),$(5)))

$(call arm_image,m0plus,m0plus,m0plus.ld,FW_IMAGE_SRCS,-DCM_CPU_HZ=16000000u)
$(call arm_image,m4f,m4f,m4f.ld,FW_IMAGE_SRCS,-DCM_CPU_HZ=80000000u)

ARM_IMAGES := $(ARM_DIR)/m0plus/cablemgr.elf $(ARM_DIR)/m4f/cablemgr.elf
# the codec includes the generated cm_dbc.h (firmware/build.mk)
$(foreach c,m0plus m4f test-microbit test-an385 test-an386,$(ARM_DIR)/$(c)/firmware/src/can/cm_can_codec.o): $(CAN_GEN_H)

# The processor-in-the-loop images: a shipped image's very core objects
# (build/arm/<shipped>/firmware/src/) with the PIL port (SLCAN over a UART,
# receive interrupt into the mailbox). pil-microbit: the M0+ objects on QEMU
# -M microbit (nRF51 UART0, 16 MHz); pil-an386: the M4F objects on
# mps2-an386 (CMSDK UART0, 25 MHz). Separate images: the UART line buffer,
# the codec state and the watchdog's controller copy do not fit the
# product's 1 KiB RAM budget, which stays the shipped M0+ image's; these are
# held to their boards' RAM by their linker scripts.
PIL_PORT_SRCS := $(addprefix $(CM_PORT)/,startup.c pil_main.c pil_vectors.c cm_pil_proto.c libc_min.c)
# $(call pil_image,CONFIG,SHIPPED,CPU,LDSCRIPT,EXTRA_CFLAGS)
define pil_image_tmpl
$(call arm_includes,$(1))
$(ARM_DIR)/$(1)/%.o: %.c | $(STAMP)
	@mkdir -p $$(@D)
	$(ARM_CC) $(ARM_CFLAGS) $$(ARM_INC) $(CPU_$(3)) $(5) -c $$< -o $$@
$(ARM_DIR)/$(1)/cablemgr.elf: $(patsubst %.c,$(ARM_DIR)/$(2)/%.o,$(FW_CORE_SRCS)) \
  $(patsubst %.c,$(ARM_DIR)/$(1)/%.o,$(PIL_PORT_SRCS)) $(CM_PORT)/$(4) $(CM_PORT)/sections.ld
	$(ARM_CC) $(CPU_$(3)) $(ARM_LDFLAGS) -T$(4) -Wl,-Map=$$@.map -o $$@ $$(filter %.o,$$^) -lgcc
	@sh $(CM_PORT)/check_symbols.sh $(ARM_NM) $$@ || { rm -f $$@; exit 1; }
endef
pil_image = $(eval $(call pil_image_tmpl,$(1),$(2),$(3),$(4),$(5)))
$(call pil_image,pil-microbit,m0plus,m0plus,microbit.ld,-DCM_CPU_HZ=16000000u)
$(call pil_image,pil-an386,m4f,m4f,mps2.ld,-DCM_CPU_HZ=25000000u -DCM_PIL_CMSDK)
# The same with the tension mode on in their parameters (pil_main.c,
# CM_PIL_TENSION_MODE): the link picks them for a scenario whose parameters
# are the defaults but for tension_mode = 1.
$(call pil_image,pil-microbit-sea,m0plus,m0plus,microbit.ld,-DCM_CPU_HZ=16000000u -DCM_PIL_TENSION_MODE)
$(call pil_image,pil-an386-sea,m4f,m4f,mps2.ld,-DCM_CPU_HZ=25000000u -DCM_PIL_CMSDK -DCM_PIL_TENSION_MODE)
PIL_IMAGE := $(ARM_DIR)/pil-microbit/cablemgr.elf
# The PIL images compute their parameter digest (NodeParams) at boot:
# cm_params_digest hands cm_params_visit one callback, crc_item.
PIL_INDIRECT := --indirect cm_params_visit,visit_array=crc_item
PIL_IMAGES := $(PIL_IMAGE) $(ARM_DIR)/pil-an386/cablemgr.elf $(ARM_DIR)/pil-microbit-sea/cablemgr.elf \
  $(ARM_DIR)/pil-an386-sea/cablemgr.elf
.PHONY: arm-pil
arm-pil: $(PIL_IMAGES)

# The cross-compiled sources' compile commands (a tool pointed at build/arm
# sees the target's flags): the M0+ image's objects, and (tests/firmware/build.mk
# adds them) the test files of the microbit test image. The host's are in
# build/compile_commands.json.
comma := ,
arm_cc_entry = {"directory":"$(CURDIR)","file":"$(4)","command":"$(ARM_CC) $(ARM_CFLAGS) $(if $(filter firmware/src/%,$(4)),$(FW_INC),$(ARM_PORT_INC)) $(CPU_$(2)) $(3) -c $(4) -o $(ARM_DIR)/$(1)/$(4:.c=.o)"}
ARM_CC_ENTRIES := $(foreach f,$(FW_IMAGE_SRCS),$(call arm_cc_entry,m0plus,m0plus,-DCM_CPU_HZ=16000000u,$(f)))
$(ARM_DIR)/compile_commands.json: $(MAKEFILE_LIST) | $(STAMP)
	@mkdir -p $(@D)
	@printf '[\n%b\n]\n' '$(subst } {,}$(comma)\n{,$(strip $(ARM_CC_ENTRIES)))' > $@

M0PLUS_TEXT_BUDGET := 8192
M0PLUS_RAM_BUDGET  := 1024

# make arm: both images, their sizes, the worst stack depth of each (which
# must fit the stack block the linker script reserves), and the M0+ budget:
# flash (text + data) <= 8 KiB, RAM (data + bss + reserved stack) <= 1 KiB.
arm: $(ARM_IMAGES) $(PIL_IMAGES) $(ARM_DIR)/compile_commands.json
	@sh $(CM_PORT)/check_core_globals.sh $(ARM_NM) $(patsubst %.c,$(ARM_DIR)/m0plus/%.o,$(FW_CORE_SRCS))
	@for cfg in m0plus m4f; do \
	  elf=$(ARM_DIR)/$$cfg/cablemgr.elf; \
	  echo "== $$elf"; $(ARM_SIZE) $$elf; \
	  python3 $(CM_PORT)/stack_depth.py $(ARM_DIR)/$$cfg $$elf Reset_Handler SysTick_Handler || exit 1; \
	  worst=$$(python3 $(CM_PORT)/stack_depth.py --total $(ARM_DIR)/$$cfg $$elf Reset_Handler SysTick_Handler); \
	  block=$$($(ARM_SIZE) -A $$elf | awk '$$1 == ".stack" {print $$2}'); \
	  echo "stack: reserved $$block B"; \
	  [ $$worst -le $$block ] || { echo "$$elf: worst stack $$worst B exceeds the reserved $$block B" >&2; exit 1; }; \
	done
	@for p in pil-microbit:m0plus pil-an386:m4f pil-microbit-sea:m0plus pil-an386-sea:m4f; do \
	  cfg=$${p%%:*}; core=$${p##*:}; elf=$(ARM_DIR)/$$cfg/cablemgr.elf; dirs=$(ARM_DIR)/$$cfg:$(ARM_DIR)/$$core/firmware/src:$(ARM_DIR)/$$core/$(CAN_GEN_DIR); \
	  echo "== $$elf (the core objects of build/arm/$$core)"; $(ARM_SIZE) $$elf; \
	  python3 $(CM_PORT)/stack_depth.py $(PIL_INDIRECT) $$dirs $$elf Reset_Handler SysTick_Handler cm_pil_uart_irq || exit 1; \
	  worst=$$(python3 $(CM_PORT)/stack_depth.py --total $(PIL_INDIRECT) $$dirs $$elf Reset_Handler SysTick_Handler cm_pil_uart_irq); \
	  block=$$($(ARM_SIZE) -A $$elf | awk '$$1 == ".stack" {print $$2}'); \
	  echo "stack: reserved $$block B"; \
	  [ $$worst -le $$block ] || { echo "$$elf: worst stack $$worst B exceeds the reserved $$block B" >&2; exit 1; }; \
	done
	@set -- $$($(ARM_SIZE) $(ARM_DIR)/m0plus/cablemgr.elf | tail -1); \
	  flash=$$(($$1 + $$2)); ram=$$(($$2 + $$3)); \
	  echo "M0+ budget: flash $$flash / $(M0PLUS_TEXT_BUDGET) B, RAM $$ram / $(M0PLUS_RAM_BUDGET) B (data + bss + reserved stack)"; \
	  [ $$flash -le $(M0PLUS_TEXT_BUDGET) ] && [ $$ram -le $(M0PLUS_RAM_BUDGET) ] || { echo "M0+ budget exceeded" >&2; exit 1; }
