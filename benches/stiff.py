"""The stiff integrator's ring rows: directed rings of 100, 1,000 and
10,000 followers over 20 s at rtol = atol = 1e-6 with `auto` and `bdf_sparse`, at gains the
theorem admits for the ring, and the 100-ring's ladder to equal accuracy (each method's time to
a final-state error ≤ 1e-4 against a checked reference), the peer CasADi cvodes beside elsync.
The paper's scenario ladder (elsync's methods, `auto` among them, against CasADi cvodes and
scipy) is `scripts/bench simulation` (reports/bench/results.md).
Started by `scripts/bench stiff`; writes reports/bench/stiff.md and stiff.json. Every run is
its own process, stopped beyond LIMIT_S of wall time; integration wall time (inside the
process), the process's CPU time (user + sys) and peak RSS from os.wait4.

Gains: the paper's, except k_c2 = 1.05 × the bound of eq. (eq_r2_them) for the ring at the
paper's κ with Lemma 2's P (`elsync gains --json`, p[0].kc2_bound), rounded up. With the
paper's k_c2 = 6 (below the bound for every ring here: 1,853 at 100 followers) the 1,000-ring
is not a converging loop to time: its states grow along the ring (max |y| ≈ 4e3 at t ≈ 12 s)."""

import json
import math
import os
import subprocess
import time

import numpy as np
import run as bench

RINGS = [100, 1_000, 10_000]
RING_TOL = 1e-6
RING_HORIZON = 20.0
KC2_FACTOR = 1.05
METHODS = {100: ["auto", "bdf_sparse"], 1_000: ["auto", "bdf_sparse"], 10_000: ["auto"]}
# The peer on the same networks (CasADi's cvodes, BDF, SX virtual machine: its JIT compile of a
# 1,000-follower expression is not a fair part of a run), up to the size where it stops.
PEER = "casadi-cvodes"
PEER_RINGS = [100, 1_000]
LIMIT_S = 300.0
LIMIT_MIB = 4096.0
FLAT_WITHIN = 2.0  # target: cost per follower flat within 2x from 100 to 10,000
RING_10000_WALL_S = 20.0
RING_10000_RSS_MIB = 1024.0
ELSYNC = bench.BENCH.parent.parent / "elsync"
# Equal accuracy on one ring (equal tolerance is not equal accuracy: at rtol = atol = 1e-6 on
# the 100-ring cvodes' final state is 5.6× closer to a tight reference than `auto`'s and 2.7×
# than `bdf_sparse`'s, stiff.json of 2026-12-17 06:18 UTC): each
# method's time to a final-state error ≤ ACCURACY_TARGET (rad, rad/s and the observer and
# path states alike: max norm), by run.py's matched-accuracy ladder, against a reference by
# `bdf_sparse` at ACCURACY_REF_TOL that cvodes at ACCURACY_REF_CHECK_TOL must meet within
# ACCURACY_REF_AGREE. The 1,000-ring is not laddered: its tolerance-1e-6 runs take 1-3 min.
ACCURACY_RING = 100
ACCURACY_TARGET = 1e-4
# 1e-6, then 5, 2, 1 × 10^-e for e = 7 … 10 (the shape of run.py's LADDER)
ACCURACY_LADDER = [1e-6] + [float(f"{m}e-{e}") for e in range(7, 11) for m in (5, 2, 1)]
ACCURACY_REF_TOL = 1e-11
ACCURACY_REF_CHECK_TOL = 1e-10
ACCURACY_REF_AGREE = ACCURACY_TARGET / 10


def kc2_bound(path, kappa):
    graph = path.with_name(path.stem + "_graph.json")
    graph.write_text(json.dumps(json.loads(path.read_text())["graph"]))
    cmd = [ELSYNC, "gains", "--graph", graph, "--kappa", repr(kappa), "--p", "lemma2", "--json"]
    out = subprocess.run(cmd, capture_output=True, text=True, check=True).stdout
    bound = json.loads(out)["p"][0]["kc2_bound"]
    if bound is None:
        raise SystemExit(f"stiff: no k_c2 bound for {graph} (Q not positive definite)")
    return bound


def ring(n):
    """The ring scenario of n followers over RING_HORIZON with the admitted k_c2."""
    path = bench.WORK / f"ring_{n}_20s.json"
    bench.ring_scenario(n, path)
    s = json.loads(path.read_text())
    bound = kc2_bound(path, s["gains"]["kappa"])
    s["horizon"] = RING_HORIZON
    s["gains"]["kc2"] = float(math.ceil(KC2_FACTOR * bound))
    s["output"]["csv_interval"] = RING_HORIZON
    # The scenario's own integrator is checked when it is read (the bench passes its own).
    integ = {"kind": "auto", "rtol": RING_TOL, "atol": RING_TOL}
    s["mode"] = {"kind": "continuous", "integrator": integ}
    path.write_text(json.dumps(s))
    return path, bound, s["gains"]["kc2"]


def peer(path, n, answer, log):
    """The peer on the ring of `path`, its final state against elsync's `answer`."""
    problem = path.with_name(path.stem + "_problem.json")
    bench.resolve(path, problem)
    r = bench.run_limited(bench.peer_sim(problem, PEER, RING_TOL), LIMIT_S, LIMIT_MIB)
    if r["finished"]:
        r["max_diff_from_elsync"] = bench.error(r, answer)
        del r["final_state"]
        log(f"ring {n} {PEER}: {r['median_s']:.3f} s, differs by {r['max_diff_from_elsync']:.1e}")
    return r


def rings(log):
    rows = {}
    for n in RINGS:
        path, bound, kc2 = ring(n)
        answer = None
        for kind in METHODS[n]:
            integ = {"kind": kind, "rtol": RING_TOL, "atol": RING_TOL}
            r = bench.run_limited(bench.elsync_sim(path, integ), LIMIT_S, LIMIT_MIB)
            if r["finished"] and kind == "auto":
                answer = np.array(r["final_state"])
            r.pop("final_state", None)
            r.update(followers=n, kind=kind, kc2_bound=bound, kc2=kc2)
            rows[f"{n} {kind}"] = r
            if r["finished"]:
                log(
                    f"ring {n} {kind}: {r['median_s']:.3f} s integration, CPU {r['cpu_s']:.3f}"
                    f" s, {r['peak_rss_mib']:.0f} MiB, {r['steps']} steps,"
                    f" {r['rhs_evaluations']} evaluations, {r['factorisations']} factorisations"
                )
            else:
                log(f"ring {n} {kind}: stopped ({r['stopped_by']}), CPU {r['cpu_s']:.1f} s")
        if n in PEER_RINGS and answer is not None:
            r = peer(path, n, answer, log)
            r.update(followers=n, kind=PEER, kc2_bound=bound, kc2=kc2)
            rows[f"{n} {PEER}"] = r
    return rows


def equal_accuracy(log):
    """The ACCURACY_RING ring's ladder to ACCURACY_TARGET for `auto`, `bdf_sparse` and the
    peer, medians of run.py's interleaved rounds."""
    path, _, kc2 = ring(ACCURACY_RING)
    problem = path.with_name(path.stem + "_problem.json")
    bench.resolve(path, problem)
    tight = {"kind": "bdf_sparse", "rtol": ACCURACY_REF_TOL, "atol": ACCURACY_REF_TOL}
    ref = np.array(bench.run(bench.elsync_sim(path, tight))["final_state"])
    check = bench.run(bench.peer_sim(problem, PEER, ACCURACY_REF_CHECK_TOL))
    agree = bench.error(check, ref)
    log(
        f"reference: bdf_sparse {ACCURACY_REF_TOL:g} and {PEER} {ACCURACY_REF_CHECK_TOL:g} "
        f"agree to {agree:.2e}"
    )
    if agree > ACCURACY_REF_AGREE:
        raise SystemExit(f"stiff: references disagree by {agree:.2e} > {ACCURACY_REF_AGREE:g}")

    def elsync(kind):
        return lambda tol: bench.elsync_sim(path, {"kind": kind, "rtol": tol, "atol": tol})

    methods = {"auto": elsync("auto"), "bdf_sparse": elsync("bdf_sparse")}
    methods[PEER] = lambda tol: bench.peer_sim(problem, PEER, tol)
    accuracy = {"target": ACCURACY_TARGET, "ladder": ACCURACY_LADDER}
    cases, extra, unreached = bench.ladders(methods, ref, log, **accuracy)
    results = bench.interleave(cases, log)
    bench.finish(results, extra, ref)
    return {
        "followers": ACCURACY_RING,
        "kc2": kc2,
        "reference_agreement": agree,
        "methods": results,
        "unreached": unreached,
    }


def accuracy_lines(acc):
    """The equal-accuracy table and the peer's ratio to elsync's best."""
    n, rows = acc["followers"], acc["methods"]
    lines = [
        "",
        f"## Equal accuracy: the {n}-ring to a final-state error ≤ {ACCURACY_TARGET:g}",
        "",
        f"Reference: `bdf_sparse` at rtol = atol = {ACCURACY_REF_TOL:g}; `{PEER}` at "
        f"{ACCURACY_REF_CHECK_TOL:g} is within {acc['reference_agreement']:.1e} of it "
        f"(required ≤ {ACCURACY_REF_AGREE:g}). Each method's loosest tolerance of the ladder "
        f"{', '.join(f'{t:g}' for t in ACCURACY_LADDER)} (rtol = atol) reaching the error, "
        "run.py's matched-accuracy search; times are medians of "
        f"{bench.ROUNDS} interleaved runs (integration wall inside the process).",
        "",
        "| method | tolerance | error | median (s) | steps | RHS evaluations | factorisations |",
        "|---|---|---|---|---|---|---|",
    ]
    for name, r in rows.items():
        lines.append(
            f"| `{name}` | {r['tolerance']:g} | {r['error']:.2e} | {r['median_s']:.3f} | "
            f"{r.get('steps', '')} | {r.get('rhs_evaluations', '')} | "
            f"{r.get('factorisations', '')} |"
        )
    for name, tried in acc["unreached"].items():
        ladder = ", ".join(f"{t:g}: {e:.1e}" for t, e in tried.items())
        lines.append(f"| `{name}` | not reached ({ladder}) | | | | | |")
    own = [r["median_s"] for name, r in rows.items() if name != PEER]
    if PEER in rows and own:
        lines += [
            "",
            f"- `{PEER}` / elsync's best at equal accuracy: "
            f"{rows[PEER]['median_s'] / min(own):.2f}×.",
        ]
    return lines


def write(data):
    (bench.OUT / "stiff.json").write_text(json.dumps(data, indent=1, default=str))
    rows = data["rings"]

    def yes(ok):
        return "yes" if ok else "**no**"

    lines = [
        "# Stiff integrator (issue 13): directed rings",
        "",
        "Written by `scripts/bench stiff` (`benches/stiff.py`; do not edit by hand). Raw data: "
        f"`stiff.json`. Date {data['date']}; 1-min load average {data['load'][0]:.1f} at start, "
        f"{data['load'][1]:.1f} at end, on {os.cpu_count()} CPUs shared with other jobs; CPU "
        "time (user + sys of the process) is the steadier figure. Ring: leader → 1, i → i + 1, "
        f"n → 1, {RING_HORIZON:g} s, rtol = atol = {RING_TOL:g}, the paper's gains and initial "
        f"state rule with k_c2 = ⌈{KC2_FACTOR:g} × bound⌉ (the bound of eq. (eq_r2_them) for the "
        "ring, Lemma 2's P). Each run stopped beyond "
        f"{LIMIT_S:g} s of wall time. The paper's scenario (`auto` against CasADi cvodes and "
        "scipy) is in `results.md`.",
        "",
        "| followers | states | k_c2 bound | k_c2 | method | integration wall (s) | CPU (s) | "
        "peak RSS (MiB) | steps | RHS evaluations | factorisations | CPU per follower (ms) |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows.values():
        n = r["followers"]
        head = f"| {n} | {9 * n + 1} | {r['kc2_bound']:.0f} | {r['kc2']:.0f} | `{r['kind']}` |"
        if r["finished"]:
            lines.append(
                f"{head} {r['median_s']:.2f} | {r['cpu_s']:.2f} | {r['peak_rss_mib']:.0f} | "
                f"{r.get('steps', '')} | {r['rhs_evaluations']} | {r.get('factorisations', '')} | "
                f"{1e3 * r['cpu_s'] / n:.2f} |"
            )
        else:
            lines.append(
                f"{head} stopped ({r['stopped_by']}) | {r['cpu_s']:.1f} | "
                f"{r['peak_rss_mib']:.0f} | | | | |"
            )
    auto = {r["followers"]: r for r in rows.values() if r["kind"] == "auto"}
    big = auto[RINGS[-1]]
    done = {n: r for n, r in auto.items() if r["finished"]}
    per = {n: r["cpu_s"] / n for n, r in done.items()}
    flat = max(per.values()) / min(per.values()) if per else float("nan")
    # Flat "from 100 to 10,000" needs both ends measured.
    flat_met = RINGS[0] in done and RINGS[-1] in done and flat <= FLAT_WITHIN
    steps = {n: r["steps"] for n, r in done.items()}
    met = big["finished"] and big["median_s"] <= RING_10000_WALL_S
    met = met and big["peak_rss_mib"] <= RING_10000_RSS_MIB
    lines += [
        "",
        f"- 10,000 followers ≤ {RING_10000_WALL_S:g} s and ≤ 1 GiB: "
        + (
            f"{yes(met)} ({big['median_s']:.2f} s, {big['peak_rss_mib']:.0f} MiB)."
            if big["finished"]
            else f"**no** (not finished in {LIMIT_S:g} s; {big['peak_rss_mib']:.0f} MiB)."
        ),
        f"- CPU per follower flat within {FLAT_WITHIN:g}× over the finished `auto` runs "
        f"({', '.join(map(str, done))} followers): {yes(flat_met)} (max/min "
        f"{flat:.2f}); steps {', '.join(f'{steps[n]} at {n}' for n in done)}.",
    ]
    peers = [r for r in rows.values() if r["kind"] == PEER]
    lines += [
        f"- The peer, `{PEER}` (CasADi's cvodes: BDF with CasADi's default linear solver, "
        "its SX virtual machine; its process CPU includes building the expression) at the same "
        "tolerance: "
        + "; ".join(
            f"{r['followers']} followers "
            + (
                f"{r['median_s']:.2f} s, final state within {r['max_diff_from_elsync']:.1e} of "
                "elsync `auto`'s"
                if r["finished"]
                else f"stopped ({r['stopped_by']})"
            )
            for r in peers
        )
        + f"; not run at {RINGS[-1]} followers (beyond the size where it stops or elsync "
        "does not finish).",
    ]
    lines += accuracy_lines(data["equal_accuracy"])
    (bench.OUT / "stiff.md").write_text("\n".join(lines) + "\n")


def main():
    bench.WORK.mkdir(parents=True, exist_ok=True)
    load = [os.getloadavg()[0]]
    date = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())

    def log(line):
        print(line, flush=True)

    data = {"date": date, "rings": rings(log), "equal_accuracy": equal_accuracy(log)}
    load.append(os.getloadavg()[0])
    data["load"] = load
    write(data)


if __name__ == "__main__":
    main()
