# The sea state (JONSWAP realisation, the ship's response at the tow point).
$(call area_includes,tests/sim_waves,$(SIM_INC))
$(call cmocka_test,test_waves,tests/sim_waves/test_waves.c,cablesim_sys)

# The sea in the system (needs the cable library).
$(call cmocka_test,test_waves_system,tests/sim_waves/test_waves_system.c,cablesim_sys cablesim_cable)
