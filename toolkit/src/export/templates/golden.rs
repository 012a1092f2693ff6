//! The simulator's first samples, replayed through [`step`]: every torque and message bit for
//! bit (tests/data/golden_data.rs, written by `elsync export` from its recorded run).

use @LIB@::{initial_state, step, Message, IN_DEGREE};

include!("data/golden_data.rs");

/// The words of a message in the golden data.
const WORDS: usize = 9 + @LIB@::MAX_STATES;

/// A message from its words: seq, send_time, sender | layout << 32, x, zhat, q, eta.
fn message(w: &[u64]) -> Message {
    let v = |k: usize| f64::from_bits(w[3 + k]);
    Message {
        seq: w[0],
        send_time: f64::from_bits(w[1]),
        sender: (w[2] & 0xFFFF_FFFF) as u32,
        layout: (w[2] >> 32) as u32,
        x: [v(0), v(1)],
        zhat: [v(2), v(3)],
        q: [v(4), v(5)],
        eta: core::array::from_fn(|k| v(6 + k)),
    }
}

#[test]
fn steps_reproduce_the_simulator_bit_for_bit() {
    let mut state = initial_state();
    for (k, r) in GOLDEN.chunks(GOLDEN_RECORD_WORDS).enumerate() {
        let inbox: [Message; IN_DEGREE] = core::array::from_fn(|j| message(&r[3 + WORDS * j..]));
        let leader = message(&r[3 + WORDS * IN_DEGREE..]);
        let want = &r[3 + WORDS * (IN_DEGREE + 1)..];
        let q = [f64::from_bits(r[1]), f64::from_bits(r[2])];
        let out = step(&mut state, f64::from_bits(r[0]), q, &inbox, &leader).unwrap();
        assert_eq!(out.tau.map(f64::to_bits), [want[0], want[1]], "torque at sample {k}");
        assert_eq!(out.message.encode(), message(&want[2..]).encode(), "message at {k}");
        assert_eq!(Message::decode(&out.message.encode()), Ok(out.message));
    }
    assert_eq!(GOLDEN.len(), GOLDEN_SAMPLES * GOLDEN_RECORD_WORDS);
}

#[test]
fn a_repeated_time_is_refused_and_leaves_the_state() {
    let mut state = initial_state();
    let r = &GOLDEN[..GOLDEN_RECORD_WORDS];
    let inbox: [Message; IN_DEGREE] = core::array::from_fn(|j| message(&r[3 + WORDS * j..]));
    let leader = message(&r[3 + WORDS * IN_DEGREE..]);
    let (t, q) = (f64::from_bits(r[0]), [f64::from_bits(r[1]), f64::from_bits(r[2])]);
    step(&mut state, t, q, &inbox, &leader).unwrap();
    let before = state;
    assert_eq!(
        step(&mut state, t, q, &inbox, &leader),
        Err(@LIB@::StepError::TimeNotIncreasing)
    );
    assert_eq!(state, before);
}
