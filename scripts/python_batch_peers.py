#!/usr/bin/env python3
"""Batch forward kinematics and Jacobian of the PUMA 560 through Python, side by side in one
run on the same configurations: the `dh_kinematics` package (the model derived at run time,
its programs interpreted over the batch), the build step's compiled Rust
(tests/examples/batch_fk_timing.rs) and Robotics Toolbox for Python (`fkine`, `jacob0`, on
the same table built as its `DHRobot`). Also the first call of a model loaded
at run time (derivation and program compilation, then one forward kinematics).

Needs a Python with the package, NumPy and `roboticstoolbox-python`:
    python3 -m venv /tmp/peers && /tmp/peers/bin/pip install ./python roboticstoolbox-python
    OPENBLAS_NUM_THREADS=1 /tmp/peers/bin/python scripts/python_batch_peers.py [N]
"""
import os
import subprocess
import sys
import time

import numpy as np

import dh_kinematics as dk

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MODEL = os.path.join(ROOT, "generated", "models", "puma560.dh")


def best(f, reps):
    """The best of five runs of `reps` calls, in seconds a call."""
    out = []
    for _ in range(5):
        t = time.perf_counter()
        for _ in range(reps):
            f()
        out.append((time.perf_counter() - t) / reps)
    return min(out)


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 10_000
    q = np.random.default_rng(7).uniform(-np.pi, np.pi, (n, 6))

    t0 = time.perf_counter()
    m = dk.Model.from_file(MODEL)
    m.forward(q[0])
    first = time.perf_counter() - t0
    print(f"first call (derivation, programs, one forward): {first * 1e3:.1f} ms")

    ours_t = best(lambda: m.forward(q), 20) / n
    ours_j = best(lambda: m.jacobian(q), 20) / n
    print(f"dh_kinematics  forward  {ours_t * 1e9:8.1f} ns/pose   jacobian {ours_j * 1e9:8.1f} ns/pose")

    text = "\n".join(" ".join(f"{x:.17g}" for x in row) for row in q) + "\n"
    run = subprocess.run(
        ["cargo", "run", "--quiet", "--release", "-p", "tests", "--example", "batch_fk_timing", "20"],
        input=text, capture_output=True, text=True, cwd=ROOT, check=True)
    rust = {w[0]: float(w[1]) * 1e-9 for w in (l.split() for l in run.stdout.splitlines()) if w[0] in ("transform", "jacobian")}
    print(f"compiled Rust  forward  {rust['transform'] * 1e9:8.1f} ns/pose   jacobian {rust['jacobian'] * 1e9:8.1f} ns/pose")
    print(f"  ratio        forward  {ours_t / rust['transform']:8.2f}x         jacobian {ours_j / rust['jacobian']:8.2f}x")

    try:
        import roboticstoolbox as rtb
    except ImportError:
        print("Robotics Toolbox not installed: pip install roboticstoolbox-python")
        return
    # puma560.dh's table (distal: theta, d, a, alpha), built in Robotics Toolbox's own terms
    a2, a3, d3, d4 = 0.4318, 0.0203, 0.15005, 0.4318
    pi2 = np.pi / 2
    robot = rtb.DHRobot([
        rtb.RevoluteDH(d=0, a=0, alpha=pi2),
        rtb.RevoluteDH(d=0, a=a2, alpha=0),
        rtb.RevoluteDH(d=d3, a=a3, alpha=-pi2),
        rtb.RevoluteDH(d=d4, a=0, alpha=pi2),
        rtb.RevoluteDH(d=0, a=0, alpha=-pi2),
        rtb.RevoluteDH(d=0, a=0, alpha=0),
    ], name="puma560.dh")
    k = min(n, 1000)
    t = time.perf_counter()
    ts = robot.fkine(q[:k])
    rtb_t = (time.perf_counter() - t) / k
    t = time.perf_counter()
    js = [robot.jacob0(x) for x in q[:k]]
    rtb_j = (time.perf_counter() - t) / k
    print(f"Robotics Toolbox fkine  {rtb_t * 1e9:8.1f} ns/pose   jacob0   {rtb_j * 1e9:8.1f} ns/pose  ({k} poses)")
    print(f"  we are       forward  {rtb_t / ours_t:8.0f}x faster jacobian {rtb_j / ours_j:8.0f}x faster")
    ours = m.forward(q[:k])
    theirs = np.stack([x.A for x in ts])
    print(f"  largest difference of the transforms: {np.max(np.abs(ours - theirs)):.1e}")
    # Robotics Toolbox's rows are [v; omega], ours [omega; v]
    theirs_j = np.stack(js)[:, [3, 4, 5, 0, 1, 2], :]
    print(f"  largest difference of the Jacobians:  {np.max(np.abs(m.jacobian(q[:k]) - theirs_j)):.1e}")


if __name__ == "__main__":
    main()
