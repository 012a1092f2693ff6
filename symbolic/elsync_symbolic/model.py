"""The paper's two-link manipulator model as CasADi SX expressions.

Conventions (implied by the energy derivation in `energy_model`, which reproduces the
paper's M, C and G): the arm moves in a vertical plane, gravity points along -y;
q1 is the angle of link 1 measured from the horizontal x axis, q2 is the angle of
link 2 relative to link 1 (both counter-clockwise positive, in rad).

Every expression is built from the symbols of `Symbols`; nothing here evaluates numbers.
Equation labels refer to the paper in ../shared/paper (errata at its end).
"""

# ruff: noqa: E741 - `O` is the paper's name for the inertial parameter vector.
from dataclasses import dataclass

import casadi as ca
import numpy as np

#: Physical parameters of the paper's Section V robots, in SI units:
#: [m1, m2, l1, l2, lc1, lc2, J1, J2, g] (kg, kg, m, m, m, m, kg m^2, kg m^2, m/s^2).
PAPER_PHYSICAL = (0.5, 0.4, 0.4, 0.3, 0.2, 0.15, 0.0067, 0.003, 9.8)
PHYSICAL_NAMES = ("m1", "m2", "l1", "l2", "lc1", "lc2", "J1", "J2", "g")


@dataclass(frozen=True)
class Symbols:
    """Scalar SX symbols, with 2-vectors assembled from them."""

    q1: ca.SX
    q2: ca.SX
    qd1: ca.SX
    qd2: ca.SX
    qdd1: ca.SX
    qdd2: ca.SX
    z1: ca.SX
    z2: ca.SX
    u1: ca.SX
    u2: ca.SX
    O: ca.SX  # 5x1: O1..O5
    g: ca.SX
    phys: ca.SX  # 9x1: PHYSICAL_NAMES

    @property
    def q(self) -> ca.SX:
        return ca.vertcat(self.q1, self.q2)

    def named(self, name: str) -> ca.SX:
        """The input of an emitted function called `name` (emit_functions.INPUT_LEN)."""
        return {
            "q2": self.q2,
            "q": self.q,
            "qd": self.qd,
            "qdd": self.qdd,
            "tau": self.u,
            "z": self.z,
            "o": self.O,
            "g": self.g,
            "phys": self.phys,
        }[name]

    @property
    def qd(self) -> ca.SX:
        return ca.vertcat(self.qd1, self.qd2)

    @property
    def qdd(self) -> ca.SX:
        return ca.vertcat(self.qdd1, self.qdd2)

    @property
    def z(self) -> ca.SX:
        return ca.vertcat(self.z1, self.z2)

    @property
    def u(self) -> ca.SX:
        return ca.vertcat(self.u1, self.u2)


def symbols() -> Symbols:
    s = ca.SX.sym
    return Symbols(
        q1=s("q1"),
        q2=s("q2"),
        qd1=s("qd1"),
        qd2=s("qd2"),
        qdd1=s("qdd1"),
        qdd2=s("qdd2"),
        z1=s("z1"),
        z2=s("z2"),
        u1=s("u1"),
        u2=s("u2"),
        O=s("O", 5),
        g=s("g"),
        phys=s("phys", 9),
    )


def o_from_physical(phys: ca.SX) -> ca.SX:
    """O = [O1..O5] from [m1, m2, l1, l2, lc1, lc2, J1, J2, g] (the paper, Sec. II-A)."""
    m1, m2, l1, _l2, lc1, lc2, J1, J2 = (phys[k] for k in range(8))
    return ca.vertcat(
        m1 * lc1**2 + m2 * (l1**2 + lc2**2) + J1 + J2,
        m2 * l1 * lc2,
        m2 * lc2**2 + J2,
        m1 * lc1 + m2 * l1,
        m2 * lc2,
    )


def mass_matrix(q2, O) -> ca.SX:
    """M(q) of eq. (equ01), as printed."""
    c2 = ca.cos(q2)
    m11 = O[0] + 2 * O[1] * c2
    m12 = O[2] + O[1] * c2
    return ca.blockcat([[m11, m12], [m12, O[2]]])


def mass_det(q2, O) -> ca.SX:
    """|M(q)|."""
    M = mass_matrix(q2, O)
    return M[0, 0] * M[1, 1] - M[0, 1] * M[1, 0]


def coriolis_matrix(q2, qd, O) -> ca.SX:
    """C(q, q̇) of eq. (equ01), as printed."""
    h = O[1] * ca.sin(q2)
    return ca.blockcat([[-h * qd[1], -h * (qd[0] + qd[1])], [h * qd[0], 0]])


def gravity(q, O, g) -> ca.SX:
    """G(q) of eq. (equ01), as printed."""
    return ca.vertcat(
        O[3] * g * ca.cos(q[0]) + O[4] * g * ca.cos(q[0] + q[1]),
        O[4] * g * ca.cos(q[0] + q[1]),
    )


def t22(q2, O) -> ca.SX:
    """T22 = sqrt(|M| / M11), eq. (equ12)."""
    return ca.sqrt(mass_det(q2, O) / mass_matrix(q2, O)[0, 0])


def transform(q2, O) -> ca.SX:
    """T(q), eq. (equaa-100): upper triangular, first row that of M."""
    M = mass_matrix(q2, O)
    return ca.blockcat([[M[0, 0], M[0, 1]], [0, t22(q2, O)]])


def a_matrix_paper(q2, O) -> ca.SX:
    """A(q) as printed in eq. (equ14)."""
    M = mass_matrix(q2, O)
    det = mass_det(q2, O)
    return ca.blockcat(
        [[1 / M[0, 0], -M[0, 1] / ca.sqrt(M[0, 0] * det)], [0, ca.sqrt(det / M[0, 0])]]
    )


def a_matrix_errata(q2, O) -> ca.SX:
    """A(q) as printed in the errata's eq. (10)."""
    M = mass_matrix(q2, O)
    det = mass_det(q2, O)
    return ca.blockcat(
        [[1 / M[0, 0], -M[0, 1] / ca.sqrt(M[0, 0] * det)], [0, ca.sqrt(M[0, 0] / det)]]
    )


def d_matrix(q2, O) -> ca.SX:
    """D(q) of eq. (equ14)."""
    M = mass_matrix(q2, O)
    det = mass_det(q2, O)
    return ca.blockcat([[1, 0], [-M[0, 1] / ca.sqrt(M[0, 0] * det), ca.sqrt(M[0, 0] / det)]])


def delta(q2, O) -> ca.SX:
    """δ(q2) of eq. (equ2a-1)."""
    M = mass_matrix(q2, O)
    return -O[1] * ca.sin(q2) / (ca.sqrt(M[0, 0] * mass_det(q2, O)) * M[0, 0])


def f_vector(q2, z, O) -> ca.SX:
    """f(q, z) of eq. (equ14): [0, δ(q2) z1²]."""
    return ca.vertcat(0, delta(q2, O) * z[0] ** 2)


def x_map_printed(q, O) -> ca.SX:
    """x(q) of eq. (equ3-14) as printed, integrals in closed form.

    x1 = ∫_0^{q1} M11(q2) e^{-(q1-s)} ds + ∫_0^{q1} M12(s) ds
       = M11(q2) (1 - e^{-q1}) + O3 q1 + O2 sin q1;
    x2 = ∫_0^{q2} M12(s) ds = O3 q2 + O2 sin q2.
    """
    m11 = mass_matrix(q[1], O)[0, 0]
    return ca.vertcat(
        m11 * (1 - ca.exp(-q[0])) + int_m12(q[0], O),
        int_m12(q[1], O),
    )


def int_m12(q2, O) -> ca.SX:
    """∫_0^{q2} M12(s) ds = O3 q2 + O2 sin q2 (M12(s) = O3 + O2 cos s)."""
    return O[2] * q2 + O[1] * ca.sin(q2)


def energy_model(q, qd, phys):
    """M, C, G of a planar two-link revolute arm from its energies, by AD.

    Link centres of mass: p1 = lc1 (cos q1, sin q1),
    p2 = l1 (cos q1, sin q1) + lc2 (cos(q1+q2), sin(q1+q2)); gravity g along -y.
    Kinetic energy K = ½ m1 |ṗ1|² + ½ J1 q̇1² + ½ m2 |ṗ2|² + ½ J2 (q̇1+q̇2)²;
    potential P = g (m1 p1_y + m2 p2_y).
    M = ∂²K/∂q̇²; C_kj = Σ_i ½ (∂M_kj/∂q_i + ∂M_ki/∂q_j − ∂M_ij/∂q_k) q̇_i; G = ∂P/∂q.
    Returns (M, C, G) as SX in q, q̇ and the physical parameters.
    """
    m1, m2, l1, _l2, lc1, lc2, J1, J2, g = (phys[k] for k in range(9))
    q1, q2 = q[0], q[1]
    p1 = lc1 * ca.vertcat(ca.cos(q1), ca.sin(q1))
    p2 = l1 * ca.vertcat(ca.cos(q1), ca.sin(q1)) + lc2 * ca.vertcat(
        ca.cos(q1 + q2), ca.sin(q1 + q2)
    )
    v1 = ca.jtimes(p1, q, qd)
    v2 = ca.jtimes(p2, q, qd)
    kinetic = (
        0.5 * m1 * ca.dot(v1, v1)
        + 0.5 * J1 * qd[0] ** 2
        + 0.5 * m2 * ca.dot(v2, v2)
        + 0.5 * J2 * (qd[0] + qd[1]) ** 2
    )
    potential = g * (m1 * p1[1] + m2 * p2[1])
    M, _ = ca.hessian(kinetic, qd)
    dM = [ca.jacobian(M, q[i]) for i in range(2)]  # dM[i] = ∂M/∂q_i (column-stacked)
    dMr = [ca.reshape(d, 2, 2) for d in dM]
    C = ca.SX.zeros(2, 2)
    for k in range(2):
        for j in range(2):
            C[k, j] = sum(
                0.5 * (dMr[i][k, j] + dMr[j][k, i] - dMr[k][i, j]) * qd[i] for i in range(2)
            )
    G = ca.gradient(potential, q)
    return M, C, G


def acceleration(q2, qd, u, O) -> ca.SX:
    """q̈ = M(q)⁻¹ (u − C(q, q̇) q̇) from eq. (equ01) with u = τ − G(q) (the paper's input)."""
    M = mass_matrix(q2, O)
    rhs = u - coriolis_matrix(q2, qd, O) @ qd
    det = mass_det(q2, O)
    return ca.vertcat(
        (M[1, 1] * rhs[0] - M[0, 1] * rhs[1]) / det,
        (M[0, 0] * rhs[1] - M[1, 0] * rhs[0]) / det,
    )


def int_t22(q2, O, panels: int = 8, order: int = 16) -> ca.SX:
    """x2 = ∫_0^{q2} T22(s) ds of the errata's eq. (15), by composite Gauss–Legendre
    quadrature (`panels` equal panels of `order` nodes on [0, q2]); T22 has no elementary
    primitive. Accurate to rounding for |q2| ≤ π on well-conditioned robots; for larger |q2|
    split off whole periods (T22 is 2π-periodic) before calling."""
    nodes, weights = np.polynomial.legendre.leggauss(order)
    width = q2 / panels
    total = 0
    for p in range(panels):
        for xi, w in zip(nodes, weights, strict=True):
            total += float(w) * t22(width * (p + 0.5 + 0.5 * float(xi)), O)
    return 0.5 * width * total
