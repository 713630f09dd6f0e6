# Ship/winch/UUV models and the lambda solve: no cable needed.
$(call area_includes,tests/sim_system,$(SIM_INC))
$(call cmocka_test,test_sys_parts,tests/sim_system/test_sys_parts.c,cablesim_sys cablesim_cable)

# The whole system against physics; needs the cable library.
$(call cmocka_test,test_system,tests/sim_system/test_system.c,cablesim_sys cablesim_cable)

# The operating envelope as a matrix of short runs (covering design).
$(call cmocka_test,test_envelope_matrix,tests/sim_system/test_envelope_matrix.c,cablesim_sys cablesim_cable)

# The 3-D operations (ship yaw, tow point, sway channel, mirror, Galilean
# invariance, turn sequencing); needs the cable library.
$(call cmocka_test,test_3d_ops,tests/sim_system/test_3d_ops.c,cablesim_sys cablesim_cable)

# The fast electric winch against the analytic first-order response, and as
# a part of the system.
$(call cmocka_test,test_winch_fast,tests/sim_system/test_winch_fast.c,cablesim_sys cablesim_cable)

# The part registry: hooks, key rows, defaults.
$(call cmocka_test,test_parts,tests/sim_system/test_parts.c,cablesim_sys cablesim_cable)

# The ideal tension-regulating winch (the floor at sea): rate mode, its drum
# law, and the sheave's tension held at the set-point on a tow.
$(call cmocka_test,test_winch_ideal,tests/sim_system/test_winch_ideal.c,cablesim_sys cablesim_cable)
