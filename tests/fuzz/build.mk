# Fuzzing (tests/fuzz/README.md): the core-overflow regressions (CMocka), the
# libFuzzer harnesses (make fuzz), and their replay in make test.
$(call cmocka_test,test_core_overflow,tests/fuzz/test_core_overflow.c,cablemgr_host cablemgr,-linih)
