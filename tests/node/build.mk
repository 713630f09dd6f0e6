# cablemgr-node's core (seq cache, runs, stale-sensor watchdog) and its LCM
# wire mapping, around the real firmware core.
$(call area_includes,tests/node,$(FW_INC) $(CMHOST_INC) -Ifirmware/port/host)
$(call cmocka_test,test_node_core,tests/node/test_node_core.c,cablemgr_node cablemgr,)
$(call cmocka_test,test_node_lcm_wire,tests/node/test_lcm_wire.c,cablemgr_lcmwire cablemgr_lcm cablemgr,$(LCM_LDLIBS))

# The host ends' clock and round-trip log (libcablemgr_hostutil).
$(call cmocka_test,test_host_util,tests/node/test_host_util.c,cablemgr_hostutil,)
