//! The leader's trajectory as the output of a known linear exosystem and the distributed
//! observer of its state that the heterogeneous design runs (`docs/heterogeneous_design.md`,
//! labels hd-NN).
//!
//! eq. (hd-01): η̇ = S η, q₀ = C η. Each joint's polynomial Σ cₖ tᵏ of degree d is a chain of
//! d + 1 integrators holding its value and derivatives (p, ṗ, …, p⁽ᵈ⁾); each sinusoid
//! A sin(ω t + φ) is an oscillator holding (A sin(ω t + φ), A cos(ω t + φ)). S has every
//! eigenvalue on the imaginary axis (0 for the chains, ±iω for the oscillators), so the
//! observer's error dynamics I ⊗ S − μ (L+B) ⊗ I (hd-02) are Hurwitz for every μ > 0.
//!
//! What a follower is assumed to know: the class of the leader's trajectory (the blocks: the
//! polynomials' degrees and the sinusoids' frequencies), not its coefficients; the leader
//! sends its exosystem state η₀(t) to the followers it pins.

/// The most exosystem states the design carries.
pub const MAX_STATES: usize = 16;

/// An exosystem state η (the first [`Exosystem::dim`] entries are used, the rest stay zero).
pub type ExoState = [f64; MAX_STATES];

/// Position, velocity and acceleration of the two joints (rad, rad/s, rad/s²).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Motion {
    /// Position (rad).
    pub q: [f64; 2],
    /// Velocity (rad/s).
    pub qd: [f64; 2],
    /// Acceleration (rad/s²).
    pub qdd: [f64; 2],
}

/// One block of S, of one joint (0 or 1).
#[repr(C, u32)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Block {
    /// A chain of `len` ≥ 1 integrators: a polynomial of degree `len − 1`.
    Chain {
        /// The joint.
        joint: u32,
        /// Its states.
        len: u32,
    },
    /// A harmonic oscillator of angular frequency `omega` (rad/s): two states.
    Oscillator {
        /// The joint.
        joint: u32,
        /// ω (rad/s).
        omega: f64,
    },
}

impl Block {
    /// Its number of states.
    #[must_use]
    pub fn len(&self) -> usize {
        match *self {
            Self::Chain { len, .. } => len as usize,
            Self::Oscillator { .. } => 2,
        }
    }

    /// True for a chain of no state (never built).
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    fn joint(&self) -> usize {
        match *self {
            Self::Chain { joint, .. } | Self::Oscillator { joint, .. } => joint as usize,
        }
    }
}

/// The exosystem (S, C): its blocks in state order.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Exosystem {
    /// The blocks; the first `count` are used.
    pub blocks: [Block; MAX_STATES],
    /// The number of blocks.
    pub count: u32,
}

/// More exosystem states than [`MAX_STATES`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TooManyStates {
    /// The states the blocks would need.
    pub needed: usize,
}

impl Exosystem {
    /// The exosystem of `blocks`, in state order.
    ///
    /// # Errors
    /// [`TooManyStates`] when they need more than [`MAX_STATES`] states.
    pub fn new(blocks: &[Block]) -> Result<Self, TooManyStates> {
        let needed = blocks.iter().map(Block::len).sum();
        if needed > MAX_STATES {
            return Err(TooManyStates { needed });
        }
        let mut exo = Self {
            blocks: [Block::Chain { joint: 0, len: 0 }; MAX_STATES],
            count: blocks.len() as u32,
        };
        exo.blocks[..blocks.len()].copy_from_slice(blocks);
        Ok(exo)
    }

    fn used(&self) -> &[Block] {
        &self.blocks[..self.count as usize]
    }

    /// The number of states.
    #[must_use]
    pub fn dim(&self) -> usize {
        self.used().iter().map(Block::len).sum()
    }

    /// S η, eq. (hd-01).
    #[must_use]
    pub fn rate(&self, eta: &ExoState) -> ExoState {
        let mut out = [0.0; MAX_STATES];
        let mut k = 0;
        for block in self.used() {
            match *block {
                Block::Chain { .. } => {
                    let len = block.len();
                    out[k..k + len - 1].copy_from_slice(&eta[k + 1..k + len]);
                }
                Block::Oscillator { omega, .. } => {
                    out[k] = omega * eta[k + 1];
                    out[k + 1] = -omega * eta[k];
                }
            }
            k += block.len();
        }
        out
    }

    /// (C η, C S η, C S² η): the motion that η stands for.
    #[must_use]
    pub fn motion(&self, eta: &ExoState) -> Motion {
        let mut out = Motion::default();
        let mut k = 0;
        for block in self.used() {
            let j = block.joint();
            match *block {
                Block::Chain { .. } => {
                    let d = |n: usize| if n < block.len() { eta[k + n] } else { 0.0 };
                    out.q[j] += d(0);
                    out.qd[j] += d(1);
                    out.qdd[j] += d(2);
                }
                Block::Oscillator { omega, .. } => {
                    out.q[j] += eta[k];
                    out.qd[j] += omega * eta[k + 1];
                    out.qdd[j] -= omega * omega * eta[k];
                }
            }
            k += block.len();
        }
        out
    }

    /// eq. (hd-02): follower i's leader observer,
    /// η̇_i = S η_i + μ [Σ_j a_ij (η_j − η_i) + b_i (η₀ − η_i)], from its own η_i and the
    /// weighted estimates its in-neighbours (and the leader, η₀) sent.
    #[must_use]
    pub fn observer_rate<'a>(
        &self,
        mu: f64,
        own: &ExoState,
        senders: impl Iterator<Item = (f64, &'a ExoState)>,
    ) -> ExoState {
        let dim = self.dim();
        let mut out = self.rate(own);
        let mut pull = [0.0; MAX_STATES];
        for (a, eta) in senders {
            for k in 0..dim {
                pull[k] += a * (eta[k] - own[k]);
            }
        }
        for k in 0..dim {
            out[k] += mu * pull[k];
        }
        out
    }
}
