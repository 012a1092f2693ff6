"""Runs elsync and every peer on the same inputs and writes reports/bench/ (results.md,
results.json, ratios.svg). Started by scripts/bench; see benches/README.md.

Accuracy: error = max_k |y_k(20 s) − y_ref,k| over the whole final ODE state (absolute;
entries are O(1)–O(50)); the reference is elsync's DoPri5 at rtol = atol = 1e-13, checked
against scipy's DOP853 at 1e-13 (they must agree to REF_AGREE). Every adaptive method, elsync's
and the peers' alike, is timed at a tolerance rtol = atol of LADDER (1, 2, 5 per decade,
1e-7 … 1e-13) reaching error ≤ TARGET ("matched accuracy"), found by match_accuracy's
coarse-to-fine rule. RK4 dt = 1e-4 is compared method to method; the peers' final states must
equal elsync's to RK4_AGREE. Every run is its own process (peak RSS from os.wait4); timed runs
are interleaved over ROUNDS rounds and the median is reported."""

import json
import os
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
BENCH = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target")) / "release/examples/bench"
OPTIMAL_P = BENCH.parent / "optimal_p"
OUT = ROOT / "reports/bench"
WORK = OUT / "inputs"
PY = sys.executable
PEERS = ROOT / "benches/peers"
# One BLAS thread for every process, elsync's and the peers': elsync is single-threaded, and on
# this shared 2-core machine the peers' default BLAS threads made their times swing (scipy
# iterative at n = 100,000: 2.9-6.6 s with the default against 1.1-1.4 s with one thread).
ENV = {
    **os.environ,
    "PYTHONPATH": f"{PEERS}:{ROOT / 'symbolic'}",
    "OPENBLAS_NUM_THREADS": "1",
    "OMP_NUM_THREADS": "1",
}
# DOP853 up to this time, BDF after it: the hand-over is picked for this scenario's transient
# (toolkit/src/integrate/switched.rs), so the method is reported apart from the untuned ones.
SWITCH_AT_S = 1.0
TUNED = "elsync DOP853→BDF"
TARGET = 1e-8
REF_AGREE = 1e-9  # two tight references from different methods must agree this well
# 1e-7, then 5, 2, 1 × 10^-e for e = 8 … 13, loosest first (decimal literals, not products)
LADDER = [1e-7] + [float(f"{m}e-{e}") for e in range(8, 14) for m in (5, 2, 1)]
# Same method on the same grid: the final states differ by rounding only (measured ≈ 3e-13
# over 800,000 evaluations); RK4's own error here is 3e-8, so a different method or grid
# would show far above this.
RK4_AGREE = 1e-10
ROUNDS = 3
# CVXPY+Clarabel alone at n = 200 (elsync's SDP stops at 100 followers): stopped beyond these.
SDP_200_LIMIT_S = 120.0
SDP_200_LIMIT_MIB = 4096.0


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


def rss_mib(pid):
    """Current resident set of a running process (MiB), 0 once it is gone."""
    try:
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1]) / 1024
    except FileNotFoundError:
        pass
    return 0.0


def run_limited(cmd, limit_s, limit_mib):
    """One process stopped (SIGKILL) beyond limit_s of wall time or limit_mib of RSS (polled
    every 0.2 s): {"finished": True, **its JSON} or {"finished": False, "stopped_by": ...};
    wall_s and peak_rss_mib (os.wait4) either way."""
    start = time.perf_counter()
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, env=ENV, text=True)
    # Drained by a thread: a child whose output outgrows the pipe would otherwise block on its
    # write and be killed as too slow.
    chunks = []
    reader = threading.Thread(target=lambda: chunks.append(proc.stdout.read()))
    reader.start()
    stopped_by = None
    # os.wait4 with WNOHANG both polls and reaps (Popen.poll would reap first and leave
    # wait4 without a child, and without the peak RSS).
    while not (waited := os.wait4(proc.pid, os.WNOHANG))[0]:
        if time.perf_counter() - start > limit_s:
            stopped_by = f"wall time > {limit_s:g} s"
        elif rss_mib(proc.pid) > limit_mib:
            stopped_by = f"RSS > {limit_mib:g} MiB"
        if stopped_by:
            proc.kill()
            waited = os.wait4(proc.pid, 0)
            break
        time.sleep(0.2)
    _, status, usage = waited
    proc.returncode = os.waitstatus_to_exitcode(status)
    reader.join()
    out = "".join(chunks)
    wall = time.perf_counter() - start
    base = {
        "wall_s": wall,
        "process_wall_s": wall,
        "cpu_s": usage.ru_utime + usage.ru_stime,
        "peak_rss_mib": usage.ru_maxrss / 1024,
    }
    if stopped_by:
        return {"finished": False, "stopped_by": stopped_by, **base}
    if proc.returncode != 0:
        raise SystemExit(f"bench: {' '.join(map(str, cmd))} exited with {proc.returncode}")
    # A program's own wall_s (elsync's optimal_p example: the computation alone) wins over
    # the process's, which stays in process_wall_s.
    return {"finished": True, **base, **json.loads(out)}


def elsync_sim(scenario, integrator):
    return [BENCH, "sim", scenario, json.dumps(integrator), "1"]


def peer_sim(problem, method, param):
    return [PY, PEERS / "sim.py", problem, method, str(param)]


def error(r, ref):
    return float(np.max(np.abs(np.array(r["final_state"]) - ref)))


def match_accuracy(name, make, ref, log, target=TARGET, ladder=LADDER):
    """A tolerance of `ladder` (shaped as LADDER: a decade, then 5, 2, 1 × each next decade)
    reaching `target`, coarse to fine: the ladder's decades (LADDER's 1e-7, 1e-8, …) in turn
    down to the first, d, whose error is ≤ target; then 5d and 2d, looser first; the first of
    5d, 2d, d that reaches target is taken (d alone if d is the first decade). Returns the
    tolerance, its run and every tolerance tried with its error; (None, None, tried) if no
    tolerance of the ladder reaches target."""
    tried = {}

    def attempt(tol):
        r = run(make(tol))
        tried[tol] = e = error(r, ref)
        log(f"  {name} tol={tol:g}: error {e:.2e}, {r['median_s']:.4f} s")
        return r if e <= target else None

    for i in range(0, len(ladder), 3):  # the decades sit at 0, 3, 6, …
        hit = attempt(ladder[i])
        if hit is None:
            continue
        for looser in ladder[max(i - 2, 0) : i]:  # 5d, 2d
            r = attempt(looser)
            if r is not None:
                return looser, r, tried
        return ladder[i], hit, tried
    log(f"  {name} never reached error {target:g} on the ladder")
    return None, None, tried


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


def resolve(scen, problem):
    """Writes the resolved closed loop of `scen` for the Python peers to `problem`."""
    resolved = run([BENCH, "problem", scen])
    del resolved["peak_rss_mib"]  # a measurement of the dump, not part of the problem
    problem.write_text(json.dumps(resolved))


# scipy DOP853's tolerances for the check of the reference: 1e-13, then its tightest (scipy
# raises rtol below 100 ε to 100 ε ≈ 2.2e-14) when 1e-13 does not agree to REF_AGREE.
REF_CHECK_TOLS = (1e-13, 2.3e-14)


def reference(scen, problem, log):
    """The reference final state (elsync DoPri5 1e-13), checked against scipy DOP853 (at the
    first of REF_CHECK_TOLS that agrees) to REF_AGREE; returns it, the agreement and the
    tolerance of the check."""
    ref_run = run(elsync_sim(scen, {"kind": "dopri5", "rtol": 1e-13, "atol": 1e-13}))
    ref = np.array(ref_run["final_state"])
    for tol in REF_CHECK_TOLS:
        agree = error(run(peer_sim(problem, "scipy-DOP853", tol)), ref)
        log(f"reference: elsync DoPri5 1e-13 and scipy DOP853 {tol:g} agree to {agree:.2e}")
        if agree <= REF_AGREE:
            return ref, agree, tol
    raise SystemExit(f"bench: references disagree by {agree:.2e} > {REF_AGREE}")


def adaptive_methods(scen, problem):
    """Every adaptive method of the ladder: name -> (tolerance -> command)."""

    def elsync_adaptive(kind, **extra):
        return lambda tol: elsync_sim(scen, {"kind": kind, "rtol": tol, "atol": tol, **extra})

    return {
        "elsync DoPri5": elsync_adaptive("dopri5"),
        "elsync BDF": elsync_adaptive("bdf"),
        "elsync auto": elsync_adaptive("auto"),
        TUNED: elsync_adaptive("dop853_bdf", switch_at=SWITCH_AT_S),
        "scipy RK45": lambda tol: peer_sim(problem, "scipy-RK45", tol),
        "scipy DOP853": lambda tol: peer_sim(problem, "scipy-DOP853", tol),
        "CasADi cvodes (BDF)": lambda tol: peer_sim(problem, "casadi-cvodes", tol),
        "CasADi cvodes (BDF, JIT gcc -O3)": lambda tol: peer_sim(problem, "casadi-cvodes-jit", tol),
    }


def ladders(methods, ref, log, **accuracy):
    """Each method's tolerance by match_accuracy (`accuracy`: its target and ladder, if not
    TARGET and LADDER): (cases for interleave, extra fields, the ladders of the methods that
    never reached the target)."""
    cases, extra, unreached = {}, {}, {}
    for name, make in methods.items():
        tol, first, tried = match_accuracy(name, make, ref, log, **accuracy)
        if tol is None:
            unreached[name] = tried
            continue
        cases[name] = (make(tol), first)
        extra[name] = {"tolerance": tol, "ladder_tried": tried, "tuned": name == TUNED}
    return cases, extra, unreached


def finish(results, extra, ref):
    """Errors against `ref` and the extra fields in each result; the final states dropped."""
    for name, r in results.items():
        r["error"] = error(r, ref)
        r.update(extra[name])
        del r["final_state"]


def simulation(log, build):
    """The closed loop; `build` is a scratch directory for the generated C peer."""
    start, load_start = time.time(), os.getloadavg()[0]
    scen = WORK / "paper_scenario.json"
    problem = WORK / "paper_problem.json"
    resolve(scen, problem)
    ref, agree, _ = reference(scen, problem, log)
    cases, extra, unreached = ladders(adaptive_methods(scen, problem), ref, log)
    if unreached:
        raise SystemExit(f"bench: {', '.join(unreached)} never reached {TARGET:g}")
    extra[TUNED]["switch_at_s"] = SWITCH_AT_S
    log("CasADi-generated C + C RK4 loop: generating and compiling")
    c_build = run([PY, PEERS / "casadi_c.py", problem, build])
    rk4 = {
        "elsync RK4 dt=1e-4": elsync_sim(scen, {"kind": "rk4", "dt": 1e-4}),
        "CasADi RK4 dt=1e-4": peer_sim(problem, "casadi-rk4", 1e-4),
        C_RK4: [*c_build["command"], "1e-4"],
    }
    for name, cmd in rk4.items():
        cases[name] = (cmd, run(cmd))
        extra[name] = {"tolerance": None, "tuned": False}
    extra[C_RK4]["cflags"] = c_build["cflags"]
    results = interleave(cases, log)
    own = np.array(results["elsync RK4 dt=1e-4"]["final_state"])
    for name in ("CasADi RK4 dt=1e-4", C_RK4):
        check_rk4(name, results[name], results["elsync RK4 dt=1e-4"], log)
        extra[name]["max_diff_from_elsync_rk4"] = error(results[name], own)
    finish(results, extra, ref)
    ring = WORK / "ring_10000.json"
    ring_scenario(10_000, ring)
    log("10,000-follower ring, 1 s, RK4 dt=1e-3")
    r = run(elsync_sim(ring, {"kind": "rk4", "dt": 1e-3}))
    del r["final_state"]
    r["agent_steps_per_s"] = 10_000 * 1000 / r["median_s"]
    log(f"  {r['median_s']:.3f} s, {r['peak_rss_mib']:.0f} MiB")
    return {
        "reference_agreement": agree,
        "paper": results,
        "ring_10000": r,
        "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime(start)),
        "load_average_1min": [load_start, os.getloadavg()[0]],
    }


# The paper's scenario with two other initial conditions and with heterogeneous robots (so
# that the closed loop's speed is not tuned to one case): name -> changes to the scenario.
VARIANTS = {
    "initial seed 2": {"initial": {"kind": "random_x", "scale": 3.0, "seed": 2}},
    "initial seed 3, scale 1.5": {"initial": {"kind": "random_x", "scale": 1.5, "seed": 3}},
    "heterogeneous robots": {
        "robots": {
            "2": {
                "m1": 0.7,
                "m2": 0.5,
                "l1": 0.45,
                "l2": 0.35,
                "lc1": 0.22,
                "lc2": 0.17,
                "j1": 0.009,
                "j2": 0.004,
                "g": 9.8,
            },
            "3": {
                "m1": 0.4,
                "m2": 0.3,
                "l1": 0.35,
                "l2": 0.25,
                "lc1": 0.18,
                "lc2": 0.12,
                "j1": 0.005,
                "j2": 0.002,
                "g": 9.8,
            },
        }
    },
}
# The methods run on the variants: elsync's untuned ones and each peer family's fastest on
# the paper's scenario.
VARIANT_METHODS = [
    "elsync DoPri5",
    "elsync BDF",
    "elsync auto",
    "scipy DOP853",
    "CasADi cvodes (BDF, JIT gcc -O3)",
]


def variants(log):
    """The ladder of VARIANT_METHODS on each of VARIANTS."""
    start, load_start = time.time(), os.getloadavg()[0]
    base = json.loads((WORK / "paper_scenario.json").read_text())
    out = {}
    for k, (name, change) in enumerate(VARIANTS.items()):
        log(f"variant: {name}")
        scen, problem = WORK / f"variant_{k}.json", WORK / f"variant_{k}_problem.json"
        scen.write_text(json.dumps(base | change))  # a change replaces whole top-level keys
        resolve(scen, problem)
        ref, agree, check_tol = reference(scen, problem, log)
        every = adaptive_methods(scen, problem)
        methods = {m: every[m] for m in VARIANT_METHODS}
        cases, extra, unreached = ladders(methods, ref, log)
        results = interleave(cases, log)
        finish(results, extra, ref)
        out[name] = {
            "change": change,
            "reference_agreement": agree,
            "reference_check_tolerance": check_tol,
            "paper": results,
            "unreached": unreached,
        }
    return {
        "cases": out,
        "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime(start)),
        "load_average_1min": [load_start, os.getloadavg()[0]],
    }


C_RK4 = "CasADi-generated C + C RK4 loop dt=1e-4"


def check_rk4(name, peer, own, log):
    """A peer's RK4 is elsync's method on elsync's grid: same evaluation count, final states
    equal to RK4_AGREE."""
    d = error(peer, np.array(own["final_state"]))
    log(f"  {name}: final state differs from elsync RK4's by {d:.2e}")
    if peer["rhs_evaluations"] != own["rhs_evaluations"] or d > RK4_AGREE:
        raise SystemExit(
            f"bench: {name} is not elsync's RK4: {peer['rhs_evaluations']} evaluations "
            f"(elsync {own['rhs_evaluations']}), final states differ by {d:.2e} > {RK4_AGREE}"
        )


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


def sdp_200_peer_alone(log):
    """CVXPY+Clarabel at n = 200, one run within SDP_200_LIMIT_S and SDP_200_LIMIT_MIB; elsync
    is not run (its SDP stops at 100 followers, gains/src/sdp.rs), so there is no ratio."""
    graph = WORK / "graph_200.json"
    run([BENCH, "gains", "200", str(GAINS_SEED), "1", graph])  # writes the same digraph
    log("SDP n=200, CVXPY+Clarabel alone")
    r = run_limited([PY, PEERS / "gains.py", graph, "sdp"], SDP_200_LIMIT_S, SDP_200_LIMIT_MIB)
    r["limits"] = {"wall_s": SDP_200_LIMIT_S, "rss_mib": SDP_200_LIMIT_MIB}
    if r["finished"]:
        log(f"  {r['median_s']:.1f} s (solve), {r['peak_rss_mib']:.0f} MiB, t = {r['result']}")
    else:
        log(f"  stopped after {r['wall_s']:.0f} s ({r['stopped_by']}), {r['peak_rss_mib']:.0f} MiB")
    return r


# The optimal diagonal P (gains/src/eigopt): elsync alone at scale, against its targets.
OPTIMAL_P_CASES = [(f, n) for n in (1_000, 10_000) for f in ("bench", "ring", "random")] + [
    ("complete", n) for n in (100, 300, 1_000)
]
# Its ordinary section runs every case; `run.py optimal_p --n 1000` only those of that size.
OPTIMAL_P_N = sorted({n for _, n in OPTIMAL_P_CASES})
OPTIMAL_P_GAP = 1e-4
OPTIMAL_P_LIMIT_S = {1_000: 10.0, 10_000: 120.0}  # elsync's own budget (--max-seconds)
OPTIMAL_P_LIMIT_MIB = 2048.0
# The same SDP by the peers, against elsync's optimal P (eigopt) on the bench family.
OPTIMAL_P_PEER_N = (50, 100, 200)
PEER_LIMIT_S, PEER_LIMIT_MIB = 300.0, 4096.0


def optimal_p(log, sizes=OPTIMAL_P_N):
    """elsync's optimal P at scale (time, memory, certified gap) for the cases of `sizes`,
    then the SDP peers (their values checked against elsync's, see check_optimal_p)."""
    out = {"elsync": {}, "peers": {}, "gap_tolerance": OPTIMAL_P_GAP}
    out["load_average_1min_start"] = os.getloadavg()[0]
    for family, n in (c for c in OPTIMAL_P_CASES if c[1] in sizes):
        budget = OPTIMAL_P_LIMIT_S.get(n, 10.0)
        cmd = [OPTIMAL_P, family, str(n), str(OPTIMAL_P_GAP), str(budget)]
        r = run_limited(cmd, budget + 60.0, OPTIMAL_P_LIMIT_MIB)
        out["elsync"][f"{family} n={n}"] = r
        log(
            f"optimal P {family} n={n}: {r.get('wall_s'):.1f} s, {r['peak_rss_mib']:.0f} MiB, "
            f"gap {r.get('gap')}"
        )
    for n in OPTIMAL_P_PEER_N:
        graph = WORK / f"graph_{n}.json"
        run([BENCH, "gains", str(n), str(GAINS_SEED), "1", graph])
        cases = {"elsync": [OPTIMAL_P, "bench", str(n), "1e-6", "60"]}
        for kind, name in (("sdp", "CVXPY+Clarabel"), ("scs", "CVXPY+SCS")):
            cases[name] = [PY, PEERS / "gains.py", graph, kind]
        row = {name: run_limited(cmd, PEER_LIMIT_S, PEER_LIMIT_MIB) for name, cmd in cases.items()}
        check_optimal_p(n, row)
        out["peers"][f"n={n}"] = row
        log(
            f"optimal P peers n={n}: "
            + ", ".join(f"{k} {v['wall_s']:.2f} s (cpu {v['cpu_s']:.1f} s)" for k, v in row.items())
        )
    out["load_average_1min_end"] = os.getloadavg()[0]
    return out


# CVXPY+Clarabel and elsync solve the same SDP to 1e-6 relative gap or better, so their values
# agree to that; SCS (first order, eps 1e-6 on its scaled residuals) is only recorded.
OPTIMAL_P_AGREE = 1e-6


def check_optimal_p(n, row):
    """CVXPY+Clarabel's t equals elsync's certified value to OPTIMAL_P_AGREE relative."""
    own, peer = row["elsync"], row["CVXPY+Clarabel"]
    for name, r in row.items():
        if name != "elsync" and r["finished"]:
            r["relative_difference"] = abs(r["result"]["t"] - own["value"]) / own["value"]
    if peer["finished"] and peer["relative_difference"] > OPTIMAL_P_AGREE:
        raise SystemExit(
            f"bench: optimal P n={n}: CVXPY+Clarabel t = {peer['result']['t']} "
            f"but elsync {own['value']}"
        )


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


SECTIONS = ("simulation", "variants", "gains", "sdp_200", "optimal_p")


def arguments():
    import argparse

    parser = argparse.ArgumentParser(description="elsync's benchmarks against its peers")
    parser.add_argument(
        "sections",
        nargs="*",
        help=f"sections to run, of {', '.join(SECTIONS)} (default: all); the others keep "
        "their last results.json entries",
    )
    parser.add_argument(
        "--n",
        type=int,
        action="append",
        choices=OPTIMAL_P_N,
        help="optimal_p: only the elsync-alone cases of this size (repeatable)",
    )
    args = parser.parse_args()
    unknown = [s for s in args.sections if s not in SECTIONS]
    if unknown:
        parser.error(f"unknown section {unknown[0]!r}, expected one of {', '.join(SECTIONS)}")
    return args.sections or list(SECTIONS), args.n or OPTIMAL_P_N


def main():
    sections, sizes = arguments()
    WORK.mkdir(parents=True, exist_ok=True)
    (WORK / "paper_scenario.json").write_text((ROOT / "examples/paper_scenario.json").read_text())
    start = time.time()
    load_before = os.getloadavg()[0]
    lines = []

    def log(s):
        print(s, flush=True)
        lines.append(s)

    everything = len(sections) == len(SECTIONS)
    data = {} if everything else json.loads((OUT / "results.json").read_text())
    if "simulation" in sections:
        with tempfile.TemporaryDirectory(prefix="elsync-bench-") as build:
            data["simulation"] = simulation(log, Path(build))
    if "variants" in sections:
        data["variants"] = variants(log)
    if "gains" in sections:
        data["gains"] = gains(log)
    if "sdp_200" in sections:
        data["sdp_n200_peer_alone"] = sdp_200_peer_alone(log)
    if "optimal_p" in sections:
        data["optimal_p"] = optimal_p(log, sizes)
    total = time.time() - start
    if everything:
        data |= {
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
