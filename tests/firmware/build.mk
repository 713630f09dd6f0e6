# Firmware unit tests (CMocka, plain and sanitized) and the portable cases
# that also run on the emulated MCUs (make test-target: the test images, built
# with firmware/port/cortex-m/arm.mk's image template, are defined here).
$(call area_includes,tests/firmware,$(FW_INC) $(CMHOST_INC))
FWT_PORTABLE_SRCS := $(addprefix tests/firmware/portable/,fwt.c fwt_cases.c fwt_script.c)
$(call objs,rel,$(FWT_PORTABLE_SRCS)) $(call objs,san,$(FWT_PORTABLE_SRCS)): CSTD := -std=c99 -ffreestanding -Wpedantic
$(call cmocka_test,fw_portable,tests/firmware/test_fw_portable.c $(FWT_PORTABLE_SRCS),cablemgr)
$(call cmocka_test,fw_reference,tests/firmware/test_fw_reference.c tests/firmware/portable/fwt_script.c,cablemgr)
$(call cmocka_test,fw_config,tests/firmware/test_fw_config.c,cablemgr_host cablemgr,-linih)
$(call cmocka_test,fw_sea,tests/firmware/test_fw_sea.c,cablemgr)
$(call cmocka_test,fw_turn,tests/firmware/test_fw_turn.c,cablemgr_host cablemgr,-linih)

# The host run of the portable cases, compared with the MCUs' output.
FWT_HOST_RUNNER := $(BUILD)/rel/tests/fw_portable_host
$(FWT_HOST_RUNNER): $(call objs,rel,tests/firmware/portable/fwt_host_main.c $(FWT_PORTABLE_SRCS)) $(BUILD)/rel/libcablemgr.a
	@mkdir -p $(@D)
	$(CC) -o $@ $^
ALL_SRCS += tests/firmware/portable/fwt_host_main.c

# The test images: the core, the port's startup, semihosting and libc, and the
# portable cases with their target runner (portable/fwt_target_main.c; its
# host counterpart is fwt_host_main.c).
FW_TEST_SRCS  := $(FW_CORE_SRCS) $(addprefix $(CM_PORT)/,startup.c semihost.c libc_min.c) \
  $(filter-out %_host_main.c,$(wildcard tests/firmware/portable/*.c))
$(call arm_image,test-microbit,m0,microbit.ld,FW_TEST_SRCS,-DCM_CPU_HZ=16000000u)
$(call arm_image,test-an385,m3,mps2.ld,FW_TEST_SRCS,-DCM_CPU_HZ=25000000u)
$(call arm_image,test-an386,m4f,mps2.ld,FW_TEST_SRCS,-DCM_CPU_HZ=25000000u)
ARM_CC_ENTRIES += $(foreach f,$(filter-out $(FW_IMAGE_SRCS),$(FW_TEST_SRCS)),$(call arm_cc_entry,test-microbit,m0,-DCM_CPU_HZ=16000000u,$(f)))

# make test-target: the portable tests on QEMU, compared with the host run.
QEMU := qemu-system-arm
QEMU_FLAGS := -nographic -monitor none -serial null -semihosting-config enable=on,target=native -icount shift=0
TARGET_BOARDS := microbit:test-microbit mps2-an385:test-an385 mps2-an386:test-an386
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
