#!/usr/bin/env python3
"""lcm_record.py [--lcm-url URL] [--queue N] FILE: record every LCM message to
an lcm-logger log file, with a receive queue of N messages (default 100000).

lcm-logger (Debian's 1.3.1 and the lcm wheel's 1.5.3) subscribes with LCM's
default queue of 30 messages and has no option to raise it: when it is not
scheduled for a few milliseconds during a fast lockstep run, LCM drops the
newest messages. This recorder is the same loop on the same library (LCM's
EventLog writes the file, lcm-logger's format), with a deep queue. SIGINT or
SIGTERM stops it after writing what has been received.
"""
import argparse
import select
import signal
import sys

import lcm


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--lcm-url", default=None, help="LCM URL (default: $LCM_DEFAULT_URL or LCM's)")
    ap.add_argument("--queue", type=int, default=100000, metavar="N",
                    help="messages LCM may hold before dropping (default 100000)")
    ap.add_argument("-f", "--force", action="store_true", help="overwrite FILE")
    ap.add_argument("file")
    a = ap.parse_args(argv)
    if a.queue < 1:
        ap.error("--queue must be >= 1")
    try:
        lc = lcm.LCM(a.lcm_url) if a.lcm_url else lcm.LCM()
    except RuntimeError as e:
        sys.exit(f"lcm_record: cannot open LCM ({a.lcm_url or 'default URL'}): {e}")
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
    print(f"lcm_record: recording to {a.file}", flush=True)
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


def lcm_utime():
    import time

    return time.time_ns() // 1000


if __name__ == "__main__":
    sys.exit(main())
