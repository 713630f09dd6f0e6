#!/usr/bin/env bash
# bench_doc.sh 'make bench-x' NAME[:K][^][+]... -- COMMAND [ARGS...]
# Runs a benchmark, shows its output and, when it succeeds, writes its K-th
# Markdown table (default the 1st; with ^ / +, and the paragraph before / after it) into the
# docs' <!-- bench:NAME begin --> blocks, stamped with the make target and the
# date (tools/docs/doc_tables.py). BENCH_DOCS=0 leaves the docs alone.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$here/../..
cmd=$1
shift
names=()
while [ $# -gt 0 ] && [ "$1" != -- ]; do
    names+=("$1")
    shift
done
[ "${1:-}" = -- ] || { echo "usage: bench_doc.sh 'make bench-x' NAME[:K][^][+]... -- COMMAND..." >&2; exit 2; }
shift
out_dir=$root/${BUILD:-build}/bench
mkdir -p "$out_dir"
out=$out_dir/${names[0]%%[:+^]*}.out
"$@" | tee "$out"
if [ "${BENCH_DOCS:-1}" != 0 ]; then
    "$root/.venv/bin/python" "$here/../docs/doc_tables.py" capture --cmd "$cmd" --input "$out" "${names[@]}"
fi
