"""The paper's closed loop in numpy, vectorised over followers: the same equations and the
same ODE state layout as elsync's `toolkit/src/simulate.rs`, on the problem that
`bench problem SCENARIO` resolves (initial state, every arm's O and g, graph, leader, gains).

Per follower i, 9 entries: q (2), q̇ (2), x̂ (2), ẑ (2), P (1); one final entry P₀ (leader).
Model formulas mirror symbolic/elsync_symbolic/model.py (labels of the paper in comments).
"""

import json

import numpy as np
import scipy.sparse as sp

FOURIER_POINTS = 128  # as elsync's x_map::FOURIER_POINTS
TRUNCATION = 1e-18  # as elsync's x_map: drop a_k/k below this fraction of a0


def load(path):
    with open(path) as f:
        return json.load(f)


def mass(q2, o):
    """M11, M12, M22, |M| of eq. (equ01); o columns O1..O5."""
    c2 = np.cos(q2)
    m11 = o[0] + 2 * o[1] * c2
    m12 = o[2] + o[1] * c2
    m22 = o[2] + 0 * c2
    return m11, m12, m22, m11 * m22 - m12 * m12


def t22(q2, o):
    """T22 = sqrt(|M| / M11), eq. (equ12)."""
    m11, _, _, det = mass(q2, o)
    return np.sqrt(det / m11)


def x2_coefficients(o):
    """a0 and a_k/k of T22's cosine series (trapezoid rule), errata eq. (15)."""
    n = FOURIER_POINTS
    theta = 2 * np.pi * np.arange(n) / n
    samples = t22(theta, o)
    a0 = samples.mean()
    k = np.arange(1, n // 2)
    b = 2 / n * np.cos(np.outer(k, theta)) @ samples / k
    keep = np.nonzero(np.abs(b) >= TRUNCATION * abs(a0))[0]
    return a0, b[: keep[-1] + 1] if keep.size else b[:0]


def int_m12(q2, o):
    """∫₀^{q2} M12 = O3 q2 + O2 sin q2."""
    return o[2] * q2 + o[1] * np.sin(q2)


def leader_kinematics(traj, t):
    """q₀(t), q̇₀(t): polynomial plus sinusoids per joint."""
    q, qd = np.zeros(2), np.zeros(2)
    for j, key in enumerate(("q1", "q2")):
        joint = traj[key]
        for k, c in enumerate(joint.get("polynomial", [])):
            q[j] += c * t**k
            if k:
                qd[j] += k * c * t ** (k - 1)
        for s in joint.get("sinusoids", []):
            arg = s["omega"] * t + s.get("phase", 0.0)
            q[j] += s["amplitude"] * np.sin(arg)
            qd[j] += s["amplitude"] * s["omega"] * np.cos(arg)
    return q, qd


def switching(spec):
    kind = spec["kind"]
    if kind == "tanh":
        eps = spec["epsilon"]
        return lambda s: np.tanh(s / eps)
    if kind == "sat":
        eps = spec["epsilon"]
        return lambda s: np.clip(s / eps, -1.0, 1.0)
    return np.sign


class ClosedLoop:
    """rhs(t, y) of the continuous mode, numpy only."""

    def __init__(self, problem):
        fol = problem["followers"]
        self.n = n = len(fol)
        self.o = np.array([f["o"] for f in fol]).T  # 5 x n
        self.g = np.array([f["g"] for f in fol])
        self.b = np.array([f["b"] for f in fol])
        rows, cols, vals = [], [], []
        for i, f in enumerate(fol):
            for j, a in f["in_edges"]:
                rows.append(i)
                cols.append(j)
                vals.append(a)
        adj = sp.csr_matrix((vals, (rows, cols)), shape=(n, n))
        deg = np.asarray(adj.sum(axis=1)).ravel()
        self.lb = (sp.diags(deg + self.b) - adj).tocsr()  # L + B
        coeffs = [x2_coefficients(self.o[:, i]) for i in range(n)]
        self.a0 = np.array([c[0] for c in coeffs])
        width = max(len(c[1]) for c in coeffs)
        self.bk = np.zeros((n, width))
        for i, (_, b) in enumerate(coeffs):
            self.bk[i, : len(b)] = b
        self.k = np.arange(1, width + 1)
        lead = problem["leader"]
        self.o0 = np.array(lead["o"])
        self.a00, self.b0 = x2_coefficients(self.o0)
        self.k0 = np.arange(1, len(self.b0) + 1)
        self.traj = lead["trajectory"]
        self.gains = problem["gains"]
        self.sw = switching(problem["switching"])
        self.nfev = 0

    def x2(self, q2):
        return self.a0 * q2 + np.sum(self.bk * np.sin(np.outer(q2, self.k)), axis=1)

    def leader(self, t, p0):
        q, qd = leader_kinematics(self.traj, t)
        o = self.o0
        m11, m12, _, _ = mass(q[1], o)
        x0 = np.array([p0 + int_m12(q[1], o), self.a00 * q[1] + self.b0 @ np.sin(self.k0 * q[1])])
        z0 = np.array([m11 * qd[0] + m12 * qd[1], t22(q[1], o) * qd[1]])
        return x0, z0, m11 * qd[0]

    def rhs(self, t, y):
        self.nfev += 1
        n, o, gn = self.n, self.o, self.gains
        s9 = y[: 9 * n].reshape(n, 9)
        q2, qd1, qd2 = s9[:, 1], s9[:, 2], s9[:, 3]
        xhat, zhat, path = s9[:, 4:6], s9[:, 6:8], s9[:, 8]
        x0, z0, p0_rate = self.leader(t, y[9 * n])
        m11, m12, m22, det = mass(q2, o)
        sq = np.sqrt(m11 * det)
        # x_i from the measured q and the sensor's P, errata eq. (15)
        x = np.column_stack([path + int_m12(q2, o), self.x2(q2)])
        # eq. (cd-03), (cd-04): x_ir, z_ir, s_i with L + B
        x_ir = self.lb @ x - np.outer(self.b, x0)
        z_ir = self.lb @ zhat - np.outer(self.b, z0)
        s = z_ir + gn["kappa"] * x_ir
        # eq. (equ14): D, δ, f = [0, δ ẑ1²]
        d21, d22 = -m12 / sq, np.sqrt(m11 / det)
        delta = -o[1] * np.sin(q2) / (sq * m11)
        xt = xhat - x
        v = gn["kc1"] * xt - gn["kc2"] * s - gn["kc3"] * self.sw(s)
        v[:, 1] -= delta * zhat[:, 0] ** 2
        # eq. (eq_r2_in): u = D⁻¹ v
        u1 = v[:, 0]
        u2 = (v[:, 1] - d21 * u1) / d22
        # eq. (equ01) with τ = u + G: q̈ = M⁻¹(u − C q̇)
        h = o[1] * np.sin(q2)
        r1 = u1 + h * qd2 * qd1 + h * (qd1 + qd2) * qd2
        r2 = u2 - h * qd1 * qd1
        dy = np.empty_like(y)
        d9 = dy[: 9 * n].reshape(n, 9)
        d9[:, 0], d9[:, 1] = qd1, qd2
        d9[:, 2] = (m22 * r1 - m12 * r2) / det
        d9[:, 3] = (m11 * r2 - m12 * r1) / det
        # observers (ob-03), (ob-08)
        d9[:, 4:6] = -gn["ko1"] * xt + zhat
        d9[:, 6] = -gn["ko2"] * xt[:, 0] + u1
        d9[:, 7] = -gn["ko2"] * xt[:, 1] + delta * zhat[:, 0] ** 2 + d21 * u1 + d22 * u2
        d9[:, 8] = m11 * qd1
        dy[9 * n] = p0_rate
        return dy
