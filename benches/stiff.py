"""The sparse stiff integrator's rows of issue 13 (item 4, without the analytic Jacobian):
directed rings of 100, 1,000 and 10,000 followers over 20 s at rtol = atol = 1e-6 with
`bdf_sparse`, and the paper's scenario to final-state error <= 1e-8 with `bdf_sparse` and
`auto`, set beside the committed rows of reports/bench/results.json. Started by
`scripts/bench stiff`; writes reports/bench/stiff.md and stiff.json. Every run is its own
process; wall (inside the process, integration only) and the process's CPU time (user + sys)
and peak RSS from os.wait4."""

import json
import os
import subprocess
import sys
import time

import numpy as np
import run as bench

RINGS = [100, 1_000, 10_000]
RING_TOL = 1e-6
RING_HORIZON = 20.0
FLAT_WITHIN = 2.0  # target: cost per follower flat within 2x from 100 to 10,000
RING_10000_WALL_S = 20.0
RING_10000_RSS_MIB = 1024.0


def run_timed(cmd):
    """(parsed JSON stdout, process wall s, CPU s, peak RSS MiB) of one process."""
    start = time.perf_counter()
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, env=bench.ENV, text=True)
    out = proc.stdout.read()
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - start
    if os.waitstatus_to_exitcode(status) != 0:
        raise SystemExit(f"stiff: {' '.join(map(str, cmd))} failed")
    r = json.loads(out)
    r.update(
        process_wall_s=wall,
        cpu_s=usage.ru_utime + usage.ru_stime,
        peak_rss_mib=usage.ru_maxrss / 1024,
    )
    return r


def ring(n, path):
    bench.ring_scenario(n, path)
    s = json.loads(path.read_text())
    s["horizon"] = RING_HORIZON
    path.write_text(json.dumps(s))


def rings(log):
    rows = {}
    for n in RINGS:
        path = bench.WORK / f"ring_{n}_20s.json"
        ring(n, path)
        integ = {"kind": "bdf_sparse", "rtol": RING_TOL, "atol": RING_TOL}
        r = run_timed(bench.elsync_sim(path, integ))
        del r["final_state"]
        r["per_follower_us"] = r["median_s"] / n * 1e6
        r["cpu_per_follower_ms"] = r["cpu_s"] / n * 1e3
        rows[n] = r
        log(
            f"ring {n}: {r['median_s']:.3f} s integration, {r['process_wall_s']:.3f} s process,"
            f" CPU {r['cpu_s']:.3f} s, {r['peak_rss_mib']:.0f} MiB, {r['steps']} steps,"
            f" {r['rhs_evaluations']} evaluations, {r['per_follower_us']:.1f} us/follower"
        )
    return rows


def paper(log):
    scen = bench.WORK / "paper_scenario.json"
    scen.write_text((bench.ROOT / "examples/paper_scenario.json").read_text())
    ref = np.array(
        bench.run(bench.elsync_sim(scen, {"kind": "dopri5", "rtol": 1e-13, "atol": 1e-13}))[
            "final_state"
        ]
    )
    out = {}
    for kind in ["bdf_sparse", "auto", "bdf"]:

        def make(tol, kind=kind):
            return bench.elsync_sim(scen, {"kind": kind, "rtol": tol, "atol": tol})

        tol, _, tried = bench.match_accuracy(f"elsync {kind}", make, ref, log)
        runs = [run_timed(make(tol)) for _ in range(bench.ROUNDS)]
        r = runs[-1]
        r["error"] = bench.error(r, ref)
        del r["final_state"]
        r["median_s"] = float(np.median([x["median_s"] for x in runs]))
        r["cpu_s"] = float(np.median([x["cpu_s"] for x in runs]))
        r.update(tolerance=tol, ladder_tried=tried)
        out[kind] = r
        log(f"paper {kind}: tol {tol:g}, error {r['error']:.2e}, median {r['median_s']:.4f} s")
    return out


def committed():
    """The committed rows of reports/bench/results.json this is set beside."""
    data = json.loads((bench.OUT / "results.json").read_text())
    p = data["simulation"]["paper"]
    keep = ["elsync BDF", "elsync DOP853→BDF", "CasADi cvodes (BDF, JIT gcc -O3)", "scipy DOP853"]
    return {k: {f: p[k][f] for f in ("median_s", "tolerance", "error")} for k in keep}


def write(data):
    (bench.OUT / "stiff.json").write_text(json.dumps(data, indent=1, default=str))
    rows = data["rings"]
    small, big = rows[RINGS[0]], rows[RINGS[-1]]
    flat = max(r["per_follower_us"] for r in rows.values()) / min(
        r["per_follower_us"] for r in rows.values()
    )

    def yes(ok):
        return "yes" if ok else "**no**"

    lines = [
        "# Sparse stiff integrator (issue 13): rings and the paper's scenario",
        "",
        "Written by `scripts/bench stiff` (`benches/stiff.py`; do not edit by hand). Raw data: "
        f"`stiff.json`. Date {data['date']}; 1-min load average {data['load'][0]:.1f} at start, "
        f"{data['load'][1]:.1f} at end, on {os.cpu_count()} CPUs shared with other jobs: wall "
        "times are inflated by the load, CPU time (user + sys of the process) is the steadier "
        "figure. Jacobian values: the emitted analytic closed-loop Jacobian (sim::jacobian).",
        "",
        f"## Directed ring, 20 s, `bdf_sparse` at rtol = atol = {RING_TOL:g}",
        "",
        "| followers | states | integration wall (s) | process wall (s) | CPU (s) | peak RSS (MiB)"
        " | steps | RHS evaluations (w/o Jacobians) | wall per follower (µs) |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for n, r in rows.items():
        lines.append(
            f"| {n} | {9 * n + 1} | {r['median_s']:.3f} | {r['process_wall_s']:.3f} | "
            f"{r['cpu_s']:.3f} | {r['peak_rss_mib']:.0f} | {r['steps']} | "
            f"{r['rhs_evaluations']} | {r['per_follower_us']:.1f} |"
        )
    lines += [
        "",
        f"- 10,000 followers ≤ {RING_10000_WALL_S:g} s: {yes(big['median_s'] <= RING_10000_WALL_S)}"
        f" ({big['median_s']:.2f} s wall, {big['cpu_s']:.2f} s CPU);"
        f" ≤ 1 GiB: {yes(big['peak_rss_mib'] <= RING_10000_RSS_MIB)}"
        f" ({big['peak_rss_mib']:.0f} MiB).",
        f"- cost per follower flat within {FLAT_WITHIN:g}× from {RINGS[0]} to {RINGS[-1]}: "
        f"{yes(flat <= FLAT_WITHIN)} (max/min {flat:.2f}; {small['per_follower_us']:.1f} → "
        f"{big['per_follower_us']:.1f} µs).",
        "",
        "## Paper's scenario to final-state error ≤ 1e-8 (same rule and reference as results.md)",
        "",
        "| method | tolerance | error | RHS evaluations (w/o Jacobians) | median wall (s) "
        "| CPU (s) |",
        "|---|---|---|---|---|---|",
    ]
    for k, r in data["paper"].items():
        lines.append(
            f"| elsync {k} | {r['tolerance']:g} | {r['error']:.2e} | {r['rhs_evaluations']} | "
            f"{r['median_s']:.4f} | {r['cpu_s']:.3f} |"
        )
    lines += ["", "Committed rows of `results.md` (quiet machine) for comparison:", ""]
    lines += ["| method | tolerance | error | median wall (s) |", "|---|---|---|---|"]
    for k, r in data["committed"].items():
        lines.append(f"| {k} | {r['tolerance']} | {r['error']:.2e} | {r['median_s']:.4f} |")
    (bench.OUT / "stiff.md").write_text("\n".join(lines) + "\n")


def main():
    bench.WORK.mkdir(parents=True, exist_ok=True)
    load = [os.getloadavg()[0]]
    date = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())

    def log(s):
        print(s, flush=True)

    which = sys.argv[1:] or ["rings", "paper"]
    data = {"date": date, "rings": {}, "paper": {}, "committed": committed()}
    if "rings" in which:
        data["rings"] = rings(log)
    if "paper" in which:
        data["paper"] = paper(log)
    load.append(os.getloadavg()[0])
    data["load"] = load
    if data["rings"] and data["paper"]:
        write(data)
    else:
        print(json.dumps(data, indent=1, default=str))


if __name__ == "__main__":
    main()
