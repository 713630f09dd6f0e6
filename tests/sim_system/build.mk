# Ship/winch/UUV models and the lambda solve: no cable needed.
$(call cmocka_test,test_sys_parts,tests/sim_system/test_sys_parts.c,cablesim_sys)
