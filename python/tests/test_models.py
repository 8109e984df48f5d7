"""Models loaded at run time: their functions against independent NumPy references, their
formulas through SymPy, URDF against the model file, and bad input."""

import threading

import numpy as np
import pytest

import dh_kinematics as dk
from conftest import MODELS

RNG = np.random.default_rng(20261224)

# The PUMA 560's table as `puma560.dh` declares it (distal: theta, d, a, alpha), for a
# reference written with nothing but NumPy.
PUMA = {"a2": 0.4318, "a3": 0.0203, "d3": 0.15005, "d4": 0.4318}


def dh(theta, d, a, alpha):
    ct, st, ca, sa = np.cos(theta), np.sin(theta), np.cos(alpha), np.sin(alpha)
    return np.array(
        [[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st], [0, sa, ca, d], [0, 0, 0, 1]]
    )


def puma_reference(q, p=PUMA):
    rows = [
        (q[0], 0, 0, np.pi / 2),
        (q[1], 0, p["a2"], 0),
        (q[2], p["d3"], p["a3"], -np.pi / 2),
        (q[3], p["d4"], 0, np.pi / 2),
        (q[4], 0, 0, -np.pi / 2),
        (q[5], 0, 0, 0),
    ]
    t = np.eye(4)
    for r in rows:
        t = t @ dh(*r)
    return t


def test_forward_equals_the_product_of_dh_matrices(puma):
    q = RNG.uniform(-np.pi, np.pi, (1000, 6))
    t = puma.forward(q)
    assert t.shape == (1000, 4, 4)
    ref = np.stack([puma_reference(x) for x in q])
    assert np.max(np.abs(t - ref)) < 1e-14
    # one row in, one matrix out; other parameters are used
    p = {"a2": 0.5, "d4": 0.3}
    assert np.max(np.abs(puma.forward(q[0], p) - puma_reference(q[0], {**PUMA, **p}))) < 1e-14


def test_jacobian_matches_central_differences(puma):
    q = RNG.uniform(-np.pi, np.pi, (200, 6))
    j = puma.jacobian(q)
    assert j.shape == (200, 6, 6)
    h = 1e-6
    for k in range(6):
        dq = np.zeros(6)
        dq[k] = h
        tp, tm = puma.forward(q + dq), puma.forward(q - dq)
        v = (tp[:, :3, 3] - tm[:, :3, 3]) / (2 * h)
        dr = (tp[:, :3, :3] - tm[:, :3, :3]) / (2 * h)
        # omega from dR R^T (skew)
        w = np.einsum("nij,nkj->nik", dr, puma.forward(q)[:, :3, :3])
        omega = np.stack([w[:, 2, 1], w[:, 0, 2], w[:, 1, 0]], axis=1)
        assert np.max(np.abs(j[:, 3:, k] - v)) < 1e-7
        assert np.max(np.abs(j[:, :3, k] - omega)) < 1e-7


def test_determinant_factors_multiply_to_det_j(puma):
    q = RNG.uniform(-np.pi, np.pi, (500, 6))
    d = puma.determinant
    assert d is not None and d["proved"]
    assert any(f.text == "sin(q_5)" for f in d["factors"])  # the wrist singularity
    assert puma.det_factors(q).shape == (500, len(d["factors"]))
    ref = np.linalg.det(puma.jacobian(q))
    assert np.max(np.abs(puma.det(q) - ref) / (1 + np.abs(ref))) < 1e-12
    w = puma.manipulability(q)
    assert w.shape == (500,)
    assert np.max(np.abs(w - np.abs(ref))) < 1e-12
    # on the wrist singularity the factor and w vanish
    s = q[:5].copy()
    s[:, 4] = 0.0
    assert np.max(np.abs(puma.manipulability(s))) < 1e-12


def test_sympy_source_of_every_formula_evaluates_to_the_programs(puma):
    import sympy
    q = RNG.uniform(-np.pi, np.pi, 6)
    values = dict(zip(puma.joints, q), **PUMA)
    t, j = puma.forward(q), puma.jacobian(q)
    for r in range(3):
        for c in range(4):
            e = puma.sympy(f"T{r + 1}{c + 1}")
            assert abs(float(e.evalf(subs={sympy.Symbol(k, real=True): v for k, v in values.items()})) - t[r, c]) < 1e-12
    for r in range(6):
        for c in range(6):
            e = puma.sympy(f"J{r + 1}{c + 1}")
            got = float(e.evalf(subs={sympy.Symbol(k, real=True): v for k, v in values.items()}))
            assert abs(got - j[r, c]) < 1e-12
    text, latex = puma.formulas("text"), puma.formulas("latex")
    assert set(text) == set(latex) == set(puma.formulas("sympy"))
    assert "\\cos" in latex["T11"] or "c_{" in latex["T11"]


def test_a_keyword_named_parameter_reaches_sympy():
    import sympy
    m = dk.Model.from_text(
        "chain K { convention: distal; columns: theta, d, a, alpha; parameters { lambda = 2 } "
        "joints { revolute q1; } table { q1, 0, lambda, 0; } }"
    )
    e = m.sympy("T14")
    assert e.free_symbols == {sympy.Symbol("lambda_", real=True), sympy.Symbol("q1", real=True)}
    assert abs(m.forward([0.3])[0, 3] - 2 * np.cos(0.3)) < 1e-15


def test_urdf_chain_equals_the_model_file():
    from_urdf = dk.Model.from_urdf(MODELS / "ur5.urdf", "base_link", "ee_link", name="Ur5")
    from_file = dk.Model.from_file(MODELS / "ur5_urdf.dh")
    assert from_urdf.joints == from_file.joints
    q = RNG.uniform(-np.pi, np.pi, (300, 6))
    # the model file snaps 1.570796 to pi/2, so they agree to the snap
    assert np.max(np.abs(from_urdf.forward(q) - from_file.forward(q))) < 1e-5
    assert np.max(np.abs(from_urdf.jacobian(q) - from_file.jacobian(q))) < 1e-5


def test_prismatic_and_fewer_joints():
    scara = dk.Model.from_file(MODELS / "scara.dh")
    n = len(scara.joints)
    assert n == 4 and not all(scara.revolute)
    q = RNG.uniform(-1, 1, (50, n))
    j = scara.jacobian(q)
    assert j.shape == (50, 6, 4)
    w = scara.manipulability(q)
    jt = np.swapaxes(j, 1, 2)
    assert np.max(np.abs(w - np.sqrt(np.linalg.det(jt @ j)))) < 1e-12


def test_empty_batches_and_large_batches(puma):
    assert puma.forward(np.zeros((0, 6))).shape == (0, 4, 4)
    q = RNG.uniform(-np.pi, np.pi, (100_003, 6))  # not a whole number of blocks
    t = puma.forward(q)
    assert np.max(np.abs(t[-1] - puma_reference(q[-1]))) < 1e-14


def test_two_threads_share_a_model(puma):
    q = RNG.uniform(-np.pi, np.pi, (20_000, 6))
    want = puma.jacobian(q)
    results = [None, None]

    def work(i):
        results[i] = puma.jacobian(q)

    threads = [threading.Thread(target=work, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert all(np.array_equal(r, want) for r in results)


def test_load_time_of_the_puma_is_recorded(puma):
    # not a time assertion: the functions' operation counts, which are deterministic
    assert puma.functions["transform"] > 0 and puma.functions["jacobian"] > 0


def wrapped(d, revolute):
    """Joint differences, angles wrapped into (-pi, pi]."""
    d = np.asarray(d, dtype=float).copy()
    r = np.asarray(revolute)
    d[..., r] = (d[..., r] + np.pi) % (2 * np.pi) - np.pi
    return d


@pytest.mark.parametrize("name", ["puma560.dh", "stanford.dh", "scara.dh", "palletizer.dh"])
def test_the_inverse_of_a_loaded_arm_finds_the_start_and_reproduces_the_pose(name):
    m = dk.Model.from_file(MODELS / name)
    assert m.inverse_task is not None and m.inverse_unavailable is None
    n = len(m.joints)
    q = RNG.uniform(-2, 2, (1000, n))
    t = m.forward(q)
    r = m.inverse(t)
    assert r.joints.shape[:2] == r.status.shape and r.joints.shape[2] == n
    found = 0
    for i in range(len(q)):
        sols = r.joints[i][r.valid[i]]
        assert not np.isnan(sols).any()
        if len(sols) and np.min(np.max(np.abs(wrapped(sols - q[i], m.revolute)), axis=1)) < 1e-8:
            found += 1
        # every solution reaches the controlled part of the pose (a full pose for six joints)
        back = m.forward(sols) if len(sols) else np.zeros((0, 4, 4))
        if n == 6:
            assert np.max(np.abs(back - t[i]), initial=0.0) < 1e-9
        else:
            assert np.max(np.abs(back[:, :3, 3] - t[i][:3, 3]), initial=0.0) < 1e-9
    assert found >= 999, found


def test_the_loaded_puma_has_all_eight_branches_and_names_the_others():
    m = dk.Model.from_file(MODELS / "puma560.dh")
    q = np.array([0.3, -0.4, 0.5, 0.6, 0.7, 0.8])
    r = m.inverse(m.forward(q))
    assert r.joints.shape == (8, 6) and r.valid.all()
    assert [m.INVERSE_STATUS[s] for s in r.status] == ["solved"] * 8
    far = np.eye(4)
    far[0, 3] = 10.0  # out of reach
    r = m.inverse(far)
    assert not r.valid.any() and all(m.INVERSE_STATUS[s] == "infeasible" for s in r.status)
    bent = np.eye(4)
    bent[0, 1] = 0.5
    with pytest.raises(ValueError, match="rigid"):
        m.inverse(bent)


def test_a_loaded_chain_without_an_inverse_says_why():
    m = dk.Model.from_text(
        "chain P { convention: distal; columns: theta, d, a, alpha; parameters { a1 = 1, a2 = 1 } "
        "joints { revolute q1, q2; } table { q1, 0, a1, 0; q2, 0, a2, 0; } }"
    )
    assert m.inverse_task is None and "six joints or a declared task" in m.inverse_unavailable
    with pytest.raises(ValueError, match="no inverse"):
        m.inverse(np.eye(4))


def test_uncontrolled_parts_of_the_pose_are_accepted_on_request():
    m = dk.Model.from_file(MODELS / "five_axis.dh")
    q = RNG.uniform(-2, 2, (200, 5))
    t = m.forward(q)
    strict, loose = m.inverse(t), m.inverse(t, accept_uncontrolled=True)
    assert loose.valid.sum() > strict.valid.sum()
    assert (loose.valid | ~strict.valid).all()  # strict solutions stay solutions


def test_a_loaded_3rpr_gets_its_chain_s_inverse_and_its_legs():
    m = dk.Model.from_text(
        """chain Planar3Rpr {
            convention: distal; columns: theta, d, a, alpha;
            parameters { a2x = 10, a3x = 4, a3y = 9, b2x = 5, b3x = 2, b3y = 4 }
            joints { prismatic x, y; revolute phi; }
            base: roty(pi/2);
            table { 0, x, 0, -pi/2; pi/2, y, 0, -pi/2; phi, 0, 0, 0; }
            points { A1 in base = [0, 0, 0]; A2 in base = [a2x, 0, 0]; A3 in base = [a3x, a3y, 0];
                     B1 in end = [0, 0, 0]; B2 in end = [b2x, 0, 0]; B3 in end = [b3x, b3y, 0]; }
            legs { r1 = B1 - A1; r2 = B2 - A2; r3 = B3 - A3; }
            active { r1, r2, r3 }
            solve inverse;
        }"""
    )
    assert m.closed_loop and m.mechanism["legs"] == ["r1", "r2", "r3"]
    q = np.column_stack([RNG.uniform(2, 8, 300), RNG.uniform(2, 8, 300), RNG.uniform(-3, 3, 300)])
    r = m.inverse(m.forward(q))
    for i in range(len(q)):
        sols = r.joints[i][r.valid[i]]
        assert len(sols) >= 1
        assert np.max(np.abs(m.leg_lengths(sols) - m.leg_lengths(q[i]))) < 1e-9


PANDA = """chain Panda {
    convention: proximal;
    columns: a, alpha, d, theta;
    joints { revolute q1, q2, q3, q4, q5, q6, q7; }
    table {
        0, 0, 0.333, q1; 0, -pi/2, 0, q2; 0, pi/2, 0.316, q3; 0.0825, pi/2, 0, q4;
        -0.0825, -pi/2, 0.384, q5; 0, pi/2, 0, q6; 0.088, pi/2, 0, q7;
    }
    tool: trans(0, 0, 0.107);
    solve inverse { free q7; }
}"""


def test_a_seven_joint_arm_given_its_last_joint_solves_for_the_other_six():
    m = dk.Model.from_text(PANDA)
    assert m.given_joints == ["q7"] and m.inverse_task == "position + orientation"
    q = RNG.uniform(-2.8, 2.8, (1000, 7))
    t = m.forward(q)
    r = m.inverse(t, given=q[:, 6:])
    assert r.joints.shape == (1000, 8, 7)
    found = 0
    for i in range(len(q)):
        sols = r.joints[i][r.valid[i]]
        assert (sols[:, 6] == q[i, 6]).all()  # the given joint is kept
        back = m.forward(sols) if len(sols) else np.zeros((0, 4, 4))
        assert np.max(np.abs(back - t[i]), initial=0.0) < 1e-9
        if len(sols) and np.min(np.max(np.abs(wrapped(sols - q[i], m.revolute)), axis=1)) < 1e-8:
            found += 1
    assert found >= 990, found
    # one pose, one value
    one = m.inverse(t[0], given=q[0, 6:])
    assert one.joints.shape == (8, 7)
    with pytest.raises(ValueError, match="given joints"):
        m.inverse(t)
    with pytest.raises(ValueError, match="rows"):
        m.inverse(t, given=q[:10, 6:])
    puma = dk.Model.from_file(MODELS / "puma560.dh")
    with pytest.raises(ValueError, match="no given joints"):
        puma.inverse(np.eye(4), given=[0.0])


def test_a_loaded_mechanism_of_limbs_refuses_an_inverse_it_does_not_have():
    # its pose chain's inverse would give the platform's coordinates, not the shoulders
    m = dk.Model.from_file(MODELS / "delta.dh")
    assert m.closed_loop and m.mechanism is None
    with pytest.raises(ValueError, match="limbs and rods is not loaded at run time"):
        m.inverse(np.eye(4)[None])
    # the pose chain itself is there: the platform's translation
    t = m.forward(np.array([[1.0, -2.0, -700.0]]))
    assert np.allclose(t[0][:3, 3], [1.0, -2.0, -700.0])
