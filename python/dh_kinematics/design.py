"""The optimal design of Section 7 (Eq. 99-101) on a distributed engine.

The search is exhaustive on grids around Eq. 68 and has two levels: Eq. 100 over the lower
parameters, then Eq. 101 over the upper ones with the lower optimum. Each level's grid is cut
into shards (the points ``i`` with ``i % shards == k``); each shard is one task, and the
merge is exact, so the result equals the single-process run's bit for bit.
"""

from __future__ import annotations

import os
import sys
import time
from typing import Callable, Dict, List, Optional, Tuple

from . import _native

__all__ = ["optimize"]

Result = Tuple[Optional[Tuple[int, float]], int]


class _Progress:
    """Shards done and an estimate of the time left, on standard error."""

    def __init__(self, total: int, enabled: bool):
        self.total, self.done, self.start, self.enabled = total, 0, time.monotonic(), enabled

    def tick(self, what: str) -> None:
        self.done += 1
        if not self.enabled:
            return
        spent = time.monotonic() - self.start
        left = spent / self.done * (self.total - self.done)
        end = "\n" if self.done == self.total else "\r"
        sys.stderr.write(f"optimal design: {self.done}/{self.total} shards ({what}), about {left:.0f} s left{end}")
        sys.stderr.flush()


def _run_local(jobs: List[Tuple], progress: _Progress, what: str) -> List[Result]:
    out = []
    for job in jobs:
        out.append(_native.design_shard(*job))
        progress.tick(what)
    return out


def _run_ray(jobs: List[Tuple], progress: _Progress, what: str) -> List[Result]:
    import ray

    # one core a task: the engine supplies the parallelism, so each shard runs on one thread
    task = ray.remote(num_cpus=1, runtime_env={"env_vars": {"RAYON_NUM_THREADS": "1"}})(_native_shard)
    pending = {task.remote(*job): k for k, job in enumerate(jobs)}
    out: List[Optional[Result]] = [None] * len(jobs)
    while pending:
        ready, _ = ray.wait(list(pending), num_returns=1)
        for ref in ready:
            out[pending.pop(ref)] = ray.get(ref)
            progress.tick(what)
    return out  # type: ignore[return-value]


def _native_shard(*job):
    from dh_kinematics import _native as native

    return native.design_shard(*job)


def _workers(engine: str) -> int:
    if engine == "ray":
        import ray

        if not ray.is_initialized():
            ray.init()
        return max(1, int(ray.cluster_resources().get("CPU", 1)))
    return 1


def optimize(
    spread: float = 0.3,
    param_steps: int = 11,
    motion_steps: int = 15,
    engine: Optional[str] = None,
    shards: Optional[int] = None,
    progress: bool = True,
) -> Dict[str, object]:
    """The optimal design on grids of `param_steps` values per parameter over ±`spread`
    around Eq. 68 (widened to take in Eq. 102) and `motion_steps` values per active of the
    motion ranges, as ``hybrid optimize`` searches them.

    `engine`: ``None`` runs the search in this process on every core; ``"local"`` runs it in
    shards one after another (what a distributed run does, without the engine); ``"ray"``
    farms the shards out as Ray tasks, one core each, to the cluster ``ray.init()`` connects
    to (a local one when none is running). `shards`: how many per level (four per core of the
    engine by default).

    Returns ``{"params": {...}, "min_lower": w, "min_upper": w}``, the fields of
    ``hybrid optimize --json``'s ``best`` (``w_m`` in m, s, rad).
    """
    if engine is None:
        return _native.design_optimize(spread, param_steps, motion_steps)
    runners: Dict[str, Callable] = {"local": _run_local, "ray": _run_ray}
    if engine not in runners:
        raise ValueError(f"engine {engine!r}: one of None, 'local', 'ray'")
    run = runners[engine]
    count = int(shards) if shards is not None else 4 * _workers(engine)
    if count < 1:
        raise ValueError(f"shards {count}: at least 1")
    space = (float(spread), int(param_steps), int(motion_steps))
    _native.design_points(*space)  # the space's checks, before any task starts
    bar = _Progress(2 * count, progress)

    def level(lower: Optional[int], what: str) -> Tuple[int, float]:
        jobs = [(*space, k, count, lower) for k in range(count)]
        results = run(jobs, bar, what)
        parts = [(k, count, best, points) for k, (best, points) in enumerate(results)]
        best = _native.design_merge(parts, lower)
        if best is None:
            raise ValueError("the grid has no point")
        return best

    lower, _ = level(None, "lower level")
    upper, _ = level(lower, "upper level")
    return _native.design_result(*space, lower, upper)
