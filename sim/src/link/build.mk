# The links: how the simulator reaches a controller (cablesim/link.h). They
# speak the firmware's I/O contract (firmware/include), the in-process link
# links the core itself, and the transports use the shared host code
# (firmware/hostio) and the PIL wire codec (firmware/port/cortex-m/include).

# cablesim_link: quantization shared by every transport, the in-process link
# (the firmware core linked in), the links' identity and real-time rules.
CS_LINK_SRCS := $(addprefix sim/src/link/,quantize.c link_inproc.c link_ident.c link_realtime.c)
$(call static_lib,cablesim_link,$(CS_LINK_SRCS))

# $(call transport_lib,NAME,SRCS): a transport's link, a library of its own
# (so that a user of the other links needs none of its dependencies); cablesim
# links every one (CS_TRANSPORT_LIBS, sim/app/build.mk). Its dependencies
# (the host I/O libraries) are in the app's list.
CS_TRANSPORT_LIBS :=
transport_lib = $(call static_lib,$(1),$(2))$(eval CS_TRANSPORT_LIBS += $(1))

# The LCM link (--transport lcm); the wire mapping is cablemgr_lcmwire.
$(call transport_lib,cablesim_link_lcm,sim/src/link/link_lcm.c)

# The CAN link (--transport can): SocketCAN through cablemgr_socketcan.
$(call transport_lib,cablesim_link_can,sim/src/link/link_can.c)

# The PIL link (--transport pil): QEMU running the PIL image, with the SLCAN
# line codec the image itself uses (cablemgr_pilproto).
$(call transport_lib,cablesim_link_pil,sim/src/link/link_pil.c)
