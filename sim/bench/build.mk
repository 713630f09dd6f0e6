# The benchmark programs: each times one library of sim/src from outside it,
# through its public API (cablesim/), and prints the table tools/bench/bench_doc.sh
# stamps into the docs. Not part of any library; make bench runs them.

# The cable's order-n recursion against the dense oracle.
$(call host_program,bench-cable,sim/bench/bench_cable.c,cablesim_cable)
BENCH_GOALS += bench-cable
.PHONY: bench-cable
bench-cable: $(BIN)/bench-cable | $(STAMP)
	@tools/bench/bench_doc.sh 'make bench-cable' cable:1+ -- $(BIN)/bench-cable

# The system step (needs the cable library).
$(call host_program,bench-system,sim/bench/bench_system.c,cablesim_sys cablesim_cable)
BENCH_GOALS += bench-system
.PHONY: bench-system
bench-system: $(BIN)/bench-system | $(STAMP)
	@tools/bench/bench_doc.sh 'make bench-system' system-stiff:1+ system-payout:2^ system-rk4:3+ -- $(BIN)/bench-system

# The steady start.
$(call host_program,bench-steady,sim/bench/bench_steady.c,cablesim_sys cablesim_cable)
BENCH_GOALS += bench-steady
.PHONY: bench-steady
bench-steady: $(BIN)/bench-steady | $(STAMP)
	@tools/bench/bench_doc.sh 'make bench-steady' steady^ -- $(BIN)/bench-steady
