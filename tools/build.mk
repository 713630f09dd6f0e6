# Design studies (tools/studies/sweep): parallel efficiency and per-point overhead.
.PHONY: bench-sweep
bench-sweep: all
	@$(PY) tools/bench/bench_sweep.py
BENCH_GOALS += bench-sweep

# A 3-D case over LCM with its figures (default the 90-degree turn;
# make run-3d RUN3D_SCENARIO=sim/scenarios/seastate4.ini for another).
RUN3D_SCENARIO ?= sim/scenarios/turn90.ini
.PHONY: run-3d
run-3d: all | $(STAMP)
	@bash tools/run/run_3d.sh $(RUN3D_SCENARIO)

# The docs' measured tables: every block stamped (command, date), blocks of one
# name identical, derived tables equal to their committed artefacts; then the
# cheap numbers derived again from what measures them (tools/docs/doc_rederive.py:
# the paper cases in process, the envelope, the ARM images, the robustness
# study, the paper pin), failing on any the docs state otherwise.
.PHONY: test-docs
test-docs: $(BIN)/cablesim $(ARM_IMAGES) | $(STAMP)
	@$(PY) tools/docs/doc_tables.py check
	@$(PY) tools/docs/doc_tables.py rederive
TEST_GOALS += test-docs

# Every external command the scripts, recipes and tools run is installed by
# tools/bootstrap.sh (its packages and their dependencies) or is part of every
# Debian system: what a fresh machine lacks fails here, not on its first run.
.PHONY: test-packages
test-packages:
	@python3 tools/check/check_packages.py
TEST_GOALS += test-packages

# make chaos [CHAOS_SEED=N] [CHAOS_SIM_S=S]: the seeded fault campaign
# (tools/run/chaos.py, README "Reliability"): one run of S simulated seconds
# (default 3700: the second controller, which stops the run, comes in its
# last 90 s, so every seed runs more than an hour before it) over LCM with netem loss, delay and reordering
# on the loopback, controller restarts, SIGSTOP pauses and a second
# controller, in the guest kernel (this host has no netem); report and run in
# build/chaos/. Not part of make test (its short variant is, in the CAN suite).
CHAOS_SEED ?= 1
CHAOS_SIM_S ?= 3700
.PHONY: chaos
chaos: all | $(STAMP)
	CM_VM_TIMEOUT_S=$${CM_VM_TIMEOUT_S:-3600} tools/can/vm_run.sh --vm $(PY) tools/run/chaos.py --seed $(CHAOS_SEED) \
	  --sim-s $(CHAOS_SIM_S) --out $(CURDIR)/$(BUILD)/chaos --deadline-s 3300

# The tension mode at sea (README "At sea"): sea state 4 four ways (the paper's
# law on the paper's and on the fast winch, the tension mode on the fast winch,
# the floor), one table and one figure in build/sea.
.PHONY: run-sea
run-sea: $(BIN)/cablesim | $(STAMP)
	@$(PY) tools/run/run_sea.py --out build/sea

# tools/ keeps its files in sub-folders by job (tools/README.md); a file
# directly in tools/ that is not one of the few allowed there fails
# (tools/check/check_tools_layout.py).
.PHONY: test-tools-layout
test-tools-layout:
	@python3 tools/check/check_tools_layout.py
TEST_GOALS += test-tools-layout
