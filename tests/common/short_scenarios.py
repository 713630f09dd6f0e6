"""Short variants of the 3-D scenarios for the transport tests: a straight
start (no steady-state relaxation, which is slow under emulation) and the
turn commanded at t = 1 s instead of 60 s, so a run of a few seconds already
carries waves, headings and lateral offsets through the link."""
import re
from pathlib import Path

SCENARIOS = Path(__file__).resolve().parents[2] / "sim" / "scenarios"


def short_3d(name, out_dir):
    """Writes out_dir/NAME.ini from sim/scenarios/NAME.ini and returns its path."""
    text = (SCENARIOS / f"{name}.ini").read_text()
    text, n = re.subn(r"(?m)^initial = steady.*$", "initial = straight\ninitial_dir = 1 0 -0.1", text)
    assert n == 1, f"{name}.ini: no 'initial = steady' line to replace"
    text = re.sub(r"(?m)^at = \d+(\.\d*)? ship_heading_deg=", "at = 1 ship_heading_deg=", text)
    path = Path(out_dir) / f"{name}.ini"
    path.write_text(text)
    return path
