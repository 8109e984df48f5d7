"""Bad input: every case is a Python exception that names what is wrong."""

import numpy as np
import pytest

import dh_kinematics as dk
from conftest import MODELS


def test_a_malformed_declaration_names_its_line_and_column():
    with pytest.raises(dk.DeclarationError) as e:
        dk.Model.from_text("chain A {\n  convention: sideways;\n}")
    assert e.value.line == 2 and e.value.column > 1
    assert "<text>:2:" in str(e.value)
    assert isinstance(e.value, ValueError)


def test_a_malformed_file_names_the_file(tmp_path):
    f = tmp_path / "bad.dh"
    f.write_text("chain B { joints { revolute q1 } }")
    with pytest.raises(dk.DeclarationError) as e:
        dk.Model.from_file(f)
    assert str(f) in str(e.value)


def test_a_missing_file_is_an_os_error(tmp_path):
    with pytest.raises(OSError):
        dk.Model.from_file(tmp_path / "none.dh")
    with pytest.raises(OSError):
        dk.Model.from_file(tmp_path)  # a folder


def test_a_megabyte_of_text_is_an_error_not_a_crash():
    with pytest.raises(dk.DeclarationError):
        dk.Model.from_text("chain C { " + "(" * 1_000_000)


def test_urdf_errors():
    with pytest.raises(dk.DeclarationError) as e:
        dk.Model.from_urdf(MODELS / "ur5.urdf", "base_link", "no_such_link")
    assert "no_such_link" in str(e.value)
    with pytest.raises(ValueError):
        dk.Model.from_urdf(MODELS / "ur5.urdf", 'base" } chain X {', "ee_link")
    with pytest.raises(ValueError):
        dk.Model.from_urdf(MODELS / "ur5.urdf", "base_link", "ee_link", name="A { }")


def test_wrong_shapes_dtypes_and_values(puma):
    with pytest.raises(ValueError, match=r"\(N, 6\)"):
        puma.forward(np.zeros((3, 5)))
    with pytest.raises(ValueError):
        puma.forward(np.zeros((2, 3, 6)))
    with pytest.raises(TypeError, match="dtype"):
        puma.forward(np.array(["a"] * 6))
    with pytest.raises(TypeError):
        puma.forward(np.zeros(6, dtype=complex))
    q = np.zeros((4, 6))
    q[2, 3] = np.nan
    with pytest.raises(ValueError, match=r"joints\[2, 3\] is NaN"):
        puma.forward(q)
    q[2, 3] = np.inf
    with pytest.raises(ValueError, match="inf"):
        puma.jacobian(q)
    with pytest.raises(KeyError):
        puma.forward(np.zeros(6), {"a9": 1.0})
    with pytest.raises(ValueError, match="finite"):
        puma.forward(np.zeros(6), {"a2": float("nan")})
    with pytest.raises(KeyError):
        puma.evaluate("no_function", np.zeros(6))
    with pytest.raises(ValueError, match="form"):
        puma.formulas("mathml")


def test_the_native_layer_checks_too(puma):
    c = puma._chain
    p = puma.param_values()
    with pytest.raises(ValueError):
        c.evaluate("transform", np.zeros((3, 5)), p)
    with pytest.raises(ValueError):
        c.evaluate("transform", np.zeros((3, 6)), p[:2])
    with pytest.raises(ValueError, match="contiguous"):
        c.evaluate("transform", np.zeros((6, 6))[:, ::-1].T.copy(order="F")[:3], p)
    with pytest.raises(TypeError):
        c.evaluate("transform", np.zeros((3, 6), dtype=np.float32), p)


def test_a_parameter_without_default_must_be_given():
    m = dk.Model.from_text(
        "chain D { convention: distal; columns: theta, d, a, alpha; parameters { a1 } "
        "joints { revolute q1; } table { q1, 0, a1, 0; } }"
    )
    with pytest.raises(ValueError, match="no default"):
        m.forward([0.0])
    assert abs(m.forward([0.0], {"a1": 3.0})[0, 3] - 3.0) < 1e-15


def test_hybrid_rejects_a_pose_that_is_not_rigid():
    h = dk.Hybrid()
    pose = np.eye(4)
    pose[0, 0] = 2.0
    with pytest.raises(ValueError, match="rigid"):
        h.inverse(np.stack([np.eye(4), pose]))
    with pytest.raises(KeyError):
        dk.Hybrid({"L9": 1.0})
    with pytest.raises(ValueError, match="finite"):
        dk.Hybrid({"L1": float("nan")}).forward(np.zeros(6))
