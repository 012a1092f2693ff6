"""Sweep throughput: cells per second and per CPU-second, locally
(`elsync sweep --jobs 1|2`) and through Dask (`elsync.dask.sweep` on a LocalCluster of 1 and
2 single-threaded worker processes on 127.0.0.1), the overhead per Dask chunk (chunk sizes
1, 10, 100), and one 10^5-cell sweep (wall time, max RSS, output size). Writes
reports/bench/sweep.md and sweep.json.

Run: `bash scripts/bench sweep` (or `python benches/sweep_throughput.py [--quick]` with the
bindings installed and target/release/elsync built). CPU time is user + sys of every
process involved (the CLI; the client, scheduler and worker processes for Dask), so the
numbers mean something on a shared machine: "per core" is cells per CPU-second.

The cell: the paper's scenario (4 followers, the paper's graph) with a random k_c2 (log,
5..80) and switching ε (0.005..0.1) and per-cell initial conditions, RK4 at dt = 1 ms over
0.5 s (500 steps) for the throughput runs and over 0.05 s (50 steps) for the 10^5-cell run
— short horizons, so that the fixed per-cell and per-chunk costs show.
"""

import argparse
import json
import os
import platform
import resource
import subprocess
import sys
import tempfile
import time
from datetime import UTC, datetime
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
BINARY = Path(os.environ.get("ELSYNC_BIN", ROOT / "target" / "release" / "elsync"))
OUT = ROOT / "reports" / "bench"


def spec(cells: int, horizon: float) -> dict:
    """A random sample of `cells` cells of the paper's scenario over `horizon` seconds."""
    return {
        "base": {
            "horizon": horizon,
            "output": {"csv_interval": horizon},
            "mode": {"kind": "continuous", "integrator": {"kind": "rk4", "dt": 1e-3}},
        },
        "sampling": {"kind": "random", "cells": cells},
        "seed": 14,
        "per_cell_seeds": True,
        "axes": [
            {"path": "gains.kc2", "range": {"low": 5, "high": 80, "scale": "log"}},
            {"path": "switching.epsilon", "range": {"low": 0.005, "high": 0.1}},
        ],
    }


def cpu_self() -> float:
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime


def cpu_children() -> tuple[float, int]:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime, r.ru_maxrss


def cli(spec_file: Path, out: Path, jobs: int) -> dict:
    """`elsync sweep SPEC --out OUT --jobs N`: wall, CPU (user + sys) and max RSS of the run,
    measured by /usr/bin/time so the RSS is this run's alone."""
    timing = out.parent / f"{out.name}.time"
    t0 = time.perf_counter()
    subprocess.run(
        ["/usr/bin/time", "-f", "%U %S %M", "-o", str(timing), str(BINARY), "sweep"]
        + [str(spec_file), "--out", str(out), "--jobs", str(jobs)],
        check=True,
        stdout=subprocess.DEVNULL,
    )
    wall = time.perf_counter() - t0
    user, system, rss_kb = timing.read_text().split()[-3:]
    return {"wall_s": wall, "cpu_s": float(user) + float(system), "max_rss_mb": int(rss_kb) / 1024}


def dask_run(the_spec: dict, workers: int, chunk: int) -> dict:
    """elsync.dask.sweep on a fresh LocalCluster; CPU of this process (client and scheduler)
    and of every worker process, measured around the sweep alone."""
    import elsync.dask

    def worker_cpu() -> float:
        r = resource.getrusage(resource.RUSAGE_SELF)
        return r.ru_utime + r.ru_stime

    with elsync.dask.local_cluster(workers) as client:
        elsync.dask.sweep(spec(2, 0.01), client, chunk=1)  # warm: import elsync on workers
        before = sum(client.run(worker_cpu).values()) + cpu_self()
        t0 = time.perf_counter()
        df = elsync.dask.sweep(the_spec, client, chunk=chunk)
        wall = time.perf_counter() - t0
        cpu = sum(client.run(worker_cpu).values()) + cpu_self() - before
    assert len(df) == the_spec["sampling"]["cells"] and set(df["status"]) == {"ok"}
    return {"wall_s": wall, "cpu_s": cpu, "chunks": -(-len(df) // chunk)}


def rates(r: dict, cells: int) -> dict:
    return {**r, "cells_per_s": cells / r["wall_s"], "cells_per_cpu_s": cells / r["cpu_s"]}


def dir_size(d: Path) -> int:
    return sum(p.stat().st_size for p in d.rglob("*") if p.is_file())


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="small sizes (a smoke run, not results)")
    ap.add_argument("--cells", type=int, default=2000, help="cells of the local runs")
    ap.add_argument("--dask-cells", type=int, default=2000, help="cells of each Dask run")
    args = ap.parse_args()
    n_local, n_dask, n_big = (
        (200, 200, 2000) if args.quick else (args.cells, args.dask_cells, 100_000)
    )
    load_before = os.getloadavg()
    results: dict = {
        "date": datetime.now(UTC).strftime("%Y-%m-%d %H:%M UTC"),
        "machine": f"{platform.machine()}, {os.cpu_count()} cores",
        "cells": {"throughput": n_local, "dask": n_dask, "big": n_big},
        "local": {},
        "dask": {},
    }
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        spec_file = tmp / "throughput.json"
        spec_file.write_text(json.dumps(spec(n_local, 0.5)))
        for jobs in (1, 2):
            r = cli(spec_file, tmp / f"local{jobs}", jobs)
            results["local"][f"jobs{jobs}"] = rates(r, n_local)
            print(f"local --jobs {jobs}: {results['local'][f'jobs{jobs}']}", flush=True)
        per_cell_cpu = results["local"]["jobs1"]["cpu_s"] / n_local
        for workers in (1, 2):
            for chunk in (1, 10, 100):
                r = rates(dask_run(spec(n_dask, 0.5), workers, chunk), n_dask)
                # What the chunks cost beyond the cells: wall time over N·t_cell/W, times W,
                # per chunk (t_cell: CPU per cell of `elsync sweep --jobs 1`).
                ideal = n_dask * per_cell_cpu / workers
                r["overhead_per_chunk_ms"] = (r["wall_s"] - ideal) * workers / r["chunks"] * 1e3
                results["dask"][f"workers{workers}_chunk{chunk}"] = r
                print(f"dask {workers} workers, chunk {chunk}: {r}", flush=True)
        big_file = tmp / "big.json"
        big_file.write_text(json.dumps(spec(n_big, 0.05)))
        big_out = tmp / "big"
        r = rates(cli(big_file, big_out, 2), n_big)
        r["output_mb"] = dir_size(big_out) / 2**20
        r["csv_mb"] = (big_out / "sweep.csv").stat().st_size / 2**20
        r["npz_mb"] = (big_out / "sweep.npz").stat().st_size / 2**20
        r["chunk_files_mb"] = dir_size(big_out / "chunks") / 2**20
        results["big"] = r
        print(f"10^5 cells: {r}", flush=True)
    results["load_before"] = load_before
    results["load_after"] = os.getloadavg()
    if not args.quick:
        OUT.mkdir(parents=True, exist_ok=True)
        (OUT / "sweep.json").write_text(json.dumps(results, indent=2) + "\n")
        (OUT / "sweep.md").write_text(markdown(results))
        print(f"wrote {OUT / 'sweep.md'}")


def markdown(r: dict) -> str:
    lo, da, big = r["local"], r["dask"], r["big"]
    lines = [
        "# Sweep throughput (`bash scripts/bench sweep`, benches/sweep_throughput.py)",
        "",
        f"Measured {r['date']} on {r['machine']}, shared with other jobs: load average "
        f"(1, 5, 15 min) {', '.join(f'{x:.1f}' for x in r['load_before'])} before, "
        f"{', '.join(f'{x:.1f}' for x in r['load_after'])} after. Wall times depend on that "
        "load; CPU time (user + sys of every process involved) much less, so the per-core "
        "rate is cells per CPU-second.",
        "",
        f"Cell: the paper's scenario, random k_c2 and ε, per-cell seeds, RK4 dt = 1 ms over "
        f"0.5 s (500 steps). {r['cells']['throughput']} cells locally, {r['cells']['dask']} "
        "through Dask.",
        "",
        "| run | wall (s) | CPU (s) | cells/s | cells per CPU-s | overhead per chunk (ms) |",
        "|---|---|---|---|---|---|",
    ]
    for jobs in (1, 2):
        x = lo[f"jobs{jobs}"]
        lines.append(
            f"| `elsync sweep --jobs {jobs}` | {x['wall_s']:.2f} | {x['cpu_s']:.2f} | "
            f"{x['cells_per_s']:.0f} | {x['cells_per_cpu_s']:.0f} | — |"
        )
    for key, x in da.items():
        workers, chunk = key.removeprefix("workers").split("_chunk")
        lines.append(
            f"| Dask, {workers} worker(s), chunk {chunk} ({x['chunks']} tasks) | "
            f"{x['wall_s']:.2f} | {x['cpu_s']:.2f} | {x['cells_per_s']:.0f} | "
            f"{x['cells_per_cpu_s']:.0f} | {x['overhead_per_chunk_ms']:.1f} |"
        )
    lines += [
        "",
        "Overhead per chunk = (wall − N·t_cell/W)·W / chunks, t_cell = CPU per cell of "
        "`elsync sweep --jobs 1`, W workers: what a Dask task costs beyond its cells "
        "(scheduling, pickling the spec text, gathering the table, building the expansion of "
        "the spec in the task). Negative or noisy values mean the overhead is below what the "
        "load lets this measure.",
        "",
        f"## {r['cells']['big']:,} cells, `elsync sweep --jobs 2 --out DIR`",
        "",
        "Cell: as above over 0.05 s (50 RK4 steps).",
        "",
        f"- wall {big['wall_s']:.1f} s, CPU {big['cpu_s']:.1f} s "
        f"({big['cells_per_s']:.0f} cells/s, {big['cells_per_cpu_s']:.0f} per CPU-s)",
        f"- max RSS {big['max_rss_mb']:.0f} MiB",
        f"- output {big['output_mb']:.1f} MiB: sweep.csv {big['csv_mb']:.1f} MiB, sweep.npz "
        f"{big['npz_mb']:.1f} MiB, chunk files {big['chunk_files_mb']:.1f} MiB",
        "",
    ]
    return "\n".join(lines)


if __name__ == "__main__":
    sys.exit(main())
