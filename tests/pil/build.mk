# Processor in the loop: the MCU mailbox's sequence lock on the host (CMocka),
# and the M0+ PIL image against cablesim over QEMU's UART (pytest, tests/pil).
$(call cmocka_test,test_pil_mailbox,tests/pil/test_mailbox.c,)
$(call objs,rel,tests/pil/test_mailbox.c) $(call objs,san,tests/pil/test_mailbox.c): \
  CSTD := $(HOST_STD) -Ifirmware/port/cortex-m

# The PIL cases: a 30 s deployment at n = 10 byte-identical to in process,
# and the faults (QEMU killed, garbage, silence, wrong image). Seconds.
.PHONY: test-pil
test-pil: all $(PIL_IMAGE) $(ARM_DIR)/test-microbit/cablemgr.elf
	$(PY) -m pytest -v -p no:cacheprovider tests/pil
TEST_GOALS += test-pil
