"""One timed closed-loop run by a peer: `sim.py PROBLEM METHOD PARAM` prints JSON with the
wall time of the integration alone, the final state and the number of RHS evaluations.

METHOD: scipy-RK45 | scipy-DOP853 (PARAM = rtol = atol; numpy RHS of closed_loop.py),
casadi-cvodes (PARAM = reltol = abstol; BDF; CasADi's SX virtual machine evaluates the RHS),
casadi-cvodes-jit (the same with CasADi's JIT: RHS and Jacobian compiled by `gcc JIT_FLAGS`
when the integrator is built, outside the timed call), casadi-rk4 (PARAM = dt; a CasADi RK4 step
Function iterated with mapaccum)."""

import json
import sys
import time

import casadi as ca
import casadi_loop
import closed_loop
import numpy as np
from scipy.integrate import solve_ivp


def scipy_run(problem, method, tol):
    sys_ = closed_loop.ClosedLoop(problem)
    start = time.perf_counter()
    sol = solve_ivp(
        sys_.rhs,
        (0.0, problem["horizon"]),
        np.array(problem["y0"]),
        method=method,
        rtol=tol,
        atol=tol,
    )
    seconds = time.perf_counter() - start
    if not sol.success:
        raise SystemExit(f"solve_ivp {method} failed: {sol.message}")
    return seconds, sol.y[:, -1], sol.nfev


JIT_FLAGS = ["-O3"]


def cvodes_run(problem, tol, jit):
    t, y, dy = casadi_loop.build(problem)
    opts = {"abstol": tol, "reltol": tol, "max_num_steps": 10**7}
    if jit:
        opts |= {"jit": True, "compiler": "shell", "jit_options": {"flags": JIT_FLAGS}}
    f = ca.integrator("F", "cvodes", {"t": t, "x": y, "ode": dy}, 0.0, problem["horizon"], opts)
    start = time.perf_counter()
    out = f(x0=problem["y0"])
    seconds = time.perf_counter() - start
    return seconds, np.array(out["xf"]).ravel(), f.stats()["nfevals"]


def casadi_rk4_run(problem, dt):
    t, y, dy = casadi_loop.build(problem)
    f = ca.Function("f", [t, y], [dy])
    steps = int(round(problem["horizon"] / dt))
    h = problem["horizon"] / steps
    k1 = f(t, y)
    k2 = f(t + h / 2, y + h / 2 * k1)
    k3 = f(t + h / 2, y + h / 2 * k2)
    k4 = f(t + h, y + h * k3)
    step = ca.Function("step", [y, t], [y + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)])
    loop = step.mapaccum("loop", steps)
    grid = ca.DM(np.arange(steps) * h).T
    start = time.perf_counter()
    ys = loop(ca.DM(problem["y0"]), grid)
    seconds = time.perf_counter() - start
    return seconds, np.array(ys[:, -1]).ravel(), 4 * steps


def main():
    problem_file, method, param = sys.argv[1], sys.argv[2], float(sys.argv[3])
    problem = closed_loop.load(problem_file)
    if method.startswith("scipy-"):
        seconds, yf, nfev = scipy_run(problem, method.removeprefix("scipy-"), param)
    elif method in ("casadi-cvodes", "casadi-cvodes-jit"):
        seconds, yf, nfev = cvodes_run(problem, param, jit=method.endswith("-jit"))
    elif method == "casadi-rk4":
        seconds, yf, nfev = casadi_rk4_run(problem, param)
    else:
        raise SystemExit(f"sim.py: unknown method {method}")
    print(json.dumps({"median_s": seconds, "final_state": yf.tolist(), "rhs_evaluations": nfev}))


if __name__ == "__main__":
    main()
