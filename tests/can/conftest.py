import os
import subprocess
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "tools", "can"))
BIN = os.path.join(ROOT, "build", "bin")


def have_vcan(ifname="vcan0"):
    return os.path.exists("/sys/class/net/%s" % ifname)


@pytest.fixture(scope="session")
def root():
    return ROOT


@pytest.fixture(scope="session")
def bin_dir():
    return BIN


class CodecCli:
    """The firmware codec (build/bin/cm_can_codec_cli) as a line server."""

    def __init__(self):
        exe = os.path.join(BIN, "cm_can_codec_cli")
        if not os.path.exists(exe):
            pytest.fail("%s missing: run make" % exe)
        self.p = subprocess.Popen([exe], stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True, bufsize=1)

    def ask(self, line):
        self.p.stdin.write(line + "\n")
        self.p.stdin.flush()
        return self.p.stdout.readline().split()

    def close(self):
        self.p.stdin.close()
        assert self.p.wait(timeout=5) == 0


@pytest.fixture(scope="session")
def codec():
    c = CodecCli()
    yield c
    c.close()
