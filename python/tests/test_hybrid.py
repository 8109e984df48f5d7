"""The article's manipulator, precompiled: Section 5.2's worked example and the round trip
through the inverse, J_eq and w_m, the classification."""

import numpy as np

import dh_kinematics as dk

# Eq. 69: the worked example's actives [theta2, L2..L6] (rad, cm), the article's input.
EQ69 = np.array([np.pi / 3, 49.0, 81.0, 60.0, 59.0, 70.0])


def test_the_worked_example_has_sixteen_solutions_that_close_the_loop():
    h = dk.Hybrid()
    r = h.forward(EQ69)
    assert r.joints.shape == (16, 6) and r.valid.sum() == 16
    poses = h.transform(r.joints)
    inv = h.inverse(poses)
    assert inv.actives.shape == (16, 16, 6)
    # each pose is reached again by a branch whose actives are Eq. 69's; the declared steps
    # give four branches, the other slots are absent
    assert all(h.INVERSE_STATUS[s] == "absent" for s in inv.status[:, 4:].ravel())
    assert not np.isnan(inv.actives[inv.valid]).any()
    for k in range(16):
        a = inv.actives[k][inv.valid[k]]
        assert np.min(np.max(np.abs(a - EQ69), axis=1)) < 1e-9


def test_batches_agree_with_single_rows():
    h = dk.Hybrid()
    batch = np.stack([EQ69, EQ69 + [0.01, 0.5, -0.5, 0.3, 0.2, -0.1]])
    b = h.forward(batch)
    assert b.joints.shape == (2, 16, 6)
    one = h.forward(batch[1])
    assert np.array_equal(b.joints[1], one.joints, equal_nan=True)
    assert [h.FORWARD_STATUS[s] for s in b.status[0]] == ["solved"] * 16


def test_j_eq_w_m_and_classify():
    h = dk.Hybrid()
    r = h.forward(EQ69)
    q = r.joints[r.valid]
    a = np.tile(EQ69, (len(q), 1))
    j, valid = h.j_eq(q, a)
    assert j.shape == (16, 6, 6) and valid.all()
    w, wvalid = h.w_m(q, a)
    assert wvalid.all()
    # w_m in m, s, rad is |det J_eq| in cm scaled by 100^5 / 100^3
    assert np.max(np.abs(w - np.abs(np.linalg.det(j)) * 1e4) / np.abs(w)) < 1e-9
    c = h.classify(q, a)
    assert c.factors.shape == (16, 9) and c.vanishing.shape == (16, 9)
    assert all(h.KINDS[k] is None for k in c.kind)
    # a leg of zero length makes det D vanish: type B
    a0 = a.copy()
    a0[:, 1] = 0.0  # L2, a leg
    assert all(h.KINDS[k] in ("B", "C") for k in h.classify(q, a0).kind)


def test_other_parameters_change_the_solutions():
    base, other = dk.Hybrid(), dk.Hybrid({"L1": 1.1 * dk.Hybrid.DEFAULTS["L1"]})
    a, b = base.forward(EQ69), other.forward(EQ69)
    assert not np.allclose(a.joints, b.joints, equal_nan=True)


def test_the_hybrid_loaded_at_run_time_computes_what_the_compiled_one_does():
    from conftest import MODELS

    m = dk.Model.from_file(MODELS / "hybrid.dh")
    h = dk.Hybrid()
    mech = m.mechanism
    assert mech is not None and m.closed_loop
    assert mech["active"] == h.ACTIVE and [s.text for s in mech["singularities"]] == h.SINGULARITY_TEXT
    assert [s.kind for s in mech["singularities"]] == h.SINGULARITY_TYPES
    r = h.forward(EQ69)
    q = r.joints[r.valid]
    a = np.tile(EQ69, (len(q), 1))
    # the loaded programs against the build step's compiled functions
    jeq, valid = m.j_eq(q, a)
    want, wvalid = h.j_eq(q, a)
    assert valid.all() and wvalid.all()
    assert np.max(np.abs(jeq - want) / (1 + np.abs(want))) < 1e-12
    f = m.singularity_factors(q)
    assert np.max(np.abs(f - h.classify(q, a).factors)) < 1e-10
    assert np.allclose(m.forward(q), h.transform(q), atol=1e-12)
    # the legs close: each leg's length from the joints is its active
    legs = m.leg_lengths(q)
    idx = [h.ACTIVE.index(l) for l in mech["legs"]]
    assert np.max(np.abs(legs - a[:, idx])) < 1e-9
    assert m.points(q).shape == (16, len(mech["points"]), 3)


def test_a_serial_chain_has_no_mechanism():
    from conftest import MODELS

    m = dk.Model.from_file(MODELS / "puma560.dh")
    assert m.mechanism is None
    import pytest

    with pytest.raises(ValueError, match="no legs"):
        m.jp(np.zeros(6))


def test_tracking_follows_each_mode_and_stops_at_a_type_a_singularity():
    h = dk.Hybrid()
    r = h.forward(EQ69)
    target = np.tile(EQ69 + [0.01, 0.2, -0.1, 0.0, 0.1, 0.0], (16, 1))
    t = h.forward_near(target, r.joints)
    assert t.valid.all() and (t.iterations <= 4).all()
    want = h.forward(target[0])
    assert np.max(np.abs(t.joints - want.joints)) < 1e-9  # each row stays in its mode
    at_singular = r.joints[0].copy()
    at_singular[3] = 0.0  # s_4 = 0, a type A factor
    s = h.forward_near(EQ69 + [0, 0, 0, 1e-6, 0, 0], at_singular)
    assert h.NEAR_STATUS[s.status] == "near_singular" and not s.valid
    assert np.isnan(s.joints).all()
