#!/usr/bin/env bash
# make test: runs every suite (a make goal each) even when one fails, then
# lists each with its result and time, so one failure never hides another.
#   tools/run_suites.sh GOAL...   (MAKE: the make to call, as make passes it)
set -uo pipefail
make=${MAKE:-make}
passed=() failed=() times=()
for goal in "$@"; do
    echo "== make test: $goal"
    t0=$(date +%s)
    if $make --no-print-directory "$goal"; then
        passed+=("$goal")
        r=passed
    else
        failed+=("$goal")
        r=FAILED
    fi
    times+=("$(printf '%-24s %-6s %4d s' "$goal" "$r" $(($(date +%s) - t0)))")
done
echo "== make test: ${#passed[@]} of $# suites passed"
printf '   %s\n' "${times[@]}"
if ((${#failed[@]})); then
    echo "make test: FAILED: ${failed[*]}" >&2
    exit 1
fi
