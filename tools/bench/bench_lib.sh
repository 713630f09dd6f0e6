# Sourced by the bench-* scripts: the round-trip statistics and the table of
# runs they all print.

# rtf DIR / wall DIR: real-time factor / wall time from DIR/summary.txt.
rtf() { grep -o 'real-time factor [0-9.]*' "$1/summary.txt" | grep -o '[0-9.]*$'; }
wall() { grep -o 'Wall time [0-9.]* s' "$1/summary.txt" | grep -o '[0-9.]*'; }

# rtt_stats FILE: "count median p99 max" of the round trips in FILE (us, one per line).
rtt_stats() {
    sort -n "$1" | awk '{ a[NR] = $1 } END {
        m = a[int((NR + 1) / 2)]; p = a[int(NR * 0.99 + 0.999999)]; printf "%d %d %d %d\n", NR, m, p, a[NR] }'
}

# same_run INPROC_DIR LINK_DIR: "SAME TICKS": whether the link's run wrote the
# in-process run's timeseries.csv byte for byte (yes or no), and the ticks of
# the in-process run (its rows, the header not counted). Fails when either
# file is missing.
same_run() {
    local f same=no
    for f in "$1/timeseries.csv" "$2/timeseries.csv"; do
        [ -r "$f" ] || { echo "bench: $f missing" >&2; return 1; }
    done
    cmp -s "$1/timeseries.csv" "$2/timeseries.csv" && same=yes
    echo "$same $(($(wc -l <"$1/timeseries.csv") - 1))"
}

table_header() {
    printf '| %-34s | %12s | %12s | %10s | %16s |\n' "run" "RTT median" "RTT p99" "wall [s]" "real-time factor"
    printf '|%s|%s|%s|%s|%s|\n' "------------------------------------" "--------------" "--------------" \
        "------------" "------------------"
}

# table_row NAME DIR [MEDIAN_US P99_US]: one run (no RTT columns without them).
table_row() {
    if [ $# -ge 4 ]; then
        printf '| %-34s | %9s us | %9s us | %10s | %15sx |\n' "$1" "$3" "$4" "$(wall "$2")" "$(rtf "$2")"
    else
        printf '| %-34s | %12s | %12s | %10s | %15sx |\n' "$1" "-" "-" "$(wall "$2")" "$(rtf "$2")"
    fi
}
