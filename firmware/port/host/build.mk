# cablemgr-node: the firmware core as a host process, reached over LCM or
# SocketCAN. Its parts are a library (cablemgr_node) so the tests link the
# same code; the shared host code is firmware/hostio's.

# Debian's liblcm-dev 1.3.1 (pkg-config needs glib for its cflags). Defined
# wherever first needed: fragments are read in path order.
ifndef LCM_LDLIBS
LCM_LDLIBS := $(or $(shell pkg-config --libs lcm 2>/dev/null),-llcm)
endif
CM_NODE_LIB_SRCS := $(addprefix firmware/port/host/,node_core.c node_lcm.c node_can.c can_node_io.c)
$(call static_lib,cablemgr_node,$(CM_NODE_LIB_SRCS))
CM_NODE_LIBS := cablemgr_node cablemgr_lcmwire cablemgr_lcm cablemgr_socketcan cablemgr_hostutil cablemgr_host cablemgr
$(call host_program,cablemgr-node,firmware/port/host/node_main.c,$(CM_NODE_LIBS),-linih $(LCM_LDLIBS))

# --version: the commit it was built from (sim/app/build.mk defines CS_COMMIT and its stamp)
$(call objs,rel,firmware/port/host/node_main.c) $(call objs,san,firmware/port/host/node_main.c): \
  $(BUILD)/commit.stamp
$(call objs,rel,firmware/port/host/node_main.c) $(call objs,san,firmware/port/host/node_main.c): \
  CSTD = $(HOST_STD) -DCS_COMMIT='"$(CS_COMMIT)"'
