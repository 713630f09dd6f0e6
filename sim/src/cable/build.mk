# The cable dynamics: order-n recursion, dense oracle (its benchmark: sim/bench/).
CABLE_SRCS := sim/src/cable/cable_model.c sim/src/cable/cable_aba.c sim/src/cable/cable_dense.c \
  sim/src/cable/cable_energy.c
$(call static_lib,cablesim_cable,$(CABLE_SRCS))
