# 3-D physics of the whole system: the steady tow in a cross current against the
# steady solver, the energy balance through the product's integrators.
$(call area_includes,tests/sim_3d,$(SIM_INC))
$(call cmocka_test,test_sim_3d,tests/sim_3d/test_steady_3d.c,cablesim_sys cablesim_cable)
$(call cmocka_test,test_sim_3d_energy,tests/sim_3d/test_energy_3d.c,cablesim_sys cablesim_cable)

# The 3-D acceptance numbers from full runs of the scenarios (tools/bench/bench_3d.sh).
.PHONY: bench-3d
bench-3d: all | $(STAMP)
	@PY=$(PY) tools/bench/bench_doc.sh 'make bench-3d' accept-3d^ -- bash tools/bench/bench_3d.sh
BENCH_GOALS += bench-3d

# The goal check at load on the 3-D scenarios (the vehicle on its track).
$(call area_includes,tests/sim_3d,$(SIM_INC) $(CSAPP_INC) $(FW_INC) $(CMHOST_INC))
$(call cmocka_test,test_sim_3d_goal,tests/sim_3d/test_goal_3d.c,$(CS_APP_LIBS),-linih $(LCM_LDLIBS))
