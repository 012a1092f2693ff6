"""examples/python/robustness_on_dask.py with --tiny (8 cells over 1 s) on its LocalCluster:
it writes its PNG and ranks every varied axis of the robustness sweep."""

import re

import pytest

pytest.importorskip("distributed")
pytest.importorskip("matplotlib")

AXES = {
    "network.default.delay.max",
    "network.default.drop.p",
    "model_error.default.m1",
    "model_error.default.m2",
    "model_error.default.l1",
}


def test_robustness_example_runs_on_dask_and_ranks_the_axes(tmp_path, run_example):
    done = run_example("robustness_on_dask.py")
    png = tmp_path / "out" / "robustness_on_dask.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "8 cells, 8 finished" in done.stdout, done.stdout
    ranked = re.findall(r"^\d+\. (\S+): Spearman rho = (-?[\d.]+|nan)$", done.stdout, re.M)
    assert {name for name, _ in ranked} == AXES
    rhos = [abs(float(r)) for _, r in ranked]
    assert rhos == sorted(rhos, reverse=True)
