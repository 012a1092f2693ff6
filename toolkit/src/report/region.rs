//! The admissible gain region of eq. (eq_r2_them) for Lemma 2's P and the SDP's P, and its
//! three figures: the k_c2 bound against κ, the admissible ϖ interval against k_c2, and the
//! bound's growth with |k_c1 − k_o2|.

use elsync_gains::bounds::{kc2_bound, varpi_interval};
use elsync_gains::{Constants, Gains, GraphAnalysis};

use super::error::ReportError;
use super::figures::{self, colour, Axis, Band, Figure, LineChart, Marker, Series, Stroke};
use crate::sim::scenario::Scenario;

/// Points per curve.
const SAMPLES: usize = 200;
/// κ range of the plots (κ > 1; the bound grows like κ² beyond it).
pub const KAPPA_RANGE: (f64, f64) = (1.05, 4.0);

/// The two P's and the scenario's gains.
#[derive(Debug, Clone)]
pub struct Region {
    /// (name, constants) for Lemma 2's P (or the corrected P where Lemma 2's Q is not
    /// positive definite), then the SDP's P.
    pub p: [(&'static str, Constants); 2],
    /// The scenario's gain set.
    pub gains: Gains,
    /// z̄₀ = sup‖ż₀‖ of the scenario's leader over its horizon.
    pub zbar0: f64,
}

impl Region {
    /// The constants of both P's; where Lemma 2's P fails (its Q is not positive definite,
    /// as for the counterexample of the gains crate's docs) the corrected P of `a` stands in.
    ///
    /// # Errors
    /// [`ReportError::NoBound`] if neither Lemma 2's nor the corrected P, or the SDP's P,
    /// gives a bound.
    pub fn new(a: &GraphAnalysis, scenario: &Scenario, zbar0: f64) -> Result<Self, ReportError> {
        let optimal = a.optimal.as_ref().and_then(|o| o.constants);
        let corrected = a.corrected.as_ref().and_then(|c| c.constants);
        let first = match (a.lemma2.constants, corrected) {
            (Some(c), _) => ("Lemma 2's P", c),
            (None, Some(c)) => ("corrected P", c),
            (None, None) => {
                return Err(ReportError::NoBound {
                    which: "Lemma 2's P",
                })
            }
        };
        Ok(Region {
            p: [
                first,
                (
                    "optimal P (SDP)",
                    optimal.ok_or(ReportError::NoBound {
                        which: "the SDP's P",
                    })?,
                ),
            ],
            gains: scenario.gains,
            zbar0,
        })
    }

    /// The k_c2 bound with P number `k` at κ (other gains the scenario's).
    #[must_use]
    pub fn bound(&self, k: usize, kappa: f64) -> f64 {
        kc2_bound(&self.p[k].1, kappa, self.gains.kc1, self.gains.ko2)
    }

    /// k_c3 > z̄₀, the other condition of the theorem.
    #[must_use]
    pub fn kc3_holds(&self) -> bool {
        self.gains.kc3 > self.zbar0
    }

    /// Whether the theorem (with the better, optimal P) guarantees (κ, k_c2).
    #[must_use]
    pub fn guaranteed(&self, kappa: f64, kc2: f64) -> bool {
        self.kc3_holds() && kc2 > self.bound(1, kappa)
    }

    /// The three figures.
    ///
    /// # Errors
    /// [`ReportError::Figure`].
    pub fn figures(&self) -> Result<Vec<Figure>, ReportError> {
        Ok(vec![
            self.kappa_figure()?,
            self.varpi_figure()?,
            self.coupling_figure()?,
        ])
    }

    fn chosen(&self) -> String {
        format!(
            "chosen: κ = {:.3}, k_c2 = {}",
            self.gains.kappa,
            figures::label_number(self.gains.kc2)
        )
    }

    fn kappa_figure(&self) -> Result<Figure, ReportError> {
        let kappas = grid(KAPPA_RANGE, SAMPLES);
        let rows: Vec<Vec<f64>> = kappas
            .iter()
            .map(|&k| vec![k, self.bound(0, k), self.bound(1, k)])
            .collect();
        let top = rows.iter().map(|r| r[1]).fold(self.gains.kc2, f64::max) * 1.1;
        let chart = LineChart {
            title: "Lower bound on k_c2 against κ (eq. eq_r2_them)".into(),
            x: Axis::linear("κ of eq. (cd-02) (dimensionless)", KAPPA_RANGE),
            y: Axis::linear("k_c2 lower bound (1/s)", (0.0, top)),
            bands: vec![],
            series: self.curves(&rows),
            markers: vec![Marker {
                label: self.chosen(),
                at: (self.gains.kappa, self.gains.kc2),
            }],
        };
        Ok(Figure {
            id: "fig-bound-kappa",
            caption: format!(
                "The theorem needs k_c2 above the curve (and k_c3 > z̄₀). Minimum over κ at κ* = {:.4} for both P: {:.3} ({}), {:.3} (optimal P). The other gains are the scenario's (k_c1 = {}, k_o2 = {}).",
                elsync_gains::optimal_kappa(),
                self.bound(0, elsync_gains::optimal_kappa()),
                self.p[0].0,
                self.bound(1, elsync_gains::optimal_kappa()),
                figures::label_number(self.gains.kc1),
                figures::label_number(self.gains.ko2),
            ),
            svg: figures::render("fig-bound-kappa", figures::SIZE, |a| figures::line_chart(a, &chart))?,
            data_file: "bound_vs_kappa.csv".into(),
            data: figures::csv(&["kappa", "kc2_bound_lemma2", "kc2_bound_optimal"], &rows),
        })
    }

    /// Lemma-2 solid, optimal dashed, from rows (x, lemma2, optimal).
    fn curves(&self, rows: &[Vec<f64>]) -> Vec<Series> {
        (0..2)
            .map(|k| Series {
                label: self.p[k].0.into(),
                points: rows.iter().map(|r| (r[0], r[k + 1])).collect(),
                colour: colour(k),
                stroke: if k == 0 {
                    Stroke::Solid
                } else {
                    Stroke::Dashed
                },
            })
            .collect()
    }

    fn varpi_figure(&self) -> Result<Figure, ReportError> {
        let hi = 2.5 * self.bound(0, self.gains.kappa).max(self.gains.kc2);
        let kc2s = grid((0.0, hi), SAMPLES);
        let interval =
            |k: usize, kc2: f64| varpi_interval(&self.p[k].1, &Gains { kc2, ..self.gains });
        let mut rows = Vec::new();
        let mut bands: Vec<Band> = (0..2)
            .map(|k| Band {
                label: format!("admissible ϖ, {}", self.p[k].0),
                points: vec![],
                colour: colour(k),
            })
            .collect();
        for &kc2 in &kc2s {
            let mut row = vec![kc2];
            for (k, band) in bands.iter_mut().enumerate() {
                let iv = interval(k, kc2);
                if let Some((lo, up)) = iv {
                    band.points.push((kc2, lo, up));
                }
                let (lo, up) = iv.unwrap_or((f64::NAN, f64::NAN));
                row.extend([lo, up]);
            }
            rows.push(row);
        }
        let top = bands
            .iter()
            .flat_map(|b| b.points.iter().map(|p| p.2))
            .fold(1.0, f64::max)
            * 1.05;
        let chart = LineChart {
            title: format!("Admissible ϖ against k_c2 at κ = {:.3}", self.gains.kappa),
            x: Axis::linear("k_c2 (1/s)", (0.0, hi)),
            y: Axis::linear("ϖ of V_c, eq. (eq_r2_001) (same units as P)", (0.0, top)),
            bands,
            series: vec![],
            markers: vec![Marker {
                label: self.chosen(),
                at: (self.gains.kc2, 0.0),
            }],
        };
        let data: Vec<Vec<f64>> = rows
            .into_iter()
            .filter(|r| r[1..].iter().any(|v| v.is_finite()))
            .collect();
        Ok(Figure {
            id: "fig-varpi",
            caption: "The interval of ϖ with α₁ > 0 and α₂ > 0 is empty below the k_c2 bound and widens linearly above it. ϖ scales with P (P → cP scales both ends), so the two P's are not on a common scale; what matters is where each interval opens. Rows where both are empty are left out of the CSV.".into(),
            svg: figures::render("fig-varpi", figures::SIZE, |a| figures::line_chart(a, &chart))?,
            data_file: "varpi_vs_kc2.csv".into(),
            data: figures::csv(&["kc2", "varpi_low_lemma2", "varpi_high_lemma2", "varpi_low_optimal", "varpi_high_optimal"], &data),
        })
    }

    fn coupling_figure(&self) -> Result<Figure, ReportError> {
        let now = (self.gains.kc1 - self.gains.ko2).abs();
        let cs = grid((0.0, (2.0 * now).max(10.0)), SAMPLES);
        let at = |k: usize, c: f64| {
            kc2_bound(
                &self.p[k].1,
                self.gains.kappa,
                self.gains.ko2 + c,
                self.gains.ko2,
            )
        };
        let rows: Vec<Vec<f64>> = cs.iter().map(|&c| vec![c, at(0, c), at(1, c)]).collect();
        let top = rows.last().map_or(1.0, |r| r[1]) * 1.05;
        let chart = LineChart {
            title: format!(
                "k_c2 bound against |k_c1 − k_o2| at κ = {:.3}",
                self.gains.kappa
            ),
            x: Axis::linear("|k_c1 − k_o2| (1/s)", (0.0, cs[cs.len() - 1])),
            y: Axis::linear("k_c2 lower bound (1/s)", (0.0, top)),
            bands: vec![],
            series: self.curves(&rows),
            markers: vec![Marker {
                label: format!("chosen: |k_c1 − k_o2| = {}", figures::label_number(now)),
                at: (now, at(0, now)),
            }],
        };
        Ok(Figure {
            id: "fig-bound-coupling",
            caption: "The bound grows linearly in |k_c1 − k_o2| with slope (λ̄_P/λ_min(Q))·σ̄(L+B); choosing k_c1 = k_o2 (as the paper does) removes that term.".into(),
            svg: figures::render("fig-bound-coupling", figures::SIZE, |a| figures::line_chart(a, &chart))?,
            data_file: "bound_vs_coupling.csv".into(),
            data: figures::csv(&["abs_kc1_minus_ko2", "kc2_bound_lemma2", "kc2_bound_optimal"], &rows),
        })
    }
}

/// `n` evenly spaced points from `range.0` to `range.1` inclusive.
#[must_use]
pub fn grid(range: (f64, f64), n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| range.0 + (range.1 - range.0) * i as f64 / (n - 1) as f64)
        .collect()
}
