"""elsync.sweep (local, rayon) against elsync.dask.sweep on a LocalCluster bound to the
loopback interface, and against `elsync sweep` (the CLI's CSV): the same table, bit for
bit, whatever the chunking and the workers."""

import json
import math
import subprocess
from pathlib import Path

import pandas as pd
import pytest

import elsync
import elsync.dask

ROOT = Path(__file__).resolve().parent.parent
BINARY = ROOT / "target" / "release" / "elsync"
#: Exact float parsing in read_csv: pandas 3's default (its `float_precision` is deprecated),
#: asked for in pandas 2.
ROUND_TRIP = {} if int(pd.__version__.split(".")[0]) >= 3 else {"float_precision": "round_trip"}

# 24 cells of 0.02 s of RK4 at 2 ms: a random sample of k_c2 × ε, per-cell initial
# conditions, and a graph axis: the paper's graph and the same without the edge 3→1 (every
# follower still reachable: 0→1→2→4→3).
PAPER = json.loads((ROOT / "examples" / "paper_graph.json").read_text())
DROPPED = {**PAPER, "edges": [e for e in PAPER["edges"] if e != {"from": 3, "to": 1}]}
SPEC = {
    "base": {
        "horizon": 0.02,
        "output": {"csv_interval": 0.01},
        "mode": {"kind": "continuous", "integrator": {"kind": "rk4", "dt": 2e-3}},
    },
    "sampling": {"kind": "random", "cells": 24},
    "seed": 11,
    "per_cell_seeds": True,
    "axes": [
        {"path": "gains.kc2", "range": {"low": 5, "high": 80, "scale": "log"}},
        {"path": "switching.epsilon", "range": {"low": 0.01, "high": 0.5}},
        {"path": "graph", "values": [PAPER, DROPPED]},
    ],
}


def _same(a: pd.DataFrame, b: pd.DataFrame) -> None:
    """Equal columns, dtypes and values; floats compared by their bits (NaN == NaN)."""
    assert list(a.columns) == list(b.columns)
    for c in a.columns:
        assert a[c].dtype == b[c].dtype, c
        for x, y in zip(a[c], b[c], strict=True):
            if x is pd.NA or y is pd.NA:
                assert x is y, (c, x, y)
            elif isinstance(x, float) and isinstance(y, float) and math.isnan(x):
                assert math.isnan(y), c
            else:
                assert x == y and type(x) is type(y), (c, x, y)


def test_column_dtypes_are_fixed_by_the_spec_not_by_the_results():
    # every cell over its step budget: the summary's numbers are all missing, and stay float64
    # (NaN); verdicts are pandas' nullable boolean, whether or not a cell has them
    spec = {
        "base": {"horizon": 0.3, "mode": {"kind": "sampled", "h": 0.001, "dt": 0.0005}},
        "budget": {"steps": 50},
        "axes": [{"path": "horizon", "values": [0.3, 0.4]}],
    }
    df = elsync.sweep(spec)
    assert set(df["status"]) == {"over budget"}, df["status"]
    tails = [c for c in df.columns if c.endswith(".tail_max")]
    verdicts = [c for c in df.columns if c.endswith(".converged")]
    assert tails and verdicts
    for c in tails:
        assert df[c].dtype == "float64" and df[c].isna().all(), c
    for c in verdicts:
        assert str(df[c].dtype) == "boolean", (c, df[c].dtype)
    ran = elsync.sweep({**spec, "budget": {}})
    for c in verdicts:
        assert str(ran[c].dtype) == "boolean", (c, ran[c].dtype)


def test_local_sweep_is_a_table_of_one_row_per_cell():
    df = elsync.sweep(SPEC)
    assert len(df) == 24
    assert list(df["cell"]) == list(range(24))
    assert set(df["status"]) == {"ok"}
    assert set(df["param.graph"]) == {0, 1}
    assert df["param.gains.kc2"].between(5, 80).all()
    assert df["agents.3.errors.position.tail_max"].dtype == "float64"
    assert (df["stats.steps"] == 10).all()
    # Cells of the dropped-edge graph have another Theorem-1 bound than the paper's.
    bound = df.groupby("param.graph")["theorem.assessment.kc2_bound"].first()
    assert bound[0] != bound[1]


def test_a_bad_cell_raises_input_error_naming_it():
    bad = json.loads(json.dumps(SPEC))
    bad["axes"][1]["range"]["low"] = -1.0
    with pytest.raises(
        elsync.InputError, match=r"cell \d+ \(.*\): scenario field `switching.epsilon`"
    ):
        elsync.sweep(bad)


def test_dask_equals_local_bit_for_bit():
    local = elsync.sweep(SPEC)
    with elsync.dask.local_cluster() as client:
        for chunk in (5, 24):
            _same(elsync.dask.sweep(SPEC, client, chunk=chunk), local)
        with pytest.raises(elsync.InputError):
            elsync.dask.sweep(SPEC, client, chunk=0)


@pytest.mark.skipif(not BINARY.exists(), reason="needs the release binary")
def test_the_cli_writes_the_same_table(tmp_path):
    spec = tmp_path / "spec.json"
    spec.write_text(json.dumps(SPEC))
    done = subprocess.run(
        [str(BINARY), "sweep", str(spec), "--out", str(tmp_path / "out")],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 0, done.stderr
    from_path = elsync.sweep(spec)
    csv = pd.read_csv(tmp_path / "out" / "sweep.csv", **ROUND_TRIP)
    assert list(csv.columns) == list(from_path.columns)
    numeric = [c for c in csv.columns if from_path[c].dtype == "float64"]
    assert numeric
    import numpy as np

    for c in numeric:  # the CSV's text reads back as int64 where every value is whole
        assert np.array_equal(csv[c].to_numpy(float), from_path[c].to_numpy(), equal_nan=True), c

    npz = np.load(tmp_path / "out" / "sweep.npz")
    assert list(npz.keys()) == list(csv.columns)
    for c in numeric:
        assert np.array_equal(npz[c], from_path[c].to_numpy(), equal_nan=True), c
