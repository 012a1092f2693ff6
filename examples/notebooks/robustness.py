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
# # How much delay, loss and model error does a design tolerate?
#
# The source of this notebook is `examples/notebooks/robustness.py` (jupytext percent
# format); `bash scripts/notebooks` executes it (CI does, over 10 s and six cells:
# set `ELSYNC_NOTEBOOK_HORIZON` for longer runs). Everything here is **measured**
# on seeded runs, not proven: `docs/network.md` says what the network block models.

# %%
import os

import matplotlib.pyplot as plt

import elsync

#: Seconds simulated per run (short in CI).
HORIZON = float(os.environ.get("ELSYNC_NOTEBOOK_HORIZON", "10.0"))
SAMPLED = {"kind": "sampled", "h": 0.001, "dt": 0.0005}
REPAIRED = {"kind": "repaired", "gamma": "auto", "saturation": 0.5}

# %% [markdown]
# ## One run over a lossy, delayed network
#
# The paper's example in the sampled mode (controllers every 1 ms), the repaired design at
# k_c2 = 40; every edge (the leader's too) delays its messages by up to 4 ms and loses 10 %
# of them. A receiver holds the newest message that has arrived.

# %%
base = elsync.Scenario().vary(horizon=HORIZON, mode=SAMPLED, gains={"kc2": 40}, design=REPAIRED)
network = {
    "seed": 3,
    "default": {
        "delay": {"kind": "uniform", "min": 0.0, "max": 0.004},
        "drop": {"kind": "bernoulli", "p": 0.1},
    },
}
ideal, lossy = base.run(), base.vary(network=network).run()
lossy

# %%
fig, ax = plt.subplots(figsize=(7, 3))
for name, run in [("every message at once", ideal), ("delay ≤ 4 ms, 10 % lost", lossy)]:
    worst = run.errors["position"].max(axis=1)
    ax.semilogy(run.t, worst, label=name)
ax.set_xlabel("t (s)")
ax.set_ylabel("max_i ‖q_i − q_0‖ (rad)")
ax.legend()

# %% [markdown]
# ## A sweep over the loss probability and the delay bound
#
# `elsync.sweep` runs every cell in parallel and returns a DataFrame whose column types are
# fixed by the spec (float64 with NaN for a number a cell did not produce).

# %%
spec = {
    "base": base.to_dict() | {"network": network},
    "axes": [
        {"path": "network.default.drop.p", "values": [0.0, 0.3, 0.6]},
        {"path": "network.default.delay.max", "values": [0.0, 0.01]},
    ],
}
df = elsync.sweep(spec)
tails = [c for c in df.columns if c.endswith(".errors.position.tail_max")]
df["worst tail (rad)"] = df[tails].max(axis=1)
table = df.pivot(
    index="param.network.default.drop.p",
    columns="param.network.default.delay.max",
    values="worst tail (rad)",
)
table

# %% [markdown]
# ## A model error, and the term that removes it
#
# Each controller's model of its arm off by 5 % in every parameter (`model_error`): the
# heterogeneous design's observer is then biased. Its extended-state observer (`ko3`,
# docs/heterogeneous_design.md §4) estimates what the model misses in ż and cancels it; with
# the three observer poles at −ω the gains are k_o1 = 3ω, k_o2 = 3ω², k_o3 = ω³.

# %%
omega = 20.0
observer = {"ko1": 3 * omega, "ko2": 3 * omega**2}
heterogeneous = {"kind": "heterogeneous", "gamma": "auto", "mu": "auto", "saturation": 0.5}
erred = base.vary(
    model_error={"default": {"m1": 0.05, "m2": -0.05, "l1": 0.05, "j1": -0.05}},
    gains=observer,
    design=heterogeneous,
)
without = erred.run()
with_eso = erred.vary(design=heterogeneous | {"ko3": omega**3}).run()
tail = len(without.t) // 10  # the last tenth of the horizon
{
    "without the extended state (rad)": without.errors["position"][-tail:].max(),
    "with k_o3 = ω³ (rad)": with_eso.errors["position"][-tail:].max(),
}
