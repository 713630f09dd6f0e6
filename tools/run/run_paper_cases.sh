#!/usr/bin/env bash
# run_paper_cases.sh: the paper's three cases (Figs. 7-9: deployment,
# retrieval, station keeping), each over LCM in lockstep in a private network
# namespace, into runs/<case>/ with CSV, PNG figures and summary (an earlier
# run's folder is replaced; any other content is refused).
set -euo pipefail
cd "$(dirname "$0")/../.."
source tools/run/run_dir.sh
for c in deploy retrieve stationkeep; do
    out=runs/$c
    prepare_run_dir "$out"
    tools/run/lockstep_lcm.sh "sim/scenarios/$c.ini" "$out" --quiet "${RUN_FORCE[@]}"
    .venv/bin/python tools/plot/plot_run.py "$out" >/dev/null
    echo "== $out/"
    cat "$out/summary.txt"
done
