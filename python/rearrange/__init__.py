"""Rearrangement planning for a robot arm: the rearrange library from Python.

A problem (a scene and movable objects with start and goal poses) is loaded or built, solved by
one of the library's methods, validated, exported as a timed joint trajectory and drawn as a
self-contained HTML page::

    import rearrange
    problem = rearrange.Problem.load("data/problems/grid_shelf_8.json")
    result = rearrange.solve(problem, method="birrt-fmrs", time_limit=30)
    if result.solved and result.valid:
        result.plan.save("shelf8.plan.json")
        rearrange.view(problem, result.plan, "shelf8.html")

Bad input raises rearrange.Error (its kind, source and reason as attributes). Long calls release
the GIL and stop on Ctrl-C (KeyboardInterrupt). docs/python.md describes the whole interface.
"""
from typing import Any, Dict, List, Optional, Sequence

from . import _paths
from ._paths import data_dir
from ._rearrange import (
    Error,
    ErrorKind,
    Move,
    Object,
    Plan,
    Pose,
    Problem,
    SolveResult,
    ValidationReport,
    Violation,
    __version__,
    environments,
    export_trajectory,
    git_commit,
    mcr_methods,
    mcr_strategies,
    methods,
    solve,
    validate,
    view,
)
from ._rearrange import _benchmark

__all__ = [
    "Error", "ErrorKind", "Move", "Object", "Plan", "Pose", "Problem", "SolveResult",
    "ValidationReport", "Violation", "benchmark", "data_dir", "environments",
    "export_trajectory", "mcr_methods", "mcr_strategies", "methods", "solve", "validate", "view",
]



def benchmark(env: str, methods: Sequence[str] = (), objects: Sequence[int] = (), runs: int = 3,
              time_limit: Optional[float] = 10.0, seed: int = 1, mcr: str = "greedy", *,
              work_limit: int = 0, improve: float = 30.0, data_dir: Optional[str] = None,
              cache_dir: Optional[str] = None) -> List[Dict[str, Any]]:
    """Runs the benchmark protocol of `rearrange bench` in one environment, in this process.

    env: one of environments(); methods: method names (empty: every method); objects: the
    object counts k (empty: the environment's defaults); runs: instances per k, each solved by
    every method. The limits and options are solve()'s, given to every run. Returns one dict
    per run, the rows of the runs.json that `rearrange bench` writes (env, objects, method, run,
    seed, solved, valid, seconds, moves, ...). Ctrl-C ends it after the run under way.
    """
    return _benchmark(env, list(methods), list(objects), runs, time_limit, seed, mcr,
                      work_limit, improve, data_dir if data_dir is not None else _paths.data_dir(),
                      cache_dir or "")
