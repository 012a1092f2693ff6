"""A robustness study on Dask: delay, loss and model error, Monte-Carlo, ranked.

    python examples/python/robustness_on_dask.py OUTPUT_DIR [--cells N] [--tiny]

Runs examples/sweeps/robustness_monte_carlo.json (the repaired design on the paper's
scenario, sampled at 1 ms, with a Latin hypercube over the delay bound, the loss
probability and the controllers' relative errors of m1, m2 and l1: docs/network.md) on a
Dask LocalCluster of 2 worker processes on the loopback interface, then ranks the
parameters by Spearman's rank correlation with the tail error (the largest ‖q_i − q_0‖
over the last tenth of the horizon, over the followers; a run that did not finish counts
as the worst), as `elsync report --sweep` does, and plots the tail error against each.
Saves OUTPUT_DIR/robustness_on_dask.png. `--tiny` (or ELSYNC_EXAMPLE_TINY=1): 8 cells over
1 s, for CI. Measured, not proven.
"""

# %% Imports
import argparse
import json
import math
import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402 - the backend must be chosen first
import pandas as pd  # noqa: E402

import elsync.dask  # noqa: E402

SPEC = Path(__file__).resolve().parent.parent / "sweeps" / "robustness_monte_carlo.json"


# %% The spec, with fewer cells or a shorter horizon if asked
def make_spec(cells: int, horizon: float | None) -> dict:
    spec = json.loads(SPEC.read_text())
    spec["sampling"]["cells"] = cells
    if horizon is not None:
        spec["base"]["horizon"] = horizon
    return spec


# %% Run it on a LocalCluster (2 worker processes, loopback only, no dashboard)
def run_on_dask(spec: dict, chunk: int) -> pd.DataFrame:
    with elsync.dask.local_cluster() as client:
        df = elsync.dask.sweep(spec, client, chunk=chunk)
    tails = [c for c in df.columns if c.endswith(".errors.position.tail_max")]
    df["tail"] = df[tails].max(axis=1).where(df["status"] == "ok", math.inf)
    return df


# %% Sensitivity: Spearman's rho of each varied axis with the tail error, largest |rho| first
def ranking(df: pd.DataFrame) -> list[tuple[str, float]]:
    params = [c for c in df.columns if c.startswith("param.") and df[c].nunique() > 1]
    # Spearman's rho is Pearson's correlation of the ranks (ties at their mean rank).
    tail = df["tail"].rank()
    rho = {p.removeprefix("param."): df[p].rank().corr(tail) for p in params}
    return sorted(rho.items(), key=lambda kv: -abs(kv[1]))


# %% Plot: the tail error against each varied axis
def plot(df: pd.DataFrame, ranked: list[tuple[str, float]], file: Path) -> None:
    fig, axes = plt.subplots(1, len(ranked), figsize=(4 * len(ranked), 3.6), squeeze=False)
    finished = df[df["status"] == "ok"]
    for ax, (name, rho) in zip(axes[0], ranked, strict=True):
        ax.scatter(finished[f"param.{name}"], finished["tail"], s=6)
        ax.set(yscale="log", xlabel=name, title=f"Spearman ρ = {rho:.2f}")
        ax.set_ylabel("tail ‖q_i − q_0‖ (rad)")
    fig.suptitle(f"Repaired design, {len(df)} runs on Dask (measured, not proven)")
    fig.tight_layout()
    file.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(file, dpi=110)


# %% Everything (worker processes re-import this file, so it runs only as the main script)
if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("output_dir", type=Path)
    ap.add_argument("--cells", type=int, default=1000)
    ap.add_argument("--tiny", action="store_true", help="8 cells over 1 s (CI)")
    args = ap.parse_args()
    tiny = args.tiny or os.environ.get("ELSYNC_EXAMPLE_TINY") == "1"
    spec = make_spec(8 if tiny else args.cells, 1.0 if tiny else None)
    df = run_on_dask(spec, chunk=2 if tiny else 25)
    ranked = ranking(df)
    plot(df, ranked, args.output_dir / "robustness_on_dask.png")
    print(f"{len(df)} cells, {int((df['status'] == 'ok').sum())} finished")
    for k, (name, rho) in enumerate(ranked, 1):
        print(f"{k}. {name}: Spearman rho = {rho:.3f}")
