"""The paper's closing remark ("can be applied to systems of n DOFs, n > 2, by setting the
transformation matrix in a particular upper triangular form") as verdicts.

- remark-n3.W-3R: for the planar three-link revolute arm with symbolic parameters, the
  curvature W of `arm_geometry.curvature_w` is 2[α sin q2 + β sin q3 + γ sin(q2 + q3)] with
  α, β, γ of `planar_3r_coefficients`; α > 0 for every physical arm (a sum of products of
  positive parameters), so W ≢ 0 and the remark fails there, pointwise;
- remark-n3.z1z3: W is the obstruction: the z1·z3 coefficient of f2 is
  W |b|²_h / (M11² T22 T33) for every such T (b the second row as a 1-form);
- remark-n2.general: for any two-joint arm with q1 cyclic, T22 = sqrt(h22) gives
  f = [0, δ z1²] with δ = ∂2M11 / (2 M11² sqrt(h22)) (a generic M(q2) = L Lᵀ);
- arm-NAME: the classifier's decisive condition for each arm of examples/arms/ (`classify`):
  the structure where the method applies, W ≡ 0 (which fails) where it does not.
"""

import functools
from pathlib import Path

import casadi as ca
import numpy as np

from . import arm_geometry, classify
from .domains import box, domain
from .verdict import Identity, Variable, Verdict

ARMS = Path(__file__).resolve().parents[2] / "examples" / "arms"
#: Example arms in the order of the verdict table.
ARM_NAMES = ("planar_2r", "scara", "elbow", "cylindrical", "planar_rrp", "planar_3r")
PHYS_NAMES = tuple(f"{p}{k}" for k in (1, 2, 3) for p in ("m", "l", "lc", "J"))


def planar_3r_mass_matrix(q: ca.SX, phys: ca.SX) -> ca.SX:
    """M of the planar 3R arm from its kinetic energy: link k has mass m_k, length l_k, its
    centre of mass lc_k along it, inertia J_k about it; angles relative (q1 absolute)."""
    m, length, lc, J = (phys[k::4] for k in range(4))
    qd = ca.SX.sym("qd", 3)
    angle, base, kinetic = 0, ca.SX.zeros(2), 0
    for k in range(3):
        angle = angle + q[k]
        direction = ca.vertcat(ca.cos(angle), ca.sin(angle))
        v = ca.jtimes(base + lc[k] * direction, q, qd)
        omega = ca.sum1(qd[: k + 1])
        kinetic += 0.5 * m[k] * ca.dot(v, v) + 0.5 * J[k] * omega**2
        base = base + length[k] * direction
    return ca.hessian(kinetic, qd)[0]


def planar_3r_coefficients(phys: ca.SX) -> tuple[ca.SX, ca.SX, ca.SX]:
    """α, β, γ of W = 2[α sin q2 + β sin q3 + γ sin(q2 + q3)] for the planar 3R arm."""
    m1, l1, c1, J1, m2, l2, c2, J2, m3, _l3, c3, J3 = (phys[k] for k in range(12))
    alpha = l1 * (J3 * (m2 * c2 + m3 * l2) + m2 * m3 * c2 * c3**2)
    beta = m3 * c3 * (l2 * (J1 + m1 * c1**2) + m2 * l1**2 * (l2 - c2))
    gamma = m3 * c3 * l1 * (m2 * c2 * (l2 - c2) - J2)
    return alpha, beta, gamma


def _physical_3r(rng: np.random.Generator, n: int) -> np.ndarray:
    """(12, n): m ∈ [0.1, 10], l ∈ [0.1, 2], lc/l ∈ [0.05, 1], J/(m l²) ∈ [0.001, 0.3]."""
    m = rng.uniform(0.1, 10.0, (3, n))
    length = rng.uniform(0.1, 2.0, (3, n))
    lc = length * rng.uniform(0.05, 1.0, (3, n))
    J = m * length**2 * rng.uniform(0.001, 0.3, (3, n))
    return np.stack([m, length, lc, J], axis=1).reshape(12, n)


def _robots_3r(phys: ca.SX):
    return (
        Variable(phys, PHYS_NAMES, positive=True),
        _physical_3r,
        "planar 3R arms (m_k ∈ [0.1, 10], l_k ∈ [0.1, 2], lc_k/l_k ∈ [0.05, 1], "
        "J_k/(m_k l_k²) ∈ [0.001, 0.3])",
    )


def w_planar_3r() -> Identity:
    q, phys = ca.SX.sym("q", 3), ca.SX.sym("phys", 12)
    W = arm_geometry.curvature_w(planar_3r_mass_matrix(q, phys), q)
    alpha, beta, gamma = planar_3r_coefficients(phys)
    formula = 2 * (alpha * ca.sin(q[1]) + beta * ca.sin(q[2]) + gamma * ca.sin(q[1] + q[2]))
    return Identity(
        label="remark-n3.W-3R",
        statement=(
            "planar 3R arm: W = −M11²[∂3(M12/M11) − ∂2(M13/M11)] = 2[α sin q2 + β sin q3 + "
            "γ sin(q2+q3)], α = l1(J3(m2lc2 + m3l2) + m2m3lc2lc3²) > 0, "
            "β = m3lc3(l2(J1 + m1lc1²) + m2l1²(l2 − lc2)), γ = m3lc3l1(m2lc2(l2 − lc2) − J2); "
            "α > 0 for every physical arm, so W ≢ 0: f2 keeps a z1·z3 term and the closing "
            "remark's upper triangular T does not exist"
        ),
        lhs=W,
        rhs=formula,
        domain=domain([_robots_3r(phys), box(q, ("q1", "q2", "q3"), -np.pi, np.pi, "q")]),
    )


def z1z3_coefficient() -> Identity:
    """remark-n3.z1z3 on the planar 3R arm with T22, T23, T33 generic functions of (q2, q3)
    (each c0 + c1 q2 + c2 q3 + c3 q2 q3, so their derivatives enter too)."""
    q, phys, c = ca.SX.sym("q", 3), ca.SX.sym("phys", 12), ca.SX.sym("c", 12)
    z, u = ca.SX.sym("z", 3), ca.SX.sym("u", 3)
    M = planar_3r_mass_matrix(q, phys)
    t22, t23, t33 = (
        c[4 * k] + c[4 * k + 1] * q[1] + c[4 * k + 2] * q[2] + c[4 * k + 3] * q[1] * q[2]
        for k in range(3)
    )
    T = ca.vertcat(M[0, :], ca.horzcat(0, t22, t23), ca.horzcat(0, 0, t33))
    f = ca.substitute(arm_geometry.z_rate(M, q, T, z, u), u, ca.DM.zeros(3))
    h, b = arm_geometry.reduced_metric(M), ca.vertcat(t22, t23)
    W = arm_geometry.curvature_w(M, q)

    def draw(rng, n):
        coeff = rng.uniform(-0.3, 0.3, (12, n))
        coeff[[0, 8]] = rng.uniform(1.0, 2.0, (2, n))  # T22, T33 ≥ 1 − 3·0.3 > 0 on q ∈ [−1, 1]³
        return coeff

    return Identity(
        label="remark-n3.z1z3",
        statement=(
            "planar 3R arm, any T with row 1 = row 1 of M and rows b = T22 dq2 + T23 dq3, "
            "T33 dq3 (functions of q2, q3): the z1·z3 coefficient of f2 is "
            "W |b|²_h / (M11² T22 T33), |b|²_h = bᵀ h⁻¹ b"
        ),
        lhs=ca.jacobian(ca.jacobian(f[1], z[0]), z[2]),
        rhs=W * (b.T @ ca.solve(h, b)) / (M[0, 0] ** 2 * t22 * t33),
        domain=domain(
            [
                _robots_3r(phys),
                (
                    Variable(c, tuple(f"c{k}" for k in range(12))),
                    draw,
                    "T entries c0 + c1 q2 + c2 q3 + c3 q2 q3, c ∈ [−0.3, 0.3] (T22, T33: "
                    "c0 ∈ [1, 2])",
                ),
                box(q, ("q1", "q2", "q3"), -1.0, 1.0, "q"),
            ]
        ),
        prove=False,
    )


def general_two_joint() -> Identity:
    """remark-n2.general on M = L Lᵀ, L = [[l11, 0], [l21, l22]], each entry
    a0 + a1 cos q2 + a2 sin q2 (l11, l22 > 0 where a0 > |a1| + |a2|)."""
    q, coeff = ca.SX.sym("q", 2), ca.SX.sym("a", 9)
    z, u = ca.SX.sym("z", 2), ca.SX.sym("u", 2)
    l11, l21, l22 = _entries(coeff, q)
    L = ca.blockcat([[l11, 0], [l21, l22]])
    M = L @ L.T
    h22 = arm_geometry.reduced_metric(M)[0, 0]
    T = ca.blockcat([[M[0, 0], M[0, 1]], [0, ca.sqrt(h22)]])
    f = ca.substitute(arm_geometry.z_rate(M, q, T, z, u), u, ca.DM.zeros(2))
    delta = ca.jacobian(M[0, 0], q[1]) / (2 * M[0, 0] ** 2 * ca.sqrt(h22))

    def draw(rng, n):
        a = rng.uniform(-1.0, 1.0, (9, n))
        a[[0, 6]] = 0.05 + np.abs(a[[1, 7]]) + np.abs(a[[2, 8]]) + rng.uniform(0, 1, (2, n))
        return a

    return Identity(
        label="remark-n2.general",
        statement=(
            "any two-joint arm with q1 cyclic (M = M(q2) ≻ 0, not only the paper's): "
            "T = [[M11, M12], [0, sqrt(h22)]], h22 = |M|/M11, gives ż = [0, δ z1²] + D u "
            "with δ = ∂2M11/(2 M11² sqrt(h22)) (for the paper's M this is its δ of (equ2a-1))"
        ),
        lhs=f,
        rhs=ca.vertcat(0, delta * z[0] ** 2),
        domain=domain(
            [
                (
                    Variable(coeff, tuple(f"a{k}" for k in range(9))),
                    draw,
                    "M = L Lᵀ, L's entries a0 + a1 cos q2 + a2 sin q2 with a ∈ [−1, 1] "
                    "(diagonal a0 > |a1| + |a2|)",
                ),
                box(q, ("q1", "q2"), -np.pi, np.pi, "q"),
                box(z, ("z1", "z2"), -10, 10, "z"),
            ]
        ),
        prove=False,
    )


def _entries(coeff: ca.SX, q: ca.SX) -> list[ca.SX]:
    return [
        coeff[3 * k] + coeff[3 * k + 1] * ca.cos(q[1]) + coeff[3 * k + 2] * ca.sin(q[1])
        for k in range(3)
    ]


@functools.cache
def classified(name: str) -> classify.Classification:
    """The classification of examples/arms/NAME.urdf (once per process)."""
    return classify.classify(ARMS / f"{name}.urdf")


def table() -> list[dict]:
    """One row per example arm for the report (symbolic/arms.json, written by `verify`)."""
    rows = []
    for name in ARM_NAMES:
        c = classified(name)
        rows.append(
            {
                "arm": name,
                "file": f"examples/arms/{name}.urdf",
                "joints": [f"{j} ({k})" for j, k in zip(c.joints, c.kinds, strict=True)],
                "applies": c.applies,
                "summary": c.summary,
                "T": c.T_text,
                "verdict": f"arm-{name}",
            }
        )
    return rows


def example_arm(name: str) -> Verdict:
    """arm-NAME: the verdict that decides the example arm (module doc)."""
    result = classified(name)
    deciding = next(
        v for v in result.verdicts if v.label == ("structure" if result.applies else "W")
    )
    if result.applies:
        rows = "; ".join(", ".join(row) for row in result.T_text)
        statement = (
            f"examples/arms/{name}.urdf ({', '.join(result.kinds)}): the paper's method applies, "
            f"T = [{rows}], {deciding.statement.removeprefix('structure ')}"
        )
        extra = (
            f" Spot check of ż from the Newton–Euler dynamics against f + D u at "
            f"{result.spot_check['points']} random (q, q̇, u): ≤ 1e-10 relative."
        )
    else:
        statement = (
            f"examples/arms/{name}.urdf ({', '.join(result.kinds)}): W ≡ 0, needed for the "
            "paper's upper triangular T (condition (1))"
        )
        extra = " W ≢ 0: the method does not apply to this arm."
    return Verdict(
        label=f"arm-{name}",
        statement=statement,
        verdict=deciding.verdict,
        residual=deciding.residual,
        counterexample=deciding.counterexample,
        method=f"{deciding.method} `python -m elsync_symbolic classify`.{extra}",
    )


def identities() -> list[Identity]:
    return [w_planar_3r(), z1z3_coefficient(), general_two_joint()]


ORDER = (
    "remark-n3.W-3R",
    "remark-n3.z1z3",
    "remark-n2.general",
    *(f"arm-{name}" for name in ARM_NAMES),
)
