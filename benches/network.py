"""The cost of the sampled mode's network layer (docs/network.md) and a 1,000-cell
robustness sweep. Writes reports/bench/network.md.

1. `elsync simulate` on the paper's scenario (4 followers, 20 s) in the sampled mode
   (h = 1 ms, plant RK4 at dt = 0.1 ms): without a network, with a perfect network (every
   edge a channel with zero delay, no loss: the layer's whole bookkeeping, the plain run's
   numbers) and with a lossy one (uniform delays up to 3 ms, Gilbert-Elliott bursts, a
   logarithmic quantiser), and with each follower's own clock (`network.sampling`: one
   follower at 2 ms, every follower's sampling jittered). CPU time (user + sys of the
   process), the least of `--repeats` runs, so that the figure means something on a shared
   machine.
2. `elsync sweep examples/sweeps/robustness_monte_carlo.json --jobs 2`: 1,000 cells (a Latin
   hypercube over delay, loss and model error of the repaired design, 10 s each); wall and
   CPU time.

Run: `python benches/network.py [--repeats N] [--no-sweep]` with target/release/elsync
built (ELSYNC_BIN overrides the binary).
"""

import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from datetime import UTC, datetime
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
BINARY = Path(os.environ.get("ELSYNC_BIN", ROOT / "target" / "release" / "elsync"))
OUT = ROOT / "reports" / "bench" / "network.md"
SWEEP = ROOT / "examples" / "sweeps" / "robustness_monte_carlo.json"

SAMPLED = {"kind": "sampled", "h": 0.001, "dt": 0.0001}
CASES = {
    "no network (plain sampled mode)": {"mode": SAMPLED},
    "perfect network (zero delay, no loss)": {"mode": SAMPLED, "network": {}},
    "lossy network (delay U[0, 3 ms], Gilbert-Elliott, log quantiser)": {
        "mode": SAMPLED,
        "network": {
            "default": {
                "delay": {"kind": "uniform", "min": 0.0, "max": 0.003},
                "drop": {"kind": "gilbert_elliott", "p_bad": 0.02, "p_good": 0.3},
                "quantiser": {"kind": "logarithmic", "rho": 0.98},
            }
        },
    },
    "own clocks (follower 3 at h = 2 ms, every follower jitter 0.2 ms)": {
        "mode": SAMPLED,
        "network": {
            "sampling": {
                "default": {"jitter": 0.0002},
                "followers": [{"id": "3", "period": 0.002}],
            }
        },
    },
}


def cpu_of(args: list[str]) -> tuple[float, float]:
    """(CPU seconds of the child, wall seconds) of one run of `elsync args`."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    subprocess.run([str(BINARY), *args], check=True, capture_output=True)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return cpu, wall


def layer_cost(repeats: int, tmp: Path) -> list[tuple[str, float]]:
    """The least CPU time of each case over `repeats` runs (interleaved)."""
    best = {name: float("inf") for name in CASES}
    for _ in range(repeats):
        for name, scenario in CASES.items():
            file = tmp / "scenario.json"
            file.write_text(json.dumps(scenario))
            cpu, _ = cpu_of(["simulate", "--scenario", str(file), "--json"])
            best[name] = min(best[name], cpu)
    return list(best.items())


def sweep(tmp: Path) -> tuple[float, float]:
    return cpu_of(["sweep", str(SWEEP), "--out", str(tmp / "sweep"), "--jobs", "2"])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--no-sweep", action="store_true")
    a = parser.parse_args()
    load = os.getloadavg()
    started = datetime.now(UTC).strftime("%Y-%m-%d %H:%M UTC")
    with tempfile.TemporaryDirectory() as d:
        tmp = Path(d)
        costs = layer_cost(a.repeats, tmp)
        swept = None if a.no_sweep else sweep(tmp)
    plain = costs[0][1]
    lines = [
        "# The network layer's cost (benches/network.py)",
        "",
        f"Measured {started} on the 2-core machine shared with other sessions (load average "
        f"{load[0]:.1f} at the start, {os.getloadavg()[0]:.1f} at the end). CPU time is the "
        "figure to read; the least of "
        f"{a.repeats} interleaved runs of each case.",
        "",
        "| the paper's scenario, sampled h = 1 ms, dt = 0.1 ms, 20 s | CPU (s) | over plain |",
        "|---|---|---|",
    ]
    for name, cpu in costs:
        lines.append(f"| {name} | {cpu:.3f} | {100 * (cpu / plain - 1):+.1f} % |")
    if swept is not None:
        cpu, wall = swept
        lines += [
            "",
            "| sweep | cells | wall (s) | CPU (s) | cells per CPU-s |",
            "|---|---|---|---|---|",
            f"| `elsync sweep examples/sweeps/robustness_monte_carlo.json --jobs 2` | 1000 | "
            f"{wall:.1f} | {cpu:.1f} | {1000 / cpu:.1f} |",
        ]
    OUT.write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    sys.exit(main())
