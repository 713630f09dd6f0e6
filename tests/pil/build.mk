# Processor in the loop: the MCU mailbox's sequence lock on the host (CMocka),
# and the M0+ PIL image against cablesim over QEMU's UART (pytest, tests/pil).
$(call cmocka_test,test_pil_mailbox,tests/pil/test_mailbox.c,)
# the SLCAN lines and PilDiag of the PIL wire (the link's library holds the codec)
$(call cmocka_test,test_pil_proto,tests/pil/test_pil_proto.c,cablesim_link_pil cablemgr_pilproto cablemgr_hostutil cablemgr)
# the mailbox is the port's own header (firmware/port/cortex-m/cm_mailbox.h)
$(call area_includes,tests/pil,$(FW_INC) $(CMPIL_INC) -Ifirmware/port/cortex-m)

# The PIL cases: a 30 s deployment at n = 10 byte-identical to in process,
# and the faults (QEMU killed, garbage, silence, wrong image). Seconds.
.PHONY: test-pil
test-pil: all $(PIL_IMAGES) $(ARM_DIR)/m0plus/cablemgr.elf $(ARM_DIR)/test-microbit/cablemgr.elf
	$(PY) -m pytest -v -p no:cacheprovider tests/pil
TEST_GOALS += test-pil

# The deployment with the PIL image in the loop, checked byte for byte
# against the in-process run, with its round trip and cm_step cost.
.PHONY: run-pil bench-pil
run-pil: all $(PIL_IMAGE)
	@tools/run/run_pil.sh runs/pil
bench-pil: all $(PIL_IMAGE)
	@tools/bench/bench_doc.sh 'make bench-pil' pil+ -- tools/run/run_pil.sh $(BUILD)/bench/pil
BENCH_GOALS += bench-pil
