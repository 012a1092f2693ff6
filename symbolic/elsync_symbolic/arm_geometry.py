"""The geometry of an arm's inertia metric M(q) that decides whether the paper's upper
triangular transformation exists: Christoffel symbols, the reduced metric of a cyclic q1,
the curvature W of its connection, the Killing operator, and ż in the coordinates z = T q̇.

A row of T is a 1-form a (z_i = a·q̇); along M q̈ + C q̇ = u (u = τ − G, eq. (equ01))
ż_i = q̇ᵀ Sym∇a q̇ + (T M⁻¹ u)_i, with ∇ the Levi-Civita connection of M. With q1 cyclic
(∂M/∂q1 ≡ 0) the rest of q carries the reduced metric h_ab = M_ab − M_1a M_1b / M11
(a, b ≥ 2), the metric of the motions M-orthogonal to ∂/∂q1.

All functions take SX expressions in the symbols `q` (column) and return SX.
"""

import casadi as ca


def christoffel_lowered(M: ca.SX, q: ca.SX) -> list[list[list[ca.SX]]]:
    """Γ[k][i][j] = ½(∂_i M_kj + ∂_j M_ki − ∂_k M_ij)."""
    n = q.numel()
    d = [[ca.jacobian(M[k, j], q) for j in range(n)] for k in range(n)]  # d[k][j][i] = ∂_i M_kj
    return [
        [[0.5 * (d[k][j][i] + d[k][i][j] - d[i][j][k]) for j in range(n)] for i in range(n)]
        for k in range(n)
    ]


def connection(M: ca.SX, q: ca.SX, k: int, x: ca.SX, y: ca.SX) -> ca.SX:
    """Γ^k(x, y) = (M⁻¹)_k· Γ_·ij x^i y^j: component k of the Christoffel form on vectors."""
    gamma = christoffel_lowered(M, q)
    n = q.numel()
    lowered = ca.vertcat(
        *[sum(gamma[m][i][j] * x[i] * y[j] for i in range(n) for j in range(n)) for m in range(n)]
    )
    return ca.solve(M, lowered)[k]


def reduced_metric(M: ca.SX) -> ca.SX:
    """h_ab = M_ab − M_1a M_1b / M11 for a, b ≥ 2 (the metric of the quotient by ∂/∂q1)."""
    row = M[0, 1:]
    return M[1:, 1:] - (row.T @ row) / M[0, 0]


def curvature_w(M: ca.SX, q: ca.SX) -> ca.SX:
    """W = −M11² [∂3(M12/M11) − ∂2(M13/M11)] (n = 3): the curvature of the connection
    1-form (M12 dq2 + M13 dq3)/M11 of the cyclic coordinate, scaled by M11²."""
    a2, a3 = M[0, 1] / M[0, 0], M[0, 2] / M[0, 0]
    return -(M[0, 0] ** 2) * (ca.jacobian(a2, q[2]) - ca.jacobian(a3, q[1]))


def killing_residual(h: ca.SX, x: ca.SX, b: ca.SX) -> ca.SX:
    """Sym∇b of the metric h in coordinates x, as its independent entries: (∂_a b_c + ∂_c b_a
    − 2 Γ^d_ac b_d) for a ≤ c. b is a Killing 1-form of h iff this vanishes."""
    m = x.numel()
    gamma = christoffel_lowered(h, x)
    raised = ca.solve(h, b)  # Γ^d_ac b_d = Γ_{e,ac} (h⁻¹)^{ed} b_d
    entries = []
    for a in range(m):
        for c in range(a, m):
            symmetric = ca.jacobian(b[c], x[a]) + ca.jacobian(b[a], x[c])
            entries.append(symmetric - 2 * sum(gamma[e][a][c] * raised[e] for e in range(m)))
    return ca.vertcat(*entries)


def z_rate(M: ca.SX, q: ca.SX, T: ca.SX, z: ca.SX, u: ca.SX) -> ca.SX:
    """ż = Ṫ q̇ + T q̈ along M q̈ + C q̇ = u, expressed in (q, z, u) with q̇ = T⁻¹ z."""
    n = q.numel()
    qd = ca.SX.sym("qd_", n)
    gamma = christoffel_lowered(M, q)
    quadratic = ca.vertcat(
        *[sum(gamma[k][i][j] * qd[i] * qd[j] for i in range(n) for j in range(n)) for k in range(n)]
    )
    qdd = ca.solve(M, u - quadratic)
    zd = ca.jtimes(T @ qd, q, qd) + T @ qdd
    return ca.substitute(zd, qd, ca.solve(T, z))
