"""The paper's closed loop as one CasADi SX right-hand side, built per follower from the
CasADi model of symbolic/elsync_symbolic/model.py, on the problem resolved by
`bench problem` (same ODE layout as elsync and closed_loop.py)."""

import casadi as ca
import numpy as np
from closed_loop import leader_kinematics, x2_coefficients

from elsync_symbolic import model


def _x2(q2, o):
    a0, b = x2_coefficients(np.asarray(o))
    return a0 * q2 + sum(float(bk) * ca.sin((k + 1) * q2) for k, bk in enumerate(b))


def _switch(spec):
    if spec["kind"] == "tanh":
        return lambda s: ca.tanh(s / spec["epsilon"])
    if spec["kind"] == "sat":
        return lambda s: ca.fmin(ca.fmax(s / spec["epsilon"], -1), 1)
    return ca.sign


def _leader_q(traj, t):
    """q₀(t), q̇₀(t) as SX in t (leader_kinematics is polymorphic in its arithmetic)."""
    q, qd = [], []
    for key in ("q1", "q2"):
        joint = traj[key]
        qj, qdj = 0, 0
        for k, c in enumerate(joint.get("polynomial", [])):
            qj += c * t**k
            if k:
                qdj += k * c * t ** (k - 1)
        for s in joint.get("sinusoids", []):
            arg = s["omega"] * t + s.get("phase", 0.0)
            qj += s["amplitude"] * ca.sin(arg)
            qdj += s["amplitude"] * s["omega"] * ca.cos(arg)
        q.append(qj)
        qd.append(qdj)
    return ca.vertcat(*q), ca.vertcat(*qd)


assert leader_kinematics  # the numpy twin of _leader_q, used by the numpy peer


def build(problem):
    """(t, y, dy) SX of the closed loop."""
    fol = problem["followers"]
    n = len(fol)
    gn = problem["gains"]
    sw = _switch(problem["switching"])
    t = ca.SX.sym("t")
    y = ca.SX.sym("y", 9 * n + 1)
    lead = problem["leader"]
    o0 = ca.DM(lead["o"])
    q0, qd0 = _leader_q(lead["trajectory"], t)
    x0 = ca.vertcat(y[9 * n] + model.int_m12(q0[1], o0), _x2(q0[1], lead["o"]))
    z0 = model.transform(q0[1], o0) @ qd0
    st = [y[9 * i : 9 * i + 9] for i in range(n)]
    os_ = [ca.DM(f["o"]) for f in fol]
    xs = [
        ca.vertcat(s[8] + model.int_m12(s[1], o), _x2(s[1], f["o"]))
        for s, o, f in zip(st, os_, fol, strict=True)
    ]
    rates = []
    for i, (s, o, f) in enumerate(zip(st, os_, fol, strict=True)):
        q, qd, xhat, zhat, x = s[0:2], s[2:4], s[4:6], s[6:8], xs[i]
        # eq. (cd-03), (cd-04)
        x_ir = sum(a * (x - xs[j]) for j, a in f["in_edges"]) + f["b"] * (x - x0)
        z_ir = sum(a * (zhat - st[j][6:8]) for j, a in f["in_edges"]) + f["b"] * (zhat - z0)
        sv = z_ir + gn["kappa"] * x_ir
        xt = xhat - x
        d = model.d_matrix(q[1], o)
        # eq. (eq_r2_in)
        v = gn["kc1"] * xt - gn["kc2"] * sv - gn["kc3"] * sw(sv) - model.f_vector(q[1], zhat, o)
        u = ca.solve(d, v)
        # eq. (equ01), τ = u + G
        qdd = model.acceleration(q[1], qd, u, o)
        # (ob-03), (ob-08)
        dzhat = -gn["ko2"] * xt + ca.vertcat(0, model.delta(q[1], o) * zhat[0] ** 2) + d @ u
        m11 = model.mass_matrix(q[1], o)[0, 0]
        rates.append(ca.vertcat(qd, qdd, -gn["ko1"] * xt + zhat, dzhat, m11 * qd[0]))
    rates.append(model.mass_matrix(q0[1], o0)[0, 0] * qd0[0])
    return t, y, ca.vertcat(*rates)
