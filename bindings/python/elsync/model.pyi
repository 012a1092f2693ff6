"""Type stubs of `elsync.model`: shapes are documented per function; every argument is an
array-like broadcasting in its leading dimensions, every result a float64 ndarray."""

import numpy as np
from numpy.typing import ArrayLike, NDArray

_F = NDArray[np.float64]

GENERATED: tuple[str, ...]

def o_from_physical(phys: ArrayLike) -> _F:
    """O = [O1..O5] from phys = [m1, m2, l1, l2, lc1, lc2, J1, J2, g]: (..., 9) -> (..., 5)."""

def mass_matrix(q2: ArrayLike, O: ArrayLike) -> _F:
    """M(q), eq. (equ01): q2 (...), O (..., 5) -> (..., 2, 2) with M[..., i, j] = M_ij."""

def mass_matrix_inv(q2: ArrayLike, O: ArrayLike) -> _F:
    """M(q)^-1: q2 (...), O (..., 5) -> (..., 2, 2)."""

def mass_det(q2: ArrayLike, O: ArrayLike) -> _F:
    """|M(q)|: q2 (...), O (..., 5) -> (...)."""

def gravity(q: ArrayLike, O: ArrayLike, g: ArrayLike) -> _F:
    """G(q), eq. (equ01): q (..., 2), O (..., 5), g (...) -> (..., 2)."""

def coriolis_qd(q2: ArrayLike, qd: ArrayLike, O: ArrayLike) -> _F:
    """C(q, q̇) q̇, eq. (equ01): q2 (...), qd (..., 2), O (..., 5) -> (..., 2)."""

def transform(q2: ArrayLike, O: ArrayLike) -> _F:
    """T(q), eq. (equaa-100): q2 (...), O (..., 5) -> (..., 2, 2)."""

def a_matrix(q2: ArrayLike, O: ArrayLike) -> _F:
    """A(q) = T(q)^-1 (errata's eq. (10)): q2 (...), O (..., 5) -> (..., 2, 2)."""

def d_matrix(q2: ArrayLike, O: ArrayLike) -> _F:
    """D(q), eq. (equ14): q2 (...), O (..., 5) -> (..., 2, 2)."""

def d_matrix_inv(q2: ArrayLike, O: ArrayLike) -> _F:
    """D(q)^-1: q2 (...), O (..., 5) -> (..., 2, 2)."""

def delta(q2: ArrayLike, O: ArrayLike) -> _F:
    """δ(q2), eq. (equ2a-1): q2 (...), O (..., 5) -> (...)."""

def f_vector(q2: ArrayLike, z: ArrayLike, O: ArrayLike) -> _F:
    """f(q, z) = [0, δ(q2) z1²], eq. (equ14): q2 (...), z (..., 2), O (..., 5) -> (..., 2)."""

def t22(q2: ArrayLike, O: ArrayLike) -> _F:
    """T22 = sqrt(|M| / M11), eq. (equ12): q2 (...), O (..., 5) -> (...)."""

def int_m12(q2: ArrayLike, O: ArrayLike) -> _F:
    """∫_0^q2 M12(s) ds = O3 q2 + O2 sin q2: q2 (...), O (..., 5) -> (...)."""

def forward_dynamics(q: ArrayLike, qd: ArrayLike, tau: ArrayLike, O: ArrayLike, g: ArrayLike) -> _F:
    """q̈ = M^-1 (τ − C q̇ − G): q, qd, tau (..., 2), O (..., 5), g (...) -> (..., 2)."""

def forward_dynamics_jac(
    q: ArrayLike, qd: ArrayLike, tau: ArrayLike, O: ArrayLike, g: ArrayLike
) -> _F:
    """∂q̈/∂(q1, q2, q̇1, q̇2): (..., 2, 4) with J[..., i, j] = ∂q̈_i/∂x_j."""

def z_from_qd(q2: ArrayLike, qd: ArrayLike, O: ArrayLike) -> _F:
    """z = T(q) q̇, eq. (equ02): q2 (...), qd (..., 2), O (..., 5) -> (..., 2)."""

def z_dot(q2: ArrayLike, qd: ArrayLike, qdd: ArrayLike, O: ArrayLike) -> _F:
    """ż = Ṫ q̇ + T q̈: q2 (...), qd, qdd (..., 2), O (..., 5) -> (..., 2)."""

def plant_rates(q: ArrayLike, qd: ArrayLike, tau: ArrayLike, O: ArrayLike, g: ArrayLike) -> _F:
    """[q̈1, q̈2, M11(q2) q̇1]: q, qd, tau (..., 2), O (..., 5), g (...) -> (..., 3)."""

def controller_terms(q: ArrayLike, O: ArrayLike, g: ArrayLike) -> _F:
    """[∫_0^q2 M12, δ, D21, D22, G1, G2]: q (..., 2), O (..., 5), g (...) -> (..., 6)."""

def energy(q: ArrayLike, qd: ArrayLike, O: ArrayLike, g: ArrayLike) -> _F:
    """½ q̇ᵀ M q̇ + g (O4 sin q1 + O5 sin(q1 + q2)): q, qd (..., 2), O (..., 5), g (...) -> (...)."""

M = mass_matrix
G = gravity
T = transform
A = a_matrix
D = d_matrix
f = f_vector
