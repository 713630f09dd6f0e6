# The cable dynamics: order-n recursion, dense oracle (its benchmark: sim/bench/).
CABLE_SRCS := sim/src/cable/cable_model.c sim/src/cable/cable_aba.c sim/src/cable/cable_dense.c \
  sim/src/cable/cable_energy.c
$(call static_lib,cablesim_cable,$(CABLE_SRCS))
# The recursion's inner loops run over 2-, 3- and 6-vectors of fixed length;
# -O2 keeps them as loops (it peels only where the code does not grow), and
# their counters and branches were about a third of the instructions of a
# cable evaluation. Unrolled, the arithmetic is the same operations in the same
# order (ISO C mode: no contraction), so every result is bit for bit that of
# -O2 (the paper cases' pins); 30 % fewer instructions per step.
$(call objs,rel,$(CABLE_SRCS)): CFLAGS_rel := -O2 -funroll-loops
