# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # elsync in a notebook: the paper's example, your own graph, the designs, a sweep
#
# The source of this notebook is `examples/notebooks/paper_example.py` (jupytext percent
# format); `bash scripts/notebooks` executes it (CI does, with short horizons: set
# `HORIZON = 30.0` for the paper's figures).

# %%
import os

import matplotlib.pyplot as plt
import networkx as nx
import pandas as pd

import elsync

#: Seconds simulated per run (short in CI; the paper's figures use 30 s).
HORIZON = float(os.environ.get("ELSYNC_NOTEBOOK_HORIZON", "3.0"))

# %% [markdown]
# ## The paper's example
#
# `Scenario()` is the paper's Section V example (graph of Fig. 1, k_c2 = 6, tanh ε = 0.01,
# RK4 at 0.1 ms); it is checked and prepared once.

# %%
paper = elsync.Scenario().vary(horizon=HORIZON)
paper

# %%
run = paper.run()
run

# %%
fig = run.plot()
# %%
run.to_pandas().head()

# %% [markdown]
# ## The gains Theorem 1 guarantees for your own graph
#
# A networkx DiGraph with the leader 0: the paper's graph and a fifth follower listening to
# followers 2 and 4 with weight 0.5.

# %%
g = nx.DiGraph(leader=0)
g.add_edges_from([(0, 1), (1, 2), (3, 1), (2, 4), (4, 3)], weight=1.0)
g.add_edges_from([(4, 5), (2, 5)], weight=0.5)
graph = nx.node_link_data(g, edges="edges")
gains = elsync.gains(graph, p="all")
gains

# %%
gains.l_plus_b

# %% [markdown]
# k_c2 a fifth above the optimal P's bound, on that graph:

# %%
kc2 = 1.2 * gains.p["optimal"].kc2_bound
mine = paper.vary(graph=graph, gains={"kc2": kc2})
mine.run()

# %% [markdown]
# ## The designs side by side
#
# The same scenario at k_c2 = 40 with the paper's law, the repaired design and the
# heterogeneous design; the position error ‖q_i − q_0‖ of every follower. With identical arms
# the heterogeneous design is the repaired one bit for bit; over 30 s (`HORIZON = 30.0`) the
# repaired designs bring every q_i to q_0 while the paper's keeps a q₁ offset (README).

# %%
designs = {
    "paper": {"kind": "paper"},
    "repaired": {"kind": "repaired", "gamma": "auto", "saturation": 0.5},
    "heterogeneous": {"kind": "heterogeneous", "gamma": "auto", "mu": "auto", "saturation": 0.5},
}
base = paper.vary(gains={"kc2": 40})
runs = {name: base.vary(design=d).run() for name, d in designs.items()}
fig, axes = plt.subplots(1, 3, figsize=(12, 3.5), sharey=True, layout="constrained")
for ax, (name, r) in zip(axes, runs.items(), strict=True):
    ax.semilogy(r.t, r.errors["position"], label=r.ids)
    ax.set_title(name)
    ax.set_xlabel("t (s)")
axes[0].set_ylabel("‖q_i − q_0‖ (rad)")
_ = axes[0].legend(title="follower")
# %%
pd.DataFrame(
    {name: r.to_pandas("errors").groupby("follower").position.last() for name, r in runs.items()}
)

# %% [markdown]
# ## A sweep on a Dask LocalCluster
#
# k_c2 against the switching's ε, every cell checked before anything runs; the same table as
# `elsync.sweep(spec)` on this machine, bit for bit.

# %%
from distributed import Client, LocalCluster

import elsync.dask

spec = {
    "base": {
        "horizon": HORIZON / 3,
        "mode": {"kind": "continuous", "integrator": {"kind": "rk4", "dt": 1e-3}},
        "output": {"csv_interval": 0.1},
    },
    "axes": [
        {"path": "gains.kc2", "values": [6, 20, 40]},
        {"path": "switching.epsilon", "values": [0.01, 0.1]},
    ],
}
with (
    LocalCluster(n_workers=2, threads_per_worker=1, processes=False) as cluster,
    Client(cluster) as client,
):
    table = elsync.dask.sweep(spec, client, chunk=2)
columns = ["param.gains.kc2", "param.switching.epsilon", "status"]
table[columns + ["agents.1.errors.x.tail_max"]]

# %%
map_ = table.pivot(
    index="param.gains.kc2", columns="param.switching.epsilon", values="agents.1.errors.x.tail_max"
)
_ = map_.plot(marker="o", logy=True, ylabel="follower 1: tail max ‖x − x₀‖")
