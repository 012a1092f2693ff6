//! `elsync.model`: every generated model function of `elsync::model::generated`, vectorised
//! over numpy arrays of points (see [`crate::points`] for shapes and the matrix layout).
//!
//! Parameters are checked before anything is evaluated, so no NaN comes out: every entry
//! finite; each `O` row with $M(q)$ positive definite for every $q_2$
//! ([`ModelParams::from_o`]); `g` positive; each `phys` row a valid robot
//! ([`RobotParams::model`]).

use elsync::model::{generated, ModelParams, RobotParams, RobotParamsError};
use numpy::ndarray::ArrayD;
use numpy::{AllowTypeChange, IntoPyArray, PyArrayDyn, PyArrayLikeDyn};
use pyo3::prelude::*;

use crate::points::{broadcast_shape, map_points, Arg, Output, PointsError};

/// Bad input to a model function. Raised as `elsync.InputError`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ModelError {
    /// Shapes that do not fit, or a non-finite entry.
    #[error(transparent)]
    Points(#[from] PointsError),
    /// A parameter row (`O`, `g` or `phys`) that does not describe a valid arm.
    #[error("{name}{}: {error}", at(index))]
    Parameters {
        /// The argument.
        name: &'static str,
        /// The row's leading index in the argument as given (empty for a single row).
        index: Vec<usize>,
        /// What is wrong with it.
        error: RobotParamsError,
    },
}

fn at(index: &[usize]) -> String {
    match index.is_empty() {
        true => String::new(),
        false => format!(" at index {index:?}"),
    }
}

/// Checks `O`, `g` and `phys` as the module doc says; other arguments pass.
fn check_parameters(arg: &Arg) -> Result<(), ModelError> {
    let check: fn(&[f64]) -> Result<(), RobotParamsError> = match arg.name {
        // Gravity does not enter the check of O; 1.0 only satisfies from_o's g > 0.
        "O" => |o| ModelParams::from_o(fixed(o), 1.0).map(drop),
        "g" => |g| positive_gravity(g[0]),
        "phys" => |p| robot(fixed(p)).model().map(drop),
        _ => return Ok(()),
    };
    for (index, value) in arg.values_with_index()? {
        check(&value).map_err(|error| ModelError::Parameters {
            name: arg.name,
            index,
            error,
        })?;
    }
    Ok(())
}

fn positive_gravity(g: f64) -> Result<(), RobotParamsError> {
    match g {
        g if !g.is_finite() => Err(RobotParamsError::NotFinite { name: "g" }),
        g if g <= 0.0 => Err(RobotParamsError::NotPositive {
            name: "g",
            value: g,
        }),
        _ => Ok(()),
    }
}

/// [m1, m2, l1, l2, lc1, lc2, J1, J2, g] as [`RobotParams`] (the order of `as_array`).
fn robot(p: [f64; 9]) -> RobotParams {
    let [m1, m2, l1, l2, lc1, lc2, j1, j2, g] = p;
    RobotParams {
        m1,
        m2,
        l1,
        l2,
        lc1,
        lc2,
        j1,
        j2,
        g,
    }
}

/// A point's slice as the fixed-size array the generated function takes.
fn fixed<const N: usize>(values: &[f64]) -> [f64; N] {
    values
        .try_into()
        .expect("map_points hands each argument its core length")
}

/// Checks the arguments and evaluates `f` at every broadcast point.
fn evaluate<F>(args: &[Arg], output: Output, f: F) -> Result<ArrayD<f64>, ModelError>
where
    F: Fn(&[&[f64]]) -> Vec<f64>,
{
    broadcast_shape(args)?;
    for arg in args {
        check_parameters(arg)?;
    }
    Ok(map_points(args, output, f)?)
}

/// A generated function's result as the flat column-major list of its entries.
trait Entries {
    fn entries(self) -> Vec<f64>;
}

impl Entries for f64 {
    fn entries(self) -> Vec<f64> {
        vec![self]
    }
}

impl<const N: usize> Entries for [f64; N] {
    fn entries(self) -> Vec<f64> {
        self.to_vec()
    }
}

/// Defines the Python function `$name($arg, ...)` evaluating `generated::$name` at every
/// point; each `$arg: $len` is the argument's core length (0 for a scalar), and `$call`
/// maps the point's slices `$p` to the generated function's arguments.
macro_rules! model_function {
    ($(#[doc = $doc:literal])* $name:ident($($arg:ident: $len:literal),*) -> $out:expr,
     |$p:ident| $call:expr) => {
        $(#[doc = $doc])*
        #[pyfunction]
        #[allow(non_snake_case)]
        fn $name<'py>(
            py: Python<'py>,
            $($arg: PyArrayLikeDyn<'py, f64, AllowTypeChange>),*
        ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
            let args = [$(Arg { name: stringify!($arg), len: $len, values: $arg.as_array() }),*];
            let values = evaluate(&args, $out, |$p: &[&[f64]]| $call.entries())?;
            Ok(values.into_pyarray(py))
        }
    };
}

const M2: Output = Output::Matrix(2, 2);
const V2: Output = Output::Vector(2);
const S: Output = Output::Scalar;

model_function! {
    /// O = [O1..O5] (Sec. II-A) from phys = [m1, m2, l1, l2, lc1, lc2, J1, J2, g], shape
    /// (..., 9) -> (..., 5).
    o_from_physical(phys: 9) -> Output::Vector(5), |p| generated::o_from_physical(&fixed(p[0]))
}
model_function! {
    /// M(q), eq. (equ01): q2 (...), O (..., 5) -> (..., 2, 2) with M[..., i, j] = M_ij.
    mass_matrix(q2: 0, O: 5) -> M2, |p| generated::mass_matrix(p[0][0], &fixed(p[1]))
}
model_function! {
    /// M(q)^-1: q2 (...), O (..., 5) -> (..., 2, 2).
    mass_matrix_inv(q2: 0, O: 5) -> M2, |p| generated::mass_matrix_inv(p[0][0], &fixed(p[1]))
}
model_function! {
    /// |M(q)|: q2 (...), O (..., 5) -> (...).
    mass_det(q2: 0, O: 5) -> S, |p| generated::mass_det(p[0][0], &fixed(p[1]))
}
model_function! {
    /// G(q), eq. (equ01): q (..., 2), O (..., 5), g (...) -> (..., 2).
    gravity(q: 2, O: 5, g: 0) -> V2, |p| generated::gravity(&fixed(p[0]), &fixed(p[1]), p[2][0])
}
model_function! {
    /// C(q, q̇) q̇, eq. (equ01): q2 (...), qd (..., 2), O (..., 5) -> (..., 2).
    coriolis_qd(q2: 0, qd: 2, O: 5) -> V2,
    |p| generated::coriolis_qd(p[0][0], &fixed(p[1]), &fixed(p[2]))
}
model_function! {
    /// T(q), eq. (equaa-100): q2 (...), O (..., 5) -> (..., 2, 2).
    transform(q2: 0, O: 5) -> M2, |p| generated::transform(p[0][0], &fixed(p[1]))
}
model_function! {
    /// A(q) = T(q)^-1 as printed in the errata's eq. (10): q2 (...), O (..., 5) -> (..., 2, 2).
    a_matrix(q2: 0, O: 5) -> M2, |p| generated::a_matrix(p[0][0], &fixed(p[1]))
}
model_function! {
    /// D(q), eq. (equ14): q2 (...), O (..., 5) -> (..., 2, 2).
    d_matrix(q2: 0, O: 5) -> M2, |p| generated::d_matrix(p[0][0], &fixed(p[1]))
}
model_function! {
    /// D(q)^-1: q2 (...), O (..., 5) -> (..., 2, 2).
    d_matrix_inv(q2: 0, O: 5) -> M2, |p| generated::d_matrix_inv(p[0][0], &fixed(p[1]))
}
model_function! {
    /// δ(q2), eq. (equ2a-1): q2 (...), O (..., 5) -> (...).
    delta(q2: 0, O: 5) -> S, |p| generated::delta(p[0][0], &fixed(p[1]))
}
model_function! {
    /// f(q, z) = [0, δ(q2) z1²], eq. (equ14): q2 (...), z (..., 2), O (..., 5) -> (..., 2).
    f_vector(q2: 0, z: 2, O: 5) -> V2,
    |p| generated::f_vector(p[0][0], &fixed(p[1]), &fixed(p[2]))
}
model_function! {
    /// T22 = sqrt(|M| / M11), eq. (equ12): q2 (...), O (..., 5) -> (...).
    t22(q2: 0, O: 5) -> S, |p| generated::t22(p[0][0], &fixed(p[1]))
}
model_function! {
    /// ∫_0^q2 M12(s) ds = O3 q2 + O2 sin q2: q2 (...), O (..., 5) -> (...).
    int_m12(q2: 0, O: 5) -> S, |p| generated::int_m12(p[0][0], &fixed(p[1]))
}
model_function! {
    /// q̈ = M^-1 (τ − C q̇ − G), eq. (equ01): q, qd, tau (..., 2), O (..., 5), g (...)
    /// -> (..., 2).
    forward_dynamics(q: 2, qd: 2, tau: 2, O: 5, g: 0) -> V2,
    |p| generated::forward_dynamics(&fixed(p[0]), &fixed(p[1]), &fixed(p[2]), &fixed(p[3]), p[4][0])
}
model_function! {
    /// ∂q̈/∂(q, q̇) of forward_dynamics: q, qd, tau (..., 2), O (..., 5), g (...)
    /// -> (..., 2, 4) with J[..., i, j] = ∂q̈_i/∂x_j, x = (q1, q2, q̇1, q̇2).
    forward_dynamics_jac(q: 2, qd: 2, tau: 2, O: 5, g: 0) -> Output::Matrix(2, 4),
    |p| generated::forward_dynamics_jac(
        &fixed(p[0]), &fixed(p[1]), &fixed(p[2]), &fixed(p[3]), p[4][0]
    )
}
model_function! {
    /// z = T(q) q̇, eq. (equ02): q2 (...), qd (..., 2), O (..., 5) -> (..., 2).
    z_from_qd(q2: 0, qd: 2, O: 5) -> V2,
    |p| generated::z_from_qd(p[0][0], &fixed(p[1]), &fixed(p[2]))
}
model_function! {
    /// ż = Ṫ q̇ + T q̈: q2 (...), qd, qdd (..., 2), O (..., 5) -> (..., 2).
    z_dot(q2: 0, qd: 2, qdd: 2, O: 5) -> V2,
    |p| generated::z_dot(p[0][0], &fixed(p[1]), &fixed(p[2]), &fixed(p[3]))
}
model_function! {
    /// [q̈1, q̈2, M11(q2) q̇1]: forward_dynamics and the path rate of the errata's x1, sharing
    /// the trigonometric terms: q, qd, tau (..., 2), O (..., 5), g (...) -> (..., 3).
    plant_rates(q: 2, qd: 2, tau: 2, O: 5, g: 0) -> Output::Vector(3),
    |p| generated::plant_rates(&fixed(p[0]), &fixed(p[1]), &fixed(p[2]), &fixed(p[3]), p[4][0])
}
model_function! {
    /// [∫_0^q2 M12, δ(q2), D21(q2), D22(q2), G1(q), G2(q)], sharing the trigonometric terms:
    /// q (..., 2), O (..., 5), g (...) -> (..., 6).
    controller_terms(q: 2, O: 5, g: 0) -> Output::Vector(6),
    |p| generated::controller_terms(&fixed(p[0]), &fixed(p[1]), p[2][0])
}
model_function! {
    /// ½ q̇ᵀ M q̇ + g (O4 sin q1 + O5 sin(q1 + q2)): q, qd (..., 2), O (..., 5), g (...)
    /// -> (...).
    energy(q: 2, qd: 2, O: 5, g: 0) -> S,
    |p| generated::energy(&fixed(p[0]), &fixed(p[1]), &fixed(p[2]), p[3][0])
}

/// The submodule `elsync.model` with every function above.
pub fn module(py: Python<'_>) -> PyResult<Bound<'_, PyModule>> {
    let m = PyModule::new(py, "model")?;
    m.add_function(wrap_pyfunction!(o_from_physical, &m)?)?;
    m.add_function(wrap_pyfunction!(mass_matrix, &m)?)?;
    m.add_function(wrap_pyfunction!(mass_matrix_inv, &m)?)?;
    m.add_function(wrap_pyfunction!(mass_det, &m)?)?;
    m.add_function(wrap_pyfunction!(gravity, &m)?)?;
    m.add_function(wrap_pyfunction!(coriolis_qd, &m)?)?;
    m.add_function(wrap_pyfunction!(transform, &m)?)?;
    m.add_function(wrap_pyfunction!(a_matrix, &m)?)?;
    m.add_function(wrap_pyfunction!(d_matrix, &m)?)?;
    m.add_function(wrap_pyfunction!(d_matrix_inv, &m)?)?;
    m.add_function(wrap_pyfunction!(delta, &m)?)?;
    m.add_function(wrap_pyfunction!(f_vector, &m)?)?;
    m.add_function(wrap_pyfunction!(t22, &m)?)?;
    m.add_function(wrap_pyfunction!(int_m12, &m)?)?;
    m.add_function(wrap_pyfunction!(forward_dynamics, &m)?)?;
    m.add_function(wrap_pyfunction!(forward_dynamics_jac, &m)?)?;
    m.add_function(wrap_pyfunction!(z_from_qd, &m)?)?;
    m.add_function(wrap_pyfunction!(z_dot, &m)?)?;
    m.add_function(wrap_pyfunction!(plant_rates, &m)?)?;
    m.add_function(wrap_pyfunction!(controller_terms, &m)?)?;
    m.add_function(wrap_pyfunction!(energy, &m)?)?;
    Ok(m)
}

#[cfg(test)]
mod tests {
    use super::*;
    use numpy::ndarray::{arr1, arr2};

    #[test]
    fn indefinite_o_row_is_named_with_its_index() {
        let paper = RobotParams::paper().model().unwrap().o;
        let o = arr2(&[paper, [1.0, 0.1, 0.0, 0.1, 0.1]]).into_dyn();
        let q2 = arr1(&[0.3]).into_dyn();
        let args = [
            Arg {
                name: "q2",
                len: 0,
                values: q2.view(),
            },
            Arg {
                name: "O",
                len: 5,
                values: o.view(),
            },
        ];
        let err = evaluate(&args, S, |_| unreachable!()).unwrap_err();
        assert_eq!(
            err.to_string(),
            "O at index [1]: M(q) is not positive definite for every q2: O3 > 0 fails: O3 = 0"
        );
    }

    #[test]
    fn non_positive_gravity_is_rejected() {
        let g = arr1(&[9.8, -1.0]).into_dyn();
        let args = [Arg {
            name: "g",
            len: 0,
            values: g.view(),
        }];
        let err = evaluate(&args, S, |_| unreachable!()).unwrap_err();
        assert_eq!(
            err.to_string(),
            "g at index [1]: parameter g = -1 must be positive"
        );
    }

    #[test]
    fn robot_keeps_the_generated_order() {
        let r = RobotParams::paper();
        assert_eq!(robot(r.as_array()), r);
    }
}
