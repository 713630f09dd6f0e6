# Ship + winch + UUV + the tip constraint and the system integrator.
SIM_SYS_SRCS := $(addprefix sim/src/system/,vehicles.c lambda_solve.c steady_shape.c defaults.c system.c init.c)
$(call static_lib,cablesim_sys,$(SIM_SYS_SRCS))

# The system step's benchmark (needs the cable library).
ifneq ($(wildcard sim/src/cable/build.mk),)
$(call host_program,bench-system,sim/src/system/bench_system.c,cablesim_sys cablesim_cable)
BENCH_GOALS += bench-system
.PHONY: bench-system
bench-system: $(BIN)/bench-system
	$(BIN)/bench-system
endif

# The steady start's benchmark.
ifneq ($(wildcard sim/src/cable/build.mk),)
$(call host_program,bench-steady,sim/src/system/bench_steady.c,cablesim_sys cablesim_cable)
BENCH_GOALS += bench-steady
.PHONY: bench-steady
bench-steady: $(BIN)/bench-steady
	$(BIN)/bench-steady
endif
