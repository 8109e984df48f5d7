"""The design sweep in shards: in this process, and on a real local Ray cluster of two
workers, against the single-process run and the `hybrid optimize` command."""

import json
import os
import subprocess

import pytest

import dh_kinematics as dk
from conftest import ROOT

GRID = {"param_steps": 3, "motion_steps": 4}


def cli_best():
    """`hybrid optimize --json`'s optimum on the same grid (HYBRID names the binary)."""
    args = ["optimize", "--param-steps", "3", "--motion-steps", "4", "--json"]
    binary = os.environ.get("HYBRID")
    cmd = [binary, *args] if binary else ["cargo", "run", "--quiet", "--release", "--bin", "hybrid", "--", *args]
    out = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, check=True)
    return json.loads(out.stdout)["best"]


def test_shards_in_this_process_equal_the_single_run():
    single = dk.optimize(**GRID)
    for shards in (1, 2, 7, 500):  # more shards than grid points leaves some empty
        assert dk.optimize(**GRID, engine="local", shards=shards, progress=False) == single


def test_a_ray_cluster_of_two_workers_equals_the_single_run_and_the_cli():
    import ray

    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        assert ray.cluster_resources()["CPU"] == 2
        got = dk.optimize(**GRID, engine="ray", progress=False)  # 4 shards a worker
        assert got == dk.optimize(**GRID)
        assert got == cli_best()
    finally:
        ray.shutdown()


def test_bad_arguments():
    with pytest.raises(ValueError, match="engine"):
        dk.optimize(**GRID, engine="spark")
    with pytest.raises(ValueError, match="spread"):
        dk.optimize(spread=1.5, engine="local")
    with pytest.raises(ValueError, match="between 1 and 200"):
        dk.optimize(param_steps=0)
    with pytest.raises(ValueError, match="shards"):
        dk.optimize(**GRID, engine="local", shards=0)
    with pytest.raises(ValueError):
        dk._native.design_shard(0.3, 3, 4, 3, 3)
    with pytest.raises(ValueError, match="missing"):
        dk._native.design_merge([(0, 2, None, 0)])
