//! JSON numbers in the one number format of tables and messages
//! ([`elsync_gains::number::shortest`]: the shortest decimal that reads back as the same
//! `f64`, without a trailing `.0`, so that `10` and `10.0` print alike).

use elsync_gains::number::shortest;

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
    fn integral_floats_lose_the_point() {
        let n = serde_json::Number::from_f64(10.0).unwrap();
        assert_eq!(json_number(&n), "10");
        assert_eq!(json_number(&serde_json::Number::from(10)), "10");
    }
}
