#!/usr/bin/env bash
# make test: runs every suite (a make goal each) even when one fails, then
# lists each with its result, time and the load average around it, so one
# failure never hides another.
#   tools/run/run_suites.sh GOAL...   (MAKE: the make to call, as make passes it)
#   CM_TEST_LANES  suites run side by side (default 2; 1: one after the other)
#
# First the build, as a step of its own (so that a broken build is named as
# such), on every core: the host programs and unit tests and every file a
# suite needs (its make prerequisites, read from make's database), so that
# suites running side by side never build one file at the same time.
#
# Then the suites, in lanes: each lane takes the next suite from one queue
# until none is left. The guest-kernel suite (test-can: one QEMU thread, much
# of it waiting) goes first, beside the host suites, the longest of them next.
# The suites are isolated from each other and from a second make test beside
# this one: LCM runs inside a private network namespace per suite
# (tools/run/netns_run.sh) or in the guest's own kernel, the PIL link on a unix
# socket in a fresh folder, every output in a fresh temporary folder or in
# this tree's build/ under the suite's own name. Each suite's output goes to
# build/test-logs/GOAL.log and is printed whole when the suite ends, never
# interleaved with another's. A build that failed leaves the suites to build
# what they need themselves: then they run in one lane.
set -uo pipefail
make=${MAKE:-make}
jobs=-j$(nproc 2>/dev/null || echo 2)
lanes=${CM_TEST_LANES:-2}
[[ $lanes =~ ^[1-9][0-9]*$ ]] || { echo "run_suites: CM_TEST_LANES must be a positive count, not '$lanes'" >&2; exit 2; }
logs=build/test-logs
rm -rf "$logs" && mkdir -p "$logs" || exit 2
load() { cut -d' ' -f1 /proc/loadavg 2>/dev/null || echo '?'; }

# The files the goals need: their prerequisites, through the phony ones
# (test-can -> test-can-socket -> all), from make's database (-p, nothing run).
prereqs() {
    $make -pq --no-print-directory "$@" 2>/dev/null | awk -v goals="$*" '
        /^# Not a target/ { skip = 1; next }
        /^$/ { skip = 0 }
        /^\.PHONY: / { for (i = 2; i <= NF; i++) phony[$i] = 1; next }
        !skip && /^[^#\t%][^:=]*: / && !($1 in deps) {
            t = substr($1, 1, length($1) - 1); line = $0; sub(/^[^:]*: */, "", line); sub(/\|.*/, "", line)
            deps[t] = line
        }
        function walk(t, n, i, d) {
            if (t in seen) return
            seen[t] = 1
            if (!(t in phony) || t == "all") { if (!(t in goal)) print t; return }
            n = split(deps[t], d, " ")
            for (i = 1; i <= n; i++) walk(d[i])
        }
        END { n = split(goals, g, " "); for (i = 1; i <= n; i++) goal[g[i]] = 1; for (i = 1; i <= n; i++) walk(g[i]) }'
}

# run GOAL LANE: one suite, its output to its log, its row to GOAL.row.
run() {
    local goal=$1 lane=$2 t0 l0 r child
    t0=$(date +%s) l0=$(load)
    [ "$lanes" -gt 1 ] && [ "$goal" != build ] && echo "== make test: $goal started (lane $lane, load $l0)"
    if [ "$goal" = build ]; then
        mapfile -t need < <(prereqs "${suites[@]}")
        $make $jobs --no-print-directory all "${need[@]}" >"$logs/$goal.log" 2>&1 &
    else
        $make $jobs --no-print-directory "$goal" >"$logs/$goal.log" 2>&1 &
    fi
    child=$!
    trap 'kill $child 2>/dev/null; exit 130' INT TERM
    if wait $child; then r=passed; else r=FAILED; fi
    trap - INT TERM
    printf '%-24s %-6s %4d s  (load %s -> %s)\n' "$goal" "$r" $(($(date +%s) - t0)) "$l0" "$(load)" >"$logs/$goal.row"
    {
        flock 9
        echo "== make test: $goal"
        # (make's word on each file named that was already built says nothing)
        grep -vE "^make(\[[0-9]+\])?: ('.*' is up to date|Nothing to be done for '.*')\.$" "$logs/$goal.log"
        echo "== make test: $(cat "$logs/$goal.row")"
    } 9>"$logs/.print.lock"
}

# lane N: takes suites from the queue until it is empty.
lane() {
    local goal
    while :; do
        goal=$({
            flock 8
            head -n 1 "$logs/.queue"
            sed -i 1d "$logs/.queue"
        } 8>"$logs/.queue.lock")
        [ -n "$goal" ] || return 0
        run "$goal" "$1"
    done
}

suites=("$@")
run build 0
grep -q '^build *passed' "$logs/build.row" || lanes=1
# the queue: the guest suite first, then the host suites longest first (on a
# quiet machine: test-py 200 s beside the guest's 180 s, the two sanitized
# halves about 40 s each, test-docs 30 s, test-unit-plain, test-fuzz-smoke
# 20 s each, test-pil 15 s),
# so that the short ones at the end even the lanes out; then the rest in the
# order given
first=(test-can test-py test-unit-san-cable test-unit-san-other test-docs test-unit-plain test-fuzz-smoke test-pil)
: >"$logs/.queue"
for g in "${first[@]}"; do
    printf '%s\n' "${suites[@]}" | grep -qx -- "$g" && echo "$g" >>"$logs/.queue"
done
for g in "${suites[@]}"; do
    printf '%s\n' "${first[@]}" | grep -qx -- "$g" || echo "$g" >>"$logs/.queue"
done
pids=()
for ((i = 1; i <= lanes; i++)); do
    lane "$i" &
    pids+=($!)
done
trap 'kill "${pids[@]}" 2>/dev/null; wait; exit 130' INT TERM
wait "${pids[@]}"
trap - INT TERM

passed=0 failed=()
for goal in build "${suites[@]}"; do
    if [ ! -f "$logs/$goal.row" ]; then
        failed+=("$goal")
        printf '%-24s %-6s\n' "$goal" "NOT RUN" >"$logs/$goal.row"
    elif grep -q '^[^ ]* *passed' "$logs/$goal.row"; then
        passed=$((passed + 1))
    else
        failed+=("$goal")
    fi
done
echo "== make test: $passed of $(($# + 1)) steps passed (the build and $# suites, $lanes lanes)"
for goal in build "${suites[@]}"; do printf '   %s' "$(cat "$logs/$goal.row")"; echo; done
if ((${#failed[@]})); then
    echo "make test: FAILED: ${failed[*]}" >&2
    exit 1
fi
