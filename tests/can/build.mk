# The CAN codec (firmware/src/can/) is part of the firmware core library
# libcablemgr (firmware/build.mk); these are its tests and those of the
# SocketCAN I/O of both ends of the loop (cablemgr_socketcan, the node's
# can_node_io.c in cablemgr_node, the simulator's cablesim_link_can).
$(call area_includes,tests/can,$(FW_INC) $(CMHOST_INC) $(SIM_INC) -Ifirmware/port/host)

$(call host_program,can_loop_peer,tests/can/can_loop_peer.c,cablesim_link_can cablemgr_node cablesim_link cablemgr_socketcan cablemgr_hostutil cablemgr)
CAN_SOCKET_DEPS := $(BIN)/can_loop_peer $(BIN)/cm_can_codec_cli

$(call cmocka_test,test_cm_can,tests/can/test_cm_can.c,cablemgr)
# The DBC's layout as a C table (generated, never committed): the codec and
# the signal table (cm_signals.h) are checked against it, so the DBC stays the
# single source of the layout and the table cannot drift from it.
CAN_DBC_H := $(BUILD)/gen/c/cm_can_dbc.h
$(CAN_DBC_H): firmware/can/cablemgr.dbc tools/gen/gen_can_layout.py tools/can/cmcan.py firmware/include/cablemgr/cm_signals.h | $(STAMP)
	@mkdir -p $(@D)
	$(PY) tools/gen/gen_can_layout.py $< $@
GEN_HEADERS += $(CAN_DBC_H)
$(call cmocka_test,test_cm_can_dbc,tests/can/test_cm_can_dbc.c,cablemgr)
$(call cmocka_test,test_can_socket,tests/can/test_can_socket.c,cablesim_link_can cablesim_link cablemgr_socketcan cablemgr_hostutil cablemgr)

# Packs/unpacks frames over stdin/stdout for the cantools conformance test.
$(call host_program,cm_can_codec_cli,tests/can/cm_can_codec_cli.c,cablemgr_host cablemgr,-linih)

# ---- pytest: conformance on the host, SocketCAN tests where vcan0 exists ----
CAN_PYTEST := $(PY) -m pytest -q -p no:cacheprovider
.PHONY: test-can test-can-conformance test-can-socket
test-can-conformance: $(BIN)/cm_can_codec_cli | $(STAMP)
	$(CAN_PYTEST) tests/can/test_conformance.py

# One guest boot for the whole SocketCAN suite (tools/can/vm_run.sh runs on the host
# kernel instead where it has vcan). The guest prints its kernel version and
# the pytest summary, so the log shows the tests ran on real SocketCAN.
test-can-socket: all | $(STAMP)
	tools/can/vm_run.sh bash tests/can/run_socket_suite.sh --ok-rc 42; rc=$$?; \
	if [ $$rc -ne 42 ]; then echo "test-can-socket: failed (exit code $$rc; 42 = suite passed and the exit code came back)" >&2; exit 1; fi

test-can: test-can-conformance test-can-socket
TEST_GOALS += test-can

# Benchmark: lockstep round trip over vcan0 (inside the emulated guest here).
.PHONY: bench-can
bench-can: all
	@tools/bench/bench_doc.sh 'make bench-can' can -- tools/bench/bench_can.sh
BENCH_GOALS += bench-can
