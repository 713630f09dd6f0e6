# The links' shared rules: the one safe command, the parameter digest and the
# controller identity of cablesim/link_ident.h.
$(call area_includes,tests/links,$(SIM_INC) $(FW_INC))
$(call cmocka_test,test_link_ident,tests/links/test_link_ident.c,cablesim_link cablemgr)
