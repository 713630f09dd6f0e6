# Ship + winch + UUV + the tip constraint and the system integrator.
# The parts (sys_part.h) are every part_*.c: adding one is its source, its
# header and its line in sim/include/cablesim/sys_part_list.h, which fails
# to link without the source.
SIM_SYS_SRCS := $(addprefix sim/src/system/,ship.c vehicles.c guidance.c parts.c lambda_solve.c steady_shape.c \
                  defaults.c system_model.c system.c system_step.c init.c waves.c) \
                $(sort $(wildcard sim/src/system/part_*.c))
$(call static_lib,cablesim_sys,$(SIM_SYS_SRCS))

# The benchmark programs of the cable, the system step and the steady start are
# in sim/bench/; the goals below time cablesim itself.
# The integrators on the in-process deployment (side by side in one run), and
# the accuracy of the paper cases against RK4 at 1 ms (slow: not in `bench`).
BENCH_GOALS += bench-integrators
.PHONY: bench-integrators bench-accuracy
bench-integrators: $(BIN)/cablesim | $(STAMP)
	@BIN=$(BIN) tools/bench/bench_doc.sh 'make bench-integrators' integrators -- bash tools/bench/bench_integrators.sh
# The elastic cable beside the inextensible one (issue 20's goals), in `bench`.
BENCH_GOALS += bench-elastic
.PHONY: bench-elastic
bench-elastic: $(BIN)/cablesim | $(STAMP)
	@BIN=$(BIN) tools/bench/bench_doc.sh 'make bench-elastic' elastic:1+ -- bash tools/bench/bench_elastic.sh
bench-accuracy: $(BIN)/cablesim | $(STAMP)
	@BIN=$(BIN) tools/bench/bench_doc.sh 'make bench-accuracy' accuracy accuracy-stationkeep:2^ -- bash tools/bench/bench_accuracy.sh
