# The links' shared rules: the one safe command, the parameter digest and the
# controller identity of cablesim/link_ident.h.
$(call cmocka_test,test_link_ident,tests/links/test_link_ident.c,cablesim_link cablemgr)
