"""The Python bindings against the `elsync` CLI: the same input gives the same JSON, and the
same bad input the same message (as `elsync.InputError`, a ValueError, where the CLI exits 2).

The CLI is the built binary at $ELSYNC_BIN (default $CARGO_TARGET_DIR/release/elsync, with
CARGO_TARGET_DIR defaulting to <repo>/target as cargo's; build it with
`cargo build --release -p elsync`).
"""

import json
import os
import subprocess
from pathlib import Path

import networkx as nx
import numpy as np
import pytest

import elsync

ROOT = Path(__file__).resolve().parent.parent
EXAMPLES = ROOT / "examples"
#: Keys whose values are wall-clock measurements, not results: removed before comparing.
TIMING_KEYS = {"solve_time_s"}


@pytest.fixture(scope="module")
def cli() -> Path:
    target = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    path = Path(os.environ.get("ELSYNC_BIN", target / "release" / "elsync"))
    if not (path.is_file() and os.access(path, os.X_OK)):
        pytest.fail(
            f"the elsync CLI is not at {path}: build it with `cargo build --release -p elsync` "
            "or set ELSYNC_BIN"
        )
    return path


def run_cli(cli: Path, *args: str) -> subprocess.CompletedProcess:
    return subprocess.run([str(cli), *args], capture_output=True, text=True, timeout=60)


def cli_json(cli: Path, *args: str) -> dict:
    done = run_cli(cli, "gains", "--json", *args)
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout)


def without_timing(data):
    if isinstance(data, dict):
        return {k: without_timing(v) for k, v in data.items() if k not in TIMING_KEYS}
    if isinstance(data, list):
        return [without_timing(v) for v in data]
    return data


# (CLI arguments, the same as keyword arguments of elsync.gains)
CASES = [
    ([], {}),
    (["--p", "lemma2", "--zbar0", "1.5"], {"p": "lemma2", "zbar0": 1.5}),
    (["--p", "optimal", "--kc2", "100", "--zbar0", "2"], {"p": "optimal", "kc2": 100, "zbar0": 2}),
    (
        ["--kappa", "2", "--kc1", "4", "--kc3", "1", "--ko1", "2", "--ko2", "7"],
        {"kappa": 2.0, "kc1": 4.0, "kc3": 1.0, "ko1": 2.0, "ko2": 7.0},
    ),
]


@pytest.mark.parametrize(("args", "kwargs"), CASES)
def test_built_in_graph_matches_cli(cli, args, kwargs):
    # Exact equality: both serialise the same Rust report with serde_json, and Python's json
    # reads the shortest round-trip decimals back to the same floats.
    assert without_timing(elsync.gains(**kwargs).to_dict()) == without_timing(cli_json(cli, *args))


@pytest.mark.parametrize("name", ["paper_graph.json", "paper_graph_networkx.json"])
def test_graph_file_matches_cli(cli, name):
    path = EXAMPLES / name
    expected = without_timing(cli_json(cli, "--graph", str(path), "--zbar0", "1"))
    assert without_timing(elsync.gains(str(path), zbar0=1).to_dict()) == expected
    assert without_timing(elsync.gains(path, zbar0=1).to_dict()) == expected  # a Path works too


def test_graph_dict_matches_cli_but_for_the_source(cli, tmp_path):
    graph = {
        "leader": "L",
        "followers": ["a", "b", "c"],
        "edges": [
            {"from": "L", "to": "a", "weight": 2.0},
            {"from": "a", "to": "b"},
            {"from": "b", "to": "c", "weight": 0.5},
            {"from": "c", "to": "a"},
        ],
    }
    file = tmp_path / "g.json"
    file.write_text(json.dumps(graph))
    expected = without_timing(cli_json(cli, "--graph", str(file)))
    got = without_timing(elsync.gains(graph).to_dict())
    assert got["graph"]["source"] == elsync.GRAPH_DICT_SOURCE
    got["graph"]["source"] = expected["graph"]["source"]
    assert got == expected


def test_networkx_node_link_dict_matches_cli(cli, tmp_path):
    g = nx.DiGraph(leader=0)
    g.add_weighted_edges_from([(0, 1, 1.0), (1, 2, 1.5), (2, 3, 1.0), (3, 1, 0.5), (0, 3, 1.0)])
    data = nx.node_link_data(g, edges="edges")
    file = tmp_path / "nx.json"
    file.write_text(json.dumps(data))
    expected = without_timing(cli_json(cli, "--graph", str(file), "--p", "lemma2"))
    got = without_timing(elsync.gains(data, p="lemma2").to_dict())
    assert got["graph"]["followers"] == ["1", "2", "3"]
    got["graph"]["source"] = expected["graph"]["source"]
    assert got == expected


def test_graph_dict_may_hold_numpy_values(cli):
    edges = [(0, 1), (1, 2), (3, 1), (2, 4), (4, 3)]
    graph = {
        "leader": np.int64(0),
        "followers": np.arange(1, 5),
        "edges": [
            {"from": np.int64(a), "to": np.int64(b), "weight": np.float32(1)} for a, b in edges
        ],
    }
    expected = without_timing(cli_json(cli, "--graph", str(EXAMPLES / "paper_graph.json")))
    got = without_timing(elsync.gains(graph).to_dict())
    got["graph"]["source"] = expected["graph"]["source"]
    assert got == expected


def test_graph_dict_with_a_non_json_value_raises_input_error():
    with pytest.raises(
        elsync.InputError,
        match=r"^<graph dict>: field `followers\[0\]` \(object\) is not JSON-compatible",
    ):
        elsync.gains({"leader": 0, "followers": [object()], "edges": []})


def test_kappa_auto_is_the_default():
    auto = elsync.gains(kappa="auto").to_dict()
    assert without_timing(auto) == without_timing(elsync.gains().to_dict())
    assert elsync.gains(kappa="auto", p="lemma2").to_dict()["kappa"]["auto"] is True
    assert elsync.gains(kappa=2, p="lemma2").to_dict()["kappa"]["auto"] is False


UNREACHABLE = {"leader": 0, "followers": [1, 2], "edges": [{"from": 0, "to": 1}]}


# (CLI arguments, elsync.gains keyword arguments) that the CLI rejects with exit code 2
BAD = [
    (["--kappa", "1"], {"kappa": 1.0}),
    (["--kc1", "-1"], {"kc1": -1.0}),
    (["--ko2", "0"], {"ko2": 0.0}),
    (["--zbar0", "-0.5"], {"zbar0": -0.5}),
]


@pytest.mark.parametrize(("args", "kwargs"), BAD)
def test_bad_gains_raise_the_clis_message(cli, args, kwargs):
    done = run_cli(cli, "gains", *args)
    assert done.returncode == 2
    with pytest.raises(elsync.InputError) as info:
        elsync.gains(**kwargs)
    assert isinstance(info.value, ValueError)
    assert done.stderr == f"error: {info.value}\n"


@pytest.mark.parametrize(
    "content",
    [
        json.dumps(UNREACHABLE),  # Assumption 2 fails
        '{"leader": 0, "followers": [1], "edges": [{"from": 0, "to": 1}],}',  # malformed
        '{"nodes": [{"id": 0}, {"id": 1}], "links": [], "directed": false}',  # undirected
    ],
)
def test_bad_graph_file_raises_the_clis_message(cli, tmp_path, content):
    file = tmp_path / "bad.json"
    file.write_text(content)
    done = run_cli(cli, "gains", "--graph", str(file))
    assert done.returncode == 2
    with pytest.raises(elsync.InputError) as info:
        elsync.gains(file)
    assert done.stderr == f"error: {info.value}\n"
    assert str(file) in str(info.value)


def test_missing_graph_file_raises_the_clis_message(cli, tmp_path):
    file = tmp_path / "none.json"
    done = run_cli(cli, "gains", "--graph", str(file))
    assert done.returncode == 2
    with pytest.raises(elsync.InputError) as info:
        elsync.gains(file)
    assert done.stderr == f"error: {info.value}\n"


def test_bad_graph_dict_names_the_problem():
    with pytest.raises(elsync.InputError, match="cannot reach follower\\(s\\) 2"):
        elsync.gains(UNREACHABLE)
    with pytest.raises(elsync.InputError, match=r"^<graph dict>:1:\d+: "):
        elsync.gains({"leader": [1, 2], "followers": []})


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        (
            {"p": "best"},
            'p must be one of "lemma2", "corrected", "optimal", "both", "all", got "best"',
        ),
        ({"kappa": "big"}, "kappa: expected a number or `auto`, got `big`"),
        ({"kappa": [2.0]}, "kappa: expected a number or `auto`"),
        ({"graph": 3}, "graph must be None, a path, a dict or a networkx graph, got int"),
    ],
)
def test_bad_arguments_raise_input_error(kwargs, message):
    with pytest.raises(elsync.InputError) as info:
        elsync.gains(**kwargs)
    assert str(info.value).startswith(message)


#: A short run (2 s of the paper's example, RK4 at 1 ms) keeps the comparison fast.
SHORT = {"horizon": 2.0, "mode": {"kind": "continuous", "integrator": {"kind": "rk4", "dt": 1e-3}}}


def test_simulate_matches_cli_summary_and_timeseries(cli, tmp_path):
    file = tmp_path / "scenario.json"
    file.write_text(json.dumps(SHORT))
    out = tmp_path / "out"
    done = run_cli(cli, "simulate", "--scenario", str(file), "--json", "--out", str(out))
    assert done.returncode == 0, done.stderr
    run = elsync.simulate(SHORT)
    # The same deterministic run: summaries equal exactly, the CSV text byte for byte.
    assert run.summary == json.loads(done.stdout)
    assert run.to_csv() == (out / "timeseries.csv").read_text()
    assert elsync.simulate(file).summary == run.summary


def test_simulate_arrays_are_the_csv_columns(cli, tmp_path):
    run = elsync.simulate(SHORT)
    lines = run.to_csv().splitlines()
    header = lines[0].split(",")
    table = np.array([[float(x) for x in line.split(",")] for line in lines[1:]])
    col = {name: table[:, j] for j, name in enumerate(header)}
    ids = run.ids
    assert ids == ["1", "2", "3", "4"]
    n_rows = len(lines) - 1
    assert run.t.shape == (n_rows,) and run.t.dtype == np.float64
    assert run.q.shape == run.qd.shape == run.tau.shape == (n_rows, 4, 2)
    np.testing.assert_array_equal(run.t, col["t_s"])
    np.testing.assert_array_equal(run.leader.qd[:, 1], col["leader_qd2_rad_per_s"])
    np.testing.assert_array_equal(run.q[:, 2, 0], col["3_q1_rad"])  # follower "3", q1
    np.testing.assert_array_equal(run.tau[:, 0, 1], col["1_tau2_N_m"])
    np.testing.assert_array_equal(run.errors["z_observer"][:, 3], col["4_err_zhat"])
    assert set(run.errors) == set(run.summary["agents"][0]["errors"])
    # The summary's final values are the last row's errors.
    final = run.summary["agents"][1]["errors"]["velocity"]["final_value"]
    assert run.errors["velocity"][-1, 1] == final


def test_simulate_gives_the_observer_states_and_their_errors():
    run = elsync.simulate(SHORT)
    n_rows = len(run.t)
    for name in ("x", "z", "xhat", "zhat"):
        assert getattr(run, name).shape == (n_rows, 4, 2), name
        assert name in run.units
    assert run.leader.x.shape == run.leader.z.shape == (n_rows, 2)
    # The error norms are recomputed from the arrays: ‖x̂ − x‖, ‖ẑ − z‖ and ‖x − x₀‖ (both
    # sides take the hypotenuse of the same doubles, so they agree to rounding: 1e-15
    # relative, plus 1e-300 for exact zeros).
    pairs = {
        "x_observer": run.xhat - run.x,
        "z_observer": run.zhat - run.z,
        "x": run.x - run.leader.x[:, None, :],
    }
    for name, diff in pairs.items():
        norm = np.hypot(diff[..., 0], diff[..., 1])
        np.testing.assert_allclose(run.errors[name], norm, rtol=1e-15, atol=1e-300)
    assert run.units["q"] == ["rad", "rad"]
    assert run.units["error_position"] == "rad"


@pytest.mark.parametrize(
    "scenario",
    [
        {"horizon": -1.0},
        {"horizonx": 1.0},
        {"gains": {"kc1": 0.0}},
        # a key the scenario does not keep: refused for a dict as for a file
        {"switching": {"kind": "sign", "epsilon": 0.01}},
    ],
)
def test_bad_scenario_raises_the_clis_message(cli, tmp_path, scenario):
    file = tmp_path / "bad.json"
    file.write_text(json.dumps(scenario))
    done = run_cli(cli, "simulate", "--scenario", str(file))
    assert done.returncode == 2
    with pytest.raises(elsync.InputError) as info:
        elsync.simulate(file)
    assert done.stderr == f"error: {info.value}\n"
    with pytest.raises(elsync.InputError):
        elsync.simulate(scenario)


def test_a_dict_scenario_is_as_strict_as_a_file():
    # the CLI's message for the same key in a file: docs/errors.md
    with pytest.raises(elsync.InputError, match="`switching.epsilon`: unknown field for this kind"):
        elsync.simulate({"switching": {"kind": "sign", "epsilon": 0.01}})


def test_an_integrator_without_kind_runs_auto():
    base = {"horizon": 2.0, "output": {"csv_interval": 0.5}}
    tolerances = {"rtol": 1e-6, "atol": 1e-8}

    def summary(integrator):
        scenario = {**base, "mode": {"kind": "continuous", "integrator": integrator}}
        return elsync.simulate(scenario).summary

    kindless = summary(tolerances)
    assert kindless == summary({"kind": "auto", **tolerances})
    assert kindless != summary({"kind": "dopri5", **tolerances})


def test_simulate_rejects_a_non_scenario():
    with pytest.raises(
        elsync.InputError, match="scenario must be None, a path or a dict, got list"
    ):
        elsync.simulate([1, 2])
