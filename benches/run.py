"""Runs elsync and every peer on the same inputs and writes reports/bench/ (results.md,
results.json, ratios.svg). Started by scripts/bench; see benches/README.md.

Accuracy: error = max_k |y_k(20 s) − y_ref,k| over the whole final ODE state (absolute;
entries are O(1)–O(50)); the reference is elsync's DoPri5 at rtol = atol = 1e-13, checked
against scipy's DOP853 at 1e-13 (they must agree to REF_AGREE). For each adaptive method the
loosest tolerance of LADDER whose error is ≤ TARGET is timed ("matched accuracy").
Every run is its own process (peak RSS from os.wait4); timed runs are interleaved over
ROUNDS rounds and the median is reported."""

import json
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
BENCH = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target")) / "release/examples/bench"
OUT = ROOT / "reports/bench"
WORK = OUT / "inputs"
PY = sys.executable
PEERS = ROOT / "benches/peers"
ENV = {**os.environ, "PYTHONPATH": f"{PEERS}:{ROOT / 'symbolic'}"}
TARGET = 1e-8
REF_AGREE = 1e-9  # two tight references from different methods must agree this well
LADDER = [1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12]
ROUNDS = 3


def run(cmd):
    """(parsed JSON stdout, peak RSS in MiB) of one process; fails loudly."""
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, env=ENV, text=True)
    out = proc.stdout.read()
    _, status, usage = os.wait4(proc.pid, 0)
    proc.returncode = os.waitstatus_to_exitcode(status)
    if proc.returncode != 0:
        raise SystemExit(f"bench: {' '.join(map(str, cmd))} exited with {proc.returncode}")
    result = json.loads(out)
    result["peak_rss_mib"] = usage.ru_maxrss / 1024
    return result


def elsync_sim(scenario, integrator):
    return [BENCH, "sim", scenario, json.dumps(integrator), "1"]


def peer_sim(problem, method, param):
    return [PY, PEERS / "sim.py", problem, method, str(param)]


def error(r, ref):
    return float(np.max(np.abs(np.array(r["final_state"]) - ref)))


def match_accuracy(name, make, ref, log):
    """The loosest tolerance of LADDER reaching TARGET, with its first run."""
    for tol in LADDER:
        r = run(make(tol))
        e = error(r, ref)
        log(f"  {name} tol={tol:g}: error {e:.2e}, {r['median_s']:.4f} s")
        if e <= TARGET:
            return tol, r
    raise SystemExit(f"bench: {name} never reached error {TARGET} on {LADDER}")


def interleave(cases, log):
    """cases: name -> (command, first result). ROUNDS − 1 more runs each, round-robin."""
    samples = {k: [first] for k, (_, first) in cases.items()}
    for _ in range(ROUNDS - 1):
        for k, (cmd, _) in cases.items():
            samples[k].append(run(cmd))
    out = {}
    for k, rs in samples.items():
        times = [r["median_s"] for r in rs]
        out[k] = {
            **rs[-1],
            "times_s": times,
            "median_s": float(np.median(times)),
            "peak_rss_mib": max(r["peak_rss_mib"] for r in rs),
        }
        log(f"  {k}: median {out[k]['median_s']:.4g} s over {times}")
    return out


def ring_scenario(n, path):
    with open(WORK / "paper_scenario.json") as f:
        s = json.load(f)
    edges = [{"from": 0, "to": 1}] + [{"from": k, "to": k % n + 1} for k in range(1, n + 1)]
    s["graph"] = {"leader": 0, "followers": list(range(1, n + 1)), "edges": edges}
    s["horizon"] = 1.0
    with open(path, "w") as f:
        json.dump(s, f)


def simulation(log):
    scen = WORK / "paper_scenario.json"
    problem = WORK / "paper_problem.json"
    problem.write_text(json.dumps(run([BENCH, "problem", scen])))
    log("reference: elsync DoPri5 1e-13 vs scipy DOP853 1e-13")
    ref_run = run(elsync_sim(scen, {"kind": "dopri5", "rtol": 1e-13, "atol": 1e-13}))
    ref = np.array(ref_run["final_state"])
    check = run(peer_sim(problem, "scipy-DOP853", 1e-13))
    agree = error(check, ref)
    log(f"  references agree to {agree:.2e}")
    if agree > REF_AGREE:
        raise SystemExit(f"bench: references disagree by {agree:.2e} > {REF_AGREE}")
    methods = {
        "elsync DoPri5": lambda tol: elsync_sim(scen, {"kind": "dopri5", "rtol": tol, "atol": tol}),
        "scipy RK45": lambda tol: peer_sim(problem, "scipy-RK45", tol),
        "scipy DOP853": lambda tol: peer_sim(problem, "scipy-DOP853", tol),
        "CasADi cvodes (BDF)": lambda tol: peer_sim(problem, "casadi-cvodes", tol),
    }
    cases, tols = {}, {}
    for name, make in methods.items():
        tol, first = match_accuracy(name, make, ref, log)
        cases[name] = (make(tol), first)
        tols[name] = tol
    rk4 = {
        "elsync RK4 dt=1e-4": elsync_sim(scen, {"kind": "rk4", "dt": 1e-4}),
        "CasADi RK4 dt=1e-4": peer_sim(problem, "casadi-rk4", 1e-4),
    }
    for name, cmd in rk4.items():
        cases[name] = (cmd, run(cmd))
        tols[name] = None
    results = interleave(cases, log)
    for name, r in results.items():
        r["error"] = error(r, ref)
        r["tolerance"] = tols[name]
        del r["final_state"]
    e = abs(results["elsync RK4 dt=1e-4"]["error"] - results["CasADi RK4 dt=1e-4"]["error"])
    log(f"  RK4 dt=1e-4: elsync and CasADi errors differ by {e:.2e}")
    ring = WORK / "ring_10000.json"
    ring_scenario(10_000, ring)
    log("10,000-follower ring, 1 s, RK4 dt=1e-3")
    r = run(elsync_sim(ring, {"kind": "rk4", "dt": 1e-3}))
    del r["final_state"]
    r["agent_steps_per_s"] = 10_000 * 1000 / r["median_s"]
    log(f"  {r['median_s']:.3f} s, {r['peak_rss_mib']:.0f} MiB")
    return {"reference_agreement": agree, "paper": results, "ring_10000": r}


GAINS_SEED = 1  # the gains crate's own benchmark graphs (gains/benches/README.md)
GAINS_CASES = {
    "n=2000": (["gains", "2000"], ["numpy dense", "scipy.sparse", "scipy.sparse iterative"]),
    # spsolve / shift-invert eigsh at n = 100,000: SuperLU's fill-in on these random digraphs
    # did not finish in 7 minutes (benches/README.md), so only the iterative peer runs there.
    "n=100000": (["gains", "100000"], ["scipy.sparse iterative"]),
    # elsync's SDP is limited to 100 followers (gains/src/sdp.rs); n = 50 takes about 0.5 s.
    "SDP n=50": (["sdp", "50"], ["CVXPY+Clarabel"]),
}
PEER_KIND = {
    "numpy dense": "dense",
    "scipy.sparse": "sparse",
    "scipy.sparse iterative": "iterative",
    "CVXPY+Clarabel": "sdp",
}


def gains(log):
    results = {}
    for key, (elsync_args, peers) in GAINS_CASES.items():
        graph = WORK / f"graph_{elsync_args[1]}.json"
        cmd = [BENCH, *elsync_args, str(GAINS_SEED), "1", graph]
        cases = {"elsync": (cmd, run(cmd))}
        for peer in peers:
            cmd = [PY, PEERS / "gains.py", graph, PEER_KIND[peer]]
            cases[peer] = (cmd, run(cmd))
        log(key)
        results[key] = interleave(cases, log)
        check_gains(key, results[key])
    return results


def check_gains(key, cases):
    """Every peer's numbers agree with elsync's (relative 1e-6: iterative eigensolvers and
    an interior-point SDP are converged to about that)."""
    ref = cases["elsync"]["result"]
    for name, c in cases.items():
        for q, v in c["result"].items():
            if ref.get(q) is None or v is None:
                continue
            if abs(v - ref[q]) > 1e-6 * max(abs(ref[q]), 1e-12):
                raise SystemExit(f"bench: {key} {name} {q} = {v} but elsync {ref[q]}")


def main():
    WORK.mkdir(parents=True, exist_ok=True)
    (WORK / "paper_scenario.json").write_text((ROOT / "examples/paper_scenario.json").read_text())
    start = time.time()
    load_before = os.getloadavg()[0]
    lines = []

    def log(s):
        print(s, flush=True)
        lines.append(s)

    sim = simulation(log)
    gn = gains(log)
    total = time.time() - start
    data = {
        "simulation": sim,
        "gains": gn,
        "wall_s": total,
        "machine": {"release": os.uname().release, "machine": os.uname().machine},
        "cpus": os.cpu_count(),
        "target_error": TARGET,
        "rounds": ROUNDS,
        "load_average_1min": [load_before, os.getloadavg()[0]],
    }
    (OUT / "results.json").write_text(json.dumps(data, indent=1, default=str))
    import report

    report.write(data, OUT)
    log(f"total {total:.0f} s")


if __name__ == "__main__":
    main()
