#!/usr/bin/env python3
"""The SCARA's inverse (generated/models/scara.dh, position and yaw) beside its peers, in one
run on the same poses: the derived closed form (tests/examples/task_ik_timing.rs, all
branches), Robotics Toolbox's masked numeric IK (`ik_LM(T, mask=[1,1,1,0,0,1])`, one
solution from a start 0.3 rad away and from zeros) and EAIK, where it takes the chain.

Needs a Python with `roboticstoolbox-python` and `eaik` (PyPI):
    python3 -m venv /tmp/peers && /tmp/peers/bin/pip install roboticstoolbox-python eaik
    /tmp/peers/bin/python scripts/task_ik_peers.py [POSES]
"""
import math
import os
import subprocess
import sys
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# scara.dh's defaults: d1, a1, a2, d4
D1, A1, A2, D4 = 0.2, 0.325, 0.275, 0.05


def derived(qs):
    """Our poses and solution counts, and the time per pose of all branches."""
    text = "\n".join(" ".join(repr(x) for x in q) for q in qs) + "\n"
    run = subprocess.run(
        ["cargo", "run", "--quiet", "--release", "-p", "tests", "--example", "task_ik_timing"],
        input=text, capture_output=True, text=True, cwd=ROOT, check=True)
    poses, counts, per_pose = [], [], None
    for line in run.stdout.splitlines():
        words = line.split()
        if words[0] == "pose":
            poses.append(np.array([float(w) for w in words[1:17]]).reshape(4, 4))
            counts.append(int(words[18]))
        elif words[0] == "time":
            per_pose = float(words[1])
    return poses, counts, per_pose


def controlled_error(t, want):
    """The largest difference in position and in the x axis's azimuth (in radians)."""
    dp = np.abs(t[:3, 3] - want[:3, 3]).max()
    yaw = math.atan2(t[1, 0], t[0, 0]) - math.atan2(want[1, 0], want[0, 0])
    return max(dp, abs(math.remainder(yaw, 2 * math.pi)))


def toolbox(qs, poses):
    import roboticstoolbox as rtb
    robot = rtb.DHRobot([
        rtb.RevoluteDH(d=D1, a=A1),
        rtb.RevoluteDH(a=A2, alpha=math.pi),
        rtb.PrismaticDH(qlim=[0.0, 0.3]),
        rtb.RevoluteDH(d=D4),
    ], name="Scara")
    agree = max(np.abs(robot.fkine(q).A - t).max() for q, t in zip(qs, poses))
    print(f"Robotics Toolbox {rtb.__version__}: its forward kinematics agrees to {agree:.1e}")
    mask = [1, 1, 1, 0, 0, 1]
    starts = [("a start 0.3 rad (0.03 m) away", lambda q: q + np.array([0.3, 0.3, 0.03, 0.3])),
              ("zeros", lambda q: np.zeros(4))]
    # its default tolerance (on the weighted residual), and a tight one for the accuracy
    for name, start in starts:
        for tol in [None, 1e-14]:
            options = {} if tol is None else {"tol": tol}
            found, near, elapsed, errors = 0, 0, 0.0, []
            for q, t in zip(qs, poses):
                q0 = start(np.array(q))
                begin = time.perf_counter()
                sol = robot.ik_LM(t, q0=q0, mask=mask, **options)
                elapsed += time.perf_counter() - begin
                if sol.success:
                    error = controlled_error(robot.fkine(sol.q).A, t)
                    errors.append(error)
                    found += error < 1e-9
                    near += np.abs(np.array(sol.q) - q).max() < 1e-6
            median = np.median(errors) if errors else float("nan")
            print(f"  ik_LM, masked, from {name}, tol {'default' if tol is None else tol}: "
                  f"{elapsed / len(qs) * 1e6:.1f} us per pose, {len(errors)}/{len(qs)} converged "
                  f"(median error in the task {median:.1e}), {found} to 1e-9, {near} the start "
                  f"to 1e-6")


def eaik_try():
    import subprocess as sp
    # EAIK's DH interface has no prismatic joint; a 4R chain of the SCARA's rotations (the
    # quill as a fixed row) is tried in a child process, which the library may crash
    code = ("import numpy as np\nfrom eaik.IK_DH import DhRobot\n"
            f"bot = DhRobot(np.array([0, np.pi, 0, 0]), np.array([{A1}, {A2}, 0, 0]), "
            f"np.array([{D1}, 0, 0.1, {D4}]))\nprint(bot.hasKnownDecomposition())\n")
    run = sp.run([sys.executable, "-c", code], capture_output=True, text=True)
    if run.returncode == 0:
        print(f"EAIK: a 4R chain of the SCARA's rotations: known decomposition {run.stdout.strip()}")
    else:
        print(f"EAIK: its DH interface has no prismatic joint, and a 4R chain of the SCARA's "
              f"rotations ends the process (exit {run.returncode}: "
              f"{'segmentation fault' if run.returncode == -11 else run.stderr.strip()[-200:]})")


def main():
    count = int(sys.argv[1]) if len(sys.argv) > 1 else 1000
    rng = np.random.default_rng(1)
    qs = [[rng.uniform(-math.pi, math.pi), rng.uniform(-math.pi, math.pi),
           rng.uniform(0.0, 0.3), rng.uniform(-math.pi, math.pi)] for _ in range(count)]
    poses, counts, per_pose = derived(qs)
    print(f"derived (scara.dh): {per_pose * 1e6:.3f} us per pose, all branches, "
          f"{sum(counts) / len(counts):.2f} solutions per pose on {count} poses")
    toolbox(qs, poses)
    eaik_try()


if __name__ == "__main__":
    main()
