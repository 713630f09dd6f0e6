# The links: how the simulator reaches a controller (cablesim/link.h). They
# speak the firmware's I/O contract (firmware/include), the in-process link
# links the core itself, and the transports use the shared host code
# (firmware/hostio) and the PIL wire codec (firmware/port/cortex-m/include).

# cablesim_link: quantization shared by every transport, the in-process link
# (the firmware core linked in), the links' identity and real-time rules.
CS_LINK_SRCS := $(addprefix sim/src/link/,quantize.c link_inproc.c link_ident.c link_realtime.c)
$(call static_lib,cablesim_link,$(CS_LINK_SRCS))

# The LCM link (--transport lcm): a library of its own so that the other
# links' users need no liblcm. The wire mapping is cablemgr_lcmwire.
$(call static_lib,cablesim_link_lcm,sim/src/link/link_lcm.c)

# The CAN link (--transport can): SocketCAN through cablemgr_socketcan.
$(call static_lib,cablesim_link_can,sim/src/link/link_can.c)

# The PIL link (--transport pil): QEMU running the PIL image, with the SLCAN
# line codec the image itself uses (cablemgr_pilproto).
$(call static_lib,cablesim_link_pil,sim/src/link/link_pil.c)
