# The host code both ends of the loop share (README.md): public headers in
# include/cmhost/ ($(CMHOST_INC)), one library per dependency so a user links
# only what it needs. All of them sit on the firmware's public headers
# (what the objects see: tools/areas.mk).

# cablemgr_hostutil: the monotonic clock and the round-trip log (cm_clock.h, cm_rtt.h).
$(call static_lib,cablemgr_hostutil,firmware/hostio/cm_clock.c firmware/hostio/cm_rtt.c)

# cablemgr_host: the controller's INI configuration (cm_config.h) and the INI
# line reader it shares with cablesim's scenario parser (cm_ini.h), on
# libinih: users link `cablemgr_host cablemgr` and -linih.
CMHOST_CONFIG_SRCS := firmware/hostio/cm_config.c firmware/hostio/cm_ini.c
$(call static_lib,cablemgr_host,$(CMHOST_CONFIG_SRCS))

# cablemgr_lcmwire: the LCM wire mapping (cm_lcm.h) on the generated types
# (link cablemgr_lcm and liblcm after it).
$(call static_lib,cablemgr_lcmwire,firmware/hostio/cm_lcm.c)

# cablemgr_socketcan: a raw SocketCAN socket with timeouts (can_socket.h; links cablemgr_hostutil).
$(call static_lib,cablemgr_socketcan,firmware/hostio/can_socket.c)
