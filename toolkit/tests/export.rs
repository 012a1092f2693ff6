//! `elsync export` and the follower crate: `elsync_follower::step`, fed the recorded inputs of
//! a sampled run, reproduces every torque and message of the simulator bit for bit (every
//! design and switching kind); an exported crate passes its own `cargo test` (Rust and C);
//! bad input is refused with exit 2 and nothing written.

use std::path::{Path, PathBuf};
use std::process::Command;

use elsync::export::{self, record::record, FollowerSpec};
use elsync::sim::controller::Switching;
use elsync::sim::correction::{Auto, Design, GammaSpec, PositionLoop};
use elsync::sim::scenario::{Mode, Scenario, ScenarioGraph};
use elsync_follower::step::FIRST_SAMPLE;
use elsync_follower::{step, Message};

/// Follower 2's arm differs from the others' and the leader's (every mass +20 %), so that the
/// heterogeneous design runs its leader observer and feed-forward.
fn differing_arms() -> std::collections::BTreeMap<String, elsync::model::RobotParams> {
    let arm = elsync::model::RobotParams::paper().scaled(&[1.2, 1.2, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0]);
    [("2".to_string(), arm)].into()
}

/// The paper's example with [`differing_arms`], sampled at 1 ms (plant step 0.25 ms) for
/// 0.5 s, with `switching`, `design` and, when `noisy`, position noise and quantisation.
fn sampled(switching: Switching, design: Design, noisy: bool) -> Scenario {
    Scenario {
        robots: differing_arms(),
        switching,
        design,
        horizon: 0.5,
        mode: Mode::Sampled {
            h: 1e-3,
            dt: 2.5e-4,
            noise_std: if noisy { 1e-4 } else { 0.0 },
            quantum: if noisy { 1e-5 } else { 0.0 },
            seed: 11,
        },
        ..Scenario::default()
    }
}

fn designs() -> [Design; 6] {
    [
        Design::Paper,
        Design::Repaired {
            gamma: GammaSpec::Auto(Auto::Auto),
            saturation: Some(0.5),
        },
        Design::Repaired {
            gamma: GammaSpec::Value(2.0),
            saturation: None,
        },
        Design::Heterogeneous {
            gamma: GammaSpec::Auto(Auto::Auto),
            mu: GammaSpec::Auto(Auto::Auto),
            beta: None,
            saturation: Some(0.5),
            ko3: None,
            position_loop: PositionLoop::Graph,
        },
        Design::Heterogeneous {
            gamma: GammaSpec::Value(2.0),
            mu: GammaSpec::Value(3.0),
            beta: Some(GammaSpec::Auto(Auto::Auto)),
            saturation: None,
            ko3: Some(4.0),
            position_loop: PositionLoop::Graph,
        },
        Design::Heterogeneous {
            gamma: GammaSpec::Auto(Auto::Auto),
            mu: GammaSpec::Value(20.0),
            beta: None,
            saturation: Some(0.5),
            ko3: None,
            position_loop: PositionLoop::Local,
        },
    ]
}

fn switchings() -> [Switching; 3] {
    [
        Switching::Sign,
        Switching::Tanh { epsilon: 0.01 },
        Switching::Sat { epsilon: 0.01 },
    ]
}

/// Every follower of `scenario` (the paper's graph: in-degree 1 each) replayed through
/// `step` on the recorded samples: torques and messages equal to the bit.
fn replay_matches(scenario: &Scenario) {
    let prepared = scenario.prepare().unwrap();
    let records = record(&prepared).unwrap();
    assert_eq!(records.len(), 500);
    for id in &prepared.checked().ids {
        let spec = FollowerSpec::new(&prepared, id).unwrap();
        let params = spec.params::<1>().unwrap();
        let i = spec.index as usize;
        let j = spec.in_edges[0].0 as usize;
        let mut state = spec.initial_state();
        for (k, r) in records.iter().enumerate() {
            let out = step(
                &mut state,
                &params,
                r.t,
                r.measured[i],
                &[r.messages[j]],
                &r.leader,
            )
            .unwrap_or_else(|e| panic!("follower {id}, sample {k}: {e:?}"));
            let what = format!("follower {id}, sample {k}, {scenario:?}");
            assert_eq!(
                out.tau.map(f64::to_bits),
                r.taus[i].map(f64::to_bits),
                "{what}"
            );
            assert_eq!(out.message.encode(), r.messages[i].encode(), "{what}");
            assert_eq!(out.flags, if k == 0 { FIRST_SAMPLE } else { 0 }, "{what}");
        }
    }
}

#[test]
fn step_reproduces_the_sampled_simulator_for_every_design_and_switching() {
    for design in designs() {
        for switching in switchings() {
            replay_matches(&sampled(switching, design, false));
        }
    }
}

/// Follower `id` of `prepared` (in-degree `N`) replayed through `step` on `records`.
fn replay_follower<const N: usize>(
    prepared: &elsync::sim::scenario::Prepared,
    records: &[elsync::sim::sampled::SampleRecord],
    id: &str,
) {
    let spec = FollowerSpec::new(prepared, id).unwrap();
    let params = spec.params::<N>().unwrap();
    let i = spec.index as usize;
    let mut state = spec.initial_state();
    for (k, r) in records.iter().enumerate() {
        let inbox: [Message; N] =
            std::array::from_fn(|e| r.messages[params.neighbours[e] as usize]);
        let out = step(&mut state, &params, r.t, r.measured[i], &inbox, &r.leader).unwrap();
        assert_eq!(
            out.tau.map(f64::to_bits),
            r.taus[i].map(f64::to_bits),
            "{id} at {k}"
        );
        assert_eq!(out.message.encode(), r.messages[i].encode(), "{id} at {k}");
    }
}

/// In-degrees 0 (only the leader) and 2 (the order of the in-edges is the simulator's order
/// of summation): follower 1 hears only the leader, 2 hears 1 and 3, 3 hears 2 and 1.
#[test]
fn step_reproduces_the_simulator_for_in_degrees_zero_and_two() {
    let edges = [
        ("0", "1", 1.0),
        ("1", "2", 0.5),
        ("3", "2", 2.0),
        ("2", "3", 1.5),
        ("1", "3", 0.25),
    ];
    let edges: Vec<_> = (edges.iter())
        .map(|(a, b, w)| serde_json::json!({"from": a, "to": b, "weight": w}))
        .collect();
    let scenario = Scenario {
        graph: ScenarioGraph::from_value(
            &serde_json::json!({"leader": "0", "followers": ["1", "2", "3"], "edges": edges}),
        )
        .unwrap(),
        ..sampled(Switching::Sat { epsilon: 0.01 }, designs()[1], false)
    };
    let prepared = scenario.prepare().unwrap();
    let records = record(&prepared).unwrap();
    replay_follower::<0>(&prepared, &records, "1");
    replay_follower::<2>(&prepared, &records, "2");
    replay_follower::<2>(&prepared, &records, "3");
}

#[test]
fn step_reproduces_the_sampled_simulator_with_noise_and_quantisation() {
    replay_matches(&sampled(
        Switching::Tanh { epsilon: 0.01 },
        designs()[1],
        true,
    ));
}

/// The replay can fail: one ulp more of k_c2 changes a torque within the first samples.
#[test]
fn a_one_ulp_change_of_a_gain_is_seen() {
    let prepared = sampled(Switching::Tanh { epsilon: 0.01 }, Design::Paper, false)
        .prepare()
        .unwrap();
    let records = record(&prepared).unwrap();
    let spec = FollowerSpec::new(&prepared, "1").unwrap();
    let mut params = spec.params::<1>().unwrap();
    params.law.gains.kc2 = f64::from_bits(params.law.gains.kc2.to_bits() + 1);
    let (i, j) = (spec.index as usize, spec.in_edges[0].0 as usize);
    let mut state = spec.initial_state();
    let differs = records.iter().take(10).any(|r| {
        let out = step(
            &mut state,
            &params,
            r.t,
            r.measured[i],
            &[r.messages[j]],
            &r.leader,
        );
        out.unwrap().tau != r.taus[i]
    });
    assert!(differs);
}

/// A message from another sender than the slot's in-neighbour, and a non-finite angle, are
/// refused and leave the state as it was.
#[test]
fn step_refuses_a_wrong_sender_and_a_nan() {
    let prepared = sampled(Switching::Sign, Design::Paper, false)
        .prepare()
        .unwrap();
    let records = record(&prepared).unwrap();
    let spec = FollowerSpec::new(&prepared, "2").unwrap();
    let params = spec.params::<1>().unwrap();
    let (i, j) = (spec.index as usize, spec.in_edges[0].0 as usize);
    let r = &records[0];
    let mut state = spec.initial_state();
    let wrong = Message {
        sender: spec.index,
        ..r.messages[j]
    };
    let err = step(&mut state, &params, r.t, r.measured[i], &[wrong], &r.leader);
    assert_eq!(
        err,
        Err(elsync_follower::StepError::WrongSender { slot: 0 })
    );
    let nan = [f64::NAN, 0.0];
    let err = step(&mut state, &params, r.t, nan, &[r.messages[j]], &r.leader);
    assert_eq!(err, Err(elsync_follower::StepError::NonFiniteMeasurement));
    assert_eq!(state, spec.initial_state());
    assert!(spec.params::<2>().is_err());
}

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("export-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn elsync(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_elsync"))
        .args(args)
        .output()
        .unwrap()
}

/// The paper's example exported (follower 1, h = 1 ms, the heterogeneous design with its
/// integral term on [`differing_arms`] via a scenario file): the crate's own `cargo test`
/// passes offline (the Rust golden test, the C program
/// linked with the staticlib), without a warning. Its target directory is kept under
/// CARGO_TARGET_TMPDIR, so a rerun only recompiles what changed.
#[test]
fn an_exported_crate_passes_its_own_tests() {
    let dir = scratch("crate");
    let scenario = dir.with_extension("json");
    let mut s = Scenario {
        robots: differing_arms(),
        design: designs()[4],
        ..Scenario::default()
    };
    s.switching = Switching::Sat { epsilon: 0.01 };
    std::fs::write(&scenario, serde_json::to_string(&s).unwrap()).unwrap();
    let out = elsync(&[
        "export",
        "--scenario",
        scenario.to_str().unwrap(),
        "--follower",
        "1",
        "--out",
        dir.to_str().unwrap(),
        "--h",
        "0.001",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let target = Path::new(env!("CARGO_TARGET_TMPDIR")).join("export-target");
    let test = Command::new(env!("CARGO"))
        .args(["test", "--offline"])
        .current_dir(&dir)
        .env("CARGO_TARGET_DIR", target)
        .output()
        .unwrap();
    let (stdout, stderr) = (
        String::from_utf8_lossy(&test.stdout),
        String::from_utf8_lossy(&test.stderr),
    );
    assert!(test.status.success(), "{stdout}\n{stderr}");
    assert!(!stderr.contains("warning"), "{stderr}");
    for name in [
        "steps_reproduce_the_simulator_bit_for_bit ... ok",
        "a_c_program_linked_with_the_staticlib_replays_the_golden_steps ... ok",
    ] {
        assert!(stdout.contains(name), "{stdout}");
    }
    let readme = std::fs::read_to_string(dir.join("README.md")).unwrap();
    assert!(
        readme.contains("follower `3` (index 2, a = 1.0)"),
        "{readme}"
    );
    assert!(!readme.contains('@'), "a placeholder left: {readme}");
}

/// Bad input: exit 2, the message names the field, and nothing is written.
#[test]
fn bad_exports_are_refused_and_write_nothing() {
    let dir = scratch("refused");
    let out = dir.to_str().unwrap();
    let cases: [(&[&str], &str); 3] = [
        (&["--follower", "9", "--h", "0.001"], "--follower `9`"),
        (&["--follower", "1"], "scenario field `mode`"),
        (&["--follower", "1", "--h=-1"], "--h -1"),
    ];
    for (args, message) in cases {
        let run = elsync(&[&["export", "--out", out], args].concat());
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert_eq!(run.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(message), "{args:?}: {stderr}");
        assert!(!dir.exists(), "{args:?} wrote {out}");
    }
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("keep.txt"), "mine").unwrap();
    let run = elsync(&["export", "--out", out, "--follower", "1", "--h", "0.001"]);
    assert_eq!(run.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&run.stderr).contains("not an empty directory"));
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1);
    std::fs::remove_dir_all(&dir).unwrap();
    // An empty directory is filled.
    std::fs::create_dir_all(&dir).unwrap();
    let run = elsync(&["export", "--out", out, "--follower", "4", "--h", "0.002"]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    assert!(dir.join("include/elsync_follower.h").exists());
    assert_eq!(export::render::crate_name("a b/É"), "elsync-follower-a_b__");
}

/// The arms' RK4 plant between samples under held torques, and the leader's P₀: the parts of
/// the simulator's ODE that do not belong to a controller (component for component the same
/// stages, so the same bits).
struct Plants<'a> {
    agents: &'a elsync::sim::agents::Agents,
    taus: Vec<[f64; 2]>,
}

impl elsync::integrate::OdeSystem for Plants<'_> {
    fn dim(&self) -> usize {
        4 * self.agents.len() + 1
    }

    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) {
        for (i, plant) in self.agents.plants.iter().enumerate() {
            let state = elsync::sim::plant::PlantState {
                q: [y[4 * i], y[4 * i + 1]],
                qd: [y[4 * i + 2], y[4 * i + 3]],
            };
            let r = plant.rates(&state, &self.taus[i]);
            dy[4 * i..4 * i + 4].copy_from_slice(&[state.qd[0], state.qd[1], r.qdd[0], r.qdd[1]]);
        }
        dy[4 * self.agents.len()] = self.agents.leader.path_rate(t);
    }
}

/// A closed loop of RK4 plants, each driven by its follower's `step` alone, ends in the
/// simulator's final plant states to the bit. The messages of a sample are exchanged in two
/// rounds, as a synchronous network would: each follower's message comes from a `step` on a
/// copy of its state whose inbox carries only the neighbours' measured angles (a message
/// depends on the inbox through ẇ, which reads only angles), and the torque from the real
/// `step` on those messages.
fn closed_loop_matches(scenario: &Scenario) {
    use elsync::sim::layout;
    use elsync_follower::message::{LAYOUT, LEADER};
    let prepared = scenario.prepare().unwrap();
    let Mode::Sampled {
        h,
        dt,
        noise_std,
        quantum,
        seed,
    } = scenario.mode
    else {
        panic!("a sampled scenario")
    };
    let expected = elsync::sim::run::run(&prepared).unwrap().final_state;
    let agents = elsync::sim::closed_loop::ClosedLoop::new(&prepared).agents;
    let n = agents.len();
    let y0 = agents.initial_state(&prepared);
    let specs: Vec<FollowerSpec> = (prepared.checked().ids.iter())
        .map(|id| FollowerSpec::new(&prepared, id).unwrap())
        .collect();
    let params: Vec<_> = specs.iter().map(|s| s.params::<1>().unwrap()).collect();
    let mut states: Vec<_> = specs.iter().map(FollowerSpec::initial_state).collect();
    let mut y: Vec<f64> = (0..n)
        .flat_map(|i| {
            let p = layout::plant_state(&y0, i);
            [p.q[0], p.q[1], p.qd[0], p.qd[1]]
        })
        .chain([y0[layout::leader_path_index(n)]])
        .collect();
    let mut sensor = elsync::sim::measurement::PositionSensor::new(noise_std, quantum, seed);
    let mut plants = Plants {
        agents: &agents,
        taus: vec![[0.0; 2]; n],
    };
    let mut rk4 = elsync::integrate::rk4::Rk4::new(4 * n + 1);
    let samples = ((scenario.horizon / h) - 1e-9).ceil() as usize;
    let substeps = (h / dt).round() as usize;
    for k in 0..samples {
        let t = h * k as f64;
        let q: Vec<[f64; 2]> = (0..n)
            .map(|i| sensor.sample([y[4 * i], y[4 * i + 1]]))
            .collect();
        let leader = agents
            .leader_message(t, &agents.leader.state(t, y[4 * n]))
            .stamped(LEADER, k as u64, t);
        let angles: Vec<Message> = (0..n)
            .map(|i| {
                Message {
                    q: q[i],
                    layout: LAYOUT,
                    ..Message::default()
                }
                .stamped(i as u32, k as u64, t)
            })
            .collect();
        let inbox = |i: usize, sent: &[Message]| [sent[params[i].neighbours[0] as usize]];
        let messages: Vec<Message> = (0..n)
            .map(|i| {
                let mut copy = states[i];
                step(&mut copy, &params[i], t, q[i], &inbox(i, &angles), &leader)
                    .unwrap()
                    .message
            })
            .collect();
        for i in 0..n {
            let out = step(
                &mut states[i],
                &params[i],
                t,
                q[i],
                &inbox(i, &messages),
                &leader,
            );
            let out = out.unwrap();
            assert_eq!(out.message, messages[i]);
            plants.taus[i] = out.tau;
        }
        for j in 0..substeps {
            rk4.step(&mut plants, t + dt * j as f64, &mut y, dt);
        }
    }
    for i in 0..n {
        let p = layout::plant_state(&expected, i);
        let got = [y[4 * i], y[4 * i + 1], y[4 * i + 2], y[4 * i + 3]];
        assert_eq!(
            got.map(f64::to_bits),
            [p.q[0], p.q[1], p.qd[0], p.qd[1]].map(f64::to_bits),
            "follower {i}"
        );
    }
}

#[test]
fn a_closed_loop_of_steps_reproduces_the_simulator() {
    for design in designs() {
        for switching in switchings() {
            closed_loop_matches(&sampled(switching, design, false));
        }
    }
    closed_loop_matches(&sampled(Switching::Sign, designs()[1], true));
}
