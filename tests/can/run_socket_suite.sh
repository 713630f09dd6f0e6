#!/usr/bin/env bash
# The SocketCAN suite, run where vcan0 is up (inside the guest kernel started by
# tools/vm_run.sh). Prints the kernel and the pytest summary for the CI log.
set -uo pipefail
cd "$(dirname "$0")/../.."
echo "== CAN suite on kernel $(uname -r), $(ip -br link show vcan0)"
.venv/bin/python -m pytest -q -p no:cacheprovider -o console_output_style=classic \
    tests/can/socket "$@"
rc=$?
echo "== CAN suite exit code $rc (kernel $(uname -r))"
exit $rc
