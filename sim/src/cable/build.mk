# The cable dynamics: order-n recursion, dense oracle, benchmark.
CABLE_SRCS := sim/src/cable/cable_model.c sim/src/cable/cable_aba.c sim/src/cable/cable_dense.c \
  sim/src/cable/cable_energy.c
$(call static_lib,cablesim_cable,$(CABLE_SRCS))

$(call host_program,bench-cable,sim/src/cable/bench_cable.c,cablesim_cable)
BENCH_GOALS += bench-cable
.PHONY: bench-cable
bench-cable: $(BIN)/bench-cable | $(STAMP)
	@tools/bench_doc.sh 'make bench-cable' cable:1+ -- $(BIN)/bench-cable
