"""The KUKA LBR iiwa 14 with its elbow roll q3 given, solved for all six other joints on the
same 1,000 poses by EAIK (pip `eaik`, its `fixed_axes`) and by this project's loaded model
(`generated/models/iiwa.dh`, `solve inverse { free q3; }`) through Python: time per pose,
solutions per pose, the largest pose error of any solution, and how often the start is found.

    OPENBLAS_NUM_THREADS=1 python scripts/seven_joint_peers.py

The compiled Rust inverse is timed by `cargo bench -p tests --bench arm_inverse -- iiwa`."""
import pathlib
import time

import numpy as np
import dh_kinematics as dk
from eaik.IK_DH import DhRobot

ROOT = pathlib.Path(__file__).resolve().parent.parent
model = dk.Model.from_file(ROOT / "generated/models/iiwa.dh")
d = np.array([0.36, 0, 0.42, 0, 0.4, 0, 0.126])
alpha = np.array([-np.pi / 2, np.pi / 2, np.pi / 2, -np.pi / 2, -np.pi / 2, np.pi / 2, 0])
q3 = 0.5
robot = DhRobot(alpha, np.zeros(7), d, fixed_axes=[(2, q3)])

rng = np.random.default_rng(1)
q = rng.uniform(-2.9, 2.9, (1000, 7))
q[:, 2] = q3
poses = model.forward(q)
assert np.max(np.abs(robot.fwdKin(q[0]) - poses[0])) < 1e-12, "the two tables differ"


def wrapped(x):
    return (x + np.pi) % (2 * np.pi) - np.pi


def report(name, seconds, solutions):
    counts = [len(s) for s in solutions]
    errors = [np.max(np.abs(model.forward(s) - poses[i])) for i, s in enumerate(solutions) if len(s)]
    found = sum(
        1 for i, s in enumerate(solutions) if len(s) and np.min(np.max(np.abs(wrapped(s - q[i])), axis=1)) < 1e-8
    )
    print(
        f"{name}: {seconds / len(q) * 1e6:.2f} us per pose, {np.mean(counts):.2f} solutions per pose, "
        f"largest pose error {max(errors):.1e}, start found in {found} of {len(q)}"
    )


# EAIK: one call per pose (its API); its solutions with the fixed joint put back in
t0 = time.perf_counter()
results = [robot.IK(t) for t in poses]
eaik_time = time.perf_counter() - t0
eaik_solutions = []
for res in results:
    sols = [s for s, ls in zip(res.Q, res.is_LS) if not ls]
    eaik_solutions.append(np.array(sols).reshape(-1, 7) if sols else np.zeros((0, 7)))
report("EAIK (fixed_axes)", eaik_time, eaik_solutions)

# this project: one batch call
given = q[:, 2:3]
model.inverse(poses[:10], given=given[:10])  # warm
t0 = time.perf_counter()
r = model.inverse(poses, given=given)
ours_time = time.perf_counter() - t0
ours = [r.joints[i][r.valid[i]] for i in range(len(q))]
report("dh_kinematics (batch)", ours_time, ours)
t0 = time.perf_counter()
for i in range(len(q)):
    model.inverse(poses[i], given=given[i])
report("dh_kinematics (one call per pose)", time.perf_counter() - t0, ours)
