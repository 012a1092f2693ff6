"""examples/python/sweep_on_dask.py with its tiny grid (--tiny: 2 graphs × 2 ε × 2 k_c2 over
1 s) on its LocalCluster: it writes its PNG and reports every graph's cells."""

import re

import pytest

pytest.importorskip("distributed")
pytest.importorskip("matplotlib")


def test_sweep_on_dask_example_runs_and_plots(tmp_path, run_example):
    done = run_example("sweep_on_dask.py")
    png = tmp_path / "out" / "sweep_on_dask.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert png.stat().st_size > 10_000  # a rendered figure, not an empty canvas
    lines = re.findall(r"^(.+): (\d+) of (\d+) cells converge", done.stdout, flags=re.MULTILINE)
    # The paper's graph and its one edge whose loss keeps every follower reachable (3→1).
    assert [name for name, _, _ in lines] == ["Fig. 1 graph", "without 3→1"]
    assert all(int(total) == 4 and int(ok) <= 4 for _, ok, total in lines)
