# Processor in the loop: the MCU mailbox's sequence lock on the host (CMocka),
# and the M0+ PIL image against cablesim over QEMU's UART (pytest, tests/pil).
$(call cmocka_test,test_pil_mailbox,tests/pil/test_mailbox.c,)
$(call objs,rel,tests/pil/test_mailbox.c) $(call objs,san,tests/pil/test_mailbox.c): \
  CSTD := $(HOST_STD) -Ifirmware/port/cortex-m
