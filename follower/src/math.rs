//! The functions of a real that the follower's code calls: std's methods with the `std`
//! feature (the same bits as the toolkit's own math), libm's functions without it. The
//! generated model calls them as `math::cos(w1)`; every function CasADi can emit is here.

/// One function of one argument: `$name(x)` = `x.$name()` with std, `libm::$libm(x)` without.
macro_rules! unary {
    ($($(#[$doc:meta])* $name:ident => $libm:ident;)*) => {$(
        $(#[$doc])*
        #[inline]
        #[must_use]
        pub fn $name(x: f64) -> f64 {
            #[cfg(feature = "std")]
            return x.$name();
            #[cfg(not(feature = "std"))]
            return libm::$libm(x);
        }
    )*};
}

/// One function of two arguments: `$name(x, y)` = `x.$name(y)` with std, `libm::$libm(x, y)`
/// without.
macro_rules! binary {
    ($($(#[$doc:meta])* $name:ident => $libm:ident;)*) => {$(
        $(#[$doc])*
        #[inline]
        #[must_use]
        pub fn $name(x: f64, y: f64) -> f64 {
            #[cfg(feature = "std")]
            return x.$name(y);
            #[cfg(not(feature = "std"))]
            return libm::$libm(x, y);
        }
    )*};
}

unary! {
    /// eˣ.
    exp => exp;
    /// Natural logarithm.
    ln => log;
    /// Square root.
    sqrt => sqrt;
    /// Sine.
    sin => sin;
    /// Cosine.
    cos => cos;
    /// Tangent.
    tan => tan;
    /// Arc sine.
    asin => asin;
    /// Arc cosine.
    acos => acos;
    /// Arc tangent.
    atan => atan;
    /// Hyperbolic sine.
    sinh => sinh;
    /// Hyperbolic cosine.
    cosh => cosh;
    /// Hyperbolic tangent.
    tanh => tanh;
    /// Inverse hyperbolic sine.
    asinh => asinh;
    /// Inverse hyperbolic cosine.
    acosh => acosh;
    /// Largest integer ≤ x.
    floor => floor;
    /// Smallest integer ≥ x.
    ceil => ceil;
    /// |x|.
    abs => fabs;
    /// ln(1 + x).
    ln_1p => log1p;
    /// eˣ − 1.
    exp_m1 => expm1;
}

binary! {
    /// xʸ (C's pow).
    powf => pow;
    /// The smaller, ignoring NaN (C's fmin).
    min => fmin;
    /// The larger, ignoring NaN (C's fmax).
    max => fmax;
    /// |x| with the sign of y.
    copysign => copysign;
    /// C's atan2(x, y): the angle of the point with abscissa y and ordinate x.
    atan2 => atan2;
    /// √(x² + y²) without overflow.
    hypot => hypot;
}

/// Inverse hyperbolic tangent by glibc's formula ½ ln1p(2|x| / (1 − |x|)) with x's sign (std's
/// `atanh` loses ~100 ulp near −1).
#[inline]
#[must_use]
pub fn atanh(x: f64) -> f64 {
    copysign(0.5 * ln_1p(2.0 * abs(x) / (1.0 - abs(x))), x)
}

/// (sin x, cos x).
#[inline]
#[must_use]
pub fn sin_cos(x: f64) -> (f64, f64) {
    #[cfg(feature = "std")]
    return x.sin_cos();
    #[cfg(not(feature = "std"))]
    return libm::sincos(x);
}
