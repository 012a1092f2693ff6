"""A design sweep on Dask: k_c2 × the switching layer ε × a dropped edge, plotted.

    python examples/python/sweep_on_dask.py OUTPUT_DIR [--tiny]

Notebook-style (each `# %%` is a cell in Jupyter or VS Code). Maps where the paper's design
converges over its gain k_c2 (log grid) and the tanh layer's ε, on the paper's Fig. 1 graph
and on each variant with one edge dropped that still reaches every follower (a plausible
link failure), with the runs spread over a Dask LocalCluster of 2 worker processes on the
loopback interface. A run converges when every follower's ‖x_i − x_0‖ and ‖z_i − z_0‖ stay
below the threshold over the last tenth of the horizon (Theorem 1's promise). Saves
OUTPUT_DIR/sweep_on_dask.png (matplotlib's Agg backend) and prints one line per graph.
`--tiny` (or ELSYNC_EXAMPLE_TINY=1) runs a 2 × 2 grid over 1 s, for CI.
"""

# %% Imports
import argparse
import json
import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402 - the backend must be chosen first
import pandas as pd  # noqa: E402

import elsync.dask  # noqa: E402

THRESHOLD = 1e-2

# %% The graphs: the paper's Fig. 1, and every single-edge drop that keeps it connected
PAPER = json.loads((Path(__file__).resolve().parent.parent / "paper_graph.json").read_text())


def reaches_all(graph: dict) -> bool:
    """Every follower is reachable from the leader (what the theorem needs)."""
    seen, todo = {graph["leader"]}, [graph["leader"]]
    while todo:
        node = todo.pop()
        for e in graph["edges"]:
            if e["from"] == node and e["to"] not in seen:
                seen.add(e["to"])
                todo.append(e["to"])
    return set(graph["followers"]) <= seen


def variants() -> dict[str, dict]:
    """The paper's graph and each variant with one edge dropped that still reaches all."""
    out = {"Fig. 1 graph": PAPER}
    for edge in PAPER["edges"]:
        dropped = {**PAPER, "edges": [e for e in PAPER["edges"] if e != edge]}
        if reaches_all(dropped):
            out[f"without {edge['from']}→{edge['to']}"] = dropped
    return out


# %% The sweep spec: a grid of graph × ε × k_c2 (log), the paper's scenario otherwise
def make_spec(graphs: list[dict], epsilons: list[float], kc2_count: int, horizon: float) -> dict:
    return {
        "base": {
            "horizon": horizon,
            "mode": {
                "kind": "continuous",
                "integrator": {"kind": "dopri5", "rtol": 1e-6, "atol": 1e-8},
            },
            "output": {"csv_interval": horizon, "converged_threshold": THRESHOLD},
        },
        "axes": [
            {"path": "graph", "values": graphs},
            {"path": "switching.epsilon", "values": epsilons},
            {
                "path": "gains.kc2",
                "range": {"low": 2, "high": 80, "count": kc2_count, "scale": "log"},
            },
        ],
    }


# %% Run it on a LocalCluster (2 worker processes, loopback only, no dashboard)
def run_on_dask(spec: dict) -> pd.DataFrame:
    with elsync.dask.local_cluster() as client:
        df = elsync.dask.sweep(spec, client, chunk=4)
    # The verdict per cell: x and z converged for every follower.
    x_z = [c for c in df.columns if c.endswith((".errors.x.tail_max", ".errors.z.tail_max"))]
    df["worst_tail"] = df[x_z].max(axis=1)
    df["converges"] = (df["status"] == "ok") & (df["worst_tail"] <= THRESHOLD)
    return df


# %% Plot: one panel per graph, the worst tail against k_c2 per ε, the theorem's bound dashed
def plot(df: pd.DataFrame, names: list[str], epsilons: list[float], horizon: float, file: Path):
    fig, axes = plt.subplots(1, len(names), figsize=(5.5 * len(names), 4.2), squeeze=False)
    for k, (ax, name) in enumerate(zip(axes[0], names, strict=True)):
        cells = df[df["param.graph"] == k]
        for j, eps in enumerate(epsilons):
            row = cells[cells["param.switching.epsilon"] == eps].sort_values("param.gains.kc2")
            label = f"ε = {eps:g}"
            ax.plot(row["param.gains.kc2"], row["worst_tail"], "o-", label=label, color=f"C{j}")
        bound = cells["theorem.assessment.kc2_bound"].iloc[0]
        ax.axvline(bound, color="k", linestyle="--", label=f"theorem's k_c2 bound {bound:.1f}")
        ax.axhline(THRESHOLD, color="grey", linestyle=":", label="threshold")
        ax.set(xscale="log", yscale="log", xlabel="k_c2 (1/s)", title=name)
        ax.set_ylabel("worst ‖x_i − x_0‖, ‖z_i − z_0‖ over the last tenth")
        ax.legend(fontsize=8)
    fig.suptitle(f"Paper's design, {horizon:g} s, {len(df)} runs on Dask")
    fig.tight_layout()
    file.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(file, dpi=110)


# %% Summary, one line per graph
def summary(df: pd.DataFrame, names: list[str]) -> None:
    for k, name in enumerate(names):
        cells = df[df["param.graph"] == k]
        ok = cells[cells["converges"]]
        smallest = f"{ok['param.gains.kc2'].min():.3g}" if len(ok) else "none"
        print(
            f"{name}: {len(ok)} of {len(cells)} cells converge; smallest converging k_c2 "
            f"{smallest}; theorem's bound {cells['theorem.assessment.kc2_bound'].iloc[0]:.3f}"
        )


# %% Everything (worker processes re-import this file, so it runs only as the main script)
if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("output_dir", type=Path)
    ap.add_argument("--tiny", action="store_true", help="a 2 × 2 grid over 1 s (CI)")
    args = ap.parse_args()
    tiny = args.tiny or os.environ.get("ELSYNC_EXAMPLE_TINY") == "1"
    kc2_count, epsilons, horizon = (2, [0.01, 0.1], 1.0) if tiny else (10, [0.005, 0.02, 0.1], 10.0)
    graphs = variants()
    df = run_on_dask(make_spec(list(graphs.values()), epsilons, kc2_count, horizon))
    png = args.output_dir / "sweep_on_dask.png"
    plot(df, list(graphs), epsilons, horizon, png)
    summary(df, list(graphs))
    print(f"wrote {png}")
