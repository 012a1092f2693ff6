//! Vectorising a point function over numpy's broadcasting rules.
//!
//! Each argument of a model function has a *core* length: 0 for a scalar (`q2`, `g`), n for
//! an n-vector (`q`: 2, `O`: 5). An array argument of shape `(*lead, n)` (or `lead` for a
//! scalar) stands for one value per index of `lead`; the leading shapes of all arguments
//! broadcast as in numpy, and the function runs once per broadcast index.
//!
//! Results are laid out row-major: a scalar gives shape `lead`, an n-vector `(*lead, n)`,
//! and an r×c matrix, which the generated Rust returns column-major (CasADi's order,
//! `m[i + r j] = M_ij`), gives `(*lead, r, c)` with `out[..., i, j] = M_ij`.

use numpy::ndarray::{ArrayD, ArrayViewD, Dimension, IxDyn};

/// A model argument or a shape that does not fit. Raised as `elsync.InputError`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PointsError {
    /// An argument's last dimension is not its core length.
    #[error("{name} must have shape (..., {len}), got {shape:?}")]
    WrongLength {
        /// The argument.
        name: &'static str,
        /// Its core length.
        len: usize,
        /// The shape given.
        shape: Vec<usize>,
    },
    /// Leading shapes that do not broadcast together.
    #[error("the leading dimensions of {names} do not broadcast together: {shapes:?}")]
    NotBroadcastable {
        /// The arguments, comma-separated.
        names: String,
        /// Their leading shapes.
        shapes: Vec<Vec<usize>>,
    },
    /// An argument has more dimensions than a model function takes (numpy 2 allows 64).
    #[error("{name} has {ndim} dimensions; a model function takes at most {MAX_DIMS}")]
    ArgumentDimensions {
        /// The argument.
        name: &'static str,
        /// Its dimensions.
        ndim: usize,
    },
    /// The result would have more dimensions than numpy allows.
    #[error("the result would have {ndim} dimensions (the points' {lead} and the value's); a model function returns at most {MAX_DIMS}")]
    TooManyDimensions {
        /// Its dimensions.
        ndim: usize,
        /// Those of the points.
        lead: usize,
    },
    /// The result, or an argument broadcast to the points, would hold more than
    /// [`MAX_VALUES`] numbers.
    #[error("{shape:?} points would hold more than {MAX_VALUES} numbers (1 GiB); evaluate them in parts")]
    TooLarge {
        /// The points' broadcast shape.
        shape: Vec<usize>,
    },
    /// An input entry is NaN or infinite.
    #[error("{name} is not finite at index {index:?}: {value}")]
    NotFinite {
        /// The argument.
        name: &'static str,
        /// The entry's index in the argument as given.
        index: Vec<usize>,
        /// The entry.
        value: f64,
    },
    /// The function's value at a point is not finite, though every input there is: the
    /// inputs are too large for double precision.
    #[error("the result is not finite at point {index:?}: its inputs there are too large for double precision")]
    NotFiniteResult {
        /// The point's index in the broadcast shape.
        index: Vec<usize>,
    },
}

/// The most dimensions of an argument or a result: numpy 1's limit (numpy 2 allows 64, but
/// rust-numpy's array view asserts 32).
pub const MAX_DIMS: usize = 32;

/// The most numbers a result, or an argument broadcast to the points, may hold: 2²⁷ f64,
/// 1 GiB (a broadcast view of 10¹² points was searched for NaNs for minutes before).
pub const MAX_VALUES: usize = 1 << 27;

/// Shape of one output point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Output {
    /// One number.
    Scalar,
    /// A vector of this length.
    Vector(usize),
    /// A matrix with this many rows and columns, column-major in the Rust result.
    Matrix(usize, usize),
}

impl Output {
    fn len(self) -> usize {
        match self {
            Output::Scalar => 1,
            Output::Vector(n) => n,
            Output::Matrix(r, c) => r * c,
        }
    }

    fn trailing_shape(self) -> Vec<usize> {
        match self {
            Output::Scalar => vec![],
            Output::Vector(n) => vec![n],
            Output::Matrix(r, c) => vec![r, c],
        }
    }

    /// Writes one point's column-major result into row-major `out`.
    fn store(self, result: &[f64], out: &mut [f64]) {
        match self {
            Output::Matrix(r, c) => {
                for i in 0..r {
                    for j in 0..c {
                        out[i * c + j] = result[i + r * j];
                    }
                }
            }
            _ => out.copy_from_slice(result),
        }
    }
}

/// A leading index and the argument's value there.
pub type IndexedValue = (Vec<usize>, Vec<f64>);

/// One argument of a model function: its name, core length and the array given for it.
pub struct Arg<'a> {
    /// The Python parameter name.
    pub name: &'static str,
    /// 0 for a scalar, else the vector length.
    pub len: usize,
    /// The values.
    pub values: ArrayViewD<'a, f64>,
}

impl Arg<'_> {
    fn lead(&self) -> Result<&[usize], PointsError> {
        let shape = self.values.shape();
        if self.len == 0 {
            return Ok(shape);
        }
        match shape.split_last() {
            Some((&last, lead)) if last == self.len => Ok(lead),
            _ => Err(PointsError::WrongLength {
                name: self.name,
                len: self.len,
                shape: shape.to_vec(),
            }),
        }
    }

    /// Each value of the argument as given (before broadcasting), a slice of its core
    /// length, with its leading index.
    ///
    /// # Errors
    /// [`PointsError::WrongLength`] if the last dimension is not the core length.
    pub fn values_with_index(&self) -> Result<Vec<IndexedValue>, PointsError> {
        let lead = self.lead()?.to_vec();
        let flat: Vec<f64> = self.values.iter().copied().collect();
        Ok(flat
            .chunks_exact(self.len.max(1))
            .enumerate()
            .map(|(k, v)| (unravel(k, &lead), v.to_vec()))
            .collect())
    }

    fn check_finite(&self) -> Result<(), PointsError> {
        match self.values.indexed_iter().find(|(_, v)| !v.is_finite()) {
            Some((index, &value)) => Err(PointsError::NotFinite {
                name: self.name,
                index: index.slice().to_vec(),
                value,
            }),
            None => Ok(()),
        }
    }
}

/// The row-major multi-index of flat position `k` in `shape`.
fn unravel(mut k: usize, shape: &[usize]) -> Vec<usize> {
    let mut index = vec![0; shape.len()];
    for (i, &d) in shape.iter().enumerate().rev() {
        index[i] = k % d;
        k /= d;
    }
    index
}

/// The broadcast of the arguments' leading shapes (numpy's rule: align at the right; each
/// dimension equal or 1).
pub fn broadcast_shape(args: &[Arg]) -> Result<Vec<usize>, PointsError> {
    let leads = args.iter().map(Arg::lead).collect::<Result<Vec<_>, _>>()?;
    let ndim = leads.iter().map(|l| l.len()).max().unwrap_or(0);
    let mut shape = vec![1; ndim];
    for lead in &leads {
        let offset = ndim - lead.len();
        for (k, &d) in lead.iter().enumerate() {
            let s = &mut shape[offset + k];
            match (*s, d) {
                (a, b) if a == b || b == 1 => {}
                (1, b) => *s = b,
                _ => {
                    return Err(PointsError::NotBroadcastable {
                        names: args.iter().map(|a| a.name).collect::<Vec<_>>().join(", "),
                        shapes: leads.iter().map(|l| l.to_vec()).collect(),
                    })
                }
            }
        }
    }
    Ok(shape)
}

/// Each argument's values at every broadcast point, row-major: `n_points × max(len, 1)`.
fn flatten(arg: &Arg, lead: &[usize]) -> Vec<f64> {
    let mut full = lead.to_vec();
    if arg.len > 0 {
        full.push(arg.len);
    }
    arg.values
        .broadcast(IxDyn(&full))
        .expect("the broadcast shape of all leads fits each argument")
        .iter()
        .copied()
        .collect()
}

/// The points' broadcast shape ([`broadcast_shape`]) of a result of at most [`MAX_DIMS`]
/// dimensions and [`MAX_VALUES`] numbers (counting each argument's values broadcast to the
/// points), checked before any work.
pub fn checked_shape(args: &[Arg], output: Output) -> Result<Vec<usize>, PointsError> {
    let lead = broadcast_shape(args)?;
    check_size(&lead, args, output)?;
    Ok(lead)
}

fn check_size(lead: &[usize], args: &[Arg], output: Output) -> Result<(), PointsError> {
    let ndim = lead.len() + output.trailing_shape().len();
    if ndim > MAX_DIMS {
        return Err(PointsError::TooManyDimensions {
            ndim,
            lead: lead.len(),
        });
    }
    let width = args
        .iter()
        .map(|a| a.len.max(1))
        .chain([output.len()])
        .max()
        .unwrap_or(1);
    let values = lead
        .iter()
        .try_fold(width, |total, &d| total.checked_mul(d));
    match values {
        Some(v) if v <= MAX_VALUES => Ok(()),
        _ => Err(PointsError::TooLarge {
            shape: lead.to_vec(),
        }),
    }
}

/// Runs `f` at every broadcast point of `args` and gathers the results (module doc).
/// `f` gets one slice per argument (of its core length, or 1 for a scalar) and returns the
/// point's result in the generated code's (column-major) order.
///
/// # Errors
/// [`PointsError`] for a wrong last dimension, leading shapes that do not broadcast, a
/// non-finite input entry, or a non-finite result.
pub fn map_points<F>(args: &[Arg], output: Output, f: F) -> Result<ArrayD<f64>, PointsError>
where
    F: Fn(&[&[f64]]) -> Vec<f64>,
{
    let lead = checked_shape(args, output)?;
    for arg in args {
        arg.check_finite()?;
    }
    let n: usize = lead.iter().product();
    let columns: Vec<(Vec<f64>, usize)> = args
        .iter()
        .map(|a| (flatten(a, &lead), a.len.max(1)))
        .collect();
    let width = output.len();
    let mut data = vec![0.0; n * width];
    for (k, out) in data.chunks_exact_mut(width).enumerate() {
        let point: Vec<&[f64]> = columns
            .iter()
            .map(|(values, len)| &values[k * len..(k + 1) * len])
            .collect();
        let result = f(&point);
        if !result.iter().all(|v| v.is_finite()) {
            return Err(PointsError::NotFiniteResult {
                index: unravel(k, &lead),
            });
        }
        output.store(&result, out);
    }
    let mut shape = lead;
    shape.extend(output.trailing_shape());
    Ok(ArrayD::from_shape_vec(IxDyn(&shape), data).expect("data has the product of the shape"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use numpy::ndarray::{arr1, arr2, Array};

    fn arg<'a>(name: &'static str, len: usize, values: &'a ArrayD<f64>) -> Arg<'a> {
        Arg {
            name,
            len,
            values: values.view(),
        }
    }

    #[test]
    fn leading_shapes_broadcast_like_numpy() {
        let q2 = Array::zeros(IxDyn(&[3, 1]));
        let o = Array::zeros(IxDyn(&[4, 5]));
        let args = [arg("q2", 0, &q2), arg("O", 5, &o)];
        assert_eq!(broadcast_shape(&args).unwrap(), [3, 4]);
        let o = Array::zeros(IxDyn(&[2, 5]));
        let q2 = Array::zeros(IxDyn(&[3]));
        let err = broadcast_shape(&[arg("q2", 0, &q2), arg("O", 5, &o)]).unwrap_err();
        assert_eq!(
            err.to_string(),
            "the leading dimensions of q2, O do not broadcast together: [[3], [2]]"
        );
    }

    #[test]
    fn wrong_core_length_is_named() {
        let o = Array::zeros(IxDyn(&[4]));
        let err = broadcast_shape(&[arg("O", 5, &o)]).unwrap_err();
        assert_eq!(err.to_string(), "O must have shape (..., 5), got [4]");
    }

    #[test]
    fn matrices_come_out_row_major() {
        // f returns the column-major [11, 21, 12, 22] scaled by the scalar argument.
        let x = arr1(&[1.0, 10.0]).into_dyn();
        let out = map_points(&[arg("x", 0, &x)], Output::Matrix(2, 2), |p| {
            [11.0, 21.0, 12.0, 22.0]
                .iter()
                .map(|m| m * p[0][0])
                .collect()
        })
        .unwrap();
        assert_eq!(out.shape(), [2, 2, 2]);
        assert_eq!(out[[1, 0, 1]], 120.0); // M12 of the second point
        assert_eq!(out[[0, 1, 0]], 21.0);
    }

    #[test]
    fn vector_arguments_are_sliced_per_point() {
        let q = arr2(&[[1.0, 2.0], [3.0, 4.0], [5.0, 6.0]]).into_dyn();
        let g = arr1(&[10.0]).into_dyn();
        let out = map_points(&[arg("q", 2, &q), arg("g", 0, &g)], Output::Scalar, |p| {
            vec![p[0][0] * p[1][0] + p[0][1]]
        })
        .unwrap();
        assert_eq!(out.into_raw_vec_and_offset().0, [12.0, 34.0, 56.0]);
    }

    #[test]
    fn a_non_finite_result_is_an_error_with_its_point() {
        let x = arr1(&[1.0, 1e300]).into_dyn();
        let err = map_points(&[arg("x", 0, &x)], Output::Scalar, |p| {
            vec![p[0][0] * p[0][0]]
        })
        .unwrap_err();
        assert_eq!(err, PointsError::NotFiniteResult { index: vec![1] });
    }

    #[test]
    fn non_finite_entry_is_reported_with_its_index() {
        let q = arr2(&[[1.0, 2.0], [3.0, f64::NAN]]).into_dyn();
        let err = map_points(&[arg("q", 2, &q)], Output::Scalar, |_| vec![0.0]).unwrap_err();
        assert_eq!(err.to_string(), "q is not finite at index [1, 1]: NaN");
    }
}
