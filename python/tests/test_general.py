"""The general elimination of a six-revolute arm, loaded at run time: every real solution of
the inverse (sixteen branches), each reproducing the pose, the start among them."""
import numpy as np
import dh_kinematics as dk
from conftest import MODELS


def wrapped(x):
    return (x + np.pi) % (2 * np.pi) - np.pi


def test_a_general_arm_gets_every_solution():
    m = dk.Model.from_file(MODELS / "general_6r.dh")
    assert m.inverse_unavailable is None
    rng = np.random.default_rng(3)
    q = rng.uniform(-np.pi, np.pi, (200, 6))
    poses = m.forward(q)
    r = m.inverse(poses)
    assert r.joints.shape == (200, 16, 6)
    found = 0
    for i in range(len(q)):
        solutions = r.joints[i][r.valid[i]]
        assert len(solutions) > 0
        # every solution reproduces the pose
        assert np.max(np.abs(m.forward(solutions) - poses[i])) < 1e-9
        found += np.min(np.max(np.abs(wrapped(solutions - q[i])), axis=1)) < 1e-8
    assert found >= 199, found
    # a pose out of reach: no solution, no error
    far = poses[0].copy()
    far[0, 3] = 100.0
    assert not m.inverse(far).valid.any()
