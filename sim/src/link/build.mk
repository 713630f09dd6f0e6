# cablesim_link: quantization shared by every transport, and the in-process
# link (the firmware core linked in) once the core is in the tree.
CS_LINK_SRCS := sim/src/link/quantize.c
ifneq ($(wildcard firmware/include/cablemgr/cablemgr.h),)
CS_LINK_SRCS += sim/src/link/link_inproc.c sim/src/link/link_ident.c
endif
$(call static_lib,cablesim_link,$(CS_LINK_SRCS))

# The LCM link (--transport lcm): a library of its own so that the other
# links' users need no liblcm. The wire mapping is the node's (cm_lcm.c).
$(call static_lib,cablesim_link_lcm,sim/src/link/link_lcm.c)

# The PIL link (--transport pil): QEMU running the PIL image, with the SLCAN
# line codec the image itself uses (firmware/port/cortex-m/cm_pil_proto.c).
CS_LINK_PIL_SRCS := sim/src/link/link_pil.c firmware/port/cortex-m/cm_pil_proto.c
$(call static_lib,cablesim_link_pil,$(CS_LINK_PIL_SRCS))
$(call objs,rel,$(CS_LINK_PIL_SRCS)) $(call objs,san,$(CS_LINK_PIL_SRCS)): CSTD := $(HOST_STD) -Ifirmware/port/cortex-m
