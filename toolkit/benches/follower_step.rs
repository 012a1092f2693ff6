//! One follower's controller step (`elsync_follower::step`, the code `elsync export`
//! deploys): nanoseconds per step and stack bytes per step, for each design and switching
//! kind, on the recorded inputs of the paper's example sampled at 1 ms (follower 1: in-degree
//! 1 and the leader). Run with `cargo bench -p elsync --bench follower_step`; the stack
//! figures are printed first (see [`stack_bytes`] for how they are measured).

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use elsync::export::{record::record, FollowerSpec};
use elsync::model::RobotParams;
use elsync::sim::controller::Switching;
use elsync::sim::correction::{Auto, Design, GammaSpec, PositionLoop};
use elsync::sim::sampled::SampleRecord;
use elsync::sim::scenario::{Mode, Scenario};
use elsync_follower::{step, Message, Params, State};

/// One sample's inputs: t_k, the measured q, the in-neighbour's message, the leader's.
type Input = (f64, [f64; 2], Message, Message);

/// The cases: (name, switching, design).
fn cases() -> Vec<(&'static str, Switching, Design)> {
    let repaired = Design::Repaired {
        gamma: GammaSpec::Auto(Auto::Auto),
        saturation: Some(0.5),
    };
    vec![
        (
            "paper_tanh",
            Switching::Tanh { epsilon: 0.01 },
            Design::Paper,
        ),
        ("paper_sat", Switching::Sat { epsilon: 0.01 }, Design::Paper),
        ("paper_sign", Switching::Sign, Design::Paper),
        ("repaired_tanh", Switching::Tanh { epsilon: 0.01 }, repaired),
        ("repaired_sat", Switching::Sat { epsilon: 0.01 }, repaired),
        ("repaired_sign", Switching::Sign, repaired),
        (
            "heterogeneous_tanh",
            Switching::Tanh { epsilon: 0.01 },
            HETEROGENEOUS,
        ),
        (
            "heterogeneous_sat",
            Switching::Sat { epsilon: 0.01 },
            HETEROGENEOUS,
        ),
        ("heterogeneous_sign", Switching::Sign, HETEROGENEOUS),
    ]
}

/// The heterogeneous design (γ, μ auto, saturation 0.5 rad), run with follower 1's arm 20 %
/// heavier than the leader's so that its leader observer and feed-forward work.
const HETEROGENEOUS: Design = Design::Heterogeneous {
    gamma: GammaSpec::Auto(Auto::Auto),
    mu: GammaSpec::Auto(Auto::Auto),
    beta: None,
    saturation: Some(0.5),
    ko3: None,
    position_loop: PositionLoop::Graph,
};

/// Follower 1's parameters, initial state and the inputs of 200 recorded samples.
fn setup(switching: Switching, design: Design) -> (Params<1>, State, Vec<Input>) {
    let robots = match design {
        Design::Heterogeneous { .. } => {
            let heavier = [1.2, 1.2, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0];
            [("1".to_string(), RobotParams::paper().scaled(&heavier))].into()
        }
        _ => Default::default(),
    };
    let scenario = Scenario {
        robots,
        switching,
        design,
        horizon: 0.2,
        mode: Mode::Sampled {
            h: 1e-3,
            dt: 2.5e-4,
            noise_std: 0.0,
            quantum: 0.0,
            seed: 0,
        },
        ..Scenario::default()
    };
    let prepared = scenario.prepare().unwrap();
    let spec = FollowerSpec::new(&prepared, "1").unwrap();
    let (i, j) = (spec.index as usize, spec.in_edges[0].0 as usize);
    let inputs = record(&prepared)
        .unwrap()
        .iter()
        .map(|r: &SampleRecord| (r.t, r.measured[i], r.messages[j], r.leader))
        .collect();
    (spec.params::<1>().unwrap(), spec.initial_state(), inputs)
}

/// Every recorded sample stepped once from the initial state (the time of a step is this
/// divided by the number of samples).
#[inline(never)]
fn run_all(params: &Params<1>, initial: State, inputs: &[Input]) -> f64 {
    let mut state = initial;
    let mut sum = 0.0;
    for (t, q, m, leader) in inputs {
        sum += step(&mut state, params, *t, *q, &[*m], leader).unwrap().tau[0];
    }
    sum
}

/// The painted depth of the stack: bytes below the caller's frame that one call of `step`
/// wrote. The region from 64 KiB below this frame up to 256 bytes below it (past x86-64's
/// 128-byte red zone) is filled with a pattern, one step runs (through an `inline(never)`
/// function), and the lowest byte no longer holding the pattern marks the depth. Run on a
/// fresh thread with a 1 MiB stack, so the painted region is mapped stack memory.
fn stack_bytes(params: &Params<1>, initial: State, input: Input) -> usize {
    const REGION: usize = 64 * 1024;
    const GAP: usize = 256;
    const PATTERN: u8 = 0xA5;
    let params = *params;
    std::thread::Builder::new()
        .stack_size(1 << 20)
        .spawn(move || {
            let marker = 0u8;
            let top = std::ptr::addr_of!(marker) as usize - GAP;
            let bottom = top - REGION;
            for a in bottom..top {
                // SAFETY: unused stack of this thread (1 MiB, of which this frame uses little).
                unsafe { std::ptr::write_volatile(a as *mut u8, PATTERN) };
            }
            let mut state = initial;
            let (t, q, m, leader) = input;
            black_box(one_step(&mut state, &params, t, q, &[m], &leader));
            let lowest = (bottom..top)
                // SAFETY: as above; read back after the call.
                .find(|&a| unsafe { std::ptr::read_volatile(a as *const u8) } != PATTERN)
                .unwrap_or(top);
            top + GAP - lowest
        })
        .unwrap()
        .join()
        .unwrap()
}

#[inline(never)]
fn one_step(
    state: &mut State,
    params: &Params<1>,
    t: f64,
    q: [f64; 2],
    inbox: &[Message; 1],
    leader: &Message,
) -> [f64; 2] {
    step(state, params, t, q, inbox, leader).unwrap().tau
}

fn follower_step(c: &mut Criterion) {
    let mut g = c.benchmark_group("follower_step_200_samples");
    for (name, switching, design) in cases() {
        let (params, initial, inputs) = setup(switching, design);
        let stack = (0..3)
            .map(|k| stack_bytes(&params, initial, inputs[k]))
            .max()
            .unwrap();
        println!("stack {name}: {stack} bytes per step (painted, max over the first 3 samples)");
        g.bench_function(name, |b| {
            b.iter(|| run_all(&params, initial, black_box(&inputs)))
        });
    }
    g.finish();
}

criterion_group!(benches, follower_step);
criterion_main!(benches);
