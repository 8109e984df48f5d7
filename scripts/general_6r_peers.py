"""The general six-revolute arm (`generated/models/general_6r.dh`) solved for all solutions on
the same 1,000 poses by IK-Geo (pip `ik-geo`, its `gen_six_dof`: a 2-D search), by EAIK
(pip `eaik`, which has no decomposition for it), by this project's loaded model through Python
(`dh_kinematics`) and by its compiled inverse (the elimination to degree 16, timed by
`cargo run --release -p tests --example general_peers`):
time per pose, solutions per pose, how often the start is found and the largest pose error.

    python scripts/general_6r_peers.py
"""
import json
import pathlib
import subprocess
import time

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parent.parent
# the table of general_6r.dh: theta = q, d, a, alpha (standard D-H)
d = np.array([0.33, 0.09, 0.05, 0.38, 0.04, 0.08])
a = np.array([0.12, 0.41, 0.07, 0.05, 0.06, 0.03])
alpha = np.array([1.2, 0.3, -1.1, 1.3, -1.4, 0.2])


def dh(theta, d, a, alpha):
    ct, st, ca, sa = np.cos(theta), np.sin(theta), np.cos(alpha), np.sin(alpha)
    return np.array([[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st], [0, sa, ca, d], [0, 0, 0, 1]])


def frames(q):
    out = [np.eye(4)]
    for k in range(6):
        out.append(out[-1] @ dh(q[k], d[k], a[k], alpha[k]))
    return out


def forward(q):
    return frames(q)[-1]


# IK-Geo's product of exponentials: joint k turns about z of frame k-1 through its origin, at
# the zero configuration; the end frame's rotation there is R0, which IK-Geo's poses leave out
zero = frames(np.zeros(6))
h = np.array([zero[k][:3, 2] for k in range(6)])
points = [zero[k][:3, 3] for k in range(6)] + [zero[6][:3, 3]]
p = np.array([points[0]] + [points[k + 1] - points[k] for k in range(6)])
R0 = zero[6][:3, :3]

rng = np.random.default_rng(1)
q = rng.uniform(-np.pi, np.pi, (1000, 6))
poses = [forward(x) for x in q]


def wrapped(x):
    return (x + np.pi) % (2 * np.pi) - np.pi


def report(name, seconds, solutions):
    counts = [len(s) for s in solutions]
    errors = [np.max(np.abs(forward(x) - poses[i])) for i, s in enumerate(solutions) for x in s]
    exact = sum(e < 1e-9 for e in errors)
    found = sum(
        1 for i, s in enumerate(solutions) if len(s) and min(np.max(np.abs(wrapped(np.array(x) - q[i]))) for x in s) < 1e-6
    )
    print(
        f"{name}: {seconds * 1e6:.1f} us per pose, {np.mean(counts):.2f} solutions returned per pose, "
        f"{exact / len(poses):.2f} reproducing the pose to 1e-9, starts found to 1e-6 {found} / {len(poses)}, "
        f"median pose error {np.median(errors) if errors else float('nan'):.1e}"
    )


try:
    import ik_geo

    robot = ik_geo.Robot.gen_six_dof(h, p)
    started = time.perf_counter()
    # the binding takes (and its forward_kinematics returns) the rotation as its columns' list
    raw = [robot.get_ik((t[:3, :3] @ R0.T).T, t[:3, 3]) for t in poses]
    seconds = (time.perf_counter() - started) / len(poses)
    # every solution returned, least-squares ones (flagged) included
    solutions = [[np.array(x) for x, ls in r] for r in raw]
    report("IK-Geo (pip ik-geo, gen_six_dof)", seconds, solutions)
except ImportError as e:
    print(f"IK-Geo: not installed ({e})")

try:
    from eaik.IK_DH import DhRobot

    r = DhRobot(alpha, a, d)
    print(f"EAIK (pip eaik): known decomposition {r.hasKnownDecomposition()}")
except Exception as e:  # EAIK refuses the arm at construction or when asked
    print(f"EAIK (pip eaik): {type(e).__name__}: {e}")

try:
    import dh_kinematics as dk

    model = dk.Model.from_file(ROOT / "generated/models/general_6r.dh")
    assert np.max(np.abs(model.forward(q[:5]) - np.array(poses[:5]))) < 1e-12, "the two tables differ"
    model.inverse(np.array(poses[:10]))  # warm
    started = time.perf_counter()
    r = model.inverse(np.array(poses))
    seconds = (time.perf_counter() - started) / len(poses)
    report("this project through Python (the loaded model, one batch call)", seconds, [r.joints[i][r.valid[i]] for i in range(len(q))])
except ImportError as e:
    print(f"dh_kinematics: not installed ({e})")

lines = "\n".join(" ".join(repr(float(v)) for v in x) for x in q)
out = subprocess.run(
    ["cargo", "run", "--quiet", "--release", "-p", "tests", "--example", "general_peers"],
    input=lines, capture_output=True, text=True, cwd=ROOT, check=True,
).stdout
ours = json.loads(out)
print(
    f"this project (compiled, elimination to degree 16): {ours['seconds_per_pose'] * 1e6:.1f} us per pose, "
    f"{ours['solutions_per_pose']:.2f} solutions per pose (each reproducing the pose to 1e-9), "
    f"starts found to 1e-8 {ours['starts_found']} / {ours['poses']}, "
    f"largest pose error {ours['largest_pose_error']:.1e}"
)
