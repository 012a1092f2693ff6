//! One edge's channel: the fate of each message (lost, or the number of samples until it is
//! used), its quantisation, the messages in flight and the newest one its receiver holds.

use elsync_follower::Message;

use super::spec::{Delay, Drop, LinkSpec, Quantiser};
use super::stream::{EdgeStream, Purpose};

/// What happens to the message sent at a sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Fate {
    /// It is lost.
    Lost,
    /// It is used from this many samples after its sending on (0: at the sample it is sent).
    After(u64),
}

/// The number of samples after which a message delayed by `d` seconds is used: the first
/// sample t_{k+m} ≥ t_k + d, m = ⌈d/h⌉, read with a relative tolerance of 1e-12 so that a
/// delay of exactly m periods (3·0.001 = 0.0030000000000000005) is m samples.
#[must_use]
pub fn samples_after(d: f64, h: f64) -> u64 {
    (d / h * (1.0 - 1e-12)).ceil().max(0.0) as u64
}

/// Q(v) of the quantiser (a non-finite v is left as it is, for the divergence check).
#[must_use]
pub fn quantise(q: &Quantiser, v: f64) -> f64 {
    if !v.is_finite() {
        return v;
    }
    match *q {
        Quantiser::None => v,
        Quantiser::Uniform { step } => {
            let steps = (v / step).round();
            match steps.is_finite() {
                true => steps * step,
                false => v,
            }
        }
        Quantiser::Logarithmic { rho } => {
            if v == 0.0 {
                return 0.0;
            }
            let delta = (1.0 - rho) / (1.0 + rho);
            // ρⁱ/(1+δ) < |v| ≤ ρⁱ/(1−δ) ⟺ i = ⌊ln(|v|(1−δ)) / ln ρ⌋ (the interval has length 1).
            let i = ((v.abs() * (1.0 - delta)).ln() / rho.ln()).floor();
            v.signum() * rho.powf(i)
        }
    }
}

/// A message with every number (x, ẑ, q, η) quantised.
#[must_use]
pub fn quantise_message(q: &Quantiser, m: &Message) -> Message {
    if *q == Quantiser::None {
        return *m;
    }
    let f = |v: [f64; 2]| v.map(|x| quantise(q, x));
    Message {
        x: f(m.x),
        zhat: f(m.zhat),
        q: f(m.q),
        eta: m.eta.map(|x| quantise(q, x)),
        ..*m
    }
}

/// One edge's state.
#[derive(Debug, Clone)]
pub struct Channel {
    link: LinkSpec,
    stream: EdgeStream,
    /// The random walk's current delay (s).
    walk: f64,
    /// The Gilbert–Elliott chain is in its bad state.
    bad: bool,
    /// Messages sent and not yet used: (the sample from which on it is used, the message).
    in_flight: Vec<(u64, Message)>,
    /// The sample number of the newest message the receiver holds.
    held: Option<u64>,
}

impl Channel {
    /// The channel of `link` drawing from `stream`.
    #[must_use]
    pub fn new(link: LinkSpec, stream: EdgeStream) -> Self {
        let walk = match link.delay {
            Delay::RandomWalk { min, max, .. } => {
                min + (max - min) * stream.uniform(Purpose::Delay, 0)
            }
            _ => 0.0,
        };
        Self {
            link,
            stream,
            walk,
            bad: false,
            in_flight: Vec::new(),
            held: None,
        }
    }

    /// The delay of the message of sample k (s); called for k = 1, 2, … in order.
    fn delay(&mut self, k: u64, h: f64) -> f64 {
        let u = self.stream.uniform(Purpose::Delay, k);
        match self.link.delay {
            Delay::Constant { seconds } => seconds,
            Delay::Uniform { min, max } => min + (max - min) * u,
            Delay::RandomWalk { min, max, rate } => {
                self.walk = (self.walk + rate * h * (2.0 * u - 1.0)).clamp(min, max);
                self.walk
            }
        }
    }

    /// Whether the message of sample k is lost; called for k = 1, 2, … in order.
    fn lost(&mut self, k: u64) -> bool {
        let u = self.stream.uniform(Purpose::Drop, k);
        match self.link.drop {
            Drop::None => false,
            Drop::Bernoulli { p } => u < p,
            Drop::GilbertElliott {
                p_bad,
                p_good,
                loss_good,
                loss_bad,
            } => {
                let v = self.stream.uniform(Purpose::Burst, k);
                self.bad = match self.bad {
                    true => v >= p_good,
                    false => v < p_bad,
                };
                u < if self.bad { loss_bad } else { loss_good }
            }
        }
    }

    /// The fate of the message of sample k (in order, once per sample). The message of
    /// sample 0 is used at once on every edge (the start-up handshake: a receiver always
    /// holds a message).
    pub fn fate(&mut self, k: u64, h: f64) -> Fate {
        if k == 0 {
            return Fate::After(0);
        }
        let d = self.delay(k, h);
        match self.lost(k) {
            true => Fate::Lost,
            false => Fate::After(samples_after(d, h)),
        }
    }

    /// The message sent as `m`, quantised, as it travels.
    #[must_use]
    pub fn carry(&self, m: &Message) -> Message {
        quantise_message(&self.link.quantiser, m)
    }

    /// Sends `m` (as sent at its `seq`), used from sample `from` on.
    pub fn send(&mut self, from: u64, m: Message) {
        self.in_flight.push((from, m));
    }

    /// Marks the message of sample k as held (it was used at its sending sample).
    pub fn hold(&mut self, k: u64) {
        self.held = Some(k);
    }

    /// The newest message usable at sample k that is newer than the one held, if any (it is
    /// then held); older ones arriving later are discarded.
    pub fn arrivals(&mut self, k: u64) -> Option<Message> {
        let mut newest: Option<Message> = None;
        let held = &mut self.held;
        self.in_flight.retain(|(from, m)| {
            if *from > k {
                return true;
            }
            if held.is_none_or(|s| m.seq > s) {
                *held = Some(m.seq);
                newest = Some(*m);
            }
            false
        });
        newest
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The logarithmic quantiser's error bound |Q(v) − v| ≤ δ|v| (to rounding, 1e-15 |v|),
    /// its levels being powers of ρ, and Q(0) = 0; the uniform one's |Q(v) − v| ≤ Δ/2.
    #[test]
    fn quantisers_keep_their_error_bounds() {
        let rho = 0.8;
        let log = Quantiser::Logarithmic { rho };
        let delta = (1.0 - rho) / (1.0 + rho);
        for k in -200..200 {
            let v = 1.37f64.powi(k) * if k % 2 == 0 { 1.0 } else { -1.0 };
            let q = quantise(&log, v);
            assert!(
                (q - v).abs() <= delta * v.abs() * (1.0 + 1e-12),
                "{v} → {q}"
            );
            let i = q.abs().ln() / rho.ln();
            assert!((i - i.round()).abs() < 1e-9, "{q} is no power of ρ");
        }
        assert_eq!(quantise(&log, 0.0), 0.0);
        let uniform = Quantiser::Uniform { step: 0.01 };
        for v in [0.004, 0.006, -0.123_456, 3.0] {
            assert!((quantise(&uniform, v) - v).abs() <= 0.005 + 1e-15);
        }
    }

    #[test]
    fn delays_of_whole_periods_are_whole_samples() {
        assert_eq!(samples_after(0.0, 1e-3), 0);
        assert_eq!(samples_after(3.0 * 1e-3, 1e-3), 3);
        assert_eq!(samples_after(0.003, 0.001), 3);
        assert_eq!(samples_after(0.0031, 0.001), 4);
    }

    /// A random walk delay stays in [min, max] and moves by at most rate·h per sample.
    #[test]
    fn random_walk_keeps_its_range_and_rate() {
        let link = LinkSpec {
            delay: Delay::RandomWalk {
                min: 0.01,
                max: 0.05,
                rate: 0.5,
            },
            ..LinkSpec::default()
        };
        let h = 1e-3;
        let mut c = Channel::new(link, EdgeStream::new(3, "1", "2"));
        let mut last = c.walk;
        for k in 1..5000 {
            let d = c.delay(k, h);
            assert!((0.01..=0.05).contains(&d));
            assert!((d - last).abs() <= 0.5 * h * (1.0 + 1e-12));
            last = d;
        }
    }
}
