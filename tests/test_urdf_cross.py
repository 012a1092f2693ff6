"""The same URDF read by both sides: the Rust toolkit's `{"urdf": PATH}` robot against the
Python classifier's reading (`elsync_symbolic.classify`) of the paper's planar 2R arm.

Python: its O fitted to M and G of the full rigid-body model equals o_from_physical of the
physical parameters it reads off the joints and bodies (`classify.paper_physical`).
Rust: `elsync simulate` with the URDF robot and with those Python parameters gives the same
summary; the bindings take the same robot in a dict. Tolerances: the two readings compose the
same decimal numbers in different orders (rounding ~1e-16 relative); 1e-12 for O leaves
margin, and 1e-9 for the simulated summaries covers the growth of a 1e-16 parameter
difference over a 0.5 s RK4 run, while any real difference (a wrong lc, a missed merge) moves
them by far more; the absolute 1e-12 covers summary values at rounding level (errors of
~1e-13 after convergence).
"""

import json
import math
import os
import subprocess
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

import elsync
from elsync_symbolic import classify, model

ROOT = Path(__file__).resolve().parent.parent
ARMS = [
    ROOT / "examples" / "arms" / "planar_2r.urdf",
    ROOT / "tests" / "data" / "planar_2r_rotated.urdf",
]


@pytest.fixture(scope="module")
def cli() -> Path:
    target = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    path = Path(os.environ.get("ELSYNC_BIN", target / "release" / "elsync"))
    if not (path.is_file() and os.access(path, os.X_OK)):
        pytest.fail(f"the elsync CLI is not at {path}: build it or set ELSYNC_BIN")
    return path


def _physical(urdf: Path) -> dict:
    form = classify.classify(urdf).extra["paper_form"]
    assert form["holds"], form["verdict"]
    return form


@pytest.mark.parametrize("urdf", ARMS, ids=lambda p: p.stem)
def test_python_reading_agrees_with_the_fitted_dynamics(urdf):
    form = _physical(urdf)
    p = form["physical"]
    phys = [p["m1"], p["m2"], p["l1"], 1.0, p["lc1"], p["lc2"], p["j1"], p["j2"], 9.8]
    O = np.array(model.o_from_physical(ca.DM(phys))).ravel()
    np.testing.assert_allclose(O, form["O"], rtol=1e-12)


def _summary(cli: Path, tmp_path: Path, name: str, robot: dict) -> dict:
    scenario = tmp_path / f"{name}.json"
    scenario.write_text(json.dumps({"robot": robot, "horizon": 0.5}))
    done = subprocess.run(
        [str(cli), "simulate", "--scenario", str(scenario), "--json"],
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout)


def _numbers(data, path=""):
    if isinstance(data, dict):
        for k, v in data.items():
            yield from _numbers(v, f"{path}.{k}")
    elif isinstance(data, list):
        for k, v in enumerate(data):
            yield from _numbers(v, f"{path}[{k}]")
    elif isinstance(data, float | int) and not isinstance(data, bool):
        yield path, float(data)


@pytest.mark.parametrize("urdf", ARMS, ids=lambda p: p.stem)
def test_rust_reading_simulates_as_the_python_parameters(cli, tmp_path, urdf):
    p = _physical(urdf)["physical"]
    typed = {**p, "l2": 1.0, "g": 9.8}  # l2 does not enter O or the dynamics
    ours = _summary(cli, tmp_path, "urdf", {"urdf": str(urdf)})
    theirs = _summary(cli, tmp_path, "typed", typed)
    a, b = dict(_numbers(ours)), dict(_numbers(theirs))
    assert a.keys() == b.keys()
    for key, x in a.items():
        assert math.isclose(x, b[key], rel_tol=1e-9, abs_tol=1e-12), (key, x, b[key])


def test_rust_refuses_what_python_classifies_as_another_arm(cli, tmp_path):
    ours = tmp_path / "s.json"
    ours.write_text(json.dumps({"robot": {"urdf": str(ROOT / "examples/arms/planar_3r.urdf")}}))
    done = subprocess.run(
        [str(cli), "simulate", "--scenario", str(ours)], capture_output=True, text=True, check=False
    )
    assert done.returncode == 2 and "3 moving joints" in done.stderr
    assert not classify.classify(ROOT / "examples/arms/planar_3r.urdf").applies


def test_the_bindings_take_a_urdf_robot():
    """elsync.simulate with a dict whose robot is the planar 2R URDF (an absolute path; a
    relative one is taken from the working directory) runs as the paper's robot: the URDF's
    numbers are the paper's, read as written, so the summaries are identical."""
    short = {"horizon": 0.2}
    urdf = {**short, "robot": {"urdf": str(ARMS[0])}}
    assert elsync.simulate(urdf).summary == elsync.simulate(short).summary
    with pytest.raises(elsync.InputError, match="robot.urdf"):
        elsync.simulate({**short, "robot": {"urdf": str(ROOT / "examples/arms/scara.urdf")}})
