# cablemgr_hostutil: the host ends' monotonic clock and round-trip log
# (cm_clock.h, cm_rtt.h), linked by the node, the links and their tests.
$(call static_lib,cablemgr_hostutil,firmware/port/host/cm_clock.c firmware/port/host/cm_rtt.c)

# cablemgr-node: the firmware core as a host process, reached over LCM (and
# more transports beside node_lcm.c). Needs the core and its host config.
CM_NODE_HAVE_FW := $(and $(wildcard firmware/include/cablemgr/cablemgr.h),$(wildcard firmware/port/host/cm_config.h))
ifneq ($(CM_NODE_HAVE_FW),)
# Debian's liblcm-dev 1.3.1 (pkg-config needs glib for its cflags). Defined
# wherever first needed: fragments are read in path order.
ifndef LCM_LDLIBS
LCM_LDLIBS := $(or $(shell pkg-config --libs lcm 2>/dev/null),-llcm)
endif
# The LCM wire mapping, shared with cablesim's LCM link.
$(call static_lib,cablemgr_lcmwire,firmware/port/host/cm_lcm.c)
CM_NODE_SRCS := firmware/port/host/node_main.c firmware/port/host/node_core.c firmware/port/host/node_lcm.c \
  firmware/port/host/node_can.c
# cmcanhost: the SocketCAN I/O (tests/can/build.mk)
$(call host_program,cablemgr-node,$(CM_NODE_SRCS),cablemgr_lcmwire cablemgr_lcm cmcanhost cablemgr_hostutil cablemgr_host cablemgr,-linih $(LCM_LDLIBS))
endif
