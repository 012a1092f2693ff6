//! Follower `@ID@`'s constants, written by `elsync export`: every number exactly as the
//! simulator used it (Rust's shortest decimal that reads back as the same double).

use elsync_follower::{@IMPORTS@Design, Gains, Law, Model, ObserverState, Params, Switching, X2Series};

/// Its in-degree (in-neighbours among the followers).
pub const IN_DEGREE: usize = @IN_DEGREE@;

/// The observer's value before the first sample.
pub const INITIAL: ObserverState = ObserverState {
    xhat: [@XHAT@],
    zhat: [@ZHAT@],
};

/// The law (arm model, gains, switching, design) and the in-edges.
pub const PARAMS: Params<IN_DEGREE> = Params {
    law: Law {
        model: Model {
            o: [@O@],
            g: @G@,
            x2: @X2_EXPR@,
        },
        gains: Gains {
            ko1: @KO1@,
            ko2: @KO2@,
            kc1: @KC1@,
            kc2: @KC2@,
            kc3: @KC3@,
            kappa: @KAPPA@,
        },
        switching: @SWITCHING_EXPR@,
        design: @DESIGN_EXPR@,
    },
    id: @INDEX@,
    neighbours: [@NEIGHBOURS@],
    weights: [@WEIGHTS@],
    leader_weight: @B@,
    period: @PERIOD@,
    max_age: @MAX_AGE@,
};
