"""The Python bindings against the `elsync` CLI: the same input gives the same JSON, and the
same bad input the same message (as `elsync.InputError`, a ValueError, where the CLI exits 2).

The CLI is the built binary at $ELSYNC_BIN (default <repo>/target/release/elsync; build it
with `cargo build --release -p elsync`).
"""

import json
import os
import subprocess
from pathlib import Path

import networkx as nx
import pytest

import elsync

ROOT = Path(__file__).resolve().parent.parent
EXAMPLES = ROOT / "examples"
#: Keys whose values are wall-clock measurements, not results: removed before comparing.
TIMING_KEYS = {"solve_time_s"}


@pytest.fixture(scope="module")
def cli() -> Path:
    path = Path(os.environ.get("ELSYNC_BIN", ROOT / "target" / "release" / "elsync"))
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
    assert without_timing(elsync.gains(**kwargs)) == without_timing(cli_json(cli, *args))


@pytest.mark.parametrize("name", ["paper_graph.json", "paper_graph_networkx.json"])
def test_graph_file_matches_cli(cli, name):
    path = EXAMPLES / name
    expected = without_timing(cli_json(cli, "--graph", str(path), "--zbar0", "1"))
    assert without_timing(elsync.gains(str(path), zbar0=1)) == expected
    assert without_timing(elsync.gains(path, zbar0=1)) == expected  # a Path works too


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
    got = without_timing(elsync.gains(graph))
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
    got = without_timing(elsync.gains(data, p="lemma2"))
    assert got["graph"]["followers"] == ["1", "2", "3"]
    got["graph"]["source"] = expected["graph"]["source"]
    assert got == expected


def test_kappa_auto_is_the_default():
    assert without_timing(elsync.gains(kappa="auto")) == without_timing(elsync.gains())
    assert elsync.gains(kappa="auto", p="lemma2")["kappa"]["auto"] is True
    assert elsync.gains(kappa=2, p="lemma2")["kappa"]["auto"] is False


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
        ({"p": "best"}, 'p must be "lemma2", "optimal" or "both", got "best"'),
        ({"kappa": "big"}, "kappa: expected a number or `auto`, got `big`"),
        ({"kappa": [2.0]}, "kappa: expected a number or `auto`"),
        ({"graph": 3}, "graph must be None, a path or a dict, got int"),
    ],
)
def test_bad_arguments_raise_input_error(kwargs, message):
    with pytest.raises(elsync.InputError) as info:
        elsync.gains(**kwargs)
    assert str(info.value).startswith(message)
