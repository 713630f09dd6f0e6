#!/usr/bin/env python3
"""The one hash of a run's time series that the paper-case pins
(tests/py/conftest.py, PAPER_CASE_SHA256), tools/run/run_pil.sh and the docs
quote: sha256 of timeseries.csv restricted to the planar model's 18 columns,
in that order, one line per row ending in a newline. A run that only adds
columns (the 3-D ones) keeps it; for a file with exactly those columns it is
the sha256 of the file itself.

    tools/check/planar_hash.py TIMESERIES.csv [...]   prints each file's hash and path
"""

import hashlib
import sys

PLANAR_HEADER = (
    "t_s,scope_m,scope_cmd_m,tension_n,tension_cmd_n,payout_rate_mps,payout_rate_cmd_mps,ship_x_m,"
    "ship_speed_mps,uuv_x_m,uuv_y_m,uuv_z_m,uuv_speed_mps,vehicle_speed_cmd_mps,constraint_error_m,"
    "lambda_iterations,mode,status"
)
PLANAR_COLUMNS = PLANAR_HEADER.split(",")


def planar_sha256(path):
    with open(path, encoding="utf-8") as f:
        lines = f.read().splitlines()
    names = lines[0].split(",")
    idx = [names.index(c) for c in PLANAR_COLUMNS]
    out = "".join(",".join(f[i] for i in idx) + "\n" for f in (ln.split(",") for ln in lines))
    return hashlib.sha256(out.encode()).hexdigest()


if __name__ == "__main__":
    if len(sys.argv) < 2:
        print(__doc__.strip(), file=sys.stderr)
        sys.exit(2)
    for p in sys.argv[1:]:
        print(f"{planar_sha256(p)}  {p}")
