"""Recursive Newton–Euler in numpy: the independent numeric rigid-body computation that the
CasADi model of `rigid_body` (a Lagrangian one) is checked against.

Everything is in the root frame. Outwards: each body's angular velocity and acceleration and
the acceleration of its frame origin (gravity as an upward acceleration of the root, g e_z);
inwards: the force and moment (about the body's frame origin) that each joint transmits, and
τ_i its component along the joint axis (the moment for a revolute joint, the force for a
prismatic one). It shares only the `Chain` data with the Lagrangian model.
"""

import numpy as np

from .urdf_chain import Chain


def _rotation(axis: np.ndarray, angle: float) -> np.ndarray:
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * (k @ k)


def _bodies(chain: Chain, params: np.ndarray, q: np.ndarray):
    """Per body: (joint axis in the root frame, frame origin, rotation, mass, com, inertia),
    the last three in the root frame."""
    rotation, origin = np.eye(3), np.zeros(3)
    out = []
    for i, joint in enumerate(chain.joints):
        origin = origin + rotation @ joint.origin[:3, 3]
        rotation = rotation @ joint.origin[:3, :3]
        axis = rotation @ joint.axis
        if joint.kind == "revolute":
            rotation = rotation @ _rotation(joint.axis, q[i])
        else:
            origin = origin + q[i] * axis
        p = params[10 * i : 10 * (i + 1)]
        inertia = np.array([[p[4], p[5], p[6]], [p[5], p[7], p[8]], [p[6], p[8], p[9]]])
        com = origin + rotation @ p[1:4]
        out.append((axis, origin, rotation, p[0], com, rotation @ inertia @ rotation.T))
    return out


def inverse_dynamics(chain: Chain, params, q, qd, qdd, g: float) -> np.ndarray:
    """τ = M(q) q̈ + C(q, q̇) q̇ + G(q) by recursive Newton–Euler (module doc)."""
    bodies = _bodies(chain, params, np.asarray(q, float))
    w, dw = np.zeros(3), np.zeros(3)
    a, prev = np.array([0.0, 0.0, g]), np.zeros(3)  # frame-origin acceleration, its point
    kinematics = []
    for i, (axis, origin, _r, _m, com, _inertia) in enumerate(bodies):
        r = origin - prev
        a = a + np.cross(dw, r) + np.cross(w, np.cross(w, r))
        if chain.joints[i].kind == "revolute":
            dw = dw + axis * qdd[i] + np.cross(w, axis * qd[i])
            w = w + axis * qd[i]
        else:
            a = a + axis * qdd[i] + 2 * np.cross(w, axis * qd[i])
        rc = com - origin
        kinematics.append((w, dw, a + np.cross(dw, rc) + np.cross(w, np.cross(w, rc))))
        prev = origin
    tau = np.zeros(chain.n)
    f_next, n_next, p_next = np.zeros(3), np.zeros(3), np.zeros(3)
    for i in reversed(range(chain.n)):
        axis, origin, _r, m, com, inertia = bodies[i]
        w, dw, a_com = kinematics[i]
        f = m * a_com + f_next
        moment = (
            inertia @ dw
            + np.cross(w, inertia @ w)
            - np.cross(origin - com, f)
            + n_next
            + np.cross(p_next - com, f_next)
        )
        tau[i] = axis @ (moment if chain.joints[i].kind == "revolute" else f)
        f_next, n_next, p_next = f, moment, origin
    return tau


def mass_matrix(chain: Chain, params, q) -> np.ndarray:
    """M(q), column j = τ at q̇ = 0, q̈ = e_j, g = 0."""
    n = chain.n
    eye = np.eye(n)
    return np.column_stack(
        [inverse_dynamics(chain, params, q, np.zeros(n), eye[j], 0.0) for j in range(n)]
    )


def acceleration(chain: Chain, params, q, qd, u, g: float) -> np.ndarray:
    """q̈ of M q̈ + C q̇ = u, the paper's input u = τ − G (eq. equ01)."""
    n = chain.n
    zero = np.zeros(n)
    coriolis = inverse_dynamics(chain, params, q, qd, zero, g) - inverse_dynamics(
        chain, params, q, zero, zero, g
    )
    return np.linalg.solve(mass_matrix(chain, params, q), u - coriolis)
