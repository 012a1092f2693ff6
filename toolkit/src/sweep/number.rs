//! The one number format of sweep tables and messages ([`shortest`], the gains crate's: the
//! shortest decimal that reads back as the same `f64`, without a trailing `.0`, so that `10`
//! and `10.0` print alike and `-1e308` is six characters, not 309), and JSON numbers in it.

pub use elsync_gains::number::shortest;

/// A JSON number in the same format (integers as they are).
#[must_use]
pub fn json_number(n: &serde_json::Number) -> String {
    match (n.is_f64(), n.as_f64()) {
        (true, Some(x)) => shortest(x),
        _ => n.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integral_floats_lose_the_point_and_extremes_stay_short() {
        assert_eq!(shortest(10.0), "10");
        assert_eq!(shortest(0.1), "0.1");
        assert_eq!(shortest(-1e308), "-1e308");
        assert_eq!(shortest(1e-7), "1e-7");
        assert_eq!(shortest(2.5e16), "2.5e16");
        assert_eq!(shortest(-0.0), "-0");
        for x in [
            0.1 + 0.2,
            1.0 / 3.0,
            123_456_789.0,
            f64::MIN_POSITIVE,
            -1e308,
        ] {
            assert_eq!(shortest(x).parse::<f64>().unwrap().to_bits(), x.to_bits());
        }
        let n = serde_json::Number::from_f64(10.0).unwrap();
        assert_eq!(json_number(&n), "10");
        assert_eq!(json_number(&serde_json::Number::from(10)), "10");
    }
}
