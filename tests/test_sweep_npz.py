"""sweep.npz through numpy and pandas: member names are UTF-8 (non-ASCII follower ids come
back as written), an id that cannot name a column is refused, and every column's dtype is
fixed by the spec (float64 with NaN for numbers and verdicts, int64 for the cell index, text
for text), never by the results."""

import json
import subprocess
from pathlib import Path

import numpy as np
import pandas as pd

ROOT = Path(__file__).resolve().parent.parent
BINARY = ROOT / "target" / "release" / "elsync"

GRAPH = {
    "leader": 0,
    "followers": ["ä", "机器人"],
    "edges": [{"from": 0, "to": "ä"}, {"from": "ä", "to": "机器人"}],
}
RK4 = {"kind": "rk4", "dt": 2e-3}
#: The integer columns: the cell index, the k_c2 axis of integer values, and the axis of
#: integrator objects (a value's index in the axis).
INTEGERS = ("cell", "param.gains.kc2", "param.mode.integrator")
TIGHT = {"kind": "dopri5", "rtol": 1e-12, "atol": 1e-14}


def _spec(integrators: list) -> dict:
    """0.02 s cells; a budget of 20 steps: RK4 at 2 ms takes 10, the tight DoPri5 more (a
    row "over budget", without a summary)."""
    return {
        "base": {"graph": GRAPH, "horizon": 0.02, "output": {"csv_interval": 0.01}},
        "budget": {"steps": 20},
        "axes": [
            {"path": "gains.kc2", "values": [10, 40]},
            {"path": "mode.integrator", "values": integrators},
        ],
    }


def _sweep(tmp_path: Path, name: str, spec: dict) -> tuple[subprocess.CompletedProcess, Path]:
    file = tmp_path / f"{name}.json"
    file.write_text(json.dumps(spec, ensure_ascii=False), encoding="utf-8")
    out = tmp_path / name
    done = subprocess.run(
        [str(BINARY), "sweep", str(file), "--out", str(out)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    return done, out


def test_the_npz_round_trips_through_numpy_and_pandas_with_types_from_the_spec(tmp_path):
    dtypes = {}
    for name, integrators in [("all_ok", [RK4]), ("mixed", [RK4, TIGHT])]:
        done, out = _sweep(tmp_path, name, _spec(integrators))
        assert done.returncode == 0, done.stderr
        csv = pd.read_csv(out / "sweep.csv")
        with np.load(out / "sweep.npz") as npz:
            assert list(npz.keys()) == list(csv.columns), "names garbled or reordered"
            df = pd.DataFrame(dict(npz))
        assert "agents.机器人.errors.position.converged" in df.columns
        status = list(df["status"])
        assert (name, "over budget" in status) == (name, name == "mixed")
        for c in df.columns:
            if df[c].dtype.kind in "OU" or str(df[c].dtype) == "str":
                # Text (status, error, design.kind, ...): "" where missing.
                expected = ["" if pd.isna(v) else str(v) for v in csv[c]]
                assert list(df[c]) == expected, (name, c)
            elif c in INTEGERS:
                assert df[c].dtype == np.int64, (name, c)
                assert list(df[c]) == list(csv[c]), (name, c)
            elif c.endswith(("converged", "satisfied", "gamma_auto")):
                # Verdicts: float64 with 1, 0 or NaN; pandas' nullable boolean is one astype
                # away and equals the CSV's true/false/empty.
                assert df[c].dtype == np.float64, (name, c, df[c].dtype)
                verdict = df[c].astype("boolean")
                expected = csv[c].map({True: True, False: False}).astype("boolean")
                assert verdict.equals(expected), (name, c)
            else:
                # Exact: the npz holds the doubles, the CSV their shortest round-trip text.
                assert df[c].dtype == np.float64, (name, c, df[c].dtype)
                assert np.array_equal(df[c], csv[c].astype("float64"), equal_nan=True), c
        dtypes[name] = {c: df[c].dtype for c in df.columns if c not in ("error",)}
    assert dtypes["all_ok"] == {
        c: t for c, t in dtypes["mixed"].items() if c in dtypes["all_ok"]
    }, "a column's dtype depends on the results"


def test_a_follower_id_that_cannot_name_a_column_is_refused(tmp_path):
    # The NUL ended the ZIP member's name: 31 columns of the follower came back as one.
    graph = {
        **GRAPH,
        "followers": ["ä", "a\u0000b"],
        "edges": [{"from": 0, "to": "ä"}, {"from": "ä", "to": "a\u0000b"}],
    }
    spec = {**_spec([RK4]), "base": {**_spec([RK4])["base"], "graph": graph}}
    done, out = _sweep(tmp_path, "nul", spec)
    assert done.returncode == 2, done.stderr
    assert "has a NUL character" in done.stderr
    assert not out.exists()
