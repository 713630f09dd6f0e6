#!/bin/sh
# The core keeps no state of its own: no object under firmware/src may define
# writable data (.data/.bss/common symbols: nm types b, B, d, D, C, g, G, s, S).
nm=$1
shift
bad=$(for o in "$@"; do "$nm" "$o" | awk -v o="$o" '$2 ~ /^[bBdDcCgGsS]$/ {print o ": " $3}'; done)
if [ -n "$bad" ]; then
    echo "firmware core defines writable data (globals):" >&2
    echo "$bad" >&2
    exit 1
fi
echo "firmware core: $# objects, no writable data (no globals)"
