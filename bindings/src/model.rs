//! `elsync.model`: every generated model function of `elsync::model::generated`, vectorised
//! over numpy arrays of points (see [`crate::points`] for shapes and the matrix layout): the
//! checks and the wrapper macro here, its invocations in the emitted `model_table`.
//!
//! Parameters are checked before anything is evaluated, so no NaN comes out: every entry
//! finite; each `O` row with $M(q)$ positive definite for every $q_2$
//! ([`ModelParams::from_o`]); `g` positive; each `phys` row a valid robot
//! ([`RobotParams::model`]).

use elsync::model::{ModelParams, RobotParams, RobotParamsError};
use numpy::ndarray::ArrayD;
use numpy::{PyArrayDyn, PyArrayMethods, PyReadonlyArrayDyn, PyUntypedArrayMethods};
use pyo3::prelude::*;

use crate::points::{checked_shape, map_points, Arg, Output, PointsError};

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
pub(crate) fn fixed<const N: usize>(values: &[f64]) -> [f64; N] {
    values
        .try_into()
        .expect("map_points hands each argument its core length")
}

/// An argument as numpy converted it, in a form whose ndarray view reads what numpy shows,
/// checked before the view is taken: more than [`crate::points::MAX_DIMS`] dimensions is an
/// error (rust-numpy's view asserts 32, and numpy 2 allows 64: a `PanicException`), and an
/// array whose strides are no multiple of 8 bytes or whose data is not aligned to 8 (from
/// `as_strided` or `frombuffer`) is copied (the view divides the strides by 8 and would read
/// other numbers than numpy's).
///
/// # Errors
/// [`PointsError::ArgumentDimensions`], or what numpy raises copying it.
pub(crate) fn well_formed<'py>(
    name: &'static str,
    array: &PyReadonlyArrayDyn<'py, f64>,
) -> PyResult<PyReadonlyArrayDyn<'py, f64>> {
    let ndim = array.ndim();
    if ndim > crate::points::MAX_DIMS {
        return Err(ModelError::from(PointsError::ArgumentDimensions { name, ndim }).into());
    }
    let size = std::mem::size_of::<f64>();
    let odd = array
        .strides()
        .iter()
        .any(|s| !s.unsigned_abs().is_multiple_of(size))
        || !(array.data() as usize).is_multiple_of(std::mem::align_of::<f64>());
    match odd {
        false => Ok(array.clone()),
        true => Ok(array
            .call_method0("copy")?
            .cast_into::<PyArrayDyn<f64>>()?
            .readonly()),
    }
}

/// Checks the arguments and evaluates `f` at every broadcast point.
pub(crate) fn evaluate<F>(args: &[Arg], output: Output, f: F) -> Result<ArrayD<f64>, ModelError>
where
    F: Fn(&[&[f64]]) -> Vec<f64>,
{
    checked_shape(args, output)?;
    for arg in args {
        check_parameters(arg)?;
    }
    Ok(map_points(args, output, f)?)
}

/// A generated function's result as the flat column-major list of its entries.
pub(crate) trait Entries {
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
/// maps the point's slices `$p` to the generated function's arguments. Its invocations, one
/// per generated function, are emitted into `model_table`.
macro_rules! model_function {
    ($(#[doc = $doc:literal])* $name:ident($($arg:ident: $len:literal),*) -> $out:expr,
     |$p:ident| $call:expr) => {
        $(#[doc = $doc])*
        #[::pyo3::pyfunction]
        #[allow(non_snake_case)]
        fn $name<'py>(
            py: ::pyo3::Python<'py>,
            $($arg: ::numpy::PyArrayLikeDyn<'py, f64, ::numpy::AllowTypeChange>),*
        ) -> ::pyo3::PyResult<::pyo3::Bound<'py, ::numpy::PyArrayDyn<f64>>> {
            $(let $arg = $crate::model::well_formed(stringify!($arg), &$arg)?;)*
            let args = [$($crate::points::Arg {
                name: stringify!($arg),
                len: $len,
                values: $arg.as_array(),
            }),*];
            let values = $crate::model::evaluate(&args, $out, |$p: &[&[f64]]| {
                $crate::model::Entries::entries($call)
            })?;
            Ok(::numpy::IntoPyArray::into_pyarray(values, py))
        }
    };
}
pub(crate) use model_function;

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
        let err = evaluate(&args, Output::Scalar, |_| unreachable!()).unwrap_err();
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
        let err = evaluate(&args, Output::Scalar, |_| unreachable!()).unwrap_err();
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
