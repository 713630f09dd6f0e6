# Design studies (tools/sweep): parallel efficiency and per-point overhead.
.PHONY: bench-sweep
bench-sweep: all
	@$(PY) tools/bench_sweep.py
BENCH_GOALS += bench-sweep
