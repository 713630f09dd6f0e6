"""The study on Dask distributed: a LocalCluster by default, or the cluster
at --scheduler; rows written as points finish, progress on stderr."""

import logging
import os
import signal
import sys
import time

import tempfile
import zipfile

import distributed
from distributed import Client, LocalCluster, wait

from . import point as point_mod
from . import results


class Progress:
    def __init__(self, total, skipped, stream=sys.stderr):
        self.total, self.skipped, self.stream = total, skipped, stream
        self.done = self.failed = 0
        self.t0 = time.monotonic()
        self.tty = stream.isatty()
        self.last_print = -1

    def line(self, running):
        finished = self.done + self.failed
        left = self.total - self.skipped - finished
        el = time.monotonic() - self.t0
        eta = "?" if finished == 0 else _hms(el / finished * left)
        width = 30
        frac = (self.skipped + finished) / self.total if self.total else 1
        bar = "#" * int(frac * width) + "." * (width - int(frac * width))
        return (
            f"[{bar}] {self.skipped + finished}/{self.total} points: {self.done} done, {running} running, "
            f"{self.failed} failed" + (f", {self.skipped} from before" if self.skipped else "") + f", elapsed {_hms(el)}, ETA {eta}"
        )

    def show(self, running, force=False):
        if self.tty:
            self.stream.write("\r\x1b[K" + self.line(running))
            self.stream.flush()
            return
        finished = self.done + self.failed
        step = max(1, (self.total - self.skipped) // 10)
        if force or (finished // step != self.last_print // step and finished != self.last_print):
            self.last_print = finished
            self.stream.write(self.line(running) + "\n")
            self.stream.flush()

    def close(self, running):
        if self.tty:
            self.stream.write("\r\x1b[K" + self.line(running) + "\n")
            self.stream.flush()


def _hms(s):
    s = int(round(s))
    return f"{s // 3600}:{s // 60 % 60:02d}:{s % 60:02d}"


def _running(client, pending_keys):
    try:
        proc = client.processing()
        nthreads = client.nthreads()
    except Exception:
        return 0
    n = 0
    for w, keys in proc.items():
        mine = sum(1 for k in keys if k in pending_keys)
        n += min(mine, nthreads.get(w, 1))
    return n


def _upload_point_code(client):
    """The scheduler and the workers of a cluster started elsewhere need only
    Python with numpy and the cablesim binary: the point code goes with the
    study (a zip on their sys.path, also for workers that join later)."""
    here = os.path.dirname(os.path.abspath(__file__))
    with tempfile.TemporaryDirectory(prefix="sweep-upload-") as tmp:
        z = os.path.join(tmp, "cmsweep_point.zip")
        with zipfile.ZipFile(z, "w") as f:
            f.writestr("cmsweep/__init__.py", "")
            f.write(os.path.join(here, "point.py"), "cmsweep/point.py")
        client.upload_file(z)  # load: puts the zip on sys.path and imports it


def open_client(scheduler, workers):
    """(client, cluster or None)."""
    if scheduler:
        client = Client(scheduler, timeout="30s")
        _upload_point_code(client)
        return client, None
    # The workers ignore SIGINT (the disposition is inherited, and Python
    # keeps an ignored SIGINT): Ctrl-C at a terminal goes to the whole process
    # group, and only this process should act on it (stop, keep the finished
    # points), not every worker with a KeyboardInterrupt traceback.
    old = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        cluster = LocalCluster(
            n_workers=workers,
            threads_per_worker=1,
            processes=True,
            dashboard_address="127.0.0.1:0",
            silence_logs=logging.ERROR,
            memory_limit=0,
        )
    finally:
        signal.signal(signal.SIGINT, old)
    return Client(cluster), cluster


def run(spec, points, tasks, out_dir, schema, client, progress_stream=sys.stderr, on_submitted=None):
    """Runs tasks (dicts for point.run_point) on client; writes each row as it
    comes. Returns (done, failed, interrupted)."""
    prog = Progress(len(points), len(points) - len(tasks), progress_stream)
    futures = {}
    for t in tasks:
        # pure=False: a rerun of the study is a new run, never a cached result
        f = client.submit(point_mod.run_point, t, key=f"point-{t['point_id']}-{os.urandom(4).hex()}", pure=False)
        futures[f] = t
    if on_submitted:
        on_submitted(futures)
    pending = set(futures)
    interrupted = []
    old = signal.getsignal(signal.SIGINT)

    def stop(sig, frame):
        interrupted.append(sig)

    def collect(f):
        t = futures[f]
        try:
            row = f.result()
        except Exception as e:  # KilledWorker, a lost scheduler, a bug in the worker
            row = {k: None for k in schema.names}
            row.update(t["inputs"])
            row.update(
                point_id=t["point_id"],
                point_index=t["point_index"],
                status="failed",
                error=f"{type(e).__name__}: {e}",
                finished_unix_s=time.time(),
            )
        results.write_row(out_dir, schema, row)
        if row["status"] == "ok":
            prog.done += 1
        else:
            prog.failed += 1
        f.release()

    signal.signal(signal.SIGINT, stop)
    signal.signal(signal.SIGTERM, stop)
    try:
        prog.show(0, force=True)
        while pending and not interrupted:
            try:
                done, pending = wait(pending, timeout=0.5, return_when="FIRST_COMPLETED")
            except distributed.TimeoutError:
                done = set()
            except TimeoutError:
                done = set()
            for f in done:
                collect(f)
            prog.show(_running(client, {f.key for f in pending}))
        # stopped: the points that finished meanwhile are kept too, so the
        # count said is the rows on disk
        for f in [f for f in pending if f.status == "finished"]:
            pending.discard(f)
            collect(f)
    finally:
        signal.signal(signal.SIGINT, old)
        signal.signal(signal.SIGTERM, signal.SIG_DFL)
        if pending:
            client.cancel(list(pending))
        prog.close(0)
    return prog.done, prog.failed, bool(interrupted)
