# SPDX-License-Identifier: MIT
"""Execution of ``xcsrr reproduce``: the tasks serially, on local processes or on a Dask
cluster, each task cached when it ends and results.json every RESULTS_EVERY seconds,
then the figure inputs, the figures and report.md; ``draw`` (also ``xcsrr plot``) redraws
figures and report.md from results.json.
The only module of the experiment that imports ``figures`` and ``report``."""

from __future__ import annotations

import json
import os
import sys
import time
from typing import Any, Callable, Dict, List, Optional, Sequence, Union

from .aggregate import aggregate
from .figdata import figure_inputs
from .files import load_cache, write_cache_entry, write_json
from .protocol import all_specs, controller_names, plan, task_key
from .tasks import run_task

#: Plain progress lines (no terminal): one per this fraction of the tasks, and one at
#: least every ``PROGRESS_SECONDS`` while tasks run.
PROGRESS_FRACTION = 0.1
PROGRESS_SECONDS = 30.0
#: Seconds between rewrites of results.json while the tasks run (the cache holds every
#: finished task at once).
RESULTS_EVERY = 30.0


def _exit_with_parent(parent: int) -> None:
    """Pool worker initializer: end this process when ``parent`` (the process running
    ``reproduce``) dies, however it dies (SIGKILL included). On Linux the kernel sends
    SIGKILL at the parent's death (prctl PR_SET_PDEATHSIG); everywhere, a daemon thread
    exits the process once its parent is no longer ``parent``."""
    import signal
    import threading
    if sys.platform.startswith("linux"):
        try:
            import ctypes
            libc = ctypes.CDLL(None, use_errno=True)
            PR_SET_PDEATHSIG = 1
            libc.prctl(PR_SET_PDEATHSIG, int(signal.SIGKILL), 0, 0, 0)
        except (OSError, AttributeError):
            pass
    if os.getppid() != parent:  # the parent died before the line above
        os._exit(1)

    def watch() -> None:
        while os.getppid() == parent:
            time.sleep(0.5)
        os._exit(1)

    threading.Thread(target=watch, name="xcsrr-parent-watch", daemon=True).start()


class SchedulerUnreachable(ConnectionError):
    """The Dask scheduler did not answer within the connect timeout."""


def _connect(scheduler: str, timeout: Optional[float]):
    from distributed import Client
    try:
        return Client(scheduler, **({} if timeout is None else {"timeout": timeout}))
    except (OSError, TimeoutError) as exc:
        raise SchedulerUnreachable(
            f"no Dask scheduler answered at {scheduler} within "
            f"{'the default timeout' if timeout is None else f'{timeout:g} s'} "
            f"({type(exc).__name__})") from exc


def execute(specs: Sequence[Dict[str, Any]], on_result: Callable[[Dict[str, Any]], None],
            jobs: int = 1, scheduler: Optional[str] = None,
            connect_timeout: Optional[float] = None, client: Any = None) -> None:
    """Run tasks serially, on a local process pool (jobs > 1), or on the Dask cluster
    of ``client`` (a connected ``distributed.Client``, left open) or at ``scheduler``
    (SchedulerUnreachable when it does not answer within ``connect_timeout`` seconds);
    call ``on_result`` in this process as each one finishes."""
    if not specs:
        return
    if client is None and scheduler:
        with _connect(scheduler, connect_timeout) as own:
            execute(specs, on_result, client=own)
        return
    if client is not None:
        from distributed import as_completed
        futs = [client.submit(run_task, s, key="xcsrr-" + task_key(s), pure=False)
                for s in specs]
        try:
            for fut in as_completed(futs):
                on_result(fut.result())
        except BaseException:
            client.cancel(futs)
            raise
        return
    if jobs <= 1:
        for s in specs:
            on_result(run_task(s))
        return
    import multiprocessing
    from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
    # Fresh interpreters (spawn): workers inherit nothing but the environment.
    # Workers end with this process, even when it is killed (no orphans on PID 1).
    pool = ProcessPoolExecutor(max_workers=jobs, mp_context=multiprocessing.get_context("spawn"),
                               initializer=_exit_with_parent, initargs=(os.getpid(),))
    try:
        running = {pool.submit(run_task, s) for s in specs}
        while running:
            done, running = wait(running, return_when=FIRST_COMPLETED)
            for fut in done:
                on_result(fut.result())
    except BaseException:
        # Ctrl-C (or a failed task): the running tasks are ended, not waited for (they
        # ran on for minutes); the finished ones are in the cache already.
        _stop_workers(pool)
        raise
    finally:
        pool.shutdown(wait=True, cancel_futures=True)


def _stop_workers(pool: Any) -> None:
    """Terminate the worker processes of a ProcessPoolExecutor (SIGTERM, then SIGKILL
    after 2 s)."""
    procs = list((getattr(pool, "_processes", None) or {}).values())
    for p in procs:
        p.terminate()
    for p in procs:
        p.join(timeout=2)
        if p.is_alive():
            p.kill()
            p.join(timeout=2)


def run_names(cfg: Dict[str, Any]) -> List[str]:
    """The controllers of a run: the registry's (``controller_names``), restricted to
    ``cfg["controllers"]`` when the config names some (``reproduce --controllers``)."""
    names = controller_names(cfg)
    if cfg.get("controllers"):
        chosen = set(cfg["controllers"])
        names = [n for n in names if n in chosen]
    return names


class _Lines:
    """Progress as plain lines on stderr ("tasks 34/68, 120 s, about 110 s left"), for
    logs: one line per ``PROGRESS_FRACTION`` of the tasks, and the last; and, while tasks
    run (a task can take minutes), one at least every ``PROGRESS_SECONDS``. The time left
    is the mean time of the tasks finished in this run times the tasks left."""

    def __init__(self, total: int, done: int, stream=None) -> None:
        import threading
        self.total, self.done, self.done0 = total, done, done
        self.stream = sys.stderr if stream is None else stream
        self.t0 = self.last_t = time.perf_counter()
        self.step = max(1, int(round(PROGRESS_FRACTION * total)))
        self.next = done + self.step
        self._lock = threading.Lock()
        self._stop = threading.Event()
        self._beat = threading.Thread(target=self._heartbeat, name="xcsrr-progress",
                                      daemon=True)
        if done < total:
            self._beat.start()

    def line(self) -> str:
        elapsed = time.perf_counter() - self.t0
        text = f"tasks {self.done}/{self.total}, {elapsed:.0f} s"
        if self.done0 < self.done < self.total:
            left = elapsed / (self.done - self.done0) * (self.total - self.done)
            text += f", about {left:.0f} s left"
        return text

    def say(self) -> None:
        print(self.line(), file=self.stream, flush=True)
        self.last_t = time.perf_counter()

    def _heartbeat(self) -> None:
        while not self._stop.wait(min(1.0, PROGRESS_SECONDS)):
            with self._lock:
                if time.perf_counter() - self.last_t >= PROGRESS_SECONDS:
                    self.say()

    def update(self, n: int = 1) -> None:
        with self._lock:
            self.done += n
            if self.done >= self.next or self.done == self.total or \
                    time.perf_counter() - self.last_t >= PROGRESS_SECONDS:
                self.say()
                while self.next <= self.done:
                    self.next += self.step

    def close(self) -> None:
        self._stop.set()
        if self._beat.is_alive():
            self._beat.join()


def _progress(mode: Union[bool, str], total: int, done: int):
    """A progress reporter: tqdm's bar on a terminal, plain lines otherwise; ``mode``
    True (choose by stderr), "bar", "lines" or False (none)."""
    if mode is False or mode is None:
        return None
    if mode == "bar" or (mode is True and sys.stderr.isatty()):
        from tqdm import tqdm
        return tqdm(total=total, initial=done, desc="reproduce", unit="task",
                    file=sys.stderr, dynamic_ncols=True)
    return _Lines(total, done)


def readme_text(out: Dict[str, Any], text: str) -> str:
    """A README's text with its results block regenerated from a results.json
    (``report.readme_block``); ValueError without the block's markers."""
    from .report import readme_block, replace_readme_block
    return replace_readme_block(text, readme_block(out))


def draw(out: Dict[str, Any], out_dir: str, fmt: str = "png", dpi: Optional[int] = None,
         report: bool = True) -> Dict[str, str]:
    """Draw the figures (and report.md) of results.json's content ``out`` into
    ``out_dir``: ``figdata.figure_data`` (results.json's ``figure_inputs`` and what is
    recomputed without training), then ``figures.make_all``. What ``reproduce`` ends with
    and all that ``xcsrr plot`` does; returns {figure: path relative to out_dir}."""
    # Matplotlib and the renderer load here, on use.
    from . import figures as figs
    from . import report as rep
    from .figdata import figure_data
    # The JSON values, as ``xcsrr plot`` reads them back: the same figures either way.
    out = json.loads(json.dumps(out, allow_nan=False))
    paths = figs.make_all(out, figure_data(out), out_dir, fmt=fmt,
                          dpi=figs.DPI if dpi is None else dpi)
    if report:
        rep.write_report(out, paths, out_dir)
    return paths


def run(cfg: Dict[str, Any], out_dir: str, jobs: int = 1, scheduler: Optional[str] = None,
        progress: Union[bool, str] = True, figures: bool = True,
        command: Optional[str] = None, connect_timeout: Optional[float] = None,
        fmt: str = "png", dpi: Optional[int] = None) -> Dict[str, Any]:
    """Run (or resume) the experiment into ``out_dir``; returns results.json's content.

    Finished tasks are read back from ``out_dir/cache`` (each written when it ends);
    results.json is rewritten at most every ``RESULTS_EVERY`` seconds while tasks run,
    and once more with its ``figure_inputs`` when every task has run;
    figures (``fmt``, ``dpi``) and report.md are written then. ``progress``: True (a bar
    on a terminal, plain lines otherwise), "bar", "lines" or False.
    """
    t0 = time.perf_counter()
    names = run_names(cfg)
    tasks = plan(cfg, names)
    specs = all_specs(tasks)
    cache_dir = os.path.join(out_dir, "cache")
    res = load_cache(cache_dir, specs)
    todo = [s for s in specs if task_key(s) not in res]
    cached = len(res)
    results_path = os.path.join(out_dir, "results.json")
    inputs: Dict[str, Any] = {}

    def write() -> Dict[str, Any]:
        out = aggregate(cfg, names, tasks, res)
        out["run"] = {"command": command, "tasks": len(specs), "done": len(res), "cached": cached,
                      "computed": len(res) - cached, "jobs": jobs, "scheduler": scheduler,
                      "elapsed_s": time.perf_counter() - t0, "complete": len(res) == len(specs)}
        if inputs:
            out["figure_inputs"] = inputs
        write_json(results_path, out)
        return out

    # The scheduler is reached before anything is written: an unreachable one leaves
    # no cache/ and no results.json of a run that never ran.
    client = _connect(scheduler, connect_timeout) if scheduler and todo else None
    bar = _progress(progress, len(specs), cached)

    last = [time.perf_counter()]

    def on_result(r: Dict[str, Any]) -> None:
        write_cache_entry(cache_dir, r)  # every task is on disk as soon as it ends
        res[r["key"]] = r
        # results.json's aggregation (the two-level bootstraps of every setting) costs
        # about as much as a task: rewritten at most every RESULTS_EVERY seconds, and at
        # the end.
        if time.perf_counter() - last[0] >= RESULTS_EVERY:
            write()
            last[0] = time.perf_counter()
        if bar is not None:
            if hasattr(bar, "set_postfix_str"):
                bar.set_postfix_str(r["key"].rsplit("-", 1)[0], refresh=False)
            bar.update(1)

    try:
        os.makedirs(cache_dir, exist_ok=True)
        out = write()
        execute(todo, on_result, jobs=jobs, client=client)
    except BaseException:
        # Interrupted or failed: results.json holds every task finished so far.
        if len(res) > cached:
            try:
                write()
            except Exception:  # the cache has them all; the first error is the one to see
                pass
        raise
    finally:
        if client is not None:
            client.close()
        if bar is not None:
            bar.close()
    inputs.update(figure_inputs(out, res, tasks))
    out = write()
    if figures:
        from . import report
        paths = draw(out, out_dir, fmt=fmt, dpi=dpi, report=False)
        out["run"]["elapsed_s"] = time.perf_counter() - t0
        report.write_report(out, paths, out_dir)
        write_json(results_path, out)
    return out
