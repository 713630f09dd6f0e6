# The links: how the simulator reaches a controller (cablesim/link.h). They
# speak the firmware's I/O contract (firmware/include), the in-process link
# links the core itself, and the transports use the shared host code
# (firmware/port/hostlib) and the PIL wire codec (firmware/port/cortex-m/include).
$(call area_includes,sim/src/link,$(SIM_INC) $(FW_INC) $(CMHOST_INC) $(CMPIL_INC))

# cablesim_link: quantization shared by every transport, and the in-process
# link (the firmware core linked in) once the core is in the tree.
CS_LINK_SRCS := sim/src/link/quantize.c
ifneq ($(wildcard firmware/include/cablemgr/cablemgr.h),)
CS_LINK_SRCS += sim/src/link/link_inproc.c sim/src/link/link_ident.c sim/src/link/link_realtime.c
endif
$(call static_lib,cablesim_link,$(CS_LINK_SRCS))

# The LCM link (--transport lcm): a library of its own so that the other
# links' users need no liblcm. The wire mapping is cablemgr_lcmwire.
$(call static_lib,cablesim_link_lcm,sim/src/link/link_lcm.c)

# The CAN link (--transport can): SocketCAN through cablemgr_socketcan.
$(call static_lib,cablesim_link_can,sim/src/link/link_can.c)

# The PIL link (--transport pil): QEMU running the PIL image, with the SLCAN
# line codec the image itself uses (cablemgr_pilproto).
$(call static_lib,cablesim_link_pil,sim/src/link/link_pil.c)
