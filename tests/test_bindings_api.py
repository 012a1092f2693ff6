"""The object API of `elsync`: `Scenario` (prepared once, varied, run), `Simulation` (arrays,
tidy tables, xarray, plots, the verdict table), `Gains`; its docstrings (numpydoc sections,
examples that run) and the native module's stubs."""

import ast
import doctest
import importlib
import json
import pydoc
import re
from pathlib import Path

import matplotlib
import numpy as np
import pytest

import elsync

matplotlib.use("Agg")

ROOT = Path(__file__).resolve().parent.parent
PACKAGE = ROOT / "bindings" / "python" / "elsync"
#: 1 s of the paper's example at RK4 1 ms, recorded every 0.05 s: 21 instants, fast.
SHORT = {
    "horizon": 1.0,
    "mode": {"kind": "continuous", "integrator": {"kind": "rk4", "dt": 1e-3}},
    "output": {"csv_interval": 0.05},
}


@pytest.fixture(scope="module")
def scenario() -> elsync.Scenario:
    return elsync.Scenario(SHORT)


@pytest.fixture(scope="module")
def run(scenario) -> elsync.Simulation:
    return scenario.run()


def test_a_scenario_from_a_dict_a_path_or_the_example(tmp_path, scenario):
    file = tmp_path / "s.json"
    file.write_text(json.dumps(SHORT))
    assert elsync.Scenario(file).to_dict() == scenario.to_dict()
    assert elsync.Scenario(scenario.to_dict()).to_dict() == scenario.to_dict()
    paper = elsync.Scenario()
    assert paper.horizon == 20.0 and paper.ids == ["1", "2", "3", "4"]
    assert paper.design == {"kind": "paper"} and paper.gains["kc2"] == 6.0


def test_vary_merges_dicts_and_leaves_the_original(scenario):
    varied = scenario.vary(gains={"kc2": 40}, horizon=0.5)
    assert (varied.gains["kc2"], varied.horizon) == (40.0, 0.5)
    assert varied.gains["kc1"] == scenario.gains["kc1"]  # merged, not replaced
    assert (scenario.gains["kc2"], scenario.horizon) == (6.0, 1.0)
    repaired = scenario.vary(design={"kind": "repaired", "gamma": "auto", "saturation": 0.5})
    assert repaired.design["kind"] == "repaired"
    # another kind replaces the field: rk4's dt does not stay in dopri5's tolerances
    dopri5 = {"kind": "dopri5", "rtol": 1e-6, "atol": 1e-8}
    adaptive = scenario.vary(mode={"kind": "continuous", "integrator": dopri5})
    assert adaptive.to_dict()["mode"]["integrator"]["kind"] == "dopri5"
    assert "dt" not in adaptive.to_dict()["mode"]["integrator"]
    # a dict with a key the field lacks replaces it: tolerances without a kind run `auto`
    tolerances = scenario.vary(mode={"integrator": {"rtol": 1e-6, "atol": 1e-8}})
    assert tolerances.to_dict()["mode"]["integrator"]["kind"] == "auto"
    urdf = scenario.vary(robot={"urdf": str(ROOT / "examples" / "arms" / "planar_2r.urdf")})
    assert urdf.run().summary == scenario.run().summary  # the paper's arm, read from its URDF


def test_vary_of_a_field_the_scenario_does_not_write_keeps_the_others(scenario):
    # a default design, an empty model_error and no network are not in to_dict(): a change of
    # them is added to the scenario, which keeps its horizon and gains
    base = scenario.vary(gains={"kc2": 40})
    sampled = {"kind": "sampled", "h": 0.001, "dt": 0.0005}
    changes = [
        {"design": {"kind": "repaired", "gamma": "auto", "saturation": 0.5}},
        {"model_error": {"default": {"m1": 0.05}}},
        {"mode": sampled, "network": {"default": {"drop": {"kind": "bernoulli", "p": 0.1}}}},
    ]
    for change in changes:
        varied = base.vary(**change)
        assert (varied.horizon, varied.gains["kc2"]) == (base.horizon, 40.0), change
    network = {"default": {"drop": {"kind": "bernoulli", "p": 0.1}}}
    assert base.vary(mode=sampled).vary(network=network).horizon == base.horizon


def test_a_varied_scenario_runs_as_the_same_scenario_made_whole(scenario):
    varied = scenario.vary(gains={"kc2": 40}, initial={"seed": 7})
    whole = scenario.to_dict()
    whole["gains"]["kc2"], whole["initial"]["seed"] = 40, 7
    a, b = varied.run(), elsync.Scenario(whole).run()
    assert a.summary == b.summary
    np.testing.assert_array_equal(a.q, b.q)
    assert not np.array_equal(a.q[0], scenario.run().q[0])  # the seed changed x_i(0)


def test_vary_with_another_graph_prepares_it(scenario):
    networkx = json.loads((ROOT / "examples" / "paper_graph_networkx.json").read_text())
    assert scenario.vary(graph=networkx).ids == scenario.ids  # replaced, not merged
    graph = {
        "leader": 0,
        "followers": [7, 8],
        "edges": [{"from": 0, "to": 7}, {"from": 7, "to": 8}],
    }
    varied = scenario.vary(graph=graph)
    assert varied.ids == ["7", "8"] and varied.run().q.shape[1] == 2


PAPER_ARM = elsync.Scenario().to_dict()["robot"]


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"gains": {"kc1": 0}}, r"scenario field `gains\.kc1`"),
        ({"horizon": -1.0}, r"scenario field `horizon`"),
        ({"gains": {"kc2": float("nan")}}, r"field `gains\.kc2` is not a finite number"),
        ({"horizonx": 1.0}, r"unknown field `horizonx`"),
        ({"robots": {"9": PAPER_ARM}}, r"`robots\.9`: not a follower of the graph"),
        ({"gains": {"kc2": "high"}}, r"^scenario field `gains\.kc2`: invalid type: string"),
        ({"mode": {"kind": "sampled"}}, r"^scenario field `mode`: missing field `h`"),
    ],
)
def test_a_bad_change_raises_input_error_naming_the_field(scenario, changes, message):
    with pytest.raises(elsync.InputError, match=message):
        scenario.vary(**changes)


def test_a_bad_dict_scenario_names_the_field():
    with pytest.raises(elsync.InputError, match=r"^scenario field `gains`: missing field `ko1`"):
        elsync.Scenario({"horizon": 1.0, "gains": {"kc2": 40}})


def test_the_arrays_have_their_documented_shapes(run):
    t, n = len(run.t), len(run.ids)
    assert t == 21 and run.t[-1] == pytest.approx(1.0, abs=1e-12)
    for name in ("q", "qd", "x", "z", "xhat", "zhat", "tau"):
        assert getattr(run, name).shape == (t, n, 2), name
    assert run.leader.q.shape == (t, 2)
    assert {name: e.shape for name, e in run.errors.items()} == {
        name: (t, n) for name in run.summary["agents"][0]["errors"]
    }
    assert run.units["tau"] == ["N·m", "N·m"] and run.units["error_position"] == "rad"


def test_to_pandas_is_tidy_and_holds_the_arrays(run):
    df = run.to_pandas()
    t, n = len(run.t), len(run.ids)
    assert len(df) == t * n * 2
    assert list(df.columns[:3]) == ["time", "follower", "joint"]
    row = df[(df.time == run.t[5]) & (df.follower == "3") & (df.joint == 2)]
    assert row.q.item() == run.q[5, 2, 1] and row.tau.item() == run.tau[5, 2, 1]
    assert row.leader_q.item() == run.leader.q[5, 1]
    errors = run.to_pandas("errors")
    assert len(errors) == t * n
    last = errors[(errors.time == run.t[-1]) & (errors.follower == "2")]
    assert last.position.item() == run.summary["agents"][1]["errors"]["position"]["final_value"]
    with pytest.raises(elsync.InputError, match='what must be "joints" or "errors"'):
        run.to_pandas("torques")


def test_to_xarray_has_time_follower_and_joint(run):
    ds = run.to_xarray()
    assert ds.q.dims == ("time", "follower", "joint")
    assert ds.error_x.dims == ("time", "follower")
    assert list(ds.follower.values) == run.ids and list(ds.joint.values) == [1, 2]
    assert float(ds.q.sel(follower="4", joint=1)[-1]) == run.q[-1, 3, 0]
    assert ds.tau.attrs["units"] == "N·m, N·m"


def test_plot_draws_every_error_and_the_torques(run, tmp_path):
    fig = run.plot()
    axes = fig.axes
    assert len(axes) == 6
    assert [len(ax.lines) for ax in axes] == [4, 4, 4, 4, 4, 8]
    np.testing.assert_array_equal(axes[0].lines[2].get_ydata(), run.errors["position"][:, 2])
    fig.savefig(tmp_path / "run.png")
    assert (tmp_path / "run.png").stat().st_size > 10_000


def test_the_verdict_table_shows_every_followers_verdicts(run):
    html = run._repr_html_()
    assert html.count("<tr>") == len(run.ids) + 1
    tails = [a["errors"]["x_observer"]["tail_max"] for a in run.summary["agents"]]
    for tail in tails:
        assert f"{tail:.3g}" in html
    converged = sum(e["converged"] for a in run.summary["agents"] for e in a["errors"].values())
    assert html.count("✓") == converged + 1  # and one in the legend
    assert "follower 1" in repr(run)


def test_the_csv_is_the_clis():
    text = elsync.simulate(SHORT).to_csv()
    assert text.splitlines()[0].startswith("t_s,")
    assert len(text.splitlines()) == 22


def test_gains_has_the_reports_matrices_and_certificates():
    g = elsync.gains(kc2=40)
    report = g.to_dict()
    np.testing.assert_array_equal(g.l_plus_b, report["matrices"]["l_plus_b"])
    np.testing.assert_array_equal(g.h, report["h"])
    assert g.followers == ["1", "2", "3", "4"] and set(g.p) == {"lemma2", "optimal"}
    optimal = g.p["optimal"]
    assert optimal.certificate.value <= optimal.certificate.bound
    assert g.p["lemma2"].certificate is None
    assert optimal.kc2_margin == pytest.approx(40 - optimal.kc2_bound, rel=1e-12)
    assert optimal.theorem_satisfied and g.p["lemma2"].kc2_bound > optimal.kc2_bound
    html = g._repr_html_()
    assert html.count("<tr>") == 3 and f"{optimal.kc2_bound:.4g}" in html


MODULES = ["elsync", "elsync._scenario", "elsync._simulation", "elsync._gains"]


@pytest.mark.parametrize("name", MODULES)
def test_the_docstring_examples_run(name):
    result = doctest.testmod(importlib.import_module(name), optionflags=doctest.ELLIPSIS)
    assert result.attempted > 0 and result.failed == 0


SCENARIO_SECTIONS = ["Parameters", "Attributes", "Raises", "Examples"]


@pytest.mark.parametrize(
    "item",
    [
        elsync.Scenario,
        elsync.Scenario.vary,
        elsync.Scenario.run,
        elsync.gains,
        elsync.sweep,
        elsync.simulate,
        elsync.Simulation.to_pandas,
        elsync.Simulation.plot,
    ],
)
def test_help_shows_numpydoc_sections(item):
    text = pydoc.render_doc(item, renderer=pydoc.plaintext)
    for section in ["Returns", "Raises"] if item is not elsync.Scenario else SCENARIO_SECTIONS:
        assert re.search(rf"^[ |]*{section}\n[ |]*-+$", text, re.M), section


def test_the_native_stubs_name_what_the_module_has():
    tree = ast.parse((PACKAGE / "_elsync.pyi").read_text())
    stubbed = {
        node.name if hasattr(node, "name") else node.target.id
        for node in tree.body
        if isinstance(node, (ast.FunctionDef, ast.ClassDef, ast.AnnAssign))
    }
    native = {n for n in dir(elsync._elsync) if not n.startswith("_")} - {"model"}
    assert stubbed == native


@pytest.mark.parametrize(
    ("scenario", "message"),
    [
        ({1.5: 2.0}, r"^<scenario dict>: has a key of type float$"),
        (
            {"robots": {"1": {"m1": 1j}}},
            r"field `robots\.1\.m1` \(complex\) is not JSON-compatible",
        ),
        ({"initial": {"seed": 2**70}}, r"field `initial\.seed` is an integer out of the 64-bit"),
    ],
)
def test_a_value_json_cannot_hold_is_named_by_its_field(scenario, message):
    with pytest.raises(elsync.InputError, match=message):
        elsync.Scenario(scenario)
