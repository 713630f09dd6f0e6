# Ship/winch/UUV models and the lambda solve: no cable needed.
$(call area_includes,tests/sim_system,$(SIM_INC))
$(call cmocka_test,test_sys_parts,tests/sim_system/test_sys_parts.c,cablesim_sys cablesim_cable)

# The whole system against physics; needs the cable library.
ifneq ($(wildcard sim/src/cable/build.mk),)
$(call cmocka_test,test_system,tests/sim_system/test_system.c,cablesim_sys cablesim_cable)
endif

# The operating envelope as a matrix of short runs (covering design).
ifneq ($(wildcard sim/src/cable/build.mk),)
$(call cmocka_test,test_envelope_matrix,tests/sim_system/test_envelope_matrix.c,cablesim_sys cablesim_cable)
endif
