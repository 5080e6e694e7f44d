# SPDX-License-Identifier: MIT
"""The paper's experiment end to end: ``xcsrr reproduce`` (docs/experiment.md).

The run is a list of independent tasks, each a pure function of its JSON spec:
a *learn* task trains one learning controller on one training seed (with a learning
curve) and tests it on the held-out test seeds; a *fixed* task builds one non-learning
controller (locked, lqr, oracle) once per setting and runs it on every test sequence
of that setting. Results are cached per task under ``DIR/cache/``, aggregated into
``DIR/results.json`` at most every 30 s while tasks run, and turned into figures and
``DIR/report.md`` at the end.

Modules, each importing only those above it:

- ``protocol``   the paper's claims, the configuration, the settings, the plan of task specs
- ``stats``      ci95, reduction, paired differences
- ``tasks``      make_plant, run_task, trace metrics
- ``aggregate``  results.json from the finished tasks
- ``files``      atomic JSON writes, the per-task cache
- ``figdata``    what the figures draw beyond results.json (computed, not drawn)
- ``figures``, ``report``  drawing and writing only
- ``runner``     execute, run (the only importer of figures and report)
- ``cli``        the ``reproduce`` subcommand
"""

from .aggregate import aggregate
from .cli import add_parser, run_from_args
from .files import load_cache, write_json
from .protocol import (
    CREDIT_LEARNERS,
    CREDIT_OPTIONS,
    DEFAULT_CREDIT,
    FIXED,
    PAPER_NN_REDUCTION,
    PAPER_PEAK,
    PAPER_REDUCTION,
    SIGNALS,
    all_specs,
    cluster_threshold,
    control_dt,
    controller_names,
    default_config,
    plan,
    settings,
    task_key,
)
from .runner import execute, run
from .stats import ci95, paired, reduction
from .tasks import make_plant, run_task, trace_metrics

__all__ = ["aggregate", "add_parser", "run_from_args", "load_cache", "write_json",
           "CREDIT_LEARNERS", "CREDIT_OPTIONS", "DEFAULT_CREDIT", "FIXED", "PAPER_NN_REDUCTION",
           "PAPER_PEAK", "PAPER_REDUCTION", "SIGNALS", "all_specs", "cluster_threshold",
           "control_dt", "controller_names", "default_config", "plan", "settings", "task_key",
           "execute", "run", "ci95", "paired", "reduction", "make_plant", "run_task",
           "trace_metrics"]
