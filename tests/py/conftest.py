"""Shared helpers of the integration tests: paths, the generated Python LCM
types, and one UDP port per LCM "bus" so that tests never hear each other."""
import itertools
import os
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
BUILD = Path(os.environ.get("BUILD", ROOT / "build"))
if not BUILD.is_absolute():
    BUILD = ROOT / BUILD
BIN = BUILD / "bin"
GEN_PY = BUILD / "gen" / "py"
sys.path.insert(0, str(GEN_PY))
sys.path.insert(0, str(ROOT / "tools"))

_ports = itertools.count(17000 + (os.getpid() % 500) * 8)


def pytest_configure(config):
    if os.environ.get("CABLEMGR_IN_NETNS") != "1":
        pytest.exit(
            "these tests send UDP multicast: run them through tools/netns_run.sh "
            "(make test-py does), so nothing leaves the machine",
            returncode=2,
        )
    if not (GEN_PY / "cablemgr" / "__init__.py").exists():
        pytest.exit(f"generated LCM types missing in {GEN_PY}: run make gen-py", returncode=2)


@pytest.fixture
def lcm_url():
    """A fresh LCM URL (own UDP port; ttl=0 keeps it on this host)."""
    return f"udpm://239.255.76.67:{next(_ports)}?ttl=0"
