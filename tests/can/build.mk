# The CAN codec (firmware core sources, C99 freestanding) as its own library
# for the codec's tests, the conformance helper and the SocketCAN links.
CM_CAN_SRCS := $(sort $(wildcard firmware/src/can/*.c))
$(call static_lib,cmcan,$(CM_CAN_SRCS))
$(call objs,rel,$(CM_CAN_SRCS)) $(call objs,san,$(CM_CAN_SRCS)): CSTD := -std=c99 -ffreestanding

$(call cmocka_test,test_cm_can,tests/can/test_cm_can.c,cmcan)

# Packs/unpacks frames over stdin/stdout for the cantools conformance test.
$(call host_program,cm_can_codec_cli,tests/can/cm_can_codec_cli.c,cmcan)
