//! Each follower's own sampling period and jitter (`network.sampling`,
//! `elsync::sim::link::clock`): every follower at the mode's h without jitter is the plain
//! sampled mode bit for bit; every follower at 2h is the plain mode at 2h; followers at h
//! and 2h sample when a hand-built table says; a jittered run samples at the merged instants
//! of the clocks, and each follower's steps in it are `elsync_follower::step` with its own
//! period, bit for bit; a follower's jitter depends on its own stream only; bad fields are
//! refused naming the field.

mod common;

use common::refusal::refused;
use elsync::export::FollowerSpec;
use elsync::sim::agents::Agents;
use elsync::sim::correction::Design;
use elsync::sim::link::clock::Clock;
use elsync::sim::link::spec::NetworkSpec;
use elsync::sim::link::spec::SamplingSpec;
use elsync::sim::measurement::PositionSensor;
use elsync::sim::run::{self, Run};
use elsync::sim::sampled::{SampleRecord, SampledLoop};
use elsync::sim::scenario::{Mode, Prepared, Scenario};
use elsync_follower::step;
use serde_json::json;

const H: f64 = 1e-3;
const DT: f64 = 1e-4;

fn sampled(h: f64) -> Mode {
    Mode::Sampled {
        h,
        dt: DT,
        noise_std: 0.0,
        quantum: 0.0,
        seed: 0,
    }
}

fn repaired() -> Design {
    serde_json::from_value(json!({"kind": "repaired", "gamma": "auto", "saturation": 0.5})).unwrap()
}

/// The paper's example, sampled at `h` over `horizon` s.
fn paper(design: Design, h: f64, horizon: f64) -> Scenario {
    Scenario {
        horizon,
        design,
        mode: sampled(h),
        ..Default::default()
    }
}

/// The heterogeneous design on a seeded random case with arms ±25 % apart, sampled, 1 s.
fn differing_arms() -> Scenario {
    let design = serde_json::from_value(
        json!({"kind": "heterogeneous", "gamma": "auto", "mu": "auto", "saturation": 0.5}),
    )
    .unwrap();
    Scenario {
        horizon: 1.0,
        mode: sampled(H),
        ..common::random_case::random_case(3, Some(0.25), design)
    }
}

fn with_network(s: &Scenario, spec: serde_json::Value) -> Scenario {
    Scenario {
        network: Some(serde_json::from_value(spec).unwrap()),
        ..s.clone()
    }
}

fn bits(r: &Run) -> Vec<u64> {
    r.final_state.iter().map(|v| v.to_bits()).collect()
}

/// Every follower given the mode's h without jitter, as the default and per follower, gives
/// the run without the `sampling` field bit for bit, for every design; a jitter of 1 µs does
/// not.
#[test]
fn every_follower_at_h_without_jitter_is_the_plain_sampled_mode_bit_for_bit() {
    for base in [
        paper(Design::Paper, H, 1.0),
        paper(repaired(), H, 1.0),
        differing_arms(),
    ] {
        let first = base.prepare().unwrap().checked().graph.followers[0].clone();
        let uniform = with_network(
            &base,
            json!({"sampling": {"default": {"period": H, "jitter": 0.0},
                                "followers": [{"id": first.0, "period": H, "jitter": 0.0}]}}),
        );
        let plain = run::run_scenario(&base).unwrap();
        let through = run::run_scenario(&uniform).unwrap();
        assert_eq!(bits(&plain), bits(&through));
        assert_eq!(plain.summary, through.summary);
        let jittered = with_network(&base, json!({"sampling": {"default": {"jitter": 1e-6}}}));
        assert_ne!(bits(&plain), bits(&run::run_scenario(&jittered).unwrap()));
    }
}

/// Every follower at period 2h (mode.h = h) is the plain sampled mode at h' = 2h, bit for
/// bit: the event loop's instants, plant steps and observer periods are the plain mode's.
#[test]
fn every_follower_at_2h_is_the_plain_sampled_mode_at_2h() {
    for design in [Design::Paper, repaired()] {
        let slow = with_network(
            &paper(design, H, 1.0),
            json!({"sampling": {"default": {"period": 2.0 * H}}}),
        );
        let plain = run::run_scenario(&paper(design, 2.0 * H, 1.0)).unwrap();
        assert_eq!(bits(&plain), bits(&run::run_scenario(&slow).unwrap()));
    }
}

/// The records of a sampled loop of `prepared` with `clocks` up to its horizon.
fn records(prepared: &Prepared, clocks: Vec<Clock>) -> (Vec<SampleRecord>, usize) {
    let agents = Agents::new(prepared);
    let mut y = agents.initial_state(prepared);
    let mut sampled = SampledLoop::new(&agents, &y, PositionSensor::new(0.0, 0.0, 0))
        .with_clocks(clocks)
        .recording();
    let horizon = prepared.scenario().horizon;
    let stats = sampled
        .run(&mut y, horizon, H, DT, |_, _, _| Ok::<(), ()>(()))
        .unwrap();
    assert!(y.iter().all(|v| v.is_finite()));
    (sampled.records().to_vec(), stats.steps)
}

fn clocks(prepared: &Prepared, spec: serde_json::Value, seed: u64) -> Vec<Clock> {
    let spec: SamplingSpec = serde_json::from_value(spec).unwrap();
    spec.clocks(&prepared.checked().graph, seed, H).unwrap()
}

/// Followers 1 and 3 at h, 2 and 4 at 2h, over 50 ms: by hand, event e is at e·h; at it
/// follower i's newest message is its sample e (period h) or ⌊e/2⌋ sent at 2h⌊e/2⌋
/// (period 2h), and a 2h follower's torque at an odd event is the one it took at the event
/// before. The plant runs 10 steps of dt per event: 500 in all.
#[test]
fn followers_at_h_and_2h_sample_as_the_table_says() {
    let prepared = paper(Design::Paper, H, 0.05).prepare().unwrap();
    let spec =
        json!({"followers": [{"id": "2", "period": 2.0 * H}, {"id": "4", "period": 2.0 * H}]});
    let (records, steps) = records(&prepared, clocks(&prepared, spec, 0));
    assert_eq!(records.len(), 50);
    assert_eq!(steps, 500);
    let ids = &prepared.checked().ids;
    for (e, r) in records.iter().enumerate() {
        assert_eq!(r.t, H * e as f64, "event {e}");
        for (i, m) in r.messages.iter().enumerate() {
            let slow = ids[i] == "2" || ids[i] == "4";
            let (k, sent) = match slow {
                true => (e / 2, 2.0 * H * (e / 2) as f64),
                false => (e, H * e as f64),
            };
            assert_eq!(
                (m.seq, m.send_time),
                (k as u64, sent),
                "event {e}, {}",
                ids[i]
            );
            if slow && e % 2 == 1 {
                assert_eq!(r.taus[i], records[e - 1].taus[i], "event {e}, {}", ids[i]);
            }
        }
    }
}

/// With a jitter of 0.4 h on every follower, the events are the sorted union of the clocks'
/// instants; at each, exactly the followers whose instant it is send a new message.
#[test]
fn a_jittered_run_samples_at_the_merged_instants() {
    let prepared = paper(repaired(), H, 0.05).prepare().unwrap();
    let clocks = clocks(&prepared, json!({"default": {"jitter": 0.4 * H}}), 7);
    let mut instants: Vec<(f64, usize)> = clocks
        .iter()
        .enumerate()
        .flat_map(|(i, c)| (0..c.samples(0.05)).map(move |k| (c.instant(k), i)))
        .collect();
    instants.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut times: Vec<f64> = instants.iter().map(|p| p.0).collect();
    times.dedup();
    let (records, _) = records(&prepared, clocks);
    assert_eq!(records.iter().map(|r| r.t).collect::<Vec<_>>(), times);
    for r in &records {
        let sending: Vec<usize> = (0..r.messages.len())
            .filter(|&i| r.messages[i].send_time == r.t)
            .collect();
        let due: Vec<usize> = instants
            .iter()
            .filter(|p| p.0 == r.t)
            .map(|p| p.1)
            .collect();
        assert_eq!(sending, due, "t = {}", r.t);
    }
}

/// In a run with jitter on every follower and follower 2 at 2h, each follower's torques and
/// messages at its own samples are those of `elsync_follower::step` (the code `elsync
/// export` deploys, with `Params::period` = h_i) fed the recorded inputs, bit for bit, for
/// the paper's and the repaired design.
#[test]
fn each_followers_steps_are_the_follower_crates_step_with_its_own_period() {
    let sampling = json!({"default": {"jitter": 0.3 * H},
                          "followers": [{"id": "2", "period": 2.0 * H, "jitter": 0.5 * H}]});
    for design in [Design::Paper, repaired()] {
        let scenario = with_network(
            &paper(design, H, 0.2),
            json!({"seed": 5, "sampling": sampling}),
        );
        let prepared = scenario.prepare().unwrap();
        let (records, _) = records(&prepared, clocks(&prepared, sampling.clone(), 5));
        for id in &prepared.checked().ids {
            let spec = FollowerSpec::new(&prepared, id).unwrap();
            assert_eq!(spec.period, if id == "2" { 2.0 * H } else { H });
            let params = spec.params::<1>().unwrap();
            let i = spec.index as usize;
            let j = spec.in_edges[0].0 as usize;
            let mut state = spec.initial_state();
            let own = records.iter().filter(|r| r.messages[i].send_time == r.t);
            let mut samples = 0;
            for r in own {
                let inbox = [r.messages[j]];
                let out = step(&mut state, &params, r.t, r.measured[i], &inbox, &r.leader)
                    .unwrap_or_else(|e| panic!("follower {id} at {}: {e:?}", r.t));
                let what = format!("follower {id} at t = {}", r.t);
                assert_eq!(
                    out.tau.map(f64::to_bits),
                    r.taus[i].map(f64::to_bits),
                    "{what}"
                );
                assert_eq!(out.message.encode(), r.messages[i].encode(), "{what}");
                samples += 1;
            }
            assert_eq!(samples, if id == "2" { 100 } else { 200 }, "{id}");
        }
    }
}

/// A follower's instants depend on the seed, its id, its period and its jitter only: not on
/// the other followers' periods and jitters, nor on the order of the overrides.
#[test]
fn a_followers_jitter_does_not_depend_on_the_other_followers() {
    let prepared = paper(Design::Paper, H, 1.0).prepare().unwrap();
    let ids = &prepared.checked().ids;
    let one = ids.iter().position(|id| id == "1").unwrap();
    let two = ids.iter().position(|id| id == "2").unwrap();
    let a = clocks(
        &prepared,
        json!({"default": {"jitter": 0.5 * H},
               "followers": [{"id": "2", "jitter": 0.1 * H, "period": 2.0 * H},
                             {"id": "1", "jitter": 0.3 * H}]}),
        11,
    );
    let b = clocks(
        &prepared,
        json!({"default": {"jitter": 0.2 * H},
               "followers": [{"id": "1", "jitter": 0.3 * H}, {"id": "3", "period": 3.0 * H}]}),
        11,
    );
    let c = clocks(
        &prepared,
        json!({"followers": [{"id": "1", "jitter": 0.3 * H}]}),
        12,
    );
    let instants = |c: &Clock| (0..1000).map(|k| c.instant(k)).collect::<Vec<_>>();
    assert_eq!(instants(&a[one]), instants(&b[one]));
    assert_ne!(instants(&a[one]), instants(&c[one]), "another seed");
    assert_ne!(instants(&a[one]), instants(&a[two]), "another follower");
}

/// A scenario with every `sampling` field, written back from the types, validates against
/// `schemas/scenario.schema.json` (a field the types have and the schema lacks fails).
#[test]
fn the_sampling_block_validates_against_the_schema() {
    let s = with_network(
        &paper(Design::Paper, H, 1.0),
        json!({"seed": 4, "sampling": {"default": {"period": H, "jitter": 2e-4},
                                       "followers": [{"id": "3", "period": 3.0 * H, "jitter": 0.0},
                                                     {"id": "4", "jitter": 1e-4}]}}),
    );
    assert!(s.prepare().is_ok());
    common::json_schema::assert_valid(
        "schemas/scenario.schema.json",
        &serde_json::to_value(&s).unwrap(),
        "sampling",
    );
}

/// Bad `network.sampling` fields are refused before anything runs, naming the field and the
/// condition.
#[test]
fn bad_sampling_fields_are_refused_naming_the_field() {
    let base = paper(Design::Paper, H, 1.0);
    let cases = [
        (
            json!({"default": {"period": 0.0}}),
            "network.sampling.default.period",
            "> 0",
        ),
        (
            json!({"followers": [{"id": "2", "period": -0.002}]}),
            "network.sampling.followers[0].period",
            "> 0",
        ),
        (
            json!({"followers": [{"id": "2", "period": 0.00125}]}),
            "network.sampling.followers[0].period",
            "integer multiple of mode.dt",
        ),
        (
            json!({"default": {"jitter": -1e-4}}),
            "network.sampling.default.jitter",
            "≥ 0",
        ),
        (
            json!({"default": {"jitter": H}}),
            "network.sampling.default.jitter",
            "smaller than the period",
        ),
        (
            json!({"default": {"jitter": 0.0015}, "followers": [{"id": "2", "period": 0.002}]}),
            "network.sampling.default.jitter",
            "smaller than the period",
        ),
        (
            json!({"followers": [{"id": "9"}]}),
            "network.sampling.followers[0].id",
            "9 is not a follower",
        ),
        (
            json!({"followers": [{"id": "2"}, {"id": "2"}]}),
            "network.sampling.followers[1].id",
            "given twice",
        ),
    ];
    for (spec, field, condition) in cases {
        let (f, problem) = refused(&with_network(&base, json!({ "sampling": spec })));
        assert_eq!(f, field, "{spec}");
        assert!(problem.contains(condition), "{spec}: {problem}");
    }
    let lossy = with_network(
        &base,
        json!({"default": {"drop": {"kind": "bernoulli", "p": 0.1}},
               "sampling": {"default": {"jitter": 1e-4}}}),
    );
    assert_eq!(refused(&lossy).0, "network.sampling");
    let uniform_and_lossy = with_network(
        &base,
        json!({"default": {"drop": {"kind": "bernoulli", "p": 0.1}},
               "sampling": {"default": {"period": H}}}),
    );
    assert!(uniform_and_lossy.prepare().is_ok());
    let parsed: NetworkSpec = serde_json::from_value(json!({"sampling": {}})).unwrap();
    assert!(parsed.sampling.unwrap().is_uniform(H));
}

/// The CLI refuses a jitter as large as the period with exit code 2, naming the field, and
/// writes nothing; the same scenario with half the jitter runs.
#[test]
fn the_cli_refuses_a_bad_jitter_and_writes_nothing() {
    let dir = std::env::temp_dir().join(format!("elsync-sim-sampling-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("out");
    let file = dir.join("scenario.json");
    let scenario = |jitter: f64| {
        json!({"horizon": 0.2, "mode": {"kind": "sampled", "h": 0.001, "dt": 0.001},
               "network": {"sampling": {"default": {"jitter": jitter}}}})
    };
    std::fs::write(&file, scenario(0.001).to_string()).unwrap();
    let args = [
        "simulate",
        "--scenario",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    let (code, _, stderr) = common::cli::elsync(&args);
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.contains("`network.sampling.default.jitter`"),
        "{stderr}"
    );
    assert!(!out.exists());
    std::fs::write(&file, scenario(0.0005).to_string()).unwrap();
    let (code, _, stderr) = common::cli::elsync(&args);
    assert_eq!(code, 0, "{stderr}");
    assert!(out.exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `elsync export` of a follower with its own period in `network.sampling` deploys that
/// period (and the recorded run it replays samples at it); another follower keeps mode.h.
#[test]
fn export_deploys_a_followers_own_period() {
    let dir = std::env::temp_dir().join(format!("elsync-sampling-export-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("scenario.json");
    let scenario = json!({"horizon": 0.5, "mode": {"kind": "sampled", "h": 0.001, "dt": 0.0005},
        "network": {"sampling": {"default": {"jitter": 0.0002},
                                 "followers": [{"id": "3", "period": 0.003}]}}});
    std::fs::write(&file, scenario.to_string()).unwrap();
    for (id, h) in [("3", "h = 0.003 s"), ("1", "h = 0.001 s")] {
        let out = dir.join(format!("crate{id}"));
        let args = [
            "export",
            "--scenario",
            file.to_str().unwrap(),
            "--follower",
            id,
            "--out",
            out.to_str().unwrap(),
        ];
        let (code, stdout, stderr) = common::cli::elsync(&args);
        assert_eq!(code, 0, "{stderr}");
        assert!(stdout.contains(h), "{id}: {stdout}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A follower's period and the default jitter are sweep axes: the 2 × 2 grid has its four
/// cells with the axes' values as parameters, the cell without jitter and with every
/// follower at h is the plain sampled run (its tail error equal to the bit), and the others
/// differ from it.
#[test]
fn period_and_jitter_are_sweep_axes() {
    let dir = std::env::temp_dir().join(format!("elsync-sampling-sweep-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("sweep.json");
    let base = json!({"horizon": 0.5, "mode": {"kind": "sampled", "h": 0.001, "dt": 0.0005},
        "network": {"sampling": {"default": {"jitter": 0.0},
                                 "followers": [{"id": "2", "period": 0.001}]}}});
    let spec = json!({"base": base, "axes": [
        {"path": "/network/sampling/default/jitter", "values": [0.0, 0.0004]},
        {"path": "/network/sampling/followers/0/period", "values": [0.001, 0.002]}]});
    std::fs::write(&file, spec.to_string()).unwrap();
    let (code, stdout, stderr) = common::cli::elsync(&["sweep", file.to_str().unwrap()]);
    assert_eq!(code, 0, "{stderr}");
    let mut lines = stdout.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let column = |name: &str| header.iter().position(|h| *h == name).expect(name);
    let (jitter, period) = (
        column("param.network.sampling.default.jitter"),
        column("param.network.sampling.followers.0.period"),
    );
    let (status, tail) = (
        column("status"),
        column("agents.2.errors.position.tail_max"),
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    let cells: Vec<(f64, f64)> = rows
        .iter()
        .map(|r| (r[jitter].parse().unwrap(), r[period].parse().unwrap()))
        .collect();
    assert_eq!(
        cells,
        [(0.0, 0.001), (0.0, 0.002), (0.0004, 0.001), (0.0004, 0.002)]
    );
    assert!(rows.iter().all(|r| r[status] == "ok"));
    let plain: Scenario = serde_json::from_value(json!({"horizon": 0.5,
        "mode": {"kind": "sampled", "h": 0.001, "dt": 0.0005}}))
    .unwrap();
    let plain = run::run_scenario(&plain).unwrap().summary.agents[1].errors["position"].tail_max;
    let tails: Vec<f64> = rows.iter().map(|r| r[tail].parse().unwrap()).collect();
    assert_eq!(tails[0].to_bits(), plain.to_bits());
    assert!(tails[1..].iter().all(|t| *t != plain), "{tails:?}");
    std::fs::remove_dir_all(&dir).unwrap();
}
