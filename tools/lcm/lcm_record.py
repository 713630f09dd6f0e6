#!/usr/bin/env python3
"""lcm_record.py [--lcm-url URL] [--queue N] FILE: record every LCM message to
an lcm-logger log file, with deep receive buffers.

lcm-logger (Debian's 1.3.1 and the lcm wheel's 1.5.3) subscribes with LCM's
default queue of 30 messages and has no option to raise it: when it is not
scheduled for a few milliseconds during a fast lockstep run, LCM drops the
newest messages. This recorder is the same loop on the same library (LCM's
EventLog writes the file, lcm-logger's format) with a queue of N messages
(default 100000) and, for udpm URLs that do not set it, recv_buf_size (the
kernel's socket buffer, capped by net.core.rmem_max). SIGINT or SIGTERM stops
it after writing what has been received.
"""
import argparse
import os
import select
import signal
import sys

import lcm

DEFAULT_URL = "udpm://239.255.76.67:7667?ttl=0"  # LCM's own default

def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--lcm-url", default=None, help=f"LCM URL (default: $LCM_DEFAULT_URL or {DEFAULT_URL})")
    ap.add_argument("--queue", type=int, default=100000, metavar="N",
                    help="messages LCM may hold before dropping (default 100000)")
    ap.add_argument("--recv-buf-bytes", type=int, default=8 << 20, metavar="B",
                    help="recv_buf_size added to a udpm URL without one (default 8 MiB)")
    ap.add_argument("-f", "--force", action="store_true", help="overwrite FILE")
    ap.add_argument("file")
    a = ap.parse_args(argv)
    if a.queue < 1:
        ap.error("--queue must be >= 1")
    if a.recv_buf_bytes < 1:
        ap.error("--recv-buf-bytes must be >= 1")
    url = with_recv_buf(a.lcm_url or os.environ.get("LCM_DEFAULT_URL") or DEFAULT_URL, a.recv_buf_bytes)
    try:
        lc = lcm.LCM(url)
    except RuntimeError as e:
        sys.exit(f"lcm_record: cannot open LCM URL {url} (bad URL, or no multicast route: run inside "
                 f"tools/run/netns_run.sh): {e}")
    try:
        log = lcm.EventLog(a.file, "w", overwrite=a.force)
    except (ValueError, IOError, OSError) as e:
        sys.exit(f"lcm_record: {a.file}: {e}")
    n = 0

    def on_message(channel, data):
        nonlocal n
        log.write_event(lcm_utime(), channel, data)
        n += 1

    sub = lc.subscribe(".*", on_message)
    sub.set_queue_capacity(a.queue)
    stop = []
    for s in (signal.SIGINT, signal.SIGTERM):
        signal.signal(s, lambda sig, _f: stop.append(sig))
    print(f"lcm_record: recording {url} to {a.file}", flush=True)
    fd = lc.fileno()
    while not stop:
        try:
            if select.select([fd], [], [], 0.1)[0]:
                lc.handle()
        except InterruptedError:
            pass
    while select.select([fd], [], [], 0)[0]:  # what LCM has queued already
        lc.handle()
    log.close()
    print(f"lcm_record: {n} messages -> {a.file}", flush=True)
    return 0


def with_recv_buf(url, nbytes):
    """A udpm URL with recv_buf_size set (kept if the URL has one)."""
    if not url.startswith("udpm://") or "recv_buf_size=" in url:
        return url
    return f"{url}{'&' if '?' in url else '?'}recv_buf_size={nbytes}"


def lcm_utime():
    import time

    return time.time_ns() // 1000


if __name__ == "__main__":
    sys.exit(main())
