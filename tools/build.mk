# Design studies (tools/sweep): parallel efficiency and per-point overhead.
.PHONY: bench-sweep
bench-sweep: all
	@$(PY) tools/bench_sweep.py
BENCH_GOALS += bench-sweep

# A 3-D case over LCM with its figures (default the 90-degree turn;
# make run-3d RUN3D_SCENARIO=sim/scenarios/seastate4.ini for another).
RUN3D_SCENARIO ?= sim/scenarios/turn90.ini
.PHONY: run-3d
run-3d: all | $(STAMP)
	@bash tools/run_3d.sh $(RUN3D_SCENARIO)

# The docs' measured tables: every block stamped (command, date), blocks of one
# name identical, derived tables equal to their committed artefacts. No runs.
.PHONY: test-docs
test-docs: | $(STAMP)
	@$(PY) tools/doc_tables.py check
TEST_GOALS += test-docs

# Every external command the scripts, recipes and tools run is installed by
# tools/bootstrap.sh (its packages and their dependencies) or is part of every
# Debian system: what a fresh machine lacks fails here, not on its first run.
.PHONY: test-packages
test-packages:
	@python3 tools/check_packages.py
TEST_GOALS += test-packages
