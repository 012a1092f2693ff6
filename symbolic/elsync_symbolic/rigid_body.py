"""M(q), C(q, q̇), G(q) of a URDF chain as CasADi expressions of the joint coordinates and
the bodies' inertial parameters (the form of eq. (equ01): M q̈ + C q̇ + G = τ).

The parameters of body i are symbols, ten per body in `PARAMETER_NAMES` order (mass, centre
of mass in the body frame, inertia about the centre of mass in the body frame); the joint
frames and axes are the URDF's numbers. Gravity is g along −z of the root link's frame, g a
symbol (URDF does not state it; `STANDARD_GRAVITY` is used for numbers).

Derivation (Lagrange): K = ½ Σ_i (m_i |v_ci|² + ω_iᵀ R_i I_i R_iᵀ ω_i) with v_ci = J_vi q̇
the velocity of body i's centre of mass and ω_i = J_ωi q̇ its angular velocity, so
M = Σ_i m_i J_viᵀ J_vi + J_ωiᵀ R_i I_i R_iᵀ J_ωi; C has the Christoffel symbols of M,
C_kj = Σ_i ½(∂_i M_kj + ∂_j M_ki − ∂_k M_ij) q̇_i; G = ∂P/∂q with P = g Σ_i m_i e_zᵀ c_i.
"""

from dataclasses import dataclass

import casadi as ca
import numpy as np

from .urdf_chain import Chain

PARAMETER_NAMES = ("m", "cx", "cy", "cz", "ixx", "ixy", "ixz", "iyy", "iyz", "izz")
#: Gravity used where a number is needed (m/s², the standard value).
STANDARD_GRAVITY = 9.80665


@dataclass(frozen=True)
class ArmModel:
    """Symbols and expressions of one chain; `values` are the URDF's parameters."""

    chain: Chain
    q: ca.SX
    qd: ca.SX
    params: ca.SX  # (10 n, 1), PARAMETER_NAMES per body
    g: ca.SX
    M: ca.SX
    C: ca.SX
    G: ca.SX
    values: np.ndarray  # (10 n,)

    @property
    def n(self) -> int:
        return self.chain.n

    def numeric(self, expr: ca.SX) -> ca.SX:
        """`expr` with the URDF's parameters and the standard gravity substituted."""
        return ca.substitute(
            [expr], [self.params, self.g], [ca.DM(self.values), ca.DM(STANDARD_GRAVITY)]
        )[0]


def parameter_values(chain: Chain) -> np.ndarray:
    """The URDF's inertial parameters in `PARAMETER_NAMES` order, body after body."""
    rows = []
    for b in chain.bodies:
        i = b.inertia
        rows.append([b.mass, *b.com, i[0, 0], i[0, 1], i[0, 2], i[1, 1], i[1, 2], i[2, 2]])
    return np.array(rows, float).ravel()


def parameter_labels(chain: Chain) -> tuple[str, ...]:
    return tuple(f"{p}_{k + 1}" for k in range(chain.n) for p in PARAMETER_NAMES)


def _skew(k) -> ca.SX:
    return ca.SX([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])


def _motion(kind: str, axis: np.ndarray, q: ca.SX) -> ca.SX:
    """4×4 transform of a joint's motion by q (Rodrigues' formula for a rotation)."""
    t = ca.SX.eye(4)
    if kind == "revolute":
        k = _skew(axis)
        t[:3, :3] = ca.SX.eye(3) + ca.sin(q) * k + (1 - ca.cos(q)) * (k @ k)
    else:
        t[:3, 3] = q * ca.DM(axis)
    return t


def _inertia(p: ca.SX) -> ca.SX:
    return ca.blockcat([[p[4], p[5], p[6]], [p[5], p[7], p[8]], [p[6], p[8], p[9]]])


def build(chain: Chain) -> ArmModel:
    """The model of `chain` (module doc)."""
    n = chain.n
    q, qd = ca.SX.sym("q", n), ca.SX.sym("qd", n)
    params, g = ca.SX.sym("p", 10 * n), ca.SX.sym("g")
    frame = ca.SX.eye(4)
    angular = ca.SX.zeros(3, n)  # columns: world axes of the revolute joints so far
    M, P = ca.SX.zeros(n, n), ca.SX(0)
    for i, (joint, _body) in enumerate(zip(chain.joints, chain.bodies, strict=True)):
        frame = frame @ ca.DM(joint.origin)
        if joint.kind == "revolute":
            angular[:, i] = frame[:3, :3] @ ca.DM(joint.axis)
        frame = frame @ _motion(joint.kind, joint.axis, q[i])
        p = params[10 * i : 10 * (i + 1)]
        rotation = frame[:3, :3]
        com = frame[:3, 3] + rotation @ p[1:4]
        jv = ca.jacobian(com, q)
        inertia_world = rotation @ _inertia(p) @ rotation.T
        M += p[0] * (jv.T @ jv) + angular.T @ inertia_world @ angular
        P += g * p[0] * com[2]
    M = ca.simplify(M)
    return ArmModel(
        chain=chain,
        q=q,
        qd=qd,
        params=params,
        g=g,
        M=M,
        C=christoffel_matrix(M, q, qd),
        G=ca.gradient(P, q),
        values=parameter_values(chain),
    )


def christoffel_matrix(M: ca.SX, q: ca.SX, qd: ca.SX) -> ca.SX:
    """C_kj = Σ_i ½(∂_i M_kj + ∂_j M_ki − ∂_k M_ij) q̇_i (module doc)."""
    n = q.numel()
    dM = [ca.jacobian(M[:, j], q) for j in range(n)]  # dM[j][k, i] = ∂_i M_kj
    C = ca.SX.zeros(n, n)
    for k in range(n):
        for j in range(n):
            C[k, j] = sum(0.5 * (dM[j][k, i] + dM[i][k, j] - dM[j][i, k]) * qd[i] for i in range(n))
    return C
