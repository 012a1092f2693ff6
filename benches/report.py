"""reports/bench/results.md and ratios.svg from the data of run.py."""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

GIB = 1024.0


def _best(cases, prefix, matched=True):
    c = {k: v for k, v in cases.items() if k.startswith(prefix)}
    if matched:
        c = {k: v for k, v in c.items() if v["error"] <= 1e-8}
    k = min(c, key=lambda k: c[k]["median_s"])
    return k, c[k]


def rows(data):
    """(comparison, peer, peer s, elsync, elsync s, ratio, target ratio)."""
    sim = data["simulation"]["paper"]
    en, el = _best(sim, "elsync")
    out = []
    for prefix, target in (("scipy", 200), ("CasADi", 10)):
        pn, p = _best(sim, prefix)
        out.append(
            (
                "closed loop to error ≤ 1e-8, best vs best",
                pn,
                p["median_s"],
                en,
                el["median_s"],
                target,
            )
        )
    out.append(
        (
            "closed loop, RK4 dt = 1e-4 (own method)",
            "CasADi RK4 dt=1e-4",
            sim["CasADi RK4 dt=1e-4"]["median_s"],
            "elsync RK4 dt=1e-4",
            sim["elsync RK4 dt=1e-4"]["median_s"],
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
        f"{data['load_average_1min'][1]:.1f} at end (the machine is shared).",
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
        f"Error = max over the final ODE state of |y − y_ref| at t = 20 s; reference elsync "
        f"DoPri5 1e-13, agreeing with scipy DOP853 1e-13 to {sim['reference_agreement']:.1e}. "
        "Tolerance = the loosest rtol = atol of 1e-7 … 1e-12 reaching 1e-8.",
        "",
        "| method | tolerance | error | RHS evaluations | µs per RHS evaluation | median (s) |"
        " peak RSS (MiB) |",
        "|---|---|---|---|---|---|---|",
    ]
    for k, v in sim["paper"].items():
        tol = "fixed step" if v["tolerance"] is None else f"{v['tolerance']:g}"
        lines.append(
            f"| {k} | {tol} | {v['error']:.2e} | {v['rhs_evaluations']} | "
            f"{1e6 * v['median_s'] / v['rhs_evaluations']:.3g} | "
            f"{v['median_s']:.4g} | {v['peak_rss_mib']:.0f} |"
        )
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
    (out / "results.md").write_text("\n".join(lines) + "\n")
    fig, ax = plt.subplots(figsize=(8, 4))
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
