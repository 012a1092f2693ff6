//! The velocity observers of follower i: eq. (ob-03) for (x₁, z₁) and eq. (ob-08) for
//! (x₂, z₂). They use only the measured x (from positions), the applied u and q₂. The
//! arithmetic is the follower crate's ([`elsync_follower::observer`]), re-exported here.

pub use elsync_follower::observer::{observer_rate, ObserverGains, ObserverState, ObserverTerms};
