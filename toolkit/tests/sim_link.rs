//! The sampled mode's network (`elsync::sim::link`): a perfect network is the plain sampled
//! mode bit for bit; a constant delay of k samples is every message shifted by k samples by
//! hand; an edge's losses depend on its own stream only; losses, bursts and delays follow
//! their laws; bad `network` fields are refused naming the field.

mod common;

use common::refusal::refused;
use elsync::sim::agents::{Agents, Delivery};
use elsync::sim::controller::{Message, NeighbourMessages};
use elsync::sim::correction::Design;
use elsync::sim::link::spec::NetworkSpec;
use elsync::sim::link::Links;
use elsync::sim::measurement::PositionSensor;
use elsync::sim::run::{self, Run};
use elsync::sim::sampled::SampledLoop;
use elsync::sim::scenario::{Mode, Prepared, Scenario};
use serde_json::json;

const H: f64 = 1e-3;

fn sampled() -> Mode {
    Mode::Sampled {
        h: H,
        dt: 1e-4,
        noise_std: 0.0,
        quantum: 0.0,
        seed: 0,
    }
}

fn repaired() -> Design {
    serde_json::from_value(json!({"kind": "repaired", "gamma": "auto", "saturation": 0.5})).unwrap()
}

fn heterogeneous() -> Design {
    serde_json::from_value(
        json!({"kind": "heterogeneous", "gamma": "auto", "mu": "auto", "saturation": 0.5}),
    )
    .unwrap()
}

/// The paper's example, sampled at 1 ms over 2 s.
fn paper(design: Design) -> Scenario {
    Scenario {
        horizon: 2.0,
        design,
        mode: sampled(),
        ..Default::default()
    }
}

/// The heterogeneous design on a seeded random case with arms ±25 % apart, sampled, 2 s.
fn differing_arms() -> Scenario {
    Scenario {
        horizon: 2.0,
        mode: sampled(),
        ..common::random_case::random_case(3, Some(0.25), heterogeneous())
    }
}

fn network(spec: serde_json::Value) -> NetworkSpec {
    serde_json::from_value(spec).unwrap()
}

fn with_network(s: &Scenario, spec: serde_json::Value) -> Scenario {
    Scenario {
        network: Some(network(spec)),
        ..s.clone()
    }
}

fn bits(r: &Run) -> Vec<u64> {
    r.final_state.iter().map(|v| v.to_bits()).collect()
}

/// Zero delays, no losses, no quantisation and a "switching" sequence that is the graph
/// itself give the plain sampled mode's final state bit for bit, for every design (the
/// repaired design reads the neighbours' angles before their messages are complete, the
/// heterogeneous one their η); one sample of delay does not.
#[test]
fn a_perfect_network_is_the_plain_sampled_mode_bit_for_bit() {
    for base in [paper(Design::Paper), paper(repaired()), differing_arms()] {
        let graph = base.prepare().unwrap().checked().graph.clone();
        let first = &graph.followers[0];
        let every_edge: Vec<_> = graph_edges(&base);
        let perfect = with_network(
            &base,
            json!({
                "seed": 9,
                "default": {"delay": {"kind": "constant", "seconds": 0.0}},
                "edges": [{"from": graph.leader.0, "to": first.0,
                           "drop": {"kind": "bernoulli", "p": 0.0},
                           "delay": {"kind": "uniform", "min": 0.0, "max": 0.0}}],
                "switching": {"window": 0.5, "sequence": [{"t": 0.0, "graph": {"edges": every_edge}}]}
            }),
        );
        let plain = run::run_scenario(&base).unwrap();
        let through = run::run_scenario(&perfect).unwrap();
        assert_eq!(bits(&plain), bits(&through));
        assert_eq!(plain.summary, through.summary);
        let late = with_network(
            &base,
            json!({"default": {"delay": {"kind": "constant", "seconds": H}}}),
        );
        assert_ne!(bits(&plain), bits(&run::run_scenario(&late).unwrap()));
    }
}

/// Every edge of the scenario's graph as a switching graph's edge list.
fn graph_edges(s: &Scenario) -> Vec<serde_json::Value> {
    serde_json::to_value(&s.graph).unwrap()["edges"]
        .as_array()
        .unwrap()
        .clone()
}

/// By hand: receiver i reads, at sample s, the messages every sender (and the leader) sent
/// at sample max(s − k, 0): complete, from the record, unless that is sample s itself
/// (k = 0 or s = 0), whose messages are read as the exchange fills them in.
struct Shifted {
    k: u64,
    s: u64,
    leaders: Vec<Message>,
    sent: Vec<Vec<Message>>,
}

impl Delivery for Shifted {
    fn begin(&mut self, k: u64, _t: f64) {
        self.s = k;
    }

    fn inbox<'a>(
        &'a self,
        agents: &'a Agents,
        i: usize,
        leader: &'a Message,
        messages: &'a [Message],
    ) -> NeighbourMessages<'a> {
        let from = self.s.saturating_sub(self.k);
        match from == self.s {
            true => agents.inbox(i, leader, messages),
            false => agents.inbox(i, &self.leaders[from as usize], &self.sent[from as usize]),
        }
    }

    fn commit(&mut self, leader: &Message, messages: &[Message]) {
        self.leaders.push(*leader);
        self.sent.push(messages.to_vec());
    }
}

/// The final state of `prepared` run by a sampled loop whose messages are shifted by k
/// samples by hand.
fn shifted_by_hand(prepared: &Prepared, k: u64) -> Vec<u64> {
    let agents = Agents::new(prepared);
    let mut y = agents.initial_state(prepared);
    let shifted = Shifted {
        k,
        s: 0,
        leaders: Vec::new(),
        sent: Vec::new(),
    };
    let mut sampled =
        SampledLoop::new(&agents, &y, PositionSensor::new(0.0, 0.0, 0)).with_delivery(shifted);
    let horizon = prepared.scenario().horizon;
    sampled
        .run(&mut y, horizon, H, 1e-4, |_, _, _| Ok::<(), ()>(()))
        .unwrap();
    y.iter().map(|v| v.to_bits()).collect()
}

/// A constant delay of k·h on every edge is the run in which every receiver reads, at sample
/// s, the messages of sample max(s − k, 0), bit for bit (k = 0, 1, 3; paper and repaired
/// designs; the heterogeneous one on differing arms).
#[test]
fn a_constant_delay_of_k_samples_is_every_message_shifted_by_k() {
    for base in [paper(Design::Paper), paper(repaired()), differing_arms()] {
        for k in [0u64, 1, 3] {
            let delayed = with_network(
                &base,
                json!({"default": {"delay": {"kind": "constant", "seconds": k as f64 * H}}}),
            );
            let through = run::run_scenario(&delayed).unwrap();
            let by_hand = shifted_by_hand(&base.prepare().unwrap(), k);
            assert_eq!(bits(&through), by_hand, "k = {k}");
        }
    }
}

/// Drives `links` with messages whose x₁ is the sample number and x₂ the sender (the
/// leader −1) for `samples` samples; returns, per sample, what receiver `to` reads from its
/// in-edge `slot` (the leader's after the in-neighbours) as (x₁, sequence number).
fn drive(
    prepared: &Prepared,
    links: &mut Links,
    to: usize,
    slot: usize,
    samples: u64,
) -> Vec<(f64, u64)> {
    let agents = Agents::new(prepared);
    let n = agents.len();
    (0..samples)
        .map(|k| {
            let t = k as f64 * H;
            let leader = Message::new([k as f64, -1.0], [0.0; 2], [0.0; 2]);
            let messages: Vec<Message> = (0..n)
                .map(|j| Message::new([k as f64, j as f64], [0.0; 2], [0.0; 2]))
                .collect();
            links.begin(k, t);
            links.update(&leader, &messages);
            let inbox = links.inbox(&agents, to, &leader, &messages);
            let (_, m) = inbox.senders().nth(slot).unwrap();
            let read = (m.x[0], m.seq);
            links.commit(&leader, &messages);
            read
        })
        .collect()
}

/// Which samples' messages of edge 1 → 2 of the paper's graph arrive at once (zero delay).
fn arrivals(prepared: &Prepared, spec: serde_json::Value) -> Vec<bool> {
    let graph = &prepared.checked().graph;
    let mut links = Links::new(&network(spec), graph, H).unwrap();
    let to = graph.followers.iter().position(|f| f.0 == "2").unwrap();
    drive(prepared, &mut links, to, 0, 2000)
        .iter()
        .enumerate()
        .map(|(k, (x, _))| *x == k as f64)
        .collect()
}

/// Edge 1 → 2 loses the same messages whatever the other edges do (other losses, delays,
/// bursts, quantisers, the order of the overrides) and however many edges the graph has; a
/// different seed loses others; about 30 % are lost.
#[test]
fn an_edges_drop_pattern_does_not_depend_on_the_other_edges() {
    let alone = Scenario {
        mode: sampled(),
        ..Default::default()
    };
    let mut crowded = alone.clone();
    let mut graph = serde_json::to_value(&crowded.graph).unwrap();
    graph["edges"]
        .as_array_mut()
        .unwrap()
        .push(json!({"from": "4", "to": "2", "weight": 2.0}));
    crowded.graph = elsync::sim::scenario::ScenarioGraph::from_value(&graph).unwrap();
    let edge = json!({"from": "1", "to": "2", "drop": {"kind": "bernoulli", "p": 0.3}});
    let quiet = arrivals(
        &alone.prepare().unwrap(),
        json!({"seed": 5, "edges": [edge]}),
    );
    let busy = arrivals(
        &crowded.prepare().unwrap(),
        json!({
            "seed": 5,
            "default": {"drop": {"kind": "gilbert_elliott", "p_bad": 0.1, "p_good": 0.3},
                        "delay": {"kind": "uniform", "min": 0.0, "max": 0.004},
                        "quantiser": {"kind": "logarithmic", "rho": 0.9}},
            "edges": [{"from": "4", "to": "2", "drop": {"kind": "bernoulli", "p": 0.9}},
                      {"from": "1", "to": "2", "drop": {"kind": "bernoulli", "p": 0.3},
                       "delay": {"kind": "constant", "seconds": 0.0},
                       "quantiser": {"kind": "none"}}]
        }),
    );
    assert_eq!(quiet, busy);
    let lost = quiet.iter().filter(|a| !**a).count() as f64 / quiet.len() as f64;
    // 2000 Bernoulli(0.3) draws: σ ≈ 0.01, so ±0.05 is 5σ.
    assert!((lost - 0.3).abs() < 0.05, "{lost}");
    let other_seed = arrivals(
        &alone.prepare().unwrap(),
        json!({"seed": 6, "edges": [edge]}),
    );
    assert_ne!(quiet, other_seed);
}

/// Gilbert–Elliott bursts (good → bad 0.05, bad → good 0.25, all lost in the bad state):
/// the stationary loss is 0.05/0.3 = 1/6 and bursts last 1/0.25 = 4 messages on average
/// (2·10⁴ messages: ±0.03 and ±1 are beyond 4σ).
#[test]
fn gilbert_elliott_losses_come_in_bursts() {
    let prepared = Scenario {
        mode: sampled(),
        horizon: 20.0,
        ..Default::default()
    }
    .prepare()
    .unwrap();
    let graph = &prepared.checked().graph;
    let spec =
        json!({"default": {"drop": {"kind": "gilbert_elliott", "p_bad": 0.05, "p_good": 0.25}}});
    let mut links = Links::new(&network(spec), graph, H).unwrap();
    let to = graph.followers.iter().position(|f| f.0 == "2").unwrap();
    let read = drive(&prepared, &mut links, to, 0, 20_000);
    let lost: Vec<bool> = read
        .iter()
        .enumerate()
        .map(|(k, (x, _))| *x != k as f64)
        .collect();
    let rate = lost.iter().filter(|l| **l).count() as f64 / lost.len() as f64;
    assert!((rate - 1.0 / 6.0).abs() < 0.03, "{rate}");
    let bursts = lost.windows(2).filter(|w| !w[0] && w[1]).count() as f64;
    let mean = lost.iter().filter(|l| **l).count() as f64 / bursts;
    assert!((mean - 4.0).abs() < 1.0, "{mean}");
    let stats = links.stats();
    assert!(stats.lost > 0 && stats.lost < stats.sent);
}

/// With delays uniform on [0, 5h] messages overtake each other, and a receiver reads the
/// newest arrival: the sequence numbers it reads never decrease, it reads a message no
/// older than 5 samples, and it reads no message before it arrived (x₁ = seq ≤ s). With a
/// random walk in [2h, 6h] at rate 0.5 every message arrives in order, so the receiver reads
/// each one (no sequence number skipped once the walk settles) at an age in [2, 6] samples.
#[test]
fn receivers_read_the_newest_arrival() {
    let prepared = Scenario {
        mode: sampled(),
        ..Default::default()
    }
    .prepare()
    .unwrap();
    let graph = &prepared.checked().graph;
    let uniform = json!({"default": {"delay": {"kind": "uniform", "min": 0.0, "max": 5.0 * H}}});
    let mut links = Links::new(&network(uniform), graph, H).unwrap();
    let read = drive(&prepared, &mut links, 0, 1, 3000); // follower 1's leader edge
    for (s, w) in read.windows(2).enumerate() {
        assert!(w[1].1 >= w[0].1, "at {s}: {w:?}");
    }
    for (s, (x, seq)) in read.iter().enumerate() {
        assert_eq!(*x, *seq as f64);
        assert!(
            *seq as usize <= s && s - *seq as usize <= 5,
            "at {s}: {seq}"
        );
    }
    let walk = json!({"default": {"delay": {"kind": "random_walk", "min": 2.0 * H, "max": 6.0 * H, "rate": 0.5}}});
    let mut links = Links::new(&network(walk), graph, H).unwrap();
    let read = drive(&prepared, &mut links, 0, 1, 3000);
    for (s, (_, seq)) in read.iter().enumerate().skip(10) {
        assert!((2..=6).contains(&(s - *seq as usize)), "at {s}: {seq}");
    }
    assert!(links.stats().max_age <= 6.0 * H * (1.0 + 1e-9));
}

/// Bad `network` fields are refused before anything runs, naming the field and the
/// condition.
#[test]
fn bad_network_fields_are_refused_naming_the_field() {
    let base = paper(Design::Paper);
    let cases = [
        (
            json!({"default": {"delay": {"kind": "constant", "seconds": -0.01}}}),
            "network.default.delay.seconds",
            "≥ 0",
        ),
        (
            json!({"edges": [{"from": "1", "to": "2", "drop": {"kind": "bernoulli", "p": 1.5}}]}),
            "network.edges[0].drop.p",
            "[0, 1]",
        ),
        (
            json!({"default": {"drop": {"kind": "gilbert_elliott", "p_bad": -0.1, "p_good": 0.5}}}),
            "network.default.drop.p_bad",
            "[0, 1]",
        ),
        (
            json!({"edges": [{"from": "2", "to": "1"}]}),
            "network.edges[0]",
            "2 → 1 is not an edge",
        ),
        (
            json!({"default": {"delay": {"kind": "random_walk", "min": 0.0, "max": 0.01, "rate": 1.0}}}),
            "network.default.delay.rate",
            "[0, 1)",
        ),
        (
            json!({"default": {"delay": {"kind": "uniform", "min": 0.02, "max": 0.01}}}),
            "network.default.delay.max",
            "≥ min",
        ),
        (
            json!({"default": {"quantiser": {"kind": "logarithmic", "rho": 1.0}}}),
            "network.default.quantiser.rho",
            "(0, 1)",
        ),
        (
            json!({"switching": {"window": 0.5, "sequence": [{"t": 0.0, "graph": {"edges": [
                {"from": "0", "to": "1"}, {"from": "1", "to": "2"}, {"from": "3", "to": "1"},
                {"from": "2", "to": "4"}]}}]}}),
            "network.switching",
            "follower(s) 3 without a path",
        ),
    ];
    for (spec, field, condition) in cases {
        let (f, problem) = refused(&with_network(&base, spec.clone()));
        assert_eq!(f, field, "{spec}");
        assert!(problem.contains(condition), "{spec}: {problem}");
    }
    let continuous = Scenario {
        network: Some(NetworkSpec::default()),
        ..Default::default()
    };
    assert_eq!(refused(&continuous).0, "network");
}

/// Two graphs taking turns every 0.2 s, each leaving a follower without a path from the
/// leader: over windows of 0.4 s their union has the paper's spanning tree (accepted, and
/// the run ends), over windows of 0.1 s it does not (refused, naming the first window).
#[test]
fn switching_graphs_are_checked_over_windows() {
    let base = paper(Design::Paper);
    let edge = |f: &str, t: &str| json!({"from": f, "to": t});
    let a = json!({"edges": [edge("0", "1"), edge("1", "2"), edge("2", "4")]});
    let b = json!({"edges": [edge("0", "1"), edge("4", "3"), edge("3", "1")]});
    let sequence: Vec<_> = (0..10)
        .map(|k| json!({"t": 0.2 * k as f64, "graph": if k % 2 == 0 { &a } else { &b }}))
        .collect();
    let spec = |window: f64| json!({"switching": {"window": window, "sequence": sequence}});
    let accepted = with_network(&base, spec(0.4));
    assert!(run::run_scenario(&accepted).is_ok());
    let (field, problem) = refused(&with_network(&base, spec(0.1)));
    assert_eq!(field, "network.switching");
    assert!(problem.contains("over [0, 0.1) s"), "{problem}");
    assert!(problem.contains("follower(s) 3"), "{problem}");
}

/// Random edge failures are checked on the very pattern the run will see: frequent failures
/// and slow repairs lose the spanning tree over short windows (refused), rare ones over long
/// windows keep it (accepted, runs), and the verdict depends on the seed only through the
/// edges' streams.
#[test]
fn random_failures_are_checked_before_the_run() {
    let base = paper(Design::Paper);
    let failures = |fail: f64, window: f64| {
        json!({"seed": 2, "switching": {"window": window,
               "failures": {"fail_rate": fail, "repair_rate": 5.0}}})
    };
    let (field, problem) = refused(&with_network(&base, failures(20.0, 0.01)));
    assert_eq!(field, "network.switching");
    assert!(problem.contains("without a path"), "{problem}");
    assert!(run::run_scenario(&with_network(&base, failures(0.1, 1.0))).is_ok());
}

/// Every kind of delay, loss and quantiser, per-edge overrides, a switching sequence and
/// failures: a valid scenario that, written back from the types, validates against
/// `schemas/scenario.schema.json` (a field the types have and the schema lacks fails).
#[test]
fn every_network_kind_validates_against_the_schema() {
    let delays = [
        json!({"kind": "constant", "seconds": 0.002}),
        json!({"kind": "uniform", "min": 0.0, "max": 0.003}),
        json!({"kind": "random_walk", "min": 0.001, "max": 0.004, "rate": 0.5}),
    ];
    let drops = [
        json!({"kind": "none"}),
        json!({"kind": "bernoulli", "p": 0.1}),
        json!({"kind": "gilbert_elliott", "p_bad": 0.05, "p_good": 0.3, "loss_good": 0.01, "loss_bad": 0.9}),
    ];
    let quantisers = [
        json!({"kind": "none"}),
        json!({"kind": "uniform", "step": 1e-4}),
        json!({"kind": "logarithmic", "rho": 0.95}),
    ];
    let base = paper(Design::Paper);
    for k in 0..3 {
        let spec = json!({
            "seed": k,
            "default": {"delay": delays[k], "drop": drops[k], "quantiser": quantisers[k]},
            "edges": [{"from": "0", "to": "1", "delay": delays[(k + 1) % 3],
                       "drop": drops[(k + 1) % 3], "quantiser": quantisers[(k + 2) % 3]}],
            "switching": {"window": 1.0,
                          "sequence": [{"t": 0.5, "graph": {"edges": graph_edges(&base)}}],
                          "failures": {"fail_rate": 0.01, "repair_rate": 10.0}}
        });
        let s = with_network(&base, spec);
        assert!(s.prepare().is_ok(), "variant {k}");
        common::json_schema::assert_valid(
            "schemas/scenario.schema.json",
            &serde_json::to_value(&s).unwrap(),
            &format!("network variant {k}"),
        );
    }
}

/// From the command line a bad `network` field exits 2 naming it and writes nothing (the
/// `--out` folder is not created); the same scenario with a valid network writes its run.
#[test]
fn the_cli_refuses_a_bad_network_and_writes_nothing() {
    let dir = std::env::temp_dir().join(format!("elsync-sim-link-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("out");
    let file = dir.join("scenario.json");
    let scenario = |p: f64| {
        json!({"horizon": 0.2, "mode": {"kind": "sampled", "h": 0.001, "dt": 0.001},
               "network": {"default": {"drop": {"kind": "bernoulli", "p": p}}}})
    };
    std::fs::write(&file, scenario(-0.5).to_string()).unwrap();
    let args = [
        "simulate",
        "--scenario",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    let (code, _, stderr) = common::cli::elsync(&args);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("`network.default.drop.p`"), "{stderr}");
    assert!(!out.exists());
    std::fs::write(&file, scenario(0.5).to_string()).unwrap();
    let (code, _, stderr) = common::cli::elsync(&args);
    assert_eq!(code, 0, "{stderr}");
    assert!(out.exists());
    std::fs::remove_dir_all(&dir).unwrap();
}
