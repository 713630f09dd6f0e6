# Ship + winch + UUV + the tip constraint and the system integrator.
SIM_SYS_SRCS := $(addprefix sim/src/system/,vehicles.c lambda_solve.c steady_shape.c defaults.c system.c init.c)
$(call static_lib,cablesim_sys,$(SIM_SYS_SRCS))
