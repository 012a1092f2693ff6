//! The paper's two-link manipulator model: physical parameters, their validation, and the
//! model functions generated from the CasADi expressions in `symbolic/`.
//!
//! The functions of [`generated`] take $O = [O_1, \dots, O_5]$ (paper, Sec. II-A) as
//! `o: &[f64; 5]`; [`RobotParams::model`] is the validated way to obtain it.

pub use elsync_follower::generated;

use serde::{Deserialize, Serialize};

/// Physical parameters of one two-link arm, in SI units (kg, m, kg m², m/s²).
///
/// `lc1`, `lc2` are the distances from each joint to its link's centre of mass and
/// `j1`, `j2` the links' inertias about their centres of mass. Only positivity is
/// required of `lc1`, `lc2`: a centre of mass beyond the link's far joint (a
/// counterweighted link) is physically possible and keeps $M(q)$ positive definite.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotParams {
    /// Mass of link 1 (kg).
    pub m1: f64,
    /// Mass of link 2 (kg).
    pub m2: f64,
    /// Length of link 1 (m).
    pub l1: f64,
    /// Length of link 2 (m).
    pub l2: f64,
    /// Distance from joint 1 to the centre of mass of link 1 (m).
    pub lc1: f64,
    /// Distance from joint 2 to the centre of mass of link 2 (m).
    pub lc2: f64,
    /// Inertia of link 1 about its centre of mass (kg m²).
    pub j1: f64,
    /// Inertia of link 2 about its centre of mass (kg m²).
    pub j2: f64,
    /// Gravitational acceleration (m/s²).
    pub g: f64,
}

impl RobotParams {
    /// The arm with m1, m2, l1, l2, lc1, lc2, J1, J2 multiplied by `factors` in that order
    /// (g kept): a payload, a tolerance, another model of arm.
    #[must_use]
    pub fn scaled(&self, factors: &[f64; 8]) -> Self {
        let [m1, m2, l1, l2, lc1, lc2, j1, j2] = *factors;
        Self {
            m1: self.m1 * m1,
            m2: self.m2 * m2,
            l1: self.l1 * l1,
            l2: self.l2 * l2,
            lc1: self.lc1 * lc1,
            lc2: self.lc2 * lc2,
            j1: self.j1 * j1,
            j2: self.j2 * j2,
            g: self.g,
        }
    }
}

/// Validated model parameters: $O$ and gravity, with $M(q)$ positive definite for every
/// $q_2$. Obtain them from [`RobotParams::model`] or [`ModelParams::from_o`]
/// (`non_exhaustive`: other crates cannot build one unvalidated).
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct ModelParams {
    /// $O = [O_1, \dots, O_5]$ of the paper (Sec. II-A).
    pub o: [f64; 5],
    /// Gravitational acceleration (m/s²).
    pub g: f64,
}

/// Why parameters do not describe a valid arm.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RobotParamsError {
    /// The parameter `name` is NaN or infinite.
    #[error("parameter {name} is not finite")]
    NotFinite {
        /// The parameter's name (`m1`, ..., `g`, or `O1`, ..., `O5`).
        name: &'static str,
    },
    /// The parameter `name` must be positive but is `value`.
    #[error("parameter {name} = {value} must be positive")]
    NotPositive {
        /// The parameter's name.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// $M(q)$ is not positive definite for some $q_2$: `condition` is the violated one.
    #[error("M(q) is not positive definite for every q2: {condition}")]
    InertiaNotPositiveDefinite {
        /// The violated condition, with the values of both sides.
        condition: String,
    },
}

impl RobotParams {
    /// The robots of the paper's Section V:
    /// $[m_1, m_2, l_1, l_2, l_{c1}, l_{c2}, J_1, J_2, g]
    /// = [0.5, 0.4, 0.4, 0.3, 0.2, 0.15, 0.0067, 0.003, 9.8]$.
    pub fn paper() -> Self {
        Self {
            m1: 0.5,
            m2: 0.4,
            l1: 0.4,
            l2: 0.3,
            lc1: 0.2,
            lc2: 0.15,
            j1: 0.0067,
            j2: 0.003,
            g: 9.8,
        }
    }

    /// The parameters in the generated code's order `[m1, m2, l1, l2, lc1, lc2, J1, J2, g]`.
    pub fn as_array(&self) -> [f64; 9] {
        [
            self.m1, self.m2, self.l1, self.l2, self.lc1, self.lc2, self.j1, self.j2, self.g,
        ]
    }

    /// $O$ and $g$ after checking that every parameter is finite and positive and that
    /// $M(q)$ is positive definite for every $q_2$ (see [`ModelParams::from_o`]).
    ///
    /// ```
    /// use elsync::model::{generated, RobotParams, RobotParamsError};
    /// let p = RobotParams::paper().model()?;
    /// let m = generated::mass_matrix(0.3, &p.o); // column-major M(q)
    /// assert!(m[0] > 0.0 && generated::mass_det(0.3, &p.o) > 0.0);
    /// let bad = RobotParams { m2: -0.4, ..RobotParams::paper() };
    /// assert!(matches!(bad.model(), Err(RobotParamsError::NotPositive { name: "m2", .. })));
    /// # Ok::<(), RobotParamsError>(())
    /// ```
    pub fn model(&self) -> Result<ModelParams, RobotParamsError> {
        const NAMES: [&str; 9] = ["m1", "m2", "l1", "l2", "lc1", "lc2", "j1", "j2", "g"];
        let values = self.as_array();
        for (name, value) in NAMES.into_iter().zip(values) {
            positive(name, value)?;
        }
        ModelParams::from_o(generated::o_from_physical(&values), self.g)
    }
}

impl ModelParams {
    /// Validates $O$ and $g$: all finite, $g > 0$, and $M(q)$ positive definite for every
    /// $q_2$, which holds exactly when
    /// $$O_3 > 0 \quad\text{and}\quad O_3 (O_1 - O_3) > O_2^2 .$$
    /// Why: $M_{22} = O_3$ and $|M| = O_1 O_3 - O_3^2 - O_2^2 \cos^2 q_2$, whose minimum over
    /// $q_2$ is $O_3 (O_1 - O_3) - O_2^2$ (at $\cos^2 q_2 = 1$); a symmetric 2x2 matrix is
    /// positive definite iff a diagonal entry and the determinant are positive (eq. (equ01)).
    pub fn from_o(o: [f64; 5], g: f64) -> Result<Self, RobotParamsError> {
        const NAMES: [&str; 5] = ["O1", "O2", "O3", "O4", "O5"];
        for (name, value) in NAMES.into_iter().zip(o) {
            finite(name, value)?;
        }
        positive("g", g)?;
        let [o1, o2, o3, ..] = o;
        if o3 <= 0.0 {
            return Err(RobotParamsError::InertiaNotPositiveDefinite {
                condition: format!("O3 > 0 fails: O3 = {o3}"),
            });
        }
        let (lhs, rhs) = (o3 * (o1 - o3), o2 * o2);
        if lhs <= rhs {
            return Err(RobotParamsError::InertiaNotPositiveDefinite {
                condition: format!("O3 (O1 - O3) > O2^2 fails: {lhs} <= {rhs}"),
            });
        }
        Ok(Self { o, g })
    }
}

fn finite(name: &'static str, value: f64) -> Result<(), RobotParamsError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(RobotParamsError::NotFinite { name })
    }
}

fn positive(name: &'static str, value: f64) -> Result<(), RobotParamsError> {
    finite(name, value)?;
    if value > 0.0 {
        Ok(())
    } else {
        Err(RobotParamsError::NotPositive { name, value })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_robot_gives_the_papers_o() {
        let p = RobotParams::paper().model().unwrap();
        // O by hand from Sec. V's values; 1e-15 relative covers the few roundings of each sum.
        let expected = [0.1027, 0.024, 0.012, 0.26, 0.06];
        for (got, want) in p.o.iter().zip(expected) {
            assert!((got - want).abs() <= 1e-15 * want, "{got} vs {want}");
        }
        assert_eq!(p.g, 9.8);
    }

    #[test]
    fn non_finite_parameter_is_named() {
        let r = RobotParams {
            lc2: f64::NAN,
            ..RobotParams::paper()
        };
        assert_eq!(r.model(), Err(RobotParamsError::NotFinite { name: "lc2" }));
        let e = ModelParams::from_o([0.1, 0.01, f64::INFINITY, 0.1, 0.1], 9.8);
        assert_eq!(e, Err(RobotParamsError::NotFinite { name: "O3" }));
    }

    #[test]
    fn non_positive_parameter_is_named() {
        let r = RobotParams {
            j1: 0.0,
            ..RobotParams::paper()
        };
        let e = RobotParamsError::NotPositive {
            name: "j1",
            value: 0.0,
        };
        assert_eq!(r.model(), Err(e));
        let r = RobotParams {
            g: -9.8,
            ..RobotParams::paper()
        };
        assert!(matches!(
            r.model(),
            Err(RobotParamsError::NotPositive { name: "g", .. })
        ));
    }

    #[test]
    fn o3_not_positive_is_indefinite() {
        let e = ModelParams::from_o([1.0, 0.1, 0.0, 0.1, 0.1], 9.8).unwrap_err();
        let RobotParamsError::InertiaNotPositiveDefinite { condition } = e else {
            panic!("wrong error {e:?}");
        };
        assert!(condition.starts_with("O3 > 0"), "{condition}");
    }

    #[test]
    fn determinant_condition_is_exact() {
        // O3 (O1 - O3) = 0.25 (1.25 - 0.25) = 0.25 = O2^2, all exact in binary: rejected.
        let at_bound = ModelParams::from_o([1.25, 0.5, 0.25, 0.1, 0.1], 9.8);
        let Err(RobotParamsError::InertiaNotPositiveDefinite { condition }) = at_bound else {
            panic!("accepted O2^2 >= O3 (O1 - O3): {at_bound:?}");
        };
        assert!(condition.starts_with("O3 (O1 - O3) > O2^2"), "{condition}");
        assert!(ModelParams::from_o([1.0, 0.43, 0.25, 0.1, 0.1], 9.8).is_ok());
    }

    #[test]
    fn accepted_o_has_positive_definite_m_on_a_grid() {
        // Near the bound: O3 (O1 - O3) - O2^2 = 0.1875 - 0.1849 > 0, so |M| > 0 at every q2.
        let p = ModelParams::from_o([1.0, 0.43, 0.25, 0.1, 0.1], 9.8).unwrap();
        for k in 0..=1000 {
            let q2 = -std::f64::consts::PI + k as f64 * std::f64::consts::TAU / 1000.0;
            assert!(generated::mass_det(q2, &p.o) > 0.0);
            assert!(generated::mass_matrix(q2, &p.o)[3] > 0.0);
        }
    }

    #[test]
    fn robot_params_round_trip_through_json() {
        let r = RobotParams::paper();
        let text = serde_json::to_string(&r).unwrap();
        assert!(text.contains("\"lc1\":0.2"), "{text}");
        assert_eq!(serde_json::from_str::<RobotParams>(&text).unwrap(), r);
        let unknown = text.replace("\"g\"", "\"gravity\"");
        assert!(serde_json::from_str::<RobotParams>(&unknown).is_err());
    }
}
