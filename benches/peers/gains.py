"""The gains crate's quantities with numpy/scipy: `gains.py GRAPH dense|sparse|iterative|sdp` prints
JSON with the wall time and the results. Same graph file as elsync's (`bench gains`).

dense:  L+B dense; H = solve(L+B, 1); P = diag(1/h); Q = P(L+B) + (L+B)ᵀP;
        eigvalsh(Q) (whole spectrum); σ̄ = svd(L+B)[0] — numpy.linalg.
sparse: the same with scipy.sparse: spsolve for H, eigsh shift-invert at 0 for λ_min(Q),
        svds for σ̄(L+B) (SuperLU's fill-in makes this impractical at n = 100,000).
iterative: scipy.sparse without factorisations (see `iterative`).
sdp:    maximise t s.t. P(L+B) + (L+B)ᵀP ⪰ tI, ε ≤ p ≤ 1 (ε as elsync's eigopt::floor) with
        CVXPY and its Clarabel backend.
scs:    the same with CVXPY and SCS (eps 1e-6)."""

import json
import sys
import time

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla


def l_plus_b(graph):
    """L + B (CSR) in the order of `followers`; an edge j→i is a_ij (the gains format)."""
    leader = str(graph["leader"])
    index = {str(f): k for k, f in enumerate(graph["followers"])}
    n = len(index)
    rows, cols, vals = [], [], []
    diag = np.zeros(n)
    for e in graph["edges"]:
        i, w = index[str(e["to"])], e.get("weight", 1.0)
        diag[i] += w
        if str(e["from"]) != leader:
            rows.append(i)
            cols.append(index[str(e["from"])])
            vals.append(-w)
    off = sp.csr_matrix((vals, (rows, cols)), shape=(n, n))
    return (off + sp.diags(diag)).tocsr()


def dense(lb):
    a = lb.toarray()
    h = np.linalg.solve(a, np.ones(len(a)))
    p = 1 / h
    q = p[:, None] * a + (p[:, None] * a).T
    eig = np.linalg.eigvalsh(q)
    sigma = np.linalg.svd(a, compute_uv=False)[0]
    return h, p, eig[0], sigma


def sparse(lb):
    h = spla.spsolve(lb.tocsc(), np.ones(lb.shape[0]))
    p = 1 / h
    pl = sp.diags(p) @ lb
    q = (pl + pl.T).tocsc()
    lam = spla.eigsh(q, k=1, sigma=0, which="LM", return_eigenvectors=False)[0]
    sigma = spla.svds(lb, k=1, return_singular_vectors=False)[0]
    return h, p, lam, sigma


def iterative(lb):
    """What a user does when spsolve's fill-in is too large: BiCGSTAB (Jacobi) for H,
    Lanczos (eigsh, smallest algebraic) on Q, svds for σ̄."""
    n = lb.shape[0]
    jacobi = sp.diags(1 / lb.diagonal())
    h, info = spla.bicgstab(lb, np.ones(n), M=jacobi, rtol=1e-13, maxiter=10_000)
    if info != 0:
        raise SystemExit(f"bicgstab did not converge: info {info}")
    p = 1 / h
    pl = sp.diags(p) @ lb
    q = (pl + pl.T).tocsr()
    lam = spla.eigsh(q, k=1, which="SA", tol=1e-12, return_eigenvectors=False)[0]
    sigma = spla.svds(lb, k=1, return_singular_vectors=False)[0]
    return h, p, lam, sigma


def sdp(lb, solver="CLARABEL"):
    import cvxpy as cp

    a = lb.toarray()
    n = len(a)
    h = np.linalg.solve(a, np.ones(n))
    w = np.linalg.solve(a.T, np.ones(n)) / h  # the warm start diag(y/h) of eigopt
    eps = min(1e-4, 0.5 * h.min() / h.max(), 0.5 * w.min() / w.max())
    p, t = cp.Variable(n), cp.Variable()
    pa = cp.diag(p) @ a
    q = pa + pa.T
    prob = cp.Problem(cp.Maximize(t), [(q + q.T) / 2 - t * np.eye(n) >> 0, p <= 1, p >= eps])
    if solver == "SCS":
        prob.solve(solver=cp.SCS, eps=1e-6)
    else:
        prob.solve(solver=cp.CLARABEL)
    return prob.value


def main():
    with open(sys.argv[1]) as f:
        lb = l_plus_b(json.load(f))
    kind = sys.argv[2]
    start = time.perf_counter()
    if kind in ("sdp", "scs"):
        result = {"t": sdp(lb, "SCS" if kind == "scs" else "CLARABEL")}
    else:
        h, p, lam, sigma = {"dense": dense, "sparse": sparse, "iterative": iterative}[kind](lb)
        result = {
            "h_min": h.min(),
            "h_max": h.max(),
            "lambda_max_p": p.max(),
            "lambda_min_q": lam,
            "sigma_max": sigma,
        }
    seconds = time.perf_counter() - start
    print(json.dumps({"median_s": seconds, "result": {k: float(v) for k, v in result.items()}}))


if __name__ == "__main__":
    main()
