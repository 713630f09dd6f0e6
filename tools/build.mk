# Design studies (tools/sweep): parallel efficiency and per-point overhead.
.PHONY: bench-sweep
bench-sweep: all
	@$(PY) tools/bench_sweep.py
BENCH_GOALS += bench-sweep

# The docs' measured tables: every block stamped (command, date), blocks of one
# name identical, derived tables equal to their committed artefacts. No runs.
.PHONY: test-docs
test-docs: | $(STAMP)
	@$(PY) tools/doc_tables.py check
TEST_GOALS += test-docs
