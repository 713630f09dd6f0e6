# Firmware unit tests (CMocka, plain and sanitized) and the portable cases
# that also run on the emulated MCUs (firmware/port/cortex-m/arm.mk).
FWT_PORTABLE_SRCS := $(addprefix tests/firmware/portable/,fwt.c fwt_cases.c fwt_script.c)
$(call objs,rel,$(FWT_PORTABLE_SRCS)) $(call objs,san,$(FWT_PORTABLE_SRCS)): CSTD := -std=c99 -ffreestanding -Wpedantic
$(call cmocka_test,fw_portable,tests/firmware/test_fw_portable.c $(FWT_PORTABLE_SRCS),cablemgr)
$(call cmocka_test,fw_reference,tests/firmware/test_fw_reference.c tests/firmware/portable/fwt_script.c,cablemgr)
$(call cmocka_test,fw_config,tests/firmware/test_fw_config.c,cablemgr_host cablemgr,-linih)

# The host run of the portable cases, compared with the MCUs' output.
# (FWT_HOST_RUNNER is named in firmware/port/cortex-m/arm.mk, read first)
$(FWT_HOST_RUNNER): $(call objs,rel,tests/firmware/portable/fwt_host_main.c $(FWT_PORTABLE_SRCS)) $(BUILD)/rel/libcablemgr.a
	@mkdir -p $(@D)
	$(CC) -o $@ $^
ALL_SRCS += tests/firmware/portable/fwt_host_main.c
