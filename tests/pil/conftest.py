"""Processor in the loop: the PIL image on QEMU microbit, driven either by
cablesim --transport pil or, for the fault cases, by a Python ship side
written from the DBC (tools/can/cmcan.py) over the same unix-socket UART."""
import os
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
BUILD = Path(os.environ.get("BUILD", ROOT / "build"))
if not BUILD.is_absolute():
    BUILD = ROOT / BUILD
sys.path.insert(0, str(ROOT / "tools" / "can"))
import cmcan  # noqa: E402

CABLESIM = BUILD / "bin" / "cablesim"
PIL_IMAGE = BUILD / "arm" / "pil-microbit" / "cablemgr.elf"
SCENARIOS = ROOT / "sim" / "scenarios"
QEMU = ["qemu-system-arm", "-M", "microbit", "-nographic", "-monitor", "none", "-icount", "shift=0"]
DIAG_ID = 0x1F1

def status_bit(name):
    """Bit value of CM_STB_<name> from firmware/include/cablemgr/cm_status.h."""
    import re

    text = (ROOT / "firmware" / "include" / "cablemgr" / "cm_status.h").read_text()
    m = re.search(r"CM_STB_%s\s*=\s*(\d+)" % name, text)
    assert m, f"CM_STB_{name} not found in cm_status.h"
    return 1 << int(m.group(1))


def need_built():
    missing = [str(p) for p in (CABLESIM, PIL_IMAGE) if not p.exists()]
    if missing:
        pytest.skip(f"not built: {', '.join(missing)} (make all arm-pil)")


def slcan(fid, data):
    return b"t%03X%d%s\r" % (fid, len(data), bytes(data).hex().upper().encode())


def parse_slcan(line):
    """(id, bytes) of a 't' line (without the CR), else None."""
    if len(line) < 5 or line[:1] != b"t":
        return None
    dlc = int(line[4:5])
    return int(line[1:4], 16), bytes.fromhex(line[5 : 5 + 2 * dlc].decode())


class Image:
    """The PIL image on QEMU with its UART on a unix socket this side owns."""

    def __init__(self, image=PIL_IMAGE):
        self.dir = tempfile.mkdtemp(prefix="pil-test-")
        path = os.path.join(self.dir, "uart.sock")
        self.srv = socket.socket(socket.AF_UNIX)
        self.srv.bind(path)
        self.srv.listen(1)
        self.qemu = subprocess.Popen(
            QEMU + ["-chardev", f"socket,id=u,path={path}", "-serial", "chardev:u", "-kernel", str(image)],
            stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        self.srv.settimeout(10)
        self.sock, _ = self.srv.accept()
        self.buf = b""
        self.bels = 0
        self.tx = cmcan.Tx()
        self.sock.sendall(b"N\r")
        assert self.read_line(5) == b"NCMPL", "the image did not name itself"

    def close(self):
        self.sock.close()
        self.qemu.terminate()
        self.qemu.wait(10)
        self.srv.close()

    def read_line(self, timeout):
        """The next line without its CR (BELs counted and skipped), or None."""
        deadline = time.monotonic() + timeout
        while True:
            while self.buf[:1] == b"\a":
                self.bels += 1
                self.buf = self.buf[1:]
            if b"\r" in self.buf and b"\a" not in self.buf.split(b"\r", 1)[0]:
                line, self.buf = self.buf.split(b"\r", 1)
                return line
            if b"\a" in self.buf:
                i = self.buf.index(b"\a")
                self.buf = self.buf[:i] + self.buf[i + 1 :]
                self.bels += 1
                continue
            left = deadline - time.monotonic()
            if left <= 0:
                return None
            self.sock.settimeout(left)
            try:
                chunk = self.sock.recv(4096)
            except socket.timeout:
                return None
            if not chunk:
                return None
            self.buf += chunk

    def send_raw(self, data):
        self.sock.sendall(data)

    def send_tick(self, sensor, op):
        self.sock.sendall(b"".join(slcan(f, d) for f, d in cmcan.sim_tick_frames(self.tx, sensor, op)))

    def read_answer(self, timeout=5):
        """One answer: (command dict incl. watchdog, heartbeat rejects, PilDiag dict) or None."""
        frames, diag = [], None
        deadline = time.monotonic() + timeout
        while diag is None:
            line = self.read_line(max(0.0, deadline - time.monotonic()))
            if line is None:
                return None
            fr = parse_slcan(line)
            if fr is None:
                continue
            fid, data = fr
            if fid == DIAG_ID:
                assert cmcan.e2e_ok(fid, data)
                v = int.from_bytes(data, "little")
                diag = {"seqlo": (v >> 12) & 0xF, "step_ticks": (v >> 16) & 0xFFFFFF,
                        "line_rejects": (v >> 40) & 0xFFFF, "watchdog_episodes": (v >> 56) & 0xFF}
            else:
                frames.append(fr)
        cmd, hb = cmcan.command_from_frames(frames)
        return cmd, hb, diag


@pytest.fixture
def image():
    need_built()
    im = Image()
    yield im
    im.close()


def sensor(seq, tension_cn=31138, fresh=1):
    return {"seq": seq, "tension_cn": tension_cn, "tension_valid": 1, "tension_fresh": fresh,
            "scope_mm": 487680, "ship_speed_mmps": 1829, "vehicle_depth_cm": 5000, "lateral_offset_dm": 0}


def operator(mode=1):
    return {"op_seq": 1, "mode_request": mode, "override_scope": 1, "override_tension": 1, "fault_reset": 0,
            "scope_goal_mm": 670560, "tension_goal_cn": 31138, "manual_payout_umps": 0}
