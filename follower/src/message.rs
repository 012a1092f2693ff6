//! What follower j sends to its out-neighbours at a sample, and what the leader sends: a
//! fixed 200-byte little-endian layout (no serde), [`Message::encode`] / [`Message::decode`].
//!
//! | bytes  | field       | type | meaning |
//! |--------|-------------|------|---------|
//! | 0..8   | `seq`       | u64  | the sender's sample number k (0 at its first sample) |
//! | 8..16  | `send_time` | f64  | t_k at the sender (s) |
//! | 16..20 | `sender`    | u32  | the sender's index in the scenario's followers, [`LEADER`] for the leader |
//! | 20..24 | `layout`    | u32  | [`LAYOUT`] |
//! | 24..40 | `x`         | 2×f64 | x'_j = x_j − w_j (rp-01); x₀ from the leader |
//! | 40..56 | `zhat`      | 2×f64 | ẑ'_j = ẑ_j − ẇ_j (rp-04); z₀ from the leader |
//! | 56..72 | `q`         | 2×f64 | q_j as measured (rad); q₀ from the leader |
//! | 72..200 | `eta`      | 16×f64 | η_j, the leader observer's estimate (hd-02); η₀(t) from the leader; zero outside the heterogeneous design |
//!
//! In memory (`#[repr(C)]`) the fields lie in the same order at the same offsets.

use crate::exosystem::{ExoState, MAX_STATES};

/// The sender id of the leader's messages.
pub const LEADER: u32 = u32::MAX;

/// The layout number this crate writes and reads.
pub const LAYOUT: u32 = 2;

/// The numbers after the header: x, ẑ, q and η.
const VALUES: usize = 6 + MAX_STATES;

/// The encoded size in bytes.
pub const ENCODED_LEN: usize = 24 + 8 * VALUES;

/// One message (see the module doc for its byte layout).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Message {
    /// The sender's sample number.
    pub seq: u64,
    /// The sender's sample time t_k (s).
    pub send_time: f64,
    /// The sender's index, [`LEADER`] for the leader.
    pub sender: u32,
    /// [`LAYOUT`].
    pub layout: u32,
    /// x'_j (x₀ from the leader).
    pub x: [f64; 2],
    /// ẑ'_j (z₀ from the leader).
    pub zhat: [f64; 2],
    /// q_j as measured (q₀ from the leader), rad; only the correction (rp-03) reads it.
    pub q: [f64; 2],
    /// η_j (η₀(t) from the leader); only the leader observer (hd-02) reads it.
    pub eta: ExoState,
}

/// Why bytes are not a message.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DecodeError {
    /// Not [`ENCODED_LEN`] bytes.
    WrongLength {
        /// The length given.
        found: usize,
    },
    /// A layout number other than [`LAYOUT`].
    WrongLayout {
        /// The number found.
        found: u32,
    },
}

impl Message {
    /// The numbers the law reads (x, ẑ, q) from a sender at a time: `seq`, `send_time`,
    /// `sender` as given, `layout` = [`LAYOUT`].
    #[must_use]
    pub fn new(x: [f64; 2], zhat: [f64; 2], q: [f64; 2]) -> Self {
        Self {
            layout: LAYOUT,
            x,
            zhat,
            q,
            ..Self::default()
        }
    }

    /// The same message stamped with a sender, its sample number and time.
    #[must_use]
    pub fn stamped(self, sender: u32, seq: u64, send_time: f64) -> Self {
        Self {
            seq,
            send_time,
            sender,
            ..self
        }
    }

    /// The numbers x, ẑ, q, η, in the order of the layout.
    #[must_use]
    pub fn values(&self) -> [f64; VALUES] {
        let head = [self.x, self.zhat, self.q];
        core::array::from_fn(|k| match k {
            0..6 => head[k / 2][k % 2],
            _ => self.eta[k - 6],
        })
    }

    /// True when the time and the values are finite.
    #[must_use]
    pub fn is_finite(&self) -> bool {
        self.send_time.is_finite() && self.values().iter().all(|v| v.is_finite())
    }

    /// The bytes of the module doc's layout.
    #[must_use]
    pub fn encode(&self) -> [u8; ENCODED_LEN] {
        let mut out = [0; ENCODED_LEN];
        out[0..8].copy_from_slice(&self.seq.to_le_bytes());
        out[8..16].copy_from_slice(&self.send_time.to_le_bytes());
        out[16..20].copy_from_slice(&self.sender.to_le_bytes());
        out[20..24].copy_from_slice(&self.layout.to_le_bytes());
        for (k, v) in self.values().iter().enumerate() {
            out[24 + 8 * k..32 + 8 * k].copy_from_slice(&v.to_le_bytes());
        }
        out
    }

    /// The message encoded in `bytes`.
    ///
    /// # Errors
    /// A length other than [`ENCODED_LEN`], a layout number other than [`LAYOUT`].
    pub fn decode(bytes: &[u8]) -> Result<Self, DecodeError> {
        let Ok(bytes) = <&[u8; ENCODED_LEN]>::try_from(bytes) else {
            return Err(DecodeError::WrongLength { found: bytes.len() });
        };
        let word = |k: usize| {
            let mut w = [0; 8];
            w.copy_from_slice(&bytes[8 * k..8 * k + 8]);
            w
        };
        let half = |k: usize| {
            let mut w = [0; 4];
            w.copy_from_slice(&bytes[4 * k..4 * k + 4]);
            u32::from_le_bytes(w)
        };
        let layout = half(5);
        if layout != LAYOUT {
            return Err(DecodeError::WrongLayout { found: layout });
        }
        let v = |k: usize| f64::from_le_bytes(word(3 + k));
        Ok(Self {
            seq: u64::from_le_bytes(word(0)),
            send_time: f64::from_le_bytes(word(1)),
            sender: half(4),
            layout,
            x: [v(0), v(1)],
            zhat: [v(2), v(3)],
            q: [v(4), v(5)],
            eta: core::array::from_fn(|k| v(6 + k)),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every field lands where the layout table says, in memory and encoded, and decoding
    /// gives the message back bit for bit (NaN payloads and −0.0 included).
    #[test]
    fn layout_and_round_trip() {
        let m = Message::new([1.5, -0.0], [f64::NAN, 2.0], [-3.25, 1e-300]).stamped(7, 42, 0.125);
        let bytes = m.encode();
        assert_eq!(&bytes[0..8], &42u64.to_le_bytes());
        assert_eq!(&bytes[8..16], &0.125f64.to_le_bytes());
        assert_eq!(&bytes[16..20], &7u32.to_le_bytes());
        assert_eq!(&bytes[20..24], &LAYOUT.to_le_bytes());
        assert_eq!(&bytes[56..64], &(-3.25f64).to_le_bytes());
        assert_eq!(core::mem::size_of::<Message>(), ENCODED_LEN);
        assert_eq!(core::mem::offset_of!(Message, x), 24);
        assert_eq!(core::mem::offset_of!(Message, q), 56);
        assert_eq!(core::mem::offset_of!(Message, eta), 72);
        let back = Message::decode(&bytes).unwrap();
        assert_eq!(back.encode(), bytes);
    }

    #[test]
    fn bad_bytes_are_refused() {
        let bytes = Message::default().encode();
        assert_eq!(
            Message::decode(&bytes[..ENCODED_LEN - 1]),
            Err(DecodeError::WrongLength {
                found: ENCODED_LEN - 1
            })
        );
        assert_eq!(
            Message::decode(&bytes),
            Err(DecodeError::WrongLayout { found: 0 })
        );
    }
}
