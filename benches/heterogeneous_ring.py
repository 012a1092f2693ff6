"""The scenario of docs/heterogeneous_design.md §5: a directed ring of N followers (leader -> 1,
i -> i+1, N -> 1), each arm within ±25 % of the paper's per physical parameter (Python's
`random.Random(1000)`), the heterogeneous design, k_c2 = 40, tanh ε = 0.01, 20 s, DoPri5 or
`auto` (tolerances alone, rtol 1e-6, atol 1e-8). With a μ (third argument) the design runs the
local position loop (§6: each follower pinned to its own estimate of the leader) at that μ;
without one, the graph loop with μ "auto".

    python benches/heterogeneous_ring.py [N] [dopri5|auto] [MU] > ring.json
    /usr/bin/time -v target/release/elsync simulate --scenario ring.json --json
"""

import json
import random
import sys

PAPER = {
    "m1": 0.5, "m2": 0.4, "l1": 0.4, "l2": 0.3, "lc1": 0.2, "lc2": 0.15,
    "j1": 0.0067, "j2": 0.003, "g": 9.8,
}  # fmt: skip
VARIED = ("m1", "m2", "l1", "l2", "lc1", "lc2", "j1", "j2")


def scenario(n: int, method: str = "dopri5", mu: float | None = None) -> dict:
    rng = random.Random(1000)
    robots = {
        str(k): {p: v * rng.uniform(0.75, 1.25) if p in VARIED else v for p, v in PAPER.items()}
        for k in range(1, n + 1)
    }
    integrator = {"rtol": 1e-6, "atol": 1e-8}
    if method != "auto":
        integrator = {"kind": method, **integrator}
    edges = [{"from": "0", "to": "1", "weight": 1.0}]
    edges += [{"from": str(k), "to": str(k % n + 1), "weight": 1.0} for k in range(1, n + 1)]
    design = {"kind": "heterogeneous", "gamma": "auto", "mu": "auto", "saturation": 0.5}
    if mu is not None:
        design |= {"mu": mu, "position_loop": "local"}
    return {
        "robot": PAPER,
        "robots": robots,
        "graph": {"leader": "0", "followers": [str(k) for k in range(1, n + 1)], "edges": edges},
        "gains": {"ko1": 3, "ko2": 5, "kc1": 5, "kc2": 40, "kc3": 3, "kappa": 1.286915},
        "design": design,
        "horizon": 20,
        "mode": {"kind": "continuous", "integrator": integrator},
        "output": {"csv_interval": 0.1, "converged_threshold": 0.02},
    }


if __name__ == "__main__":
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 1000
    method = sys.argv[2] if len(sys.argv) > 2 else "dopri5"
    mu = float(sys.argv[3]) if len(sys.argv) > 3 else None
    json.dump(scenario(n, method, mu), sys.stdout)
