//! Sweep specs: how many cells each sampling makes, that cell k is the same scenario however
//! it is reached, the samples' distributions (Latin hypercube strata), that a bad spec or a
//! bad cell is named (index, parameters, field) before anything runs, generated graph
//! families, the budget, and that the table's columns depend on the spec alone.

use std::path::Path;

mod common;

use elsync::sweep::expand::Expansion;
use elsync::sweep::row::Datum;
use elsync::sweep::spec::SweepSpec;
use elsync::sweep::SweepError;
use serde_json::{json, Value};

/// A short base scenario (0.05 s of RK4 at 1 ms: 50 steps, fast in tests).
fn base() -> Value {
    json!({"horizon": 0.05, "mode": {"kind": "continuous", "integrator": {"kind": "rk4", "dt": 1e-3}},
           "output": {"csv_interval": 0.01}})
}

/// The expansion of `spec`; a spec that expands must validate against the schema.
fn expansion(spec: Value) -> Result<Expansion, SweepError> {
    let e = Expansion::parse(&spec.to_string(), Path::new("spec.json"))?;
    common::json_schema::assert_valid("schemas/sweep.schema.json", &spec, "a test's spec");
    Ok(e)
}

fn value(e: &Expansion, k: usize) -> Vec<Value> {
    e.params(k)
}

#[test]
fn a_grid_is_the_product_with_the_first_axis_slowest() {
    let e = expansion(json!({"base": base(), "axes": [
        {"path": "gains.kc2", "range": {"low": 10, "high": 1000, "count": 3, "scale": "log"}},
        {"path": "/switching/epsilon", "values": [0.01, 0.1]},
        {"path": "initial.seed", "values": [1, 2, 3, 4]}]}))
    .unwrap();
    assert_eq!(e.len(), 3 * 2 * 4);
    assert_eq!(value(&e, 0), [json!(10.0), json!(0.01), json!(1)]);
    assert_eq!(value(&e, 1), [json!(10.0), json!(0.01), json!(2)]);
    assert_eq!(value(&e, 4), [json!(10.0), json!(0.1), json!(1)]);
    // Log spacing: the middle point is the geometric mean (to rounding of exp∘ln, 1e-12);
    // the ends are exact.
    let mid = value(&e, 8)[0].as_f64().unwrap();
    assert!((mid - 100.0).abs() < 1e-12 * 100.0, "{mid}");
    assert_eq!(value(&e, 23), [json!(1000.0), json!(0.1), json!(4)]);
    let cell = e.cell(5).unwrap();
    let s = cell.prepared().unwrap().scenario();
    assert_eq!(s.gains.kc2, 10.0);
    assert_eq!(
        s.switching,
        elsync::sim::controller::Switching::Tanh { epsilon: 0.1 }
    );
    assert!(matches!(
        s.initial,
        elsync::sim::scenario::Initial::RandomX { seed: 2, .. }
    ));
}

#[test]
fn a_list_zips_the_axes_and_checks_their_lengths() {
    let e = expansion(
        json!({"base": base(), "sampling": {"kind": "list"}, "axes": [
        {"path": "gains.kc2", "values": [10, 20, 30]},
        {"path": "gains.kappa", "values": [1.5, 2.0, 2.5]}]}),
    )
    .unwrap();
    assert_eq!(e.len(), 3);
    assert_eq!(value(&e, 2), [json!(30), json!(2.5)]);
    let err = expansion(
        json!({"base": base(), "sampling": {"kind": "list"}, "axes": [
        {"path": "gains.kc2", "values": [10, 20, 30]},
        {"path": "gains.kappa", "values": [1.5]}]}),
    )
    .unwrap_err();
    assert!(err.to_string().contains("axes[1].values"), "{err}");
}

#[test]
fn random_samples_are_reproducible_and_inside_their_ranges() {
    let spec = json!({"base": base(), "sampling": {"kind": "random", "cells": 200}, "seed": 7,
        "axes": [{"path": "gains.kc2", "range": {"low": 1, "high": 100, "scale": "log"}},
                 {"path": "initial.seed", "values": [1, 2, 3]}]});
    let (a, b) = (expansion(spec.clone()).unwrap(), expansion(spec).unwrap());
    assert_eq!(a.len(), 200);
    let mut seen = [0; 3];
    for k in 0..200 {
        assert_eq!(value(&a, k), value(&b, k), "cell {k}");
        let kc2 = value(&a, k)[0].as_f64().unwrap();
        assert!((1.0..=100.0).contains(&kc2), "{kc2}");
        seen[value(&a, k)[1].as_u64().unwrap() as usize - 1] += 1;
    }
    // Each of 3 values drawn 200/3 ≈ 67 times; ≥ 40 each fails with probability < 1e-4.
    assert!(seen.iter().all(|&n| n >= 40), "{seen:?}");
    // Another seed, another sample.
    let c = expansion(
        json!({"base": base(), "sampling": {"kind": "random", "cells": 200}, "seed": 8,
        "axes": [{"path": "gains.kc2", "range": {"low": 1, "high": 100, "scale": "log"}},
                 {"path": "initial.seed", "values": [1, 2, 3]}]}),
    )
    .unwrap();
    assert_ne!(value(&a, 0), value(&c, 0));
}

/// A range across most of the doubles (high − low overflows): every drawn point is finite and
/// inside it (before: low + u·(high − low) drew ±inf, and the cell's message showed it).
#[test]
fn a_range_wider_than_the_largest_double_draws_finite_points() {
    let e = expansion(
        json!({"base": base(), "sampling": {"kind": "random", "cells": 50},
        "axes": [{"path": "gains.kc2", "range": {"low": -1.7e308, "high": 1.7e308}}]}),
    )
    .unwrap();
    for k in 0..e.len() {
        let x = value(&e, k)[0].as_f64().expect("a number");
        assert!((-1.7e308..=1.7e308).contains(&x), "cell {k}: {x}");
    }
}

#[test]
fn a_latin_hypercube_uses_every_stratum_of_every_axis_once() {
    let n = 50;
    let e = expansion(
        json!({"base": base(), "sampling": {"kind": "latin_hypercube", "cells": n},
        "axes": [{"path": "gains.kc2", "range": {"low": 0, "high": 50}},
                 {"path": "gains.kappa", "range": {"low": 1.1, "high": 6.1}}]}),
    )
    .unwrap();
    assert_eq!(e.len(), n);
    for (axis, (low, width)) in [(0, (0.0, 1.0)), (1, (1.1, 0.1))] {
        let mut strata: Vec<usize> = (0..n)
            .map(|k| ((value(&e, k)[axis].as_f64().unwrap() - low) / width).floor() as usize)
            .collect();
        strata.sort_unstable();
        assert_eq!(strata, (0..n).collect::<Vec<_>>(), "axis {axis}");
    }
}

#[test]
fn per_cell_seeds_differ_between_cells_and_depend_on_the_spec_seed_only() {
    let spec = |seed: u64| {
        json!({"base": base(), "seed": seed, "per_cell_seeds": true,
               "axes": [{"path": "gains.kc2", "values": [10, 20, 30, 40]}]})
    };
    let seed_of =
        |e: &Expansion, k: usize| match e.cell(k).unwrap().prepared().unwrap().scenario().initial {
            elsync::sim::scenario::Initial::RandomX { seed, .. } => seed,
            _ => unreachable!("the base is random_x"),
        };
    let (a, b, c) = (
        expansion(spec(3)).unwrap(),
        expansion(spec(3)).unwrap(),
        expansion(spec(4)).unwrap(),
    );
    let seeds: Vec<u64> = (0..4).map(|k| seed_of(&a, k)).collect();
    assert_eq!(
        seeds,
        (0..4).rev().map(|k| seed_of(&b, 3 - k)).collect::<Vec<_>>()
    );
    assert!(seeds.windows(2).all(|w| w[0] != w[1]), "{seeds:?}");
    assert_ne!(seeds[0], seed_of(&c, 0));
}

#[test]
fn per_follower_robots_leader_parameters_and_graphs_are_axes() {
    let path_graph = json!({"leader": 0, "followers": [1, 2],
        "edges": [{"from": 0, "to": 1}, {"from": 1, "to": 2}]});
    let star = json!({"leader": 0, "followers": [1, 2, 3],
        "edges": [{"from": 0, "to": 1}, {"from": 0, "to": 2}, {"from": 0, "to": 3}]});
    let e = expansion(json!({"base": base(), "axes": [
        {"path": "graph", "values": [path_graph, star]},
        {"path": "robots.2.m2", "values": [0.4, 1.4]},
        {"path": "leader.trajectory.q2.sinusoids.0.amplitude", "values": [0.5]}]}))
    .unwrap();
    assert_eq!(e.len(), 4);
    let cell = e.cell(3).unwrap();
    let s = cell.prepared().unwrap().scenario();
    assert_eq!(cell.prepared().unwrap().checked().ids, ["1", "2", "3"]);
    assert_eq!(s.robots["2"].m2, 1.4);
    assert_eq!(
        s.robots["2"].m1, s.robot.m1,
        "an override starts from `robot`"
    );
    assert_eq!(s.leader.trajectory.q2.sinusoids[0].amplitude, 0.5);
}

#[test]
fn the_first_bad_cell_is_named_with_its_index_parameters_and_field() {
    let e = expansion(json!({"base": base(), "axes": [
        {"path": "gains.kc2", "values": [10, 20]},
        {"path": "switching.epsilon", "values": [0.1, 0.0, -1.0]}]}))
    .unwrap();
    let err = e.check_all().unwrap_err();
    let text = err.to_string();
    assert!(matches!(err, SweepError::Cell { index: 1, .. }), "{err:?}");
    assert!(
        text.contains("cell 1 (gains.kc2 = 10, switching.epsilon = 0)"),
        "{text}"
    );
    assert!(text.contains("`switching.epsilon`"), "{text}");
    assert_eq!(err.kind(), elsync::error::ErrorKind::Input);
}

#[test]
fn a_field_the_scenario_does_not_have_is_named_by_its_axis() {
    let e = expansion(json!({"base": base(), "axes": [
        {"path": "gains.kc2", "values": [10]},
        {"path": "gains.kc9", "values": [1]}]}))
    .unwrap();
    let err = e.check_all().unwrap_err().to_string();
    assert!(
        err.contains("cell 0") && err.contains("field `gains.kc9`"),
        "{err}"
    );
    assert!(err.contains("unknown field"), "{err}");
    // A path through a number.
    let e =
        expansion(json!({"base": base(), "axes": [{"path": "horizon.x", "values": [1]}]})).unwrap();
    let err = e.check_all().unwrap_err().to_string();
    assert!(
        err.contains("field `horizon.x`") && err.contains("not an object"),
        "{err}"
    );
}

#[test]
fn bad_specs_name_the_spec_field() {
    for (spec, needle) in [
        (json!({"axes": []}), "`axes`"),
        (json!({"axes": [{"path": "gains.kc2"}]}), "axes[0].values"),
        (
            json!({"axes": [{"path": "gains.kc2", "range": {"low": 1, "high": 2}}]}),
            "axes[0].range.count",
        ),
        (
            json!({"axes": [{"path": "gains.kc2", "range": {"low": 0, "high": 2, "count": 2, "scale": "log"}}]}),
            "axes[0].range.low",
        ),
        (
            json!({"axes": [{"path": "gains.kc2", "values": [1]}, {"path": "/gains/kc2", "values": [2]}]}),
            "axes[1].path",
        ),
        (
            json!({"axes": [{"path": "mode.integrator.rtol", "values": [1e-5, 1e-8]},
                            {"path": "mode.integrator", "values": [{"rtol": 1e-3, "atol": 1e-8}]}]}),
            "`axes[1].path`: `mode.integrator` and axis 0's `mode.integrator.rtol` overlap",
        ),
        (
            json!({"axes": [{"path": "graph", "family": {"kind": "drop_one_edge"}},
                            {"path": "graph.edges.0.weight", "values": [2]}]}),
            "`axes[1].path`: `graph.edges.0.weight` and axis 0's `graph` overlap",
        ),
        (
            json!({"sampling": {"kind": "random", "cells": 0}, "axes": [{"path": "gains.kc2", "values": [1]}]}),
            "`sampling.cells`: must be between 1 and 100000000, got 0",
        ),
        (
            json!({"axes": [{"path": "gains.kc2", "range": {"low": 1, "high": 2, "count": 100000}},
                            {"path": "gains.kc1", "range": {"low": 1, "high": 2, "count": 2000}}]}),
            "a grid of 100000 (axes[0]) × 2000 (axes[1]) = 200000000 cells is more than the limit of 100000000",
        ),
        (
            json!({"axes": [{"path": "gains.kc2", "range": {"low": 1, "high": 2, "count": 1}}]}),
            "`axes[0].range.count`: count 1 is one point, but low 1 ≠ high 2",
        ),
        (
            json!({"axes": [{"path": "gains.kc2", "range": {"low": -1e308, "high": -1e307, "count": 2, "scale": "log"}}]}),
            "a log range needs low > 0, got -1e308",
        ),
        (
            json!({"axes": [{"path": "gains.kc2", "family": {"kind": "drop_one_edge"}}]}),
            "`axes[0].family`: a graph family varies `graph`",
        ),
        (
            json!({"axes": [{"path": "graph", "values": [1], "family": {"kind": "drop_one_edge"}}]}),
            "exactly one of `values`, `range` and `family`",
        ),
        (
            json!({"budget": {"steps": 0}, "axes": [{"path": "gains.kc2", "values": [1]}]}),
            "`budget.steps`",
        ),
        (
            json!({"budget": {"seconds": -1}, "axes": [{"path": "gains.kc2", "values": [1]}]}),
            "`budget.seconds`",
        ),
        (
            json!({"axes": [{"path": "gains..kc2", "values": [1]}]}),
            "axes[0].path",
        ),
        (
            json!({"base": {"horizon": -1}, "axes": [{"path": "gains.kc2", "values": [1]}]}),
            "`base`",
        ),
        (
            json!({"base": {"initial": {"kind": "random_x", "scale": 1, "seed": 0}},
                   "axes": [{"path": "initial.scale", "values": [1]},
                            {"path": "initial.seed", "range": {"low": 0, "high": 9, "count": 10}}]}),
            "`axes[1].range`: `initial.seed` takes integers and a range's points are real \
             numbers: list the integers in `values`",
        ),
    ] {
        let err = expansion(spec.clone()).unwrap_err().to_string();
        assert!(err.contains(needle), "{spec}: {err}");
    }
    // A range over a real field of the same object is a sweep, and integers in `values` too.
    let seeds = json!({"base": {"initial": {"kind": "random_x", "scale": 1, "seed": 0}},
        "axes": [{"path": "initial.scale", "range": {"low": 0.5, "high": 2, "count": 3}},
                 {"path": "initial.seed", "values": [0, 1, 2]}]});
    assert_eq!(expansion(seeds).unwrap().len(), 9);
    let err = SweepSpec::parse("{\"axes\": [], \"sed\": 1}", Path::new("s.json")).unwrap_err();
    assert!(err.to_string().starts_with("s.json:1:"), "{err}");
    // `cells` means nothing in a grid or a list: refused, naming it.
    for kind in ["grid", "list"] {
        let text =
            format!("{{\"sampling\": {{\"kind\": \"{kind}\", \"cells\": 3}}, \"axes\": []}}");
        let err = SweepSpec::parse(&text, Path::new("s.json"))
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("`sampling.cells`: a grid or a list takes no `cells`"),
            "{err}"
        );
    }
    let err = SweepSpec::parse("[]", Path::new("s.json"))
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("s.json:1:1: a sweep spec must be a JSON object"),
        "{err}"
    );
}

/// Two spellings of one array element (`edges/0` and `edges/00` or `edges/+0`) are one field:
/// the second axis is refused, naming both (before, both passed the duplicate check and the
/// later overwrote the earlier while both columns showed their values). A `~` that is not
/// an RFC 6901 escape is refused; an object key `00` is a name and stays its own field.
#[test]
fn two_spellings_of_one_field_are_refused_naming_both_axes() {
    let graph = json!({"leader": 0, "followers": [1, 2],
                       "edges": [{"from": 0, "to": 1, "weight": 1}, {"from": 1, "to": 2, "weight": 1}]});
    let mut b = base();
    b["graph"] = graph;
    for loose in [
        "/graph/edges/00/weight",
        "graph.edges.+0.weight",
        "/graph/edges/00",
    ] {
        let spec = json!({"base": b, "axes": [{"path": "graph.edges.0.weight", "values": [2, 3]},
                                              {"path": loose, "values": [4, 5]}]});
        let err = expansion(spec).unwrap_err().to_string();
        assert!(
            err.contains("`axes[1].path`")
                && err.contains("is not an array index (RFC 6901")
                && err.contains("the field of axis 0 (`graph.edges.0.weight`)"),
            "{loose}: {err}"
        );
    }
    // Alone, a loose index is refused too, with the canonical spelling.
    let spec = json!({"base": b, "axes": [{"path": "/graph/edges/01/weight", "values": [2]}]});
    let err = expansion(spec).unwrap_err().to_string();
    assert!(err.contains("write `graph.edges.1.weight`"), "{err}");
    let spec = json!({"base": b, "axes": [{"path": "/gains/kc~2", "values": [2]}]});
    let err = expansion(spec).unwrap_err().to_string();
    assert!(
        err.contains("`axes[0].path`") && err.contains("RFC 6901"),
        "{err}"
    );
    // Canonical spellings of two different edges are two fields.
    let spec = json!({"base": b, "axes": [{"path": "/graph/edges/0/weight", "values": [2]},
                                          {"path": "graph.edges.1.weight", "values": [3]}]});
    let e = expansion(spec).unwrap();
    let cell = e.cell(0).unwrap();
    let scenario = serde_json::to_value(cell.prepared().unwrap().scenario()).unwrap();
    let edges = &scenario["graph"]["edges"];
    assert_eq!(
        (edges[0]["weight"].as_f64(), edges[1]["weight"].as_f64()),
        (Some(2.0), Some(3.0))
    );
}

/// An override of follower 1 made by a `robots.1.m2` axis starts from the cell's common
/// robot whichever axis comes first (before: with it first, follower 1 kept the base's m1
/// while the row showed the `robot.m1` axis's value); the leader's likewise.
#[test]
fn a_follower_override_starts_from_the_cells_robot_in_either_axis_order() {
    let m1 = json!({"path": "robot.m1", "values": [0.5, 5.0]});
    let m2 = json!({"path": "robots.1.m2", "values": [0.3]});
    let leader = json!({"path": "leader.robot.m2", "values": [0.35]});
    for axes in [json!([m1, m2, leader]), json!([m2, leader, m1])] {
        let e = expansion(json!({"axes": axes})).unwrap();
        for k in 0..e.len() {
            let cell = e.cell(k).unwrap();
            let s = cell.prepared().unwrap().scenario();
            let (one, lead) = (&s.robots["1"], s.leader.robot.as_ref().unwrap());
            assert_eq!((one.m1, one.m2), (s.robot.m1, 0.3), "cell {k} of {axes}");
            assert_eq!((lead.m1, lead.m2), (s.robot.m1, 0.35), "cell {k} of {axes}");
        }
        let m1s: Vec<f64> = (0..e.len())
            .map(|k| e.cell(k).unwrap().prepared().unwrap().scenario().robot.m1)
            .collect();
        assert_eq!(m1s, [0.5, 5.0]);
    }
}

const PAPER_EDGES: usize = 5;

#[test]
fn a_dropped_edge_family_has_one_cell_per_edge_and_rows_for_lost_spanning_trees() {
    let e = expansion(json!({"base": base(), "axes": [
        {"path": "graph", "family": {"kind": "drop_one_edge"}},
        {"path": "gains.kc2", "values": [10, 40]}]}))
    .unwrap();
    assert_eq!(e.len(), PAPER_EDGES * 2);
    e.check_all().unwrap();
    let rows = elsync::sweep::batch::run_cells(&e, 0..e.len(), || {}).unwrap();
    let table = elsync::sweep::table::Table::new(e.columns().to_vec(), rows).unwrap();
    let col = |name: &str| table.columns.iter().position(|c| c == name).unwrap();
    let text = |r: usize, c: usize| match &table.rows[r][c] {
        Datum::Text(t) => t.clone(),
        other => panic!("{other:?}"),
    };
    // Only 3→1 can go: the cycle 1→2→4→3 stays reachable from 0→1.
    let statuses: Vec<String> = (0..e.len()).map(|r| text(r, col("status"))).collect();
    let ok = [false, false, true, false, false];
    for (r, status) in statuses.iter().enumerate() {
        let want = if ok[r / 2] { "ok" } else { "no spanning tree" };
        assert_eq!(status, want, "row {r}");
    }
    assert_eq!(text(4, col("param.graph")), "drop 3->1");
    assert!(text(0, col("error")).contains("cannot reach follower(s) 1, 2, 3, 4"));
    assert_eq!(
        table.rows[0][col("theorem.assessment.kc2_bound")],
        Datum::Null,
        "no verdict without a spanning tree"
    );
    assert!(matches!(
        table.rows[4][col("theorem.assessment.kc2_bound")],
        Datum::Float(_)
    ));
    // The family can name its own graph (a ring of 3: dropping any edge breaks it).
    let ring = json!({"leader": 0, "followers": [1, 2, 3], "edges": [
        {"from": 0, "to": 1}, {"from": 1, "to": 2}, {"from": 2, "to": 3}, {"from": 3, "to": 1}]});
    let e = expansion(json!({"base": base(), "axes": [
        {"path": "graph", "family": {"kind": "drop_one_edge", "of": ring}}]}))
    .unwrap();
    assert_eq!(e.len(), 4);
    assert!(e.cell(3).unwrap().prepared().is_some(), "3→1 is redundant");
    assert!(e.cell(1).unwrap().prepared().is_none());
}

#[test]
fn a_new_follower_family_adds_its_columns() {
    let e = expansion(
        json!({"base": base(), "sampling": {"kind": "random", "cells": 3},
        "axes": [{"path": "graph", "family": {"kind": "add_one_follower"}}]}),
    )
    .unwrap();
    assert!(e.columns().iter().any(|c| c == "agents.5.peak_torque"));
    let cell = e.cell(0).unwrap();
    assert_eq!(
        cell.prepared().unwrap().checked().ids,
        ["1", "2", "3", "4", "5"]
    );
    assert!(matches!(&cell.columns[0].1, Datum::Text(t) if t.starts_with("add ")));
}

/// The columns are a function of the spec: the same whatever the cells' outcomes (all
/// run, all over budget, diverged), with no column for an absent part as a whole.
#[test]
fn the_columns_do_not_depend_on_the_outcomes() {
    let spec = |budget: usize| {
        json!({"base": base(), "budget": {"steps": budget},
               "axes": [{"path": "gains.kc2", "values": [10, 1e6]},
                        {"path": "initial.scale", "values": [0.5, 1e6]}]})
    };
    let mut headers = Vec::new();
    for budget in [1_000_000, 10] {
        let e = expansion(spec(budget)).unwrap();
        let rows = elsync::sweep::batch::run_cells(&e, 0..e.len(), || {}).unwrap();
        let table = elsync::sweep::table::Table::new(e.columns().to_vec(), rows).unwrap();
        let status = table.column(1).cloned().collect::<Vec<_>>();
        if budget == 10 {
            assert!(
                status
                    .iter()
                    .all(|s| *s == Datum::Text("over budget".into())),
                "{status:?}"
            );
        } else {
            assert!(status.contains(&Datum::Text("ok".into())), "{status:?}");
        }
        headers.push(table.to_csv().lines().next().unwrap().to_string());
    }
    assert_eq!(headers[0], headers[1]);
    for parent in [",theorem.assessment,", ",theorem.lyapunov,"] {
        assert!(!headers[0].contains(parent), "{parent}");
    }
    assert!(headers[0].contains(",theorem.lyapunov.violations,"));
}

/// A default budget is always there; a fixed-step cell over it is a row "over budget"
/// without running, an adaptive one is stopped at the budget's steps.
#[test]
fn cells_over_the_budget_are_rows_not_hangs() {
    let e = expansion(json!({"base": base(), "axes": [{"path": "gains.kc2", "values": [10]}]}))
        .unwrap();
    assert_eq!(e.budget().steps, elsync::sweep::spec::DEFAULT_BUDGET_STEPS);
    assert!(e.plan().contains("1 cells (a grid of 1)"), "{}", e.plan());
    let over = |spec: Value| {
        let e = expansion(spec).unwrap();
        let rows = elsync::sweep::batch::run_cells(&e, 0..1, || {}).unwrap();
        rows[0].columns.clone()
    };
    // RK4 at 1 ns over 0.05 s: 5e7 steps, more than the default 1e6.
    let mut fine = base();
    fine["mode"]["integrator"]["dt"] = json!(1e-9);
    let row = over(json!({"base": fine, "axes": [{"path": "gains.kc2", "values": [10]}]}));
    assert_eq!(row[1].1, Datum::Text("over budget".into()));
    assert!(matches!(&row[2].1, Datum::Text(t) if t.contains("needs 50000000 fixed steps")));
    let tight = json!({"horizon": 0.05, "mode": {"kind": "continuous",
        "integrator": {"kind": "dopri5", "rtol": 1e-12, "atol": 1e-14}}});
    let row = over(json!({"base": tight, "budget": {"steps": 5},
        "axes": [{"path": "gains.kc2", "values": [10]}]}));
    assert_eq!(row[1].1, Datum::Text("over budget".into()));
    assert!(
        matches!(&row[2].1, Datum::Text(t) if t.contains("budget of 5 steps")),
        "{row:?}"
    );
}

/// `budget.seconds` holds for the dense implicit methods too: a cell of 50 followers (450
/// states, their limit `MAX_DENSE_STATES`: each Jacobian is 450 products by differences and
/// a dense LU inside one step; a 1-s run takes about 45 s) with a budget of 1 s is a row
/// "over budget" well within 10 s, for each method. The bound of 10 s is the budget plus the
/// cell's set-up with room for a loaded machine.
#[test]
fn the_seconds_budget_stops_dense_implicit_cells_inside_a_step() {
    let n = 50;
    let edges: Vec<Value> = (0..n).map(|i| json!({"from": i, "to": i + 1})).collect();
    let graph = json!({"leader": 0, "followers": (1..=n).collect::<Vec<_>>(), "edges": edges});
    for integrator in [
        json!({"kind": "bdf", "rtol": 1e-6, "atol": 1e-8}),
        json!({"kind": "esdirk34", "rtol": 1e-6, "atol": 1e-8}),
        json!({"kind": "dop853_bdf", "rtol": 1e-6, "atol": 1e-8, "switch_at": 0.0}),
    ] {
        let spec = json!({"base": {"graph": graph, "horizon": 1.0, "output": {"csv_interval": 0.5},
                                    "mode": {"kind": "continuous", "integrator": integrator}},
                          "budget": {"seconds": 1.0},
                          "axes": [{"path": "gains.kc2", "values": [40]}]});
        let e = expansion(spec).unwrap();
        let start = std::time::Instant::now();
        let rows = elsync::sweep::batch::run_cells(&e, 0..1, || {}).unwrap();
        let took = start.elapsed().as_secs_f64();
        let row = &rows[0].columns;
        assert_eq!(
            row[1].1,
            Datum::Text("over budget".into()),
            "{integrator}: {row:?}"
        );
        assert!(
            matches!(&row[2].1, Datum::Text(t) if t.contains("budget of 1 s per cell")),
            "{integrator}: {row:?}"
        );
        assert!(took < 10.0, "{integrator}: {took} s for a budget of 1 s");
    }
}

/// An axis that replaces the whole integrator with objects without `max_steps` (one of them
/// kindless, so `auto`) is held to the budget's steps all the same.
#[test]
fn an_integrator_axis_without_max_steps_keeps_the_budget() {
    let integrators = json!([
        {"kind": "dopri5", "rtol": 1e-12, "atol": 1e-14},
        {"rtol": 1e-12, "atol": 1e-14}
    ]);
    let spec = json!({"base": {"horizon": 0.05}, "budget": {"steps": 5},
        "axes": [{"path": "mode.integrator", "values": integrators}]});
    let e = expansion(spec).unwrap();
    let rows = elsync::sweep::batch::run_cells(&e, 0..2, || {}).unwrap();
    for row in rows {
        assert_eq!(
            row.columns[1].1,
            Datum::Text("over budget".into()),
            "{row:?}"
        );
        assert!(
            matches!(&row.columns[2].1, Datum::Text(t) if t.contains("budget of 5 steps")),
            "{row:?}"
        );
    }
}

/// A runner that holds the whole table (`elsync sweep`, `elsync.sweep`) refuses a sweep whose
/// cells × columns exceed the limit, with the numbers, before any cell is checked (10⁷ cells
/// of the paper's 4 followers were accepted, checked for minutes, and would have needed
/// ≈ 90 GB); a chunk of the same sweep (what a Dask worker holds) is within it. A Latin
/// hypercube, whose strata are allocated with the expansion, is refused there already.
/// 10⁵ cells (the benchmark's size) fit whole.
#[test]
fn a_table_over_the_memory_limit_is_refused_up_front() {
    let limit = |err: String, cells: &str, columns: usize| {
        assert!(
            err.contains(&format!(
                "sweep spec field `axes`: the table of {cells} cells × {columns} columns"
            )) && err.contains("more than the limit of 20000000 values"),
            "{err}"
        );
    };
    let grid = expansion(json!({"base": base(), "axes": [
        {"path": "gains.kc2", "range": {"low": 1, "high": 2, "count": 10000}},
        {"path": "gains.kc1", "range": {"low": 1, "high": 2, "count": 1000}}]}))
    .unwrap();
    // 3 + one per axis + the summary's 162 of 4 followers.
    limit(
        grid.check_table(grid.len()).unwrap_err().to_string(),
        "10000000",
        167,
    );
    assert!(grid.check_table(64).is_ok());
    let hypercube = expansion(json!({"base": base(),
        "sampling": {"kind": "latin_hypercube", "cells": 100_000_000},
        "axes": [{"path": "gains.kc2", "range": {"low": 1, "high": 2}}]}));
    limit(hypercube.unwrap_err().to_string(), "100000000", 166);
    let e = expansion(json!({"base": base(), "axes": [
        {"path": "gains.kc2", "range": {"low": 1, "high": 2, "count": 100000}}]}))
    .unwrap();
    assert_eq!(e.len(), 100_000);
    assert_eq!(e.columns().len(), 166);
    assert!(e.check_table(e.len()).is_ok());
}
