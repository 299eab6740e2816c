"""Runs a checked sweep: skips the cases DIR/results.parquet already holds, runs the others on
an executor, records each outcome as it arrives, and flushes the file atomically, so Ctrl-C or a
lost client leaves a consistent file that the next run continues.

Executors: ``Serial`` (one case after the other, no Dask) and ``OnDask`` (a LocalCluster with
one single-threaded worker process per core, or an existing cluster by its scheduler address).
Either way each case runs in its own process (``worker.run_case``).
"""
from __future__ import annotations

import logging
import math
import signal
import sys
import threading
import uuid
from pathlib import Path
from typing import Iterator, Optional, Tuple

from .results import Results, atomic_write
from .worker import failed, run_case, stop_case_servers


class Serial:
    """The cases one after the other, from this process (the reference the Dask runs must equal)."""

    def __init__(self, files: dict):
        self.files = files
        self.description = "serially, without Dask"

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        if exc[0] is None:   # after Ctrl-C the servers end by themselves when this process does
            stop_case_servers()
        return False

    def map(self, cases) -> Iterator[Tuple[dict, dict]]:
        for case in cases:
            yield case, run_case(case, self.files)


class OnDask:
    """The cases as dask.distributed tasks, outcomes in completion order. The bundle's files go
    to every worker once (scattered); a task that Dask itself loses (its worker died three times)
    comes back as a failed outcome."""

    def __init__(self, files: dict, scheduler: Optional[str] = None, workers: Optional[int] = None):
        self.files, self.scheduler, self.workers = files, scheduler, workers
        self.cluster = self.client = None
        self.futures = {}

    def __enter__(self):
        from dask.distributed import Client, LocalCluster
        if self.scheduler:
            self.client = Client(self.scheduler)
            self.client.wait_for_workers(1)   # scattering needs a worker to hold the files
            n = len(self.client.scheduler_info(n_workers=-1)["workers"])
            self.description = f"on the Dask cluster at {self.scheduler} ({n} workers now)"
        else:
            self.cluster = LocalCluster(n_workers=self.workers, threads_per_worker=1, processes=True,
                                        dashboard_address=None, silence_logs=logging.ERROR)
            self.client = Client(self.cluster)
            self.description = f"on a local Dask cluster of {len(self.cluster.workers)} worker processes"
        [self.shared] = self.client.scatter([self.files], broadcast=True)
        return self

    def __exit__(self, *exc):
        try:
            if self.futures:
                self.client.cancel(list(self.futures))
            if self.cluster is not None and exc[0] is None:   # a remote cluster's workers keep theirs
                self.client.run(stop_case_servers)
            self.client.close()
        finally:
            if self.cluster is not None:
                self.cluster.close()
        return False

    def map(self, cases) -> Iterator[Tuple[dict, dict]]:
        from dask.distributed import as_completed
        token = uuid.uuid4().hex[:8]
        self.futures = {self.client.submit(run_case, c, self.shared, key=f"ht-sweep-{c['case_id']}-{token}"): c
                        for c in cases}
        for future in as_completed(self.futures):
            try:
                outcome = future.result()
            except Exception as e:
                outcome = failed(f"the task failed on its worker: {type(e).__name__}: {e}", math.nan)
            yield self.futures.pop(future), outcome


class CtrlC:
    """Ctrl-C for the length of a sweep: SIGINT raises KeyboardInterrupt as usual and also sets a
    flag that the loop checks after every case, so that an interrupt is not lost where the
    KeyboardInterrupt is (seen once: a SIGINT part-way and the sweep exited 0, the exception
    lost somewhere in dask.distributed's waiting). Only in the main thread (signals go there)."""

    def __init__(self):
        self.pressed = threading.Event()
        self.previous = None

    def _handler(self, signum, frame):
        self.pressed.set()
        raise KeyboardInterrupt

    def __enter__(self):
        if threading.current_thread() is threading.main_thread():
            self.previous = signal.signal(signal.SIGINT, self._handler)
        return self

    def __exit__(self, *exc):
        if self.previous is not None:
            signal.signal(signal.SIGINT, self.previous)
        return False

    def check(self) -> None:
        if self.pressed.is_set():
            raise KeyboardInterrupt


def run(sweep, out, executor, retry_failed: bool = False, progress: bool = True, log=sys.stdout) -> Results:
    """Runs the cases of ``sweep`` missing from ``out``/results.parquet (and, with
    ``retry_failed``, the failed ones again). Raises KeyboardInterrupt after flushing. The
    progress bar goes to a terminal only."""
    from tqdm import tqdm
    out = Path(out)
    results = Results(out, sweep)
    done = results.done(retry_failed)
    todo = [c for c in sweep.cases if c["case_id"] not in done]
    out.mkdir(parents=True, exist_ok=True)
    atomic_write(out / "spec.toml", lambda p: p.write_text(sweep.text))
    print(f"ht-sweep: {len(sweep.cases)} cases, {len(sweep.cases) - len(todo)} already in {results.path}, "
          f"{len(todo)} to run", file=log, flush=True)
    if not todo:
        results.flush()
        return results
    with CtrlC() as ctrl_c, executor:
        print(f"ht-sweep: running {executor.description}", file=log, flush=True)
        with tqdm(total=len(todo), unit="case", disable=None if progress else True, file=sys.stderr) as bar:
            failures = 0
            try:
                for case, outcome in executor.map(todo):
                    if outcome["status"] == "interrupted":   # Ctrl-C reached the case process
                        raise KeyboardInterrupt
                    results.add(case, outcome)
                    failures += outcome["status"] == "failed"
                    bar.update()
                    bar.set_postfix(failed=failures, refresh=False)
                    ctrl_c.check()
                ctrl_c.check()
            finally:
                results.flush()
    return results
