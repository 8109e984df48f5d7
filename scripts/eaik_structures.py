"""Which arms EAIK (pip `eaik`) knows a subproblem decomposition for: the tables of the
README's table of structures, as standard D-H (alpha, a, d), with `fixed_axes` for the
seven-joint arm's given joint.

    python scripts/eaik_structures.py
"""
import numpy as np
from eaik.IK_DH import DhRobot
pi = np.pi
arms = {
  "general 6R": (np.array([1.1,0.4,1.3,0.9,1.2,0.3]), np.array([0.1,0.5,0.25,0.12,0.08,0.05]), np.array([0.3,0.2,0.15,0.4,0.11,0.1]), None),
  "CRX-like offset wrist": (np.array([pi/2,0,pi/2,-pi/2,pi/2,0]), np.array([0,0.54,0,0.15,0,0]), np.array([0,0,0,0.54,0,0.16]), None),
  "Kinova Jaco (60 degree wrist)": (np.array([pi/2,pi,pi/2,pi/3,pi/3,pi]), np.array([0,0.41,0,0,0,0]), np.array([0.2755,0,-0.0098,-0.2502,-0.0858,-0.2116]), None),
  "PUMA 560": (np.array([pi/2,0,-pi/2,pi/2,-pi/2,0]), np.array([0,0.4318,0.0203,0,0,0]), np.array([0,0,0.15005,0.4318,0,0]), None),
  "iiwa, q3 given": (np.array([-pi/2, pi/2, pi/2, -pi/2, -pi/2, pi/2, 0]), np.zeros(7), np.array([0.36, 0, 0.42, 0, 0.4, 0, 0.126]), [(2, 0.5)]),
}
for name, (al, a, d, fixed) in arms.items():
    try:
        r = DhRobot(al, a, d, fixed_axes=fixed) if fixed else DhRobot(al, a, d)
        print(f"{name}: known decomposition {r.hasKnownDecomposition()}, family {r.getKinematicFamily()}")
    except Exception as e:
        print(f"{name}: {type(e).__name__}: {e}")
