"""A communication graph in networkx → gains from the theorem → a simulation → a plot.

    python examples/python/networked_arms.py OUTPUT_DIR

Builds the paper's Fig. 1 graph plus a fifth follower as a networkx DiGraph (an edge j → i:
follower i receives j's information), asks `elsync.gains` for the k_c2 bound of Theorem 1
with the SDP's optimal P, simulates the paper's robots with k_c2 set 20% above that bound,
and saves the followers' errors in the synchronised coordinates x (and the observers' errors)
to OUTPUT_DIR/networked_arms.png (matplotlib's Agg backend: no display needed). Prints the
bound and each follower's final errors.
"""

import argparse
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402 - the backend must be chosen first
import networkx as nx  # noqa: E402

import elsync  # noqa: E402

#: k_c2 is chosen this factor above the theorem's bound.
MARGIN = 1.2
HORIZON_S = 10.0


def graph() -> dict:
    """The paper's Fig. 1 (leader 0; 0→1, 1→2, 3→1, 2→4, 4→3) and a follower 5 listening to 4
    and 2 with weights 0.5, as networkx node-link data."""
    g = nx.DiGraph(leader=0)
    g.add_edges_from([(0, 1), (1, 2), (3, 1), (2, 4), (4, 3)], weight=1.0)
    g.add_edges_from([(4, 5), (2, 5)], weight=0.5)
    return nx.node_link_data(g, edges="edges")


def plot(run: elsync.Simulation, title: str, file: Path) -> None:
    fig, axes = plt.subplots(2, 1, sharex=True, figsize=(7, 6))
    for k, agent in enumerate(run.ids):
        axes[0].semilogy(run.t, run.errors["x"][:, k], label=f"follower {agent}")
        axes[1].semilogy(run.t, run.errors["x_observer"][:, k])
    axes[0].set_ylabel("‖x_i − x_0‖ (tracking)")
    axes[1].set_ylabel("‖x̂_i − x_i‖ (observer)")
    axes[1].set_xlabel("t (s)")
    axes[0].legend(fontsize="small")
    axes[0].set_title(title)
    fig.tight_layout()
    fig.savefig(file, dpi=120)
    plt.close(fig)


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("output", type=Path, help="directory for networked_arms.png")
    args = parser.parse_args(argv)
    args.output.mkdir(parents=True, exist_ok=True)

    topology = graph()
    report = elsync.gains(topology, p="optimal")
    bound = report.p["optimal"].kc2_bound
    kc2 = MARGIN * bound
    print(f"k_c2 bound (optimal P, κ = {report.kappa:.4f}): {bound:.3f}")

    gains = dict(report.gains, kc2=kc2)
    run = elsync.Scenario({"graph": topology, "gains": gains, "horizon": HORIZON_S}).run()
    errors = run.errors
    for k, agent in enumerate(run.ids):
        print(
            f"follower {agent}: final ‖x_i − x_0‖ = {errors['x'][-1, k]:.2e}, "
            f"‖q_i − q_0‖ = {errors['position'][-1, k]:.2e} rad, "
            f"peak ‖τ‖ = {run.summary['agents'][k]['peak_torque']:.1f} N·m"
        )
    file = args.output / "networked_arms.png"
    plot(run, f"k_c2 = {kc2:.1f} ({MARGIN:g} × the bound {bound:.1f})", file)
    print(f"wrote {file}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
