# Cable dynamics against physics and against the dense oracle.
$(call area_includes,tests/sim_cable,$(SIM_INC))
$(call cmocka_test,test_sim_cable,tests/sim_cable/test_cable.c tests/sim_cable/cable_fixture.c,cablesim_cable)
# The energy balance: powers against dE/dt, and along RK4 runs to the integrator's order.
$(call cmocka_test,test_sim_cable_energy,tests/sim_cable/test_cable_energy.c tests/sim_cable/cable_fixture.c,cablesim_cable)
# The elastic cable: the prismatic joints against the dense oracle and against physics.
$(call cmocka_test,test_sim_cable_elastic,tests/sim_cable/test_cable_elastic.c tests/sim_cable/cable_fixture.c,cablesim_cable)
