"""The repaired design (docs/repaired_design.md) from Python: positions converge on
the paper's example, the run reports its design, γ and the correction w, and the default
(paper's) design is unchanged.
"""

import numpy as np

import elsync

#: DoPri5 at rtol 1e-6 (as toolkit/tests/sim_repair.rs): the tails judged are ~1e-2, far above
#: the integration error.
DOPRI5 = {
    "kind": "continuous",
    "integrator": {"kind": "dopri5", "rtol": 1e-6, "atol": 1e-8, "max_steps": 10_000_000},
}
REPAIRED = {"kind": "repaired", "gamma": "auto", "saturation": 0.5}
#: The paper's example with gains satisfying the theorem (k_c2 = 40), tanh ε = 0.01, 30 s.
PAPER_EXAMPLE = {
    "gains": {"ko1": 3.0, "ko2": 5.0, "kc1": 5.0, "kc2": 40.0, "kc3": 3.0},  # κ: κ*
    "horizon": 30.0,
    "mode": DOPRI5,
    "output": {"csv_interval": 0.03},
}
SHORT = {"horizon": 2.0, "mode": {"kind": "continuous", "integrator": {"kind": "rk4", "dt": 1e-3}}}


def test_repaired_design_positions_converge_on_the_paper_example():
    run = elsync.simulate({**PAPER_EXAMPLE, "design": REPAIRED})
    # The target: every follower's ‖q_i − q₀‖ over the last tenth of 30 s ≤ 1e-2 rad
    # (tanh ε = 0.01 leaves a floor ~1e-2; sim_repair.rs asserts the same bound).
    tails = [a["errors"]["position"]["tail_max"] for a in run.summary["agents"]]
    assert all(e <= 1e-2 for e in tails), tails
    # The arrays agree: the recorded instants of the last tenth are a subset of every step.
    last = run.t >= 27.0
    assert run.errors["position"][last].max() <= max(tails)
    design = run.summary["design"]
    assert design["kind"] == "repaired" and design["gamma_auto"] is True
    # rp-09 on the paper's graph: γ = 0.8 κ* / min Re λ(L+B) = 5.693 (docs/repaired_design.md).
    assert abs(design["gamma"] - 5.693) < 5e-4
    w = run.w
    assert w.shape == run.x.shape and run.units["w"] == run.units["x"]
    # The repaired design's x error is ‖x − w − x₀‖ (rp-01), recomputed from the arrays to
    # rounding (a 2-norm of differences of O(10) numbers: 1e-12 absolute).
    x_err = np.linalg.norm(run.x - w - run.leader.x[:, None, :], axis=2)
    np.testing.assert_allclose(run.errors["x"], x_err, rtol=0, atol=1e-12)
    # w is what absorbs the offset: it ends far from zero (the paper's offsets are ~1 rad).
    assert np.abs(w[-1]).max() > 0.1


def test_the_default_design_is_the_papers_and_unchanged():
    default = elsync.simulate(SHORT)
    explicit = elsync.simulate({**SHORT, "design": {"kind": "paper"}})
    assert default.w is None and default.sigma is None and default.q0hat is None
    assert default.summary["design"] == {"kind": "paper", "x_error": "‖x_i − x_0‖"}
    assert default.summary == explicit.summary
    for name in ("q", "qd", "x", "z", "xhat", "zhat", "tau"):
        np.testing.assert_array_equal(getattr(default, name), getattr(explicit, name))
    # The paper's design on the paper's example keeps its q₁ offsets (the defect repaired).
    paper = elsync.simulate(PAPER_EXAMPLE)
    tails = [a["errors"]["position"]["tail_max"] for a in paper.summary["agents"]]
    assert max(tails) >= 0.1, tails


def test_the_heterogeneous_design_returns_its_leader_observer():
    """With arms that differ, the heterogeneous design's run carries σ and each follower's
    estimate of q0 (T, N, 2, rad), and the estimate converges to the leader's angles: its
    error decays like e^{−μ min Re λ(L+B) t} (≈ e^{−2.06 t} on the paper's graph), so over the
    last tenth of 10 s it is below 1e-6 rad (from ~1 rad at t = 0)."""
    heavier = {
        "m1": 0.6, "m2": 0.48, "l1": 0.4, "l2": 0.3, "lc1": 0.2, "lc2": 0.15,
        "j1": 0.0067, "j2": 0.003, "g": 9.8,
    }  # fmt: skip
    run = elsync.simulate(
        {
            "robots": {"1": heavier},
            "design": {"kind": "heterogeneous", "gamma": "auto", "mu": "auto"},
            "gains": {"ko1": 3, "ko2": 5, "kc1": 5, "kc2": 40, "kc3": 3, "kappa": 1.286915},
            "horizon": 10,
            "mode": {
                "kind": "continuous",
                "integrator": {"kind": "dopri5", "rtol": 1e-8, "atol": 1e-10},
            },
        }
    )
    assert run.sigma.shape == run.q0hat.shape == run.x.shape
    assert run.units["q0hat"] == run.units["q"]
    tail = run.t >= 9.0
    error = run.q0hat[tail] - run.leader.q[tail][:, None, :]
    assert abs(error).max() < 1e-6
    assert run.summary["design"]["exosystem_states"] == 4
