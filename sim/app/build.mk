# cablesim: the simulator program. Its parts (scenario parser, run log,
# summary, loop) are a library so the tests link the same code. The app links
# the firmware (in process, and its configuration): it sees its public headers
# (tools/areas.mk). Every file named here is required: a missing one fails the build.
$(call static_lib,cablesim_app,$(addprefix sim/app/,scenario.c scenario_ctrl.c runlog.c outdir.c summary.c outcome.c summary_text.c summary_json.c loop.c goal_check.c feasible.c step_rule.c envelope.c template.c cli.c))

# The program: the app on the links, the host code, the firmware core, the system and the cable.
CS_APP_LIBS := cablesim_app $(CS_TRANSPORT_LIBS) cablesim_link cablemgr_pilproto \
  cablemgr_lcmwire cablemgr_lcm cablemgr_socketcan cablemgr_hostutil cablemgr_host cablemgr cablesim_sys cablesim_cable
$(call host_program,cablesim,sim/app/main.c sim/app/transport.c,$(CS_APP_LIBS),-linih $(LCM_LDLIBS))
$(call objs,rel,sim/app/main.c) $(call objs,san,sim/app/main.c): $(BUILD)/commit.stamp
$(call objs,rel,sim/app/main.c) $(call objs,san,sim/app/main.c): CSTD = $(HOST_STD) -DCS_COMMIT='"$(CS_COMMIT)"'

# The commit the programs are built from, for their --version (cablesim, and
# cablemgr-node: firmware/port/host/build.mk): "-dirty" with uncommitted
# changes, "unknown" outside a git tree. The stamp changes only with it, so
# only the two mains are rebuilt when it does.
CS_COMMIT := $(shell git rev-parse --short=12 HEAD 2>/dev/null || echo unknown)$(shell git diff --quiet HEAD -- 2>/dev/null || echo -dirty)
.PHONY: cs-commit-force
$(BUILD)/commit.stamp: cs-commit-force
	@mkdir -p $(@D); echo '$(CS_COMMIT)' | cmp -s - $@ || echo '$(CS_COMMIT)' > $@

# Real-time factor of the deployment case at n = 50, in process.
.PHONY: bench-app
bench-app: $(BIN)/cablesim
	@$(BIN)/cablesim run sim/scenarios/deploy.ini --out $(BUILD)/bench/deploy --force --n 50 --quiet
	@printf 'bench-app: deploy, n = 50, in process: '; \
	  grep -o 'Wall time .*CPU time)' $(BUILD)/bench/deploy/summary.txt; \
	  rtf=$$(grep -o 'real-time factor [0-9.]*' $(BUILD)/bench/deploy/summary.txt | grep -o '[0-9.]*$$'); \
	  awk -v r="$$rtf" 'BEGIN { printf "bench-app: goal >= 100x (wall clock): %s\n", (r >= 100 ? "met" : "NOT met (a loaded machine inflates wall time: see the CPU-time factor)") }'
BENCH_GOALS += bench-app

# The envelope command on its default grid (7 speeds x 5 depths, the built-in table's), goal < 10 s.
.PHONY: bench-envelope
bench-envelope: $(BIN)/cablesim
	@/usr/bin/env time -f 'bench-envelope: cablesim envelope deploy.ini, default grid: %e s wall, %U s CPU (goal < 10 s)' \
	  $(BIN)/cablesim envelope sim/scenarios/deploy.ini --out $(BUILD)/bench/envelope
BENCH_GOALS += bench-envelope
