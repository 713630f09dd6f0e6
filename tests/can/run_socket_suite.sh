#!/usr/bin/env bash
# The SocketCAN suite, run where vcan0 is up (inside the guest kernel started by
# tools/can/vm_run.sh). Prints the kernel and the pytest summary for the CI log.
set -uo pipefail
cd "$(dirname "$0")/../.."
# --ok-rc N: exit N (not 0) when the suite passes, so the caller can check that
# tools/can/vm_run.sh hands back a non-zero exit code from inside the guest (a
# runner that always said 0 would otherwise pass every suite).
ok_rc=0
if [ "${1:-}" = --ok-rc ]; then
    ok_rc=$2
    shift 2
fi
echo "== CAN suite on kernel $(uname -r), $(ip -br link show vcan0)"
.venv/bin/python -m pytest -q -p no:cacheprovider -o console_output_style=classic --durations=12 \
    tests/can/socket "$@"
rc=$?
echo "== CAN suite exit code $rc (kernel $(uname -r))"
[ $rc -eq 0 ] && exit "$ok_rc"
exit $rc
