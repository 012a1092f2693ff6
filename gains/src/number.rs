//! The one number format of messages and tables, in both crates: the shortest decimal that
//! reads back as the same `f64` (Rust's round-trip digits, in exponent form where plain digits
//! would be long), without a trailing `.0`: `10`, `0.1`, `1e-7`, `-1e308` (six characters, not
//! 309), `2.5e16`, `-0`, `NaN`, `inf`.

/// `x` in the one number format (module doc).
#[must_use]
pub fn shortest(x: f64) -> String {
    let text = format!("{x:?}");
    match text.strip_suffix(".0") {
        Some(integral) => integral.to_string(),
        None => text,
    }
}

#[cfg(test)]
mod tests {
    use super::shortest;

    #[test]
    fn round_trip_digits_without_a_trailing_point() {
        for (x, text) in [
            (10.0, "10"),
            (6.0, "6"),
            (0.1, "0.1"),
            (2e-4, "0.0002"),
            (1e-124, "1e-124"),
            (-1e308, "-1e308"),
            (2.5e16, "2.5e16"),
            (-0.0, "-0"),
            (f64::INFINITY, "inf"),
        ] {
            assert_eq!(shortest(x), text);
        }
        for x in [0.1 + 0.2, 1.0 / 3.0, f64::MIN_POSITIVE, 5e-324] {
            assert_eq!(shortest(x).parse::<f64>().unwrap(), x);
        }
    }
}
