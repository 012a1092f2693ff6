"""reports/bench/results.md and ratios.svg from the data of run.py."""

import json

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

GIB = 1024.0


def _tol(x):
    """1e-10, 5e-13 (not 1e-010 or 5e-13 with a padded exponent)."""
    return f"{x:g}".replace("e-0", "e-")


def _best(cases, prefix, target, tuned=False):
    """The fastest adaptive method of `prefix` whose error is ≤ target, among the methods with
    (tuned) or without a setting picked for this scenario; None if there is none."""
    c = {
        k: v
        for k, v in cases.items()
        if k.startswith(prefix)
        and v["tolerance"] is not None
        and v["error"] <= target
        and v.get("tuned", False) == tuned
    }
    if not c:
        return None
    k = min(c, key=lambda k: c[k]["median_s"])
    setting = f", switch_at = {c[k]['switch_at_s']:g} s" if tuned else ""
    return f"{k} (rtol = atol = {_tol(c[k]['tolerance'])}{setting})", c[k]


OWN_RK4 = "elsync RK4 dt=1e-4"


def _rk4_peers(sim):
    """The peers' fixed-step RK4 runs (compared with OWN_RK4, method to method)."""
    return [k for k, v in sim.items() if v["tolerance"] is None and not k.startswith("elsync")]


def _c_peer(sim):
    """(name, case) of the generated-C peer, the one run that records compiler flags."""
    return next((k, v) for k, v in sim.items() if "cflags" in v)


def _ladder_rows(sim, target_error, where=""):
    """The best-vs-best rows of one scenario's ladder (and the tuned rows where it has them)."""
    own_best = {
        "best vs best": _best(sim, "elsync", target_error),
        "best vs elsync's hand-over tuned to this scenario": _best(
            sim, "elsync", target_error, tuned=True
        ),
    }
    out = []
    for prefix, target in (("scipy", 500), ("CasADi", 10)):
        peer = _best(sim, prefix, target_error)
        if peer is None:  # no method of this peer reached the target (listed in the section)
            continue
        pn, p = peer
        for how, own in own_best.items():
            if own is not None:
                en, el = own
                comparison = f"closed loop{where} to error ≤ {_tol(target_error)}, {how}"
                out.append((comparison, pn, p["median_s"], en, el["median_s"], target))
    return out


def rows(data):
    """(comparison, peer, peer s, elsync, elsync s, target ratio)."""
    sim = data["simulation"]["paper"]
    target_error = data["target_error"]
    out = _ladder_rows(sim, target_error)
    for name, case in data.get("variants", {}).get("cases", {}).items():
        out += _ladder_rows(case["paper"], target_error, f" ({name})")
    own = sim[OWN_RK4]
    for peer in _rk4_peers(sim):
        out.append(
            (
                "closed loop, RK4 dt = 1e-4 (own method)",
                f"{peer} (gcc {sim[peer]['cflags']})" if "cflags" in sim[peer] else peer,
                sim[peer]["median_s"],
                OWN_RK4,
                own["median_s"],
                1,
            )
        )
    targets = {"numpy dense": 5, "scipy.sparse iterative": 1, "CVXPY+Clarabel": 1}
    for key, cases in data["gains"].items():
        for peer, c in cases.items():
            if peer == "elsync":
                continue
            target = targets.get(peer) if key != "n=2000" or peer == "numpy dense" else None
            label = f"gains {key}" if key.startswith("n=") else key
            out.append((label, peer, c["median_s"], "elsync", cases["elsync"]["median_s"], target))
    return out


def _sdp_200(r):
    """The SDP at n = 200: elsync does not solve it; CVXPY+Clarabel alone, as measured."""
    head = (
        "- SDP n = 200: elsync's SDP stops at 100 followers (`SDP_LIMIT` in gains/src/sdp.rs; "
        "clarabel's PSD-cone block grows like n⁴), so there is no elsync time and no ratio. "
        "CVXPY+Clarabel "
        f"alone on the same n = 200 digraph, one run, limits {r['limits']['wall_s']:g} s wall "
        f"time and {r['limits']['rss_mib'] / GIB:g} GiB RSS: "
    )
    if r["finished"]:
        return head + (
            f"finished, {r['median_s']:.1f} s solve ({r['wall_s']:.1f} s for the process), "
            f"peak RSS {r['peak_rss_mib']:.0f} MiB, t = {r['result']['t']:.6g}."
        )
    return head + (
        f"did **not** finish: stopped after {r['wall_s']:.0f} s ({r['stopped_by']}), peak RSS "
        f"{r['peak_rss_mib']:.0f} MiB by then."
    )


def _optimal_p(op):
    """The optimal diagonal P: elsync alone at scale against the targets, then
    elsync against the CVXPY peers on the same SDP."""
    tol = op["gap_tolerance"]
    lines = [
        "",
        "## Optimal diagonal P (issue 15: n = 1,000 ≤ 10 s, n = 10,000 ≤ 2 min, ≤ 2 GiB, "
        f"gap ≤ {tol:g} relative)",
        "",
        f"1-min load average {op['load_average_1min_start']:.1f} at the start of this section, "
        f"{op['load_average_1min_end']:.1f} at its end. Time: elsync's own (graph matrices, "
        "warm start, search, final check); CPU: user + sys of the process.",
        "",
        "| case | method | iterations | wall (s) | CPU (s) | peak RSS (MiB) | value | bound | gap"
        " | stop | target met |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for case, r in op["elsync"].items():
        if not r["finished"]:
            lines.append(
                f"| {case} | | | > {r['wall_s']:.0f} | {r['cpu_s']:.1f} | "
                f"{r['peak_rss_mib']:.0f} | | | | {r['stopped_by']} | **no** |"
            )
            continue
        limit = 10.0 if r["n"] <= 1000 else 120.0
        met = r["wall_s"] <= limit and r["gap"] <= tol and r["peak_rss_mib"] <= 2 * GIB
        lines.append(
            f"| {case} | {r['method']} | {r['iterations']} | {r['wall_s']:.2f} | "
            f"{r['cpu_s']:.1f} | {r['peak_rss_mib']:.0f} | {r['value']:.9g} | {r['bound']:.9g} | "
            f"{r['gap']:.1e} | {r['stop']} | {'yes' if met else '**no**'} |"
        )
    lines += [
        "",
        "Against CVXPY on the same SDP (bench graphs, elsync at gap 1e-6; peers' time is their "
        "solve alone, limits 300 s and 4 GiB):",
        "",
        "| n | elsync wall (s) / CPU (s) | peer | peer solve (s) | peer CPU (s) | peer RSS (MiB) "
        "| peer t − elsync value (relative) | ratio peer/elsync |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for key, row in op["peers"].items():
        own = row["elsync"]
        for name, r in row.items():
            if name == "elsync":
                continue
            mine = f"{own['wall_s']:.3g} / {own['cpu_s']:.1f}"
            if not r["finished"]:
                ratio = r["wall_s"] / own["wall_s"]
                lines.append(
                    f"| {key} | {mine} | {name} | stopped ({r['stopped_by']}) | "
                    f"{r['cpu_s']:.1f} | {r['peak_rss_mib']:.0f} | | > {ratio:.3g} |"
                )
                continue
            lines.append(
                f"| {key} | {mine} | {name} | {r['median_s']:.3g} | {r['cpu_s']:.1f} | "
                f"{r['peak_rss_mib']:.0f} | {r['relative_difference']:.1e} | "
                f"{r['median_s'] / own['wall_s']:.3g} |"
            )
    return lines


def _methods_table(cases):
    """The table of one scenario's methods and its tolerance search."""
    lines = []
    for k, v in cases.items():
        tol = "fixed step" if v["tolerance"] is None else _tol(v["tolerance"])
        lines.append(
            f"| {k} | {tol} | {v['error']:.2e} | {v['rhs_evaluations']} | "
            f"{1e6 * v['median_s'] / v['rhs_evaluations']:.3g} | "
            f"{v['median_s']:.4g} | {v['peak_rss_mib']:.0f} |"
        )
    lines += ["", "Tolerance search (rtol = atol → error):", ""]
    for k, v in cases.items():
        if v["tolerance"] is not None:
            tried = ", ".join(f"{_tol(float(t))} → {e:.2e}" for t, e in v["ladder_tried"].items())
            lines.append(f"- {k}: {tried}")
    return lines


def _variants(section):
    """The paper's scenario with other initial conditions and robots, same rule."""
    lines = [
        "",
        "## Closed loop, other cases of the paper's loop (same graph, gains, leader, 20 s)",
        "",
        *_measured(section),
        "The same tolerance rule and error as above, each against its own reference (elsync "
        "DoPri5 1e-13, checked against scipy DOP853 at 1e-13, or at its tightest 2.3e-14 where "
        "1e-13 does not agree to 1e-9); elsync's untuned methods and each "
        "peer family's fastest on the paper's scenario.",
    ]
    for name, case in section["cases"].items():
        lines += [
            "",
            f"### {name}: `{json.dumps(case['change'])}` (reference and scipy DOP853 "
            f"{_tol(case['reference_check_tolerance'])} agree to "
            f"{case['reference_agreement']:.1e})",
            "",
            "| method | tolerance | error | RHS evaluations | µs per RHS evaluation | median (s) |"
            " peak RSS (MiB) |",
            "|---|---|---|---|---|---|---|",
            *_methods_table(case["paper"]),
        ]
        for k, tried in case["unreached"].items():
            errors = ", ".join(f"{_tol(float(t))} → {e:.2e}" for t, e in tried.items())
            lines.append(f"- {k}: **never reached the target on the ladder**: {errors}")
    return lines


def _measured(section):
    """The date and load line of a section that records them (none for older data)."""
    if "date" not in section:
        return []
    before, after = section["load_average_1min"]
    return [
        f"Measured {section['date']}, 1-min load average {before:.1f} at the start of this "
        f"section, {after:.1f} at its end.",
        "",
    ]


def write(data, out):
    table = rows(data)
    sim = data["simulation"]
    lines = [
        "# elsync against the tools users would pick instead",
        "",
        "Written by `scripts/bench` (do not edit by hand). Raw data: `results.json`. "
        f"Machine: {data['cpus']} CPUs, {data['machine']['release']}; medians of "
        f"{data['rounds']} interleaved runs, each its own process; total {data['wall_s']:.0f} s; "
        f"1-min load average {data['load_average_1min'][0]:.1f} at start, "
        f"{data['load_average_1min'][1]:.1f} at end (the machine is shared); a section run "
        "alone since then states its own date and load.",
        "",
        "| comparison | peer | peer time (s) | elsync | elsync time (s) | ratio peer/elsync"
        " | target | met |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for comp, pn, ps, en, es, target in table:
        r = ps / es
        met = "" if target is None else ("yes" if r >= target else "**no**")
        tgt = "" if target is None else f"≥ {target}"
        lines.append(f"| {comp} | {pn} | {ps:.4g} | {en} | {es:.4g} | {r:.3g} | {tgt} | {met} |")
    lines += [
        "",
        "## Closed loop, paper's scenario (4 followers, 20 s, tanh ε = 0.01)",
        "",
        *_measured(sim),
        f"Error = max over the final ODE state of |y − y_ref| at t = 20 s; reference elsync "
        f"DoPri5 1e-13, agreeing with scipy DOP853 1e-13 to {sim['reference_agreement']:.1e}. "
        "Tolerance: the same rule for every adaptive method, elsync's and the peers': rtol = "
        "atol on the ladder 1e-7, 5e-8, 2e-8, 1e-8, …, 2e-13, 1e-13 (1, 2, 5 per decade), "
        "searched coarse to fine: the decades 1e-7, 1e-8, … in turn down to the first, d, whose "
        f"error is ≤ {_tol(data['target_error'])}; then 5d and 2d, looser first; the first of 5d, "
        "2d, d reaching the target is timed. The best-vs-best rows take the fastest elsync "
        "method without a scenario-specific setting (DoPri5, BDF or auto) against each peer's "
        "fastest, all at their chosen tolerances; the rows marked 'hand-over tuned' take "
        "elsync's DOP853→BDF, whose hand-over time (DOP853 until then, BDF after) was picked "
        "by looking at this scenario's transient (about 1 s), so it is shown apart.",
        "",
        "| method | tolerance | error | RHS evaluations | µs per RHS evaluation | median (s) |"
        " peak RSS (MiB) |",
        "|---|---|---|---|---|---|---|",
    ]
    lines += _methods_table(sim["paper"])
    cn, c = _c_peer(sim["paper"])
    rk4_diffs = ", ".join(
        f"{k} {sim['paper'][k]['max_diff_from_elsync_rk4']:.1e}" for k in _rk4_peers(sim["paper"])
    )
    lines += [
        "",
        f"{cn}: CasADi's CodeGenerator writes C for the SX right-hand side of "
        "`benches/peers/casadi_loop.py`; the hand-written driver `benches/peers/rk4.c` runs the "
        f"RK4 loop (timed with clock_gettime); both compiled with `gcc {c['cflags']}` (no "
        "-march=native) into a temporary directory on every run. Final states against elsync's "
        f"RK4 dt = 1e-4 (run.py's RK4_AGREE: ≤ 1e-10): {rk4_diffs}.",
    ]
    if "variants" in data:
        lines += _variants(data["variants"])
    ring = sim["ring_10000"]
    gn = data["gains"]
    peer_rss = gn["n=100000"]["scipy.sparse iterative"]["peak_rss_mib"]
    lines += [
        "",
        "## Memory (target ≤ 1 GiB each)",
        "",
        f"- 10,000-follower directed ring, 1 s, RK4 dt = 1e-3: {ring['median_s']:.3g} s, "
        f"{ring['agent_steps_per_s']:.3g} agent-steps/s, peak RSS "
        f"{ring['peak_rss_mib']:.0f} MiB ({'met' if ring['peak_rss_mib'] <= GIB else 'NOT met'}).",
        f"- gains n = 100,000: elsync peak RSS {gn['n=100000']['elsync']['peak_rss_mib']:.0f} MiB"
        f", scipy.sparse iterative {peer_rss:.0f} MiB.",
        "",
        "## Gains results (elsync vs peers agree to 1e-6 relative, checked by the script)",
        "",
    ]
    for key, cases in gn.items():
        for name, c in cases.items():
            lines.append(
                f"- {key}, {name}: {c['median_s']:.4g} s, "
                f"{c['peak_rss_mib']:.0f} MiB, {c['result']}"
            )
    if "optimal_p" in data:
        lines += _optimal_p(data["optimal_p"])
    lines += ["", "## Not compared (and why)", "", _sdp_200(data["sdp_n200_peer_alone"])]
    lines.append(
        "- spsolve / shift-invert eigsh at n = 100,000: not run; SuperLU's fill-in on these "
        "digraphs did not finish in 7 minutes when run by hand (benches/README.md)."
    )
    (out / "results.md").write_text("\n".join(lines) + "\n")
    fig, ax = plt.subplots(figsize=(9, 1 + 0.5 * len(table)))
    labels = [f"{c}\n{p}" for c, p, *_ in table]
    ratios = [ps / es for _, _, ps, _, es, _ in table]
    ax.barh(labels, ratios, color="tab:blue")
    for i, (*_, t) in enumerate(table):
        if t is not None:
            ax.plot([t, t], [i - 0.4, i + 0.4], color="tab:red")
    ax.set_xscale("log")
    ax.set_xlabel("peer time / elsync time (red: target)")
    ax.tick_params(axis="y", labelsize=7)
    fig.tight_layout()
    fig.savefig(out / "ratios.svg")
