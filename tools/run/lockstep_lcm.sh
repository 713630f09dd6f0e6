#!/usr/bin/env bash
# lockstep_lcm.sh SCENARIO OUT_DIR [CABLESIM_OPTIONS...]: one lockstep run of
# cablesim against cablemgr-node over LCM, two processes, inside a private
# network namespace (re-executes itself through netns_run.sh if needed).
# OUT_DIR must be new or empty, or an earlier run's with --force among the
# options (cablesim then removes its files). The node's log is kept beside
# the run's files as OUT_DIR/node.log at the end; NODE_LOG puts it elsewhere.
# Exit status: cablesim's.
# LCM_URL overrides the URL (default udpm://239.255.76.67:7667?ttl=0).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
if [ "${CABLEMGR_IN_NETNS:-}" != 1 ]; then
    exec "$here/netns_run.sh" "$0" "$@"
fi
if [ $# -lt 2 ]; then
    echo "usage: $0 SCENARIO OUT_DIR [CABLESIM_OPTIONS...]" >&2
    exit 2
fi
scenario=$1 out=$2
shift 2
bin=${BIN:-$here/../../${BUILD:-build}/bin}
url=${LCM_URL:-udpm://239.255.76.67:7667?ttl=0}
for p in cablesim cablemgr-node; do
    [ -x "$bin/$p" ] || { echo "lockstep_lcm: $bin/$p not built (run make)" >&2; exit 1; }
done
[ -r "$scenario" ] || { echo "lockstep_lcm: cannot read scenario $scenario" >&2; exit 2; }
force=0
for a in "$@"; do [ "$a" = --force ] && force=1; done
if [ -d "$out" ] && [ -n "$(ls -A "$out")" ] && [ $force = 0 ]; then
    echo "lockstep_lcm: $out: the output folder is not empty: give a fresh folder, or --force to replace it" >&2
    exit 1
fi
# the node writes its log outside OUT_DIR while cablesim prepares the folder
nodelog=${NODE_LOG:-}
if [ -z "$nodelog" ]; then
    nodelog=$(mktemp "${TMPDIR:-/tmp}/cablemgr-node.XXXXXX")
    keep_node_log() { { mkdir -p "$out" && mv -f "$nodelog" "$out/node.log"; } 2>/dev/null || true; }
else
    keep_node_log() { :; }
fi
"$bin/cablemgr-node" --scenario "$scenario" --transport lcm --lcm-url "$url" 2>"$nodelog" &
node=$!
trap 'kill -TERM $node 2>/dev/null || true; wait $node 2>/dev/null || true; keep_node_log' EXIT
# ready once it says so; 60 s is a hang guard (a busy machine can take seconds
# to start a process)
for _ in $(seq 1200); do
    grep -q 'listening on' "$nodelog" && break
    kill -0 $node 2>/dev/null || { echo "lockstep_lcm: cablemgr-node did not start:" >&2; cat "$nodelog" >&2; exit 1; }
    sleep 0.05
done
grep -q 'listening on' "$nodelog" || { echo "lockstep_lcm: cablemgr-node not ready after 60 s" >&2; exit 1; }

rc=0
"$bin/cablesim" run "$scenario" --out "$out" --transport lcm --lcm-url "$url" "$@" || rc=$?
kill -TERM $node 2>/dev/null || true
wait $node 2>/dev/null || true
trap - EXIT
keep_node_log
exit $rc
