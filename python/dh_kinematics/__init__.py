"""Exact symbolic kinematics of robot manipulators, from Python.

A model (a declaration in the model-file grammar, or a URDF chain) is derived in-process by
the same algebra as the Rust build step; its functions (the end transform, the frames, the
geometric Jacobian, the factors of the Jacobian's determinant) run as straight-line programs
over NumPy batches, without a Rust compiler. The article's hybrid manipulator ships compiled
(:class:`Hybrid`).

>>> import numpy as np, dh_kinematics as dk
>>> arm = dk.Model.from_text('''chain Planar { convention: distal; columns: theta, d, a, alpha;
...   parameters { a1 = 1, a2 = 1 } joints { revolute q1, q2; }
...   table { q1, 0, a1, 0; q2, 0, a2, 0; } }''')
>>> arm.forward([0.0, 0.0])[0, 3]
2.0
"""

from __future__ import annotations

from typing import Dict, List, Mapping, NamedTuple, Optional, Sequence, Union

import numpy as np

from . import _native
from ._native import DeclarationError
from .design import optimize

__all__ = [
    "DeclarationError",
    "DetFactor",
    "SingularityFactor",
    "Model",
    "Hybrid",
    "ArmInverseResult",
    "ForwardResult",
    "InverseResult",
    "NearResult",
    "Classification",
    "load_all",
    "optimize",
]

ArrayLike = Union[np.ndarray, Sequence[float], Sequence[Sequence[float]]]


def _real(x: ArrayLike, what: str) -> np.ndarray:
    """`x` as an array of real numbers (integers or floats), else a `TypeError`."""
    a = np.asarray(x)
    if a.dtype == object or not (
        np.issubdtype(a.dtype, np.floating) or np.issubdtype(a.dtype, np.integer)
    ):
        raise TypeError(f"{what} must be real numbers, got an array of dtype {a.dtype}")
    return a


def _rows(x: ArrayLike, width: int, what: str) -> "tuple[np.ndarray, bool]":
    """`x` as a C-contiguous float64 array of rows of `width`, and whether it was one row."""
    a = _real(x, what)
    single = a.ndim == 1
    if single:
        a = a.reshape(1, -1)
    if a.ndim != 2 or a.shape[1] != width:
        raise ValueError(
            f"{what} must have shape ({width},) or (N, {width}), got {tuple(np.shape(x))}"
        )
    return np.ascontiguousarray(a, dtype=np.float64), single


def _matrices(x: ArrayLike, what: str) -> "tuple[np.ndarray, bool]":
    """`x` as rows of 16 (each a row-major 4x4 matrix), and whether it was one matrix."""
    a = _real(x, what)
    single = a.ndim == 2
    if single:
        a = a[None]
    if a.ndim != 3 or a.shape[1:] != (4, 4):
        raise ValueError(f"{what} must have shape (4, 4) or (N, 4, 4), got {np.shape(x)}")
    return np.ascontiguousarray(a.reshape(-1, 16), dtype=np.float64), single


class DetFactor(NamedTuple):
    """A factor of the Jacobian's determinant, in three forms, with what it depends on."""

    text: str
    latex: str
    sympy: str
    multiplicity: int
    involve: str


class SingularityFactor(NamedTuple):
    """A singularity factor of a mechanism: three forms, its type (``A``: of ``det J_p``,
    ``B``: of ``det J_s``, ``C``: both) and what it depends on."""

    text: str
    latex: str
    sympy: str
    kind: str
    involve: str


class Model:
    """A serial chain derived at run time: its functions over batches, its formulas.

    Joints are given as a row ``(n,)`` or a batch ``(N, n)``; parameters as a mapping of
    name to value over the declared defaults (``Model.parameters``).
    """

    def __init__(self, chain: "_native.Chain"):
        self._chain = chain
        self._functions = {f[0]: (f[1], f[2]) for f in chain.functions()}
        self._defaults = dict(chain.parameters)

    # -- loading -----------------------------------------------------------------------
    @classmethod
    def from_text(
        cls, text: str, name: Optional[str] = None, folder: Optional[str] = None
    ) -> "Model":
        """The chain `name` (or the only chain) of the declaration `text`; files it names
        are read inside `folder` (the current directory by default)."""
        return cls._pick(_native.load(text, folder, "<text>"), name, "<text>")

    @classmethod
    def from_file(cls, path: str, name: Optional[str] = None) -> "Model":
        """The chain `name` (or the only chain) of a model file; files it names are read
        beside it."""
        return cls._pick(_native.load_file(str(path)), name, str(path))

    @classmethod
    def from_urdf(cls, path: str, base: str, tip: str, name: str = "Urdf") -> "Model":
        """The chain of a URDF file from link `base` to link `tip`."""
        return cls(_native.load_urdf(str(path), base, tip, name))

    @classmethod
    def _pick(cls, chains: List["_native.Chain"], name: Optional[str], source: str) -> "Model":
        names = [c.name for c in chains]
        if name is None:
            if len(chains) != 1:
                raise ValueError(f"{source} declares {len(chains)} chains ({', '.join(names)}); name one")
            return cls(chains[0])
        for c in chains:
            if c.name == name:
                return cls(c)
        raise KeyError(f"{source} has no chain {name!r}; it has {', '.join(names)}")

    # -- what it is ---------------------------------------------------------------------
    @property
    def name(self) -> str:
        """The chain's name."""
        return self._chain.name

    @property
    def joints(self) -> List[str]:
        """The joint variables, in the order of a joint row."""
        return self._chain.joints

    @property
    def revolute(self) -> List[bool]:
        """Whether each joint is revolute (else prismatic)."""
        return self._chain.revolute

    @property
    def parameters(self) -> Dict[str, Optional[float]]:
        """Each parameter's declared default (``None`` when it has none)."""
        return dict(self._defaults)

    @property
    def closed_loop(self) -> bool:
        """Whether the declaration closes loops with legs or rods (this is its reference chain;
        a mechanism of limbs and rods has no inverse or :attr:`mechanism` when loaded)."""
        return self._chain.closed_loop

    @property
    def functions(self) -> Dict[str, int]:
        """Each function's operation count (the same as the generated Rust's)."""
        return {k: v[1] for k, v in self._functions.items()}

    def param_values(self, params: Optional[Mapping[str, float]] = None) -> np.ndarray:
        """The parameter array: the defaults, overridden by `params`."""
        params = dict(params or {})
        unknown = set(params) - set(self._defaults)
        if unknown:
            raise KeyError(
                f"{self.name} has no parameter {', '.join(sorted(unknown))}; "
                f"it has {', '.join(self._defaults) or 'none'}"
            )
        values = []
        for n, d in self._defaults.items():
            v = params.get(n, d)
            if v is None:
                raise ValueError(f"parameter {n!r} of {self.name} has no default; give its value")
            values.append(float(v))
        return np.asarray(values, dtype=np.float64)

    def evaluate(
        self, function: str, q: ArrayLike, params: Optional[Mapping[str, float]] = None
    ) -> np.ndarray:
        """The outputs of `function` on each joint row: ``(N, outputs)``."""
        rows, _ = _rows(q, len(self.joints), "joints")
        return self._chain.evaluate(function, rows, self.param_values(params))

    # -- the functions ------------------------------------------------------------------
    def forward(self, q: ArrayLike, params: Optional[Mapping[str, float]] = None) -> np.ndarray:
        """The end transform ``base * A1 ... An * tool``: ``(4, 4)`` or ``(N, 4, 4)``."""
        rows, single = _rows(q, len(self.joints), "joints")
        t = self._chain.evaluate("transform", rows, self.param_values(params)).reshape(-1, 4, 4)
        return t[0] if single else t

    def frames(self, q: ArrayLike, params: Optional[Mapping[str, float]] = None) -> np.ndarray:
        """Every D-H frame in the base frame: ``(k, 4, 4)`` or ``(N, k, 4, 4)``."""
        rows, single = _rows(q, len(self.joints), "joints")
        f = self._chain.evaluate("frames", rows, self.param_values(params))
        f = f.reshape(len(rows), -1, 4, 4)
        return f[0] if single else f

    def jacobian(self, q: ArrayLike, params: Optional[Mapping[str, float]] = None) -> np.ndarray:
        """The geometric Jacobian ``[omega; v]`` of the tool point: ``(6, n)`` or ``(N, 6, n)``."""
        rows, single = _rows(q, len(self.joints), "joints")
        j = self._chain.evaluate("jacobian", rows, self.param_values(params))
        j = j.reshape(-1, 6, len(self.joints))
        return j[0] if single else j

    def det_factors(self, q: ArrayLike, params: Optional[Mapping[str, float]] = None) -> np.ndarray:
        """The value of each factor of ``det J`` (see :attr:`determinant`): ``(k,)`` or ``(N, k)``."""
        if "det_factors" not in self._functions:
            raise ValueError(f"{self.name}: the Jacobian's task rows are not square, it has no determinant")
        rows, single = _rows(q, len(self.joints), "joints")
        f = self._chain.evaluate("det_factors", rows, self.param_values(params))
        return f[0] if single else f

    def det(self, q: ArrayLike, params: Optional[Mapping[str, float]] = None) -> np.ndarray:
        """``det J = unit * prod(factor ** multiplicity)`` from the factors."""
        unit, factors, _, _ = self._chain.determinant()
        f = self.det_factors(q, params)
        m = np.asarray([x[3] for x in factors], dtype=np.float64)
        return unit * np.prod(f ** m, axis=-1)

    def manipulability(self, q: ArrayLike, params: Optional[Mapping[str, float]] = None) -> np.ndarray:
        """Yoshikawa's manipulability ``sqrt(det(J J^T))`` (``sqrt(det(J^T J))`` for fewer
        than six joints; ``|det J|`` for six): ``()`` or ``(N,)``."""
        if len(self.joints) == 6 and "det_factors" in self._functions:
            # the factored determinant vanishes exactly where a factor does
            return np.abs(self.det(q, params))
        j = self.jacobian(q, params)
        jt = np.swapaxes(j, -1, -2)
        g = j @ jt if j.shape[-1] >= 6 else jt @ j
        return np.sqrt(np.maximum(np.linalg.det(g), 0.0))

    # -- a closed-loop declaration's mechanism -------------------------------------------
    @property
    def mechanism(self) -> Optional[Dict[str, object]]:
        """``None`` for a serial chain; for a closed-loop declaration ``active`` (the rows of
        ``J_p`` and ``D``), ``is_leg``, ``legs``, ``points``, ``task_rows`` (the Jacobian's rows
        that make ``J_s``) and ``singularities`` (:class:`SingularityFactor`, in the order of
        :meth:`singularity_factors`; the leg lengths, the factors of ``det D``, are not among
        them)."""
        m = self._chain.mechanism()
        if m is None:
            return None
        active, is_leg, legs, points, task_rows, singularities = m
        return {
            "active": active,
            "is_leg": is_leg,
            "legs": legs,
            "points": points,
            "task_rows": task_rows,
            "singularities": [SingularityFactor(*x) for x in singularities],
        }

    def _mechanism(self) -> Dict[str, object]:
        m = self.mechanism
        if m is None:
            raise ValueError(f"{self.name} is a serial chain: it has no legs")
        return m

    def jp(self, q: ArrayLike, params: Optional[Mapping[str, float]] = None) -> np.ndarray:
        """``J_p`` (``D dTheta/dt = J_p dq/dt``): ``(a, n)`` or ``(N, a, n)``, rows in the
        order of ``mechanism["active"]``."""
        a = len(self._mechanism()["active"])
        rows, single = _rows(q, len(self.joints), "joints")
        j = self._chain.evaluate("jp", rows, self.param_values(params)).reshape(-1, a, len(self.joints))
        return j[0] if single else j

    def js(self, q: ArrayLike, params: Optional[Mapping[str, float]] = None) -> np.ndarray:
        """``J_s``: the Jacobian's task rows (``mechanism["task_rows"]``)."""
        rows = self._mechanism()["task_rows"]
        return self.jacobian(q, params)[..., rows, :]

    def d(self, actives: ArrayLike) -> np.ndarray:
        """The diagonal of ``D`` from the actives: a leg's length, 1 for an active joint."""
        is_leg = np.asarray(self._mechanism()["is_leg"])
        a, single = _rows(actives, len(is_leg), "actives")
        out = np.where(is_leg, a, 1.0)
        return out[0] if single else out

    def j_eq(
        self, q: ArrayLike, actives: ArrayLike, params: Optional[Mapping[str, float]] = None
    ) -> "tuple[np.ndarray, np.ndarray]":
        """``J_eq = J_s J_p^-1 D`` and whether it exists (``J_p`` square and regular)."""
        jp, js, d = self.jp(q, params), self.js(q, params), self.d(actives)
        if jp.shape[-1] != jp.shape[-2]:
            raise ValueError(f"J_p is {jp.shape[-2]}x{jp.shape[-1]}, not square")
        single = jp.ndim == 2
        if single:
            jp, js, d = jp[None], js[None], np.atleast_2d(d)
        if len(d) != len(jp):
            raise ValueError(f"{len(jp)} rows of joints against {len(d)} rows of actives")
        out = np.full((len(jp), js.shape[-2], jp.shape[-1]), np.nan)
        valid = np.zeros(len(jp), dtype=bool)
        for i in range(len(jp)):
            try:
                out[i] = js[i] @ np.linalg.solve(jp[i], np.diag(d[i]))
                valid[i] = True
            except np.linalg.LinAlgError:  # J_p singular: a type A singularity
                pass
        return (out[0], valid[0]) if single else (out, valid)

    def singularity_factors(self, q: ArrayLike, params: Optional[Mapping[str, float]] = None) -> np.ndarray:
        """The value of each singularity factor (``mechanism["singularities"]``): ``(k,)`` or
        ``(N, k)``; a configuration is singular where one vanishes."""
        self._mechanism()
        rows, single = _rows(q, len(self.joints), "joints")
        f = self._chain.evaluate("singularity_factors", rows, self.param_values(params))
        return f[0] if single else f

    def leg_lengths(self, q: ArrayLike, params: Optional[Mapping[str, float]] = None) -> np.ndarray:
        """Each leg's length from the chain's joints (``mechanism["legs"]``)."""
        self._mechanism()
        rows, single = _rows(q, len(self.joints), "joints")
        l2 = self._chain.evaluate("leg_squared", rows, self.param_values(params))
        return np.sqrt(l2[0] if single else l2)

    def points(self, q: ArrayLike, params: Optional[Mapping[str, float]] = None) -> np.ndarray:
        """Every declared point in the base frame (``mechanism["points"]``): ``(p, 3)`` or
        ``(N, p, 3)``."""
        self._mechanism()
        rows, single = _rows(q, len(self.joints), "joints")
        p = self._chain.evaluate("points", rows, self.param_values(params)).reshape(len(rows), -1, 3)
        return p[0] if single else p

    @property
    def inverse_task(self) -> Optional[str]:
        """The part of the pose the closed-form inverse controls (``position + orientation``
        for six joints), or ``None`` when the chain has none (see :attr:`inverse_unavailable`)."""
        branches, text = self._chain.inverse_info()
        return text if branches is not None else None

    @property
    def given_joints(self) -> List[str]:
        """The joints whose values :meth:`inverse` takes in `given` (``solve inverse { free
        q7; }``), empty where it takes the pose alone."""
        return list(self._chain.given_joints)

    @property
    def inverse_unavailable(self) -> Optional[str]:
        """Why the chain has no closed-form inverse, or ``None`` when it has one."""
        branches, text = self._chain.inverse_info()
        return text if branches is None else None

    def inverse(
        self,
        poses: ArrayLike,
        params: Optional[Mapping[str, float]] = None,
        accept_uncontrolled: bool = False,
        limits: bool = True,
        given: Optional[ArrayLike] = None,
    ) -> "ArmInverseResult":
        """Every branch of the closed-form inverse of each end pose ``(4, 4)`` or ``(N, 4, 4)``
        (the runtime's arm driver over the loaded steps): joints ``(N, branches, n)`` (NaN where
        a branch has no solution), status codes ``(N, branches)`` (names in
        :attr:`INVERSE_STATUS`), each solution's deviation from the pose, and ``valid``.

        For an arm of fewer than six joints, a pose whose uncontrolled part is not one the arm
        reaches is ``unreachable`` unless `accept_uncontrolled`. Declared joint limits (a
        URDF's) apply unless `limits` is false.

        An arm whose caller gives some joints (``solve inverse { free q7; }``, named by
        :attr:`given_joints`) takes their values in `given`: ``(G,)`` for one pose, ``(N, G)``
        for ``N``; every solution keeps them."""
        m, single = _matrices(poses, "poses")
        g = None
        if given is not None:
            if not self.given_joints:
                raise ValueError(f"{self.name} has no given joints: its inverse takes the pose alone")
            g, _ = _rows(given, len(self.given_joints), "given")
        q, s, d = self._chain.inverse(m, self.param_values(params), accept_uncontrolled, limits, g)
        r = ArmInverseResult(q, s, d, s <= 1)
        return ArmInverseResult(*(x[0] for x in r)) if single else r

    INVERSE_STATUS: List[str] = list(_native.INVERSE_STATUS)

    # -- the formulas -------------------------------------------------------------------
    def formulas(self, form: str = "text") -> Dict[str, str]:
        """Every formula (``T11..T34``, ``J11..J6n``, ``det_J``) as ``text`` (the article's
        notation), ``latex`` or ``sympy`` (source for ``sympy.parse_expr``)."""
        k = {"text": 1, "latex": 2, "sympy": 3}.get(form)
        if k is None:
            raise ValueError(f"form {form!r}: one of 'text', 'latex', 'sympy'")
        return {f[0]: f[k] for f in self._chain.formulas()}

    def sympy(self, name: str):
        """The formula `name` as a SymPy expression, its symbols by their declared names."""
        import sympy

        source = self.formulas("sympy")
        if name not in source:
            raise KeyError(f"{self.name} has no formula {name!r}")
        symbols = {s: sympy.Symbol(s, real=True) for s in self._chain.sympy_names()}
        return sympy.parse_expr(source[name], local_dict=symbols)

    @property
    def determinant(self) -> Optional[Dict[str, object]]:
        """``None`` (no square task rows), or ``unit``, ``factors`` (:class:`DetFactor`),
        ``rows`` (the Jacobian rows it is taken over) and ``proved`` (each factor proved
        irreducible)."""
        d = self._chain.determinant()
        if d is None:
            return None
        unit, factors, rows, proved = d
        return {
            "unit": unit,
            "factors": [DetFactor(*f) for f in factors],
            "rows": rows,
            "proved": proved,
        }

    def __repr__(self) -> str:
        return f"Model({self.name!r}, joints={self.joints})"


def load_all(path: str) -> List[Model]:
    """Every chain of a model file."""
    return [Model(c) for c in _native.load_file(str(path))]


class ArmInverseResult(NamedTuple):
    """Every inverse branch of an arm: joints ``(N, branches, n)`` (NaN where unsolved),
    status codes ``(N, branches)`` (names in :attr:`Model.INVERSE_STATUS`), the deviation of
    each solution's pose from the given one ``(N, branches)``, and ``valid`` (solved, or
    coupled at a singular pose)."""

    joints: np.ndarray
    status: np.ndarray
    deviation: np.ndarray
    valid: np.ndarray


class ForwardResult(NamedTuple):
    """Every forward branch: joints ``(N, 16, 6)`` (NaN where unsolved), the status code of
    each branch ``(N, 16)`` (names in :attr:`Hybrid.FORWARD_STATUS`), and ``valid``."""

    joints: np.ndarray
    status: np.ndarray
    valid: np.ndarray


class NearResult(NamedTuple):
    """A tracked forward solution: joints, status codes (names in
    :attr:`Hybrid.NEAR_STATUS`), iterations, and ``valid`` (converged)."""

    joints: np.ndarray
    status: np.ndarray
    iterations: np.ndarray
    valid: np.ndarray


class InverseResult(NamedTuple):
    """Every inverse branch: joints and actives ``(N, 16, 6)`` (NaN where unsolved), status
    codes ``(N, 16)`` (names in :attr:`Hybrid.INVERSE_STATUS`), and ``valid`` (a solution:
    solved, or coupled at a singular pose)."""

    joints: np.ndarray
    actives: np.ndarray
    status: np.ndarray
    valid: np.ndarray


class Classification(NamedTuple):
    """The singularity type of each configuration (``kind``: 0 none, 1 A, 2 B, 3 C; names in
    :attr:`Hybrid.KINDS`), each factor's value and whether it vanishes."""

    kind: np.ndarray
    factors: np.ndarray
    vanishing: np.ndarray


class Hybrid:
    """The article's 6-DOF hybrid manipulator, compiled by the build step: joints
    ``[theta1..theta5, L4]``, actives ``[theta2, L2..L6]``, lengths in cm."""

    PARAMETERS: List[str] = list(_native.HYBRID_PARAMETERS)
    DEFAULTS: Dict[str, float] = dict(zip(_native.HYBRID_PARAMETERS, _native.HYBRID_DEFAULTS))
    JOINTS: List[str] = list(_native.HYBRID_JOINTS)
    ACTIVE: List[str] = list(_native.HYBRID_ACTIVE)
    SINGULARITY_TEXT: List[str] = list(_native.HYBRID_SINGULARITY_TEXT)
    SINGULARITY_TYPES: List[str] = list(_native.HYBRID_SINGULARITY_TYPES)
    FORWARD_STATUS: List[str] = list(_native.FORWARD_STATUS)
    INVERSE_STATUS: List[str] = list(_native.INVERSE_STATUS)
    NEAR_STATUS: List[str] = list(_native.NEAR_STATUS)
    KINDS: List[Optional[str]] = [None, "A", "B", "C"]

    def __init__(self, params: Optional[Mapping[str, float]] = None):
        params = dict(params or {})
        unknown = set(params) - set(self.PARAMETERS)
        if unknown:
            raise KeyError(f"no parameter {', '.join(sorted(unknown))}; the parameters are {self.PARAMETERS}")
        merged = {**self.DEFAULTS, **params}
        self.params = np.asarray([float(merged[n]) for n in self.PARAMETERS], dtype=np.float64)

    def transform(self, q: ArrayLike) -> np.ndarray:
        """The end pose of joints ``[theta1..theta5, L4]``: ``(4, 4)`` or ``(N, 4, 4)``."""
        qq, single = _rows(q, 6, "joints")
        t = _native.hybrid_transform(qq, self.params)
        return t[0] if single else t

    def forward(self, actives: ArrayLike) -> ForwardResult:
        """Every joint-space solution of the actives (Section 5.2), 16 branches each."""
        a, single = _rows(actives, 6, "actives")
        q, s = _native.hybrid_forward(a, self.params)
        r = ForwardResult(q, s, s == 0)
        return ForwardResult(*(x[0] for x in r)) if single else r

    def forward_near(self, actives: ArrayLike, guesses: ArrayLike) -> "NearResult":
        """The configuration with each row of actives in the assembly mode of the same row of
        guesses (a control loop's previous samples), by Newton's method: joints (NaN where it
        stopped), status codes (names in :attr:`NEAR_STATUS`: near a type A singularity, the
        residual not shrinking, ...), iterations and ``valid``."""
        (a, single), (g, _) = _rows(actives, 6, "actives"), _rows(guesses, 6, "guesses")
        q, s, it = _native.hybrid_forward_near(a, g, self.params)
        r = NearResult(q, s, it, s == 0)
        return NearResult(*(x[0] for x in r)) if single else r

    def inverse(self, poses: ArrayLike) -> InverseResult:
        """Every inverse branch of each end pose (Section 4)."""
        m, single = _matrices(poses, "poses")
        q, a, s = _native.hybrid_inverse(m, self.params)
        r = InverseResult(q, a, s, s <= 1)
        return InverseResult(*(x[0] for x in r)) if single else r

    def j_eq(self, q: ArrayLike, actives: ArrayLike) -> "tuple[np.ndarray, np.ndarray]":
        """``J_eq = J_s J_p^-1 D`` (Eq. 98) and whether it exists (not at a type A singularity)."""
        (qq, single), (aa, _) = _rows(q, 6, "joints"), _rows(actives, 6, "actives")
        j, valid = _native.hybrid_j_eq(qq, aa, self.params)
        return (j[0], valid[0]) if single else (j, valid)

    def w_m(self, q: ArrayLike, actives: ArrayLike) -> "tuple[np.ndarray, np.ndarray]":
        """The manipulability index ``|det J_eq|`` in m, s, rad, and whether it exists."""
        (qq, single), (aa, _) = _rows(q, 6, "joints"), _rows(actives, 6, "actives")
        w, valid = _native.hybrid_w_m(qq, aa, self.params)
        return (w[0], valid[0]) if single else (w, valid)

    def classify(self, q: ArrayLike, actives: ArrayLike, tolerance: float = 1e-9) -> Classification:
        """The singularity type (Section 6) of each configuration."""
        (qq, single), (aa, _) = _rows(q, 6, "joints"), _rows(actives, 6, "actives")
        r = Classification(*_native.hybrid_classify(qq, aa, self.params, float(tolerance)))
        return Classification(*(x[0] for x in r)) if single else r
