# Tests of the cablesim program's parts.
$(call area_includes,tests/sim_app,$(SIM_INC) $(CSAPP_INC) $(FW_INC) $(CMHOST_INC))
$(call cmocka_test,test_sim_scenario,tests/sim_app/test_scenario.c,cablesim_app cablemgr_host cablesim_sys cablesim_cable,-linih)
$(call cmocka_test,test_sim_part_keys,tests/sim_app/test_part_keys.c,cablesim_app cablemgr_host cablesim_sys cablesim_cable,-linih)
$(call cmocka_test,test_sim_quantize,tests/sim_app/test_quantize.c,cablesim_link,)
$(call cmocka_test,test_sim_runlog,tests/sim_app/test_runlog.c,cablesim_app,)

$(call cmocka_test,test_sim_link_inproc,tests/sim_app/test_link_inproc.c,cablesim_link cablemgr,)

# The controller's sections go through the firmware's own config code.
$(call cmocka_test,test_sim_scenario_ctrl,tests/sim_app/test_scenario_ctrl.c,cablesim_app cablesim_sys cablesim_cable cablemgr_host cablemgr,-linih)
# The loop with the real system and firmware core, in process.
$(call cmocka_test,test_sim_loop,tests/sim_app/test_loop.c,$(CS_APP_LIBS),-linih $(LCM_LDLIBS))
# The semi-implicit integrator against RK4 with the firmware core in the loop.
$(call cmocka_test,test_sim_integrators,tests/sim_app/test_integrators.c,$(CS_APP_LIBS),-linih $(LCM_LDLIBS))
# Runs the real program and signals it.
$(call cmocka_test,test_sim_signal,tests/sim_app/test_signal.c,,)
$(BUILD)/rel/tests/test_sim_signal $(BUILD)/san/tests/test_sim_signal: $(BIN)/cablesim
$(call objs,rel,tests/sim_app/test_signal.c) $(call objs,san,tests/sim_app/test_signal.c): \
  CSTD := $(HOST_STD) -DCABLESIM='"$(BIN)/cablesim"'

# The built-in goal table and the goals of a scenario against the steady-tow solver.
$(call cmocka_test,test_sim_goal_table,tests/sim_app/test_goal_table.c,$(CS_APP_LIBS),-linih $(LCM_LDLIBS))
