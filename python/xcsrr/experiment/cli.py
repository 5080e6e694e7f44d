# SPDX-License-Identifier: MIT
"""The ``reproduce``, ``plot`` and ``compare`` subcommands of ``xcsrr``: their
arguments and their runs."""

from __future__ import annotations

import argparse
import importlib
import importlib.util
import json
import os
import shlex
import sys
import time
from typing import Any, Dict, List, Optional, Tuple

from .._atomic import read_regular
from .files import CacheBlocked
from .protocol import controller_names, default_config
from .runner import SchedulerUnreachable, run

#: Figure formats and the default resolution (as ``figures.FORMATS``, ``figures.DPI``;
#: here so that the parser does not load matplotlib).
FORMATS = ("png", "pdf", "svg")
DPI = 150
#: Config values that must be positive integers (``--set``), and non-negative ones.
POSITIVE = ("seeds", "epoch", "train_steps", "chunk", "test_steps")
NON_NEGATIVE = ("curve_steps",)


def _figure_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--format", default="png", choices=FORMATS,
                   help="figure file format (default png)")
    p.add_argument("--dpi", type=int, default=DPI,
                   help=f"figure resolution, dots per inch (default {DPI})")


def add_parser(subparsers) -> argparse.ArgumentParser:
    """Register the ``reproduce`` subcommand."""
    p = subparsers.add_parser(
        "reproduce", help="run the paper's experiment: results.json, figures, report.md",
        description="Train and test every controller on the torso and the ball-screw rig "
                    "(the paper's section 4 protocol; docs/experiment.md). Resumes from "
                    "DIR/cache.")
    p.add_argument("--seeds", type=int, default=None, metavar="K",
                   help="training seeds of every setting (default 10; quick 2)")
    p.add_argument("--out", default="results", metavar="DIR",
                   help="output folder (default results)")
    p.add_argument("--quick", action="store_true", help="a short smoke run (< 1 minute)")
    p.add_argument("--scheduler", default=None, metavar="ADDRESS",
                   help="run the tasks on the Dask cluster at ADDRESS (tcp://host:port)")
    p.add_argument("--jobs", type=int, default=None, metavar="N",
                   help="local worker processes (default: the number of CPUs)")
    p.add_argument("--sac", action="store_true",
                   help="include the Stable-Baselines3 controllers sac and ppo (needs the sac "
                        "extra)")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", dest="set",
                   help="set a protocol value of the config (protocol.default_config; "
                        "nested keys with dots, e.g. default.hold=2); VALUE is JSON "
                        "(number, true/false, list, ...) or else a string; repeatable")
    p.add_argument("--controllers", default=None, metavar="A,B",
                   help="run only these controllers (comma-separated registry names; "
                        "locked, the baseline of every reduction, is always run)")
    p.add_argument("--no-progress", action="store_true",
                   help="no progress bar: plain progress lines (as without a terminal)")
    p.add_argument("--no-figures", action="store_true", help="skip figures and report.md")
    _figure_options(p)
    return p


def add_plot_parser(subparsers) -> argparse.ArgumentParser:
    """Register the ``plot`` subcommand."""
    p = subparsers.add_parser(
        "plot", help="redraw the figures and report.md of a reproduce folder",
        description="Redraw DIR/figures and DIR/report.md from DIR/results.json alone "
                    "(its figure_inputs and what is recomputed without training); "
                    "nothing is trained or tested.")
    p.add_argument("dir", metavar="RESULTS_DIR", help="a folder written by xcsrr reproduce")
    p.add_argument("--no-report", action="store_true", help="figures only")
    p.add_argument("--readme", metavar="PATH", default=None,
                   help="also rewrite the results block of this README (between its markers)")
    _figure_options(p)
    return p


def add_compare_parser(subparsers) -> argparse.ArgumentParser:
    """Register the ``compare`` subcommand."""
    p = subparsers.add_parser(
        "compare", help="the headline reductions of two reproduce folders, side by side",
        description="A table of the headline reductions (torso tipping moment and force, "
                    "rig force) of two results folders and their differences (B - A).")
    p.add_argument("a", metavar="A", help="a results folder (or its results.json)")
    p.add_argument("b", metavar="B", help="another results folder (or its results.json)")
    return p


#: The largest results.json read (bytes); the full experiment's is under 1 MB.
RESULTS_LIMIT = 256 << 20
SCHEDULER_SCHEMES = ("tcp", "tls", "inproc", "ucx", "ws", "wss")
#: Seconds to wait for the Dask scheduler before giving up.
CONNECT_TIMEOUT = 5.0


def _error(msg: str, command: str = "reproduce") -> int:
    print(f"xcsrr {command}: error: {msg}", file=sys.stderr)
    return 2


def parse_value(text: str) -> Any:
    """A ``--set`` value: JSON (numbers, true/false, null, lists, objects), Python's
    True/False/None, or else the text itself."""
    try:
        return json.loads(text)
    except ValueError:
        return {"True": True, "False": False, "None": None}.get(text, text)


def _kind(v: Any) -> str:
    if isinstance(v, bool):
        return "true or false"
    if isinstance(v, int):
        return "an integer"
    if isinstance(v, float):
        return "a number"
    return {str: "a string", list: "a list", dict: "an object"}.get(type(v), type(v).__name__)


def apply_set(cfg: Dict[str, Any], item: str) -> str:
    """Apply one ``--set KEY=VALUE`` to ``cfg`` (in place); returns why not (empty when
    applied). KEY must exist in ``cfg`` (dots reach into nested dicts) and VALUE must
    have the type of the value it replaces (an integer for a number is fine)."""
    key, sep, text = item.partition("=")
    key = key.strip()
    if not sep or not key:
        return f"--set needs KEY=VALUE, got {item!r}"
    parts = key.split(".")
    d: Any = cfg
    for i, part in enumerate(parts):
        if not isinstance(d, dict) or part not in d:
            where = ".".join(parts[:i])
            known = sorted(d) if isinstance(d, dict) else []
            return (f"--set: unknown key {key!r}" + (f" ({where!r} has no {part!r})" if where
                                                       else "")
                    + (f"; keys: {', '.join(known)}" if known else ""))
        if i < len(parts) - 1:
            d = d[part]
    old, new = d[parts[-1]], parse_value(text)
    ok = (old is None or (isinstance(old, bool) and isinstance(new, bool))
          or (not isinstance(old, bool) and isinstance(old, int) and not isinstance(new, bool)
              and isinstance(new, int))
          or (isinstance(old, float) and not isinstance(new, bool)
              and isinstance(new, (int, float)))
          or (type(old) in (str, list, dict) and type(new) is type(old)))
    if not ok:
        return f"--set {key}: expected {_kind(old)}, got {text!r}"
    if isinstance(old, float):
        new = float(new)
    if key in POSITIVE and new < 1:
        return f"--set {key}: must be >= 1, got {new}"
    if key in NON_NEGATIVE and new < 0:
        return f"--set {key}: must be >= 0, got {new}"
    d[parts[-1]] = new
    return ""


def apply_controllers(cfg: Dict[str, Any], text: str) -> str:
    """Restrict ``cfg`` to the controllers of ``--controllers A,B`` (``cfg["controllers"]``,
    with locked added: every reduction is relative to it); returns why not."""
    names = [n.strip() for n in text.split(",") if n.strip()]
    known = [str(n) for n in importlib.import_module(cfg["controllers_module"]).NAMES]
    if not names:
        return f"--controllers needs names (known: {', '.join(known)})"
    bad = [n for n in names if n not in known]
    if bad:
        return (f"--controllers: unknown controller{'s' if len(bad) > 1 else ''} "
                f"{', '.join(map(repr, bad))} (known: {', '.join(known)})")
    chosen = set(names) | {"locked"}
    cfg["controllers"] = [n for n in known if n in chosen]
    if "sac" in chosen:
        cfg["sac"] = True
    return ""


def _check_out(out: str) -> str:
    """Why ``out`` cannot be the output folder (empty when it can; it is created)."""
    if not out or not out.strip():
        return "--out must name a folder"
    if os.path.exists(out) and not os.path.isdir(out):
        return f"--out {out!r} exists and is not a folder"
    try:
        os.makedirs(out, exist_ok=True)
    except OSError as exc:
        return f"--out {out!r} cannot be created: {exc.strerror or exc}"
    if not os.access(out, os.W_OK | os.X_OK):
        return f"--out {out!r} is not writable"
    return ""


def _check_scheduler(address: str) -> str:
    """Why ``address`` is not a scheduler address (empty when it looks like one)."""
    scheme, sep, rest = address.partition("://")
    if not sep or scheme not in SCHEDULER_SCHEMES or not rest or rest.startswith(":"):
        return (f"--scheduler needs an address such as tcp://host:8786 (schemes: "
                f"{', '.join(SCHEDULER_SCHEMES)}), got {address!r}")
    host, colon, port = rest.rpartition(":")
    if scheme != "inproc" and colon and host and not (port.isdigit() and 0 < int(port) < 65536):
        return f"--scheduler port must be in [1, 65535], got {port!r}"
    try:
        import distributed  # noqa: F401
    except ImportError:
        return "--scheduler needs the dask extra (distributed)"
    return ""


# What the experiment imports beyond the learner (the "experiment" extra).
EXTRA_MODULES = ("scipy", "matplotlib", "tqdm", "gymnasium", "clarabel")


def missing_extra(modules=EXTRA_MODULES) -> Optional[str]:
    """A one-line message naming the extra when a module the experiment needs is absent."""
    absent = [m for m in modules if importlib.util.find_spec(m) is None]
    if not absent:
        return None
    return (f"the experiment needs {', '.join(absent)}: pip install 'xcsrr[experiment]' "
            "(or bash tools/setup.sh experiment)")


def run_from_args(args: argparse.Namespace) -> int:
    """Run ``reproduce`` from parsed arguments; returns the exit status (2, with one line
    on stderr, for bad arguments, an unusable --out or an unreachable scheduler)."""
    missing = missing_extra()
    if missing:
        return _error(missing)
    try:
        cfg = default_config(quick=args.quick, seeds=args.seeds)
    except ValueError as exc:
        return _error(str(exc))
    if args.jobs is not None and args.jobs < 1:
        return _error(f"--jobs must be >= 1, got {args.jobs}")
    if args.scheduler is not None:
        why = _check_scheduler(args.scheduler)
        if why:
            return _error(why)
    cfg["sac"] = bool(args.sac)
    for item in getattr(args, "set", None) or []:
        why = apply_set(cfg, item)
        if why:
            return _error(why)
    if getattr(args, "controllers", None) is not None:
        why = apply_controllers(cfg, args.controllers)
        if why:
            return _error(why)
    # sac is always registered; the extra may still be missing.
    if cfg["sac"] and ("sac" not in controller_names(cfg)
                       or importlib.util.find_spec("stable_baselines3") is None):
        return _error("--sac needs the sac extra (stable-baselines3, torch): "
                      "pip install 'xcsrr[sac]'")
    fmt, dpi = getattr(args, "format", "png"), getattr(args, "dpi", DPI)
    why = _check_dpi(dpi)
    if why:
        return _error(why)
    why = _check_out(args.out)
    if why:
        return _error(why)
    jobs = args.jobs if args.jobs is not None else (os.cpu_count() or 1)
    t0 = time.perf_counter()
    command = " ".join(["xcsrr reproduce"] + (["--quick"] if args.quick else [])
                       + (["--sac"] if getattr(args, "sac", False) else [])
                       + ([f"--seeds {args.seeds}"] if args.seeds is not None else [])
                       + [f"--set {shlex.quote(s)}" for s in getattr(args, "set", None) or []]
                       + ([f"--controllers {args.controllers}"]
                          if getattr(args, "controllers", None) is not None else [])
                       + [f"--out {args.out}"]
                       + ([f"--scheduler {args.scheduler}"] if args.scheduler else [])
                       + ([f"--jobs {args.jobs}"] if args.jobs is not None else []))
    try:
        out = run(cfg, args.out, jobs=max(1, jobs), scheduler=args.scheduler,
                  progress="lines" if args.no_progress else True,
                  figures=not args.no_figures, command=command,
                  connect_timeout=CONNECT_TIMEOUT, fmt=fmt, dpi=dpi)
    except (SchedulerUnreachable, CacheBlocked) as exc:
        return _error(str(exc))
    except KeyboardInterrupt:
        print(f"\ninterrupted: finished tasks are kept in {args.out}/cache; rerun to resume",
              file=sys.stderr)
        return 130
    head = out["controllers"]
    print(f"xcsrr reproduce: {out['run']['done']}/{out['run']['tasks']} tasks "
          f"({out['run']['cached']} cached) in {time.perf_counter() - t0:.0f} s -> {args.out}")
    for n, st in head.items():
        lo, hi = st["ci95"]
        print(f"  {n:16s} tipping-moment reduction {st['mean']:+.3f}  95% CI "
              f"[{lo:+.3f}, {hi:+.3f}]  (n={st['n']}, {st['over']})")
    return 0


def _check_dpi(dpi: Any) -> str:
    if isinstance(dpi, bool) or not isinstance(dpi, int) or not 10 <= dpi <= 2400:
        return f"--dpi must be in [10, 2400], got {dpi!r}"
    return ""


def read_results(path: str) -> Tuple[Optional[Dict[str, Any]], str]:
    """results.json of a results folder (or the file itself), and why not (empty when
    read)."""
    f = os.path.join(path, "results.json") if os.path.isdir(path) else path
    if not os.path.exists(f):
        return None, f"no results.json in {path!r}"
    try:
        out = json.loads(read_regular(f, "results file", RESULTS_LIMIT))
    except (OSError, ValueError, RecursionError) as exc:  # RecursionError: nested too deeply
        return None, f"{f!r} is not readable JSON: {type(exc).__name__}: {str(exc)[:200]}"
    if not isinstance(out, dict) or not isinstance(out.get("config"), dict) or \
            not isinstance(out.get("controllers"), dict):
        return None, f"{f!r} is not a results.json of xcsrr reproduce"
    return out, ""


def _inputs_from_cache(out: Dict[str, Any], out_dir: str) -> Optional[Dict[str, Any]]:
    # A results.json from before figure_inputs: the same inputs from the task cache.
    from .figdata import figure_inputs
    from .files import load_cache
    from .protocol import all_specs, plan
    from .runner import run_names
    cache = os.path.join(out_dir, "cache")
    if not os.path.isdir(cache):
        return None
    tasks = plan(out["config"], run_names(out["config"]))
    res = load_cache(cache, all_specs(tasks))
    return figure_inputs(out, res, tasks)


def plot_from_args(args: argparse.Namespace) -> int:
    """Run ``plot``: redraw the figures (and report.md) of a results folder."""
    missing = missing_extra(("matplotlib", "scipy"))
    if missing:
        return _error(missing, "plot")
    if not os.path.isdir(args.dir):
        return _error(f"{args.dir!r} is not a folder", "plot")
    why = _check_dpi(args.dpi)
    if why:
        return _error(why, "plot")
    out, why = read_results(args.dir)
    if out is None:
        return _error(why, "plot")
    if isinstance(out.get("run"), dict) and out["run"].get("done") == 0:
        return _error(f"{args.dir!r} holds no finished task (its run computed none): "
                      "nothing to draw", "plot")
    if "figure_inputs" not in out:
        try:
            inputs = _inputs_from_cache(out, args.dir)
        except CacheBlocked as exc:
            return _error(str(exc), "plot")
        if inputs is None:
            return _error("results.json has no figure_inputs (written before they were "
                          "kept) and there is no cache/ to recompute them from: rerun "
                          "xcsrr reproduce on the folder (it resumes from its cache)", "plot")
        out["figure_inputs"] = inputs
    if not os.access(args.dir, os.W_OK | os.X_OK):
        return _error(f"{args.dir!r} is not writable", "plot")
    readme = None
    if args.readme is not None:
        from .runner import readme_text
        try:
            with open(args.readme, encoding="utf-8") as fh:
                readme = readme_text(out, fh.read())
        except (OSError, ValueError) as exc:
            return _error(f"--readme {args.readme!r}: {exc}", "plot")
    from .runner import draw
    paths = draw(out, args.dir, fmt=args.format, dpi=args.dpi, report=not args.no_report)
    if readme is not None:
        from .._atomic import atomic_write
        atomic_write(args.readme, readme.encode("utf-8"), prefix=".tmp-", suffix=".md")
    print(f"xcsrr plot: {len(paths)} figures"
          + ("" if args.no_report else " and report.md") + f" -> {args.dir}"
          + ("" if readme is None else f"; the results block of {args.readme}"))
    return 0


def _pct(st: Optional[Dict[str, Any]]) -> str:
    if not st or st.get("mean") is None:
        return "-"
    lo, hi = st.get("ci95") or [None, None]
    if lo is None or lo == hi:
        return f"{100 * st['mean']:.1f}%"
    return f"{100 * st['mean']:.1f}% [{100 * lo:.1f}, {100 * hi:.1f}]"


def compare_table(a: Dict[str, Any], b: Dict[str, Any]) -> str:
    """A markdown table of the headline reductions of results ``a`` and ``b`` (mean and
    95% CI, in percent) and their difference B - A."""
    tables = (("torso tipping moment", lambda o: o.get("controllers", {})),
              ("torso force F_x", lambda o: o.get("force_reduction", {})),
              ("rig force", lambda o: o.get("ballscrew", {}).get("controllers", {})))
    lines = ["| quantity | controller | A | B | B - A |", "|---|---|---|---|---|"]
    for label, get in tables:
        ta, tb = get(a), get(b)
        names: List[str] = list(ta) + [n for n in tb if n not in ta]
        for n in names:
            sa, sb = ta.get(n), tb.get(n)
            d = "-"
            if sa and sb and sa.get("mean") is not None and sb.get("mean") is not None:
                d = f"{100 * (sb['mean'] - sa['mean']):+.1f} pt"
            lines.append(f"| {label} | {n} | {_pct(sa)} | {_pct(sb)} | {d} |")
    return "\n".join(lines)


def compare_from_args(args: argparse.Namespace) -> int:
    """Run ``compare``: print the table of two results folders."""
    outs = []
    for path in (args.a, args.b):
        out, why = read_results(path)
        if out is None:
            return _error(why, "compare")
        outs.append(out)
    print(f"A: {args.a}\nB: {args.b}\n")
    print(compare_table(*outs))
    return 0
