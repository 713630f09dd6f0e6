#!/usr/bin/env bash
# make test: runs every suite (a make goal each) even when one fails, then
# lists each with its result and time, so one failure never hides another.
#   tools/run/run_suites.sh GOAL...   (MAKE: the make to call, as make passes it)
set -uo pipefail
make=${MAKE:-make}
# Builds use every core (a suite's own recipe still runs its tests one after
# the other): on this project's 2-core machines the serial build was a third
# of make test. The host programs and unit tests are built first, as a step of
# their own, so that a broken build is named as such.
jobs=-j$(nproc 2>/dev/null || echo 2)
passed=() failed=() times=()
for goal in build "$@"; do
    echo "== make test: $goal"
    t0=$(date +%s)
    target=$goal
    [ "$goal" = build ] && target=all
    if $make $jobs --no-print-directory "$target"; then
        passed+=("$goal")
        r=passed
    else
        failed+=("$goal")
        r=FAILED
    fi
    times+=("$(printf '%-24s %-6s %4d s' "$goal" "$r" $(($(date +%s) - t0)))")
done
echo "== make test: ${#passed[@]} of $(($# + 1)) steps passed (the build and $# suites)"
printf '   %s\n' "${times[@]}"
if ((${#failed[@]})); then
    echo "make test: FAILED: ${failed[*]}" >&2
    exit 1
fi
