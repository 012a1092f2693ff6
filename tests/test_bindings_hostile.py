"""The bindings under this round's hostile inputs: a type error names the field's full
path, a networkx graph is a graph, a Scenario pickles and shows itself in a notebook, and
every argument of the wrong type is an InputError naming it."""

import pickle

import networkx as nx
import pytest

import elsync
import elsync.dask

PAPER_EDGES = [(0, 1), (1, 2), (3, 1), (2, 4), (4, 3)]


@pytest.mark.parametrize(
    ("scenario", "field"),
    [
        ({"gains": {"kc2": "x"}}, "gains.kc2"),
        ({"initial": {"kind": "explicit", "agents": {"1": {"q": [0, "a"]}}}}, "initial"),
        ({"output": {"csv_interval": [1]}}, "output.csv_interval"),
        (
            {"graph": {"leader": 0, "followers": [1], "edges": [{"from": 0, "to": 1, "w": 1}]}},
            "graph",
        ),
    ],
)
def test_a_type_error_names_the_fields_full_path(scenario, field):
    # Before, only the top-level key was named (`gains`, `output`).
    with pytest.raises(elsync.InputError, match=rf"^scenario field `{field}[`.\[]"):
        elsync.simulate(scenario)


def test_a_changed_fields_type_error_names_its_full_path():
    s = elsync.Scenario({"horizon": 0.05})
    with pytest.raises(elsync.InputError, match=r"^scenario field `gains\.kc2`: invalid type"):
        s.vary(gains={"kc2": "x"})
    with pytest.raises(elsync.InputError, match=r"^scenario field `leader\.trajectory\.q1"):
        s.vary(leader={"trajectory": {"q1": {"polynomial": "x"}}})
    sampled = elsync.Scenario({"mode": {"kind": "sampled", "h": 0.001, "dt": 0.001}})
    drop = {"default": {"drop": {"kind": "bernoulli", "p": "x"}}}
    # an internally tagged block is read whole: it is the field named
    with pytest.raises(elsync.InputError, match=r"^scenario field `network\.default\.drop`"):
        sampled.vary(network=drop)


def _paper_digraph(weight: float = 1.0) -> nx.DiGraph:
    g = nx.DiGraph(leader=0)
    g.add_edges_from(PAPER_EDGES, weight=weight)
    return g


def test_a_networkx_graph_is_read_as_its_node_link_data():
    # Before: "(DiGraph) is not JSON-compatible".
    g = _paper_digraph(2.0)
    as_dict = {
        "leader": 0,
        "followers": [1, 2, 3, 4],
        "edges": [{"from": a, "to": b, "weight": 2.0} for a, b in PAPER_EDGES],
    }
    assert elsync.gains(g, p="lemma2").h.tolist() == elsync.gains(as_dict, p="lemma2").h.tolist()
    s = elsync.Scenario({"graph": g, "horizon": 0.05})
    assert s.ids == ["1", "2", "3", "4"]
    by_dict = elsync.Scenario({"graph": as_dict, "horizon": 0.05}).graph

    def edges(graph):
        return sorted((e["from"], e["to"], e["weight"]) for e in graph["edges"])

    assert (s.graph["leader"], s.graph["followers"]) == (by_dict["leader"], by_dict["followers"])
    assert edges(s.graph) == edges(by_dict)
    assert s.vary(graph=_paper_digraph(3.0)).graph["edges"][0]["weight"] == 3.0


def test_a_networkx_graph_without_a_spanning_tree_is_named_as_a_graph_error():
    g = _paper_digraph()
    g.remove_edge(0, 1)
    g.add_node(0)
    with pytest.raises(elsync.InputError, match=r"scenario field `graph`"):
        elsync.Scenario({"graph": g})


def test_a_scenario_pickles_through_its_fields():
    s = elsync.Scenario({"horizon": 0.05}).vary(gains={"kc2": 40})
    back = pickle.loads(pickle.dumps(s))
    assert isinstance(back, elsync.Scenario)
    assert back.to_dict() == s.to_dict()
    assert back.run().t[-1] == pytest.approx(0.05, rel=1e-12)


def test_a_scenario_shows_itself_in_a_notebook():
    html = elsync.Scenario({"horizon": 2.0})._repr_html_()
    assert "<table>" in html
    assert "1, 2, 3, 4" in html
    assert "2 s" in html
    assert "kc2 = 6" in html


@pytest.mark.parametrize("chunk", ["8", 1.5, True, None, 0, -3])
def test_the_dask_chunk_is_a_whole_number_of_at_least_one(chunk):
    # Before: "8" and None raised a TypeError from a comparison, 1.5 one from range().
    with pytest.raises(elsync.InputError, match=r"^chunk must be"):
        elsync.dask.sweep({"axes": [{"path": "gains.kc2", "values": [6]}]}, None, chunk=chunk)


@pytest.mark.parametrize(("start", "stop", "name"), [(-1, 1, "start"), (0, 1.0, "stop")])
def test_run_chunk_names_a_bad_bound(start, stop, name):
    with pytest.raises(elsync.InputError, match=rf"^{name} must be"):
        elsync.dask.run_chunk("{}", "<test>", start, stop)


@pytest.mark.parametrize("name", ["zbar0", "kc1", "kc2", "kc3", "ko1", "ko2", "gap", "max_seconds"])
@pytest.mark.parametrize("value", ["x", [1.0], True])
def test_a_gains_argument_of_the_wrong_type_is_named(name, value):
    # Before: TypeError "must be real number, not str", naming no argument.
    with pytest.raises(elsync.InputError, match=rf"^{name}: expected a number, got"):
        elsync.gains(**{name: value})
