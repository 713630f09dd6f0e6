# The links' shared rules: the one safe command, the parameter digest and the
# controller identity of cablesim/link_ident.h.
$(call area_includes,tests/links,$(SIM_INC) $(FW_INC))
$(call cmocka_test,test_link_ident,tests/links/test_link_ident.c,cablesim_link cablemgr)
# The real-time schedule and command hold of the CAN and PIL links.
$(call cmocka_test,test_link_realtime,tests/links/test_link_realtime.c,cablesim_link cablemgr)
