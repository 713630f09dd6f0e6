# The product's areas, declared once. An area is a folder with one job: the
# top Makefile compiles the sources under AREA.FOLDER (and its subfolders, the
# deepest area winning) with exactly the public include folders its row names,
# and tools/check/check_includes.py (make test) fails on an include that reaches any
# other folder. Tests are not areas: their fragments name their own folders.
#
# Both read this file: make as make, the checker line by line, so keep to the
# two forms below (NAME := WORDS, an optional # comment after them).

# The public include folders (an area's API), by name. The two under
# $(BUILD) are generated at build time and never committed.
PUBLIC.fw     := firmware/include                 # the firmware's API (cablemgr/)
PUBLIC.cmhost := firmware/hostio/include    # the shared host code (cmhost/)
PUBLIC.cmpil  := firmware/port/cortex-m/include   # the PIL wire codec (cmpil/)
PUBLIC.sim    := sim/include                      # the simulator's libraries (cablesim/)
PUBLIC.lcmgen := $(BUILD)/gen/c                   # the LCM types (lcm-gen)
PUBLIC.cangen := $(BUILD)/gen/can                 # the CAN codec's header cm_dbc.h (cantools)

# area folder                   the public include folders its objects see
AREA.firmware/include         := fw               # headers only; C99 freestanding
AREA.firmware/src             := fw cangen        # the core: C99 freestanding, integer only
AREA.firmware/hostio    := fw cmhost lcmgen
AREA.firmware/port/host       := fw cmhost lcmgen
AREA.firmware/port/cortex-m   := fw cmpil
AREA.sim/include              := sim fw           # headers only (the links' include the firmware's API)
AREA.sim/src/cable            := sim
AREA.sim/src/system           := sim
AREA.sim/src/link             := sim fw cmhost lcmgen cmpil
AREA.sim/app                  := sim fw cmhost lcmgen
AREA.sim/bench                := sim              # the benchmark programs: the libraries' API only
