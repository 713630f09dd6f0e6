# Cortex-M images (make arm) and the portable tests on emulated MCUs
# (make test-target). Objects: build/arm/<config>/<path>.o.

ARM_CC   := arm-none-eabi-gcc
ARM_SIZE := arm-none-eabi-size
ARM_NM   := arm-none-eabi-nm
ARM_DIR  := $(BUILD)/arm
CM_PORT  := firmware/port/cortex-m
ARM_CFLAGS := -std=c99 -ffreestanding -Os -g -Wall -Wextra -Werror -Wpedantic -Wshadow \
  -ffunction-sections -fdata-sections -fstack-usage -fcallgraph-info=su -MMD -MP \
  -Ifirmware/include -I$(CM_PORT) -I$(BUILD)/gen/can
ARM_LDFLAGS := -nostdlib -nostartfiles -Wl,--gc-sections -Wl,--no-warn-rwx-segments -L$(CM_PORT)
CPU_m0plus := -mcpu=cortex-m0plus -mthumb -mfloat-abi=soft
CPU_m4f    := -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16
CPU_m0     := -mcpu=cortex-m0 -mthumb -mfloat-abi=soft
CPU_m3     := -mcpu=cortex-m3 -mthumb -mfloat-abi=soft

FW_IMAGE_SRCS := $(FW_CORE_SRCS) $(addprefix $(CM_PORT)/,startup.c main.c libc_min.c)
FW_TEST_SRCS  := $(FW_CORE_SRCS) $(addprefix $(CM_PORT)/,startup.c test_main.c semihost.c libc_min.c) \
  $(filter-out %_host_main.c,$(wildcard tests/firmware/portable/*.c))

# $(call arm_image,CONFIG,CPU,LDSCRIPT,SRCS,EXTRA_CFLAGS): $(ARM_DIR)/CONFIG/cablemgr.elf
define arm_image_tmpl
$(ARM_DIR)/$(1)/%.o: %.c | $(STAMP)
	@mkdir -p $$(@D)
	$(ARM_CC) $(ARM_CFLAGS) $(CPU_$(2)) $(5) -c $$< -o $$@
$(ARM_DIR)/$(1)/cablemgr.elf: $$(patsubst %.c,$(ARM_DIR)/$(1)/%.o,$$($(4))) $(CM_PORT)/$(3) $(CM_PORT)/sections.ld
	$(ARM_CC) $(CPU_$(2)) $(ARM_LDFLAGS) -T$(3) -Wl,-Map=$$@.map -o $$@ $$(filter %.o,$$^) -lgcc
	@sh $(CM_PORT)/check_symbols.sh $(ARM_NM) $$@ || { rm -f $$@; exit 1; }
endef
arm_image = $(eval $(call arm_image_tmpl,$(1),$(2),$(3),$(4),$(5)))

$(call arm_image,m0plus,m0plus,m0plus.ld,FW_IMAGE_SRCS,-DCM_CPU_HZ=16000000u)
$(call arm_image,m4f,m4f,m4f.ld,FW_IMAGE_SRCS,-DCM_CPU_HZ=80000000u)
$(call arm_image,test-microbit,m0,microbit.ld,FW_TEST_SRCS,-DCM_CPU_HZ=16000000u)
$(call arm_image,test-an385,m3,mps2.ld,FW_TEST_SRCS,-DCM_CPU_HZ=25000000u)
$(call arm_image,test-an386,m4f,mps2.ld,FW_TEST_SRCS,-DCM_CPU_HZ=25000000u)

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
$(ARM_DIR)/$(1)/%.o: %.c | $(STAMP)
	@mkdir -p $$(@D)
	$(ARM_CC) $(ARM_CFLAGS) $(CPU_$(3)) $(5) -c $$< -o $$@
$(ARM_DIR)/$(1)/cablemgr.elf: $(patsubst %.c,$(ARM_DIR)/$(2)/%.o,$(FW_CORE_SRCS)) \
  $(patsubst %.c,$(ARM_DIR)/$(1)/%.o,$(PIL_PORT_SRCS)) $(CM_PORT)/$(4) $(CM_PORT)/sections.ld
	$(ARM_CC) $(CPU_$(3)) $(ARM_LDFLAGS) -T$(4) -Wl,-Map=$$@.map -o $$@ $$(filter %.o,$$^) -lgcc
	@sh $(CM_PORT)/check_symbols.sh $(ARM_NM) $$@ || { rm -f $$@; exit 1; }
endef
pil_image = $(eval $(call pil_image_tmpl,$(1),$(2),$(3),$(4),$(5)))
$(call pil_image,pil-microbit,m0plus,m0plus,microbit.ld,-DCM_CPU_HZ=16000000u)
$(call pil_image,pil-an386,m4f,m4f,mps2.ld,-DCM_CPU_HZ=25000000u -DCM_PIL_CMSDK)
PIL_IMAGE := $(ARM_DIR)/pil-microbit/cablemgr.elf
# The PIL images compute their parameter digest (NodeParams) at boot:
# cm_params_digest hands cm_params_visit one callback, crc_item.
PIL_INDIRECT := --indirect cm_params_visit,visit_array=crc_item
PIL_IMAGES := $(PIL_IMAGE) $(ARM_DIR)/pil-an386/cablemgr.elf
.PHONY: arm-pil
arm-pil: $(PIL_IMAGES)

# The cross-compiled sources' compile commands (a tool pointed at build/arm
# sees the target's flags): the M0+ image's objects, and the semihosting test
# files from the microbit test image. The host's are in build/compile_commands.json.
comma := ,
arm_cc_entry = {"directory":"$(CURDIR)","file":"$(4)","command":"$(ARM_CC) $(ARM_CFLAGS) $(CPU_$(2)) $(3) -c $(4) -o $(ARM_DIR)/$(1)/$(4:.c=.o)"}
ARM_CC_ENTRIES := $(foreach f,$(FW_IMAGE_SRCS),$(call arm_cc_entry,m0plus,m0plus,-DCM_CPU_HZ=16000000u,$(f))) \
  $(foreach f,$(filter-out $(FW_IMAGE_SRCS),$(FW_TEST_SRCS)),$(call arm_cc_entry,test-microbit,m0,-DCM_CPU_HZ=16000000u,$(f)))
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
	@for p in pil-microbit:m0plus pil-an386:m4f; do \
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

# make test-target: the portable tests on QEMU, compared with the host run.
QEMU := qemu-system-arm
QEMU_FLAGS := -nographic -monitor none -serial null -semihosting-config enable=on,target=native -icount shift=0
TARGET_BOARDS := microbit:test-microbit mps2-an385:test-an385 mps2-an386:test-an386
# the host run of the same cases (its rule is in tests/firmware/build.mk)
FWT_HOST_RUNNER := $(BUILD)/rel/tests/fw_portable_host
.PHONY: test-target
test-target: $(FWT_HOST_RUNNER) $(foreach b,$(TARGET_BOARDS),$(ARM_DIR)/$(lastword $(subst :, ,$(b)))/cablemgr.elf)
	@$(FWT_HOST_RUNNER) > $(ARM_DIR)/host.out; hrc=$$?; \
	  [ $$hrc -eq 0 ] || { cat $(ARM_DIR)/host.out; echo "host run of the portable tests failed"; exit 1; }; \
	  fail=0; for b in $(TARGET_BOARDS); do \
	    m=$${b%%:*}; cfg=$${b##*:}; out=$(ARM_DIR)/$$cfg/run.out; \
	    timeout 120 $(QEMU) -M $$m $(QEMU_FLAGS) -kernel $(ARM_DIR)/$$cfg/cablemgr.elf > $$out 2>&1; rc=$$?; \
	    echo "== $$m: $$(grep -E 'passed, .* failed' $$out) (exit $$rc); $$(grep '^timing:' $$out)"; \
	    grep -v '^timing:' $$out | diff -u $(ARM_DIR)/host.out - > $$out.diff \
	      || { echo "$$m: output differs from the host run:"; cat $$out.diff; fail=1; }; \
	    [ $$rc -eq 0 ] || fail=1; \
	  done; [ $$fail -eq 0 ]

TEST_GOALS += test-target
