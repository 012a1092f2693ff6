//! The plant alone: energy conservation and RK4's order.

use elsync::integrate::{rk4, OdeSystem};
use elsync::model::{generated, RobotParams};
use elsync::sim::plant::{Plant, PlantState};

/// One free arm with τ = `gravity_compensation`·G(q) (1: τ = G, 0: τ = 0).
struct Free {
    plant: Plant,
    gravity_compensation: f64,
}

impl OdeSystem for Free {
    fn dim(&self) -> usize {
        4
    }
    fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) {
        let s = PlantState {
            q: [y[0], y[1]],
            qd: [y[2], y[3]],
        };
        let g = self.plant.gravity(&s.q);
        let tau = [
            self.gravity_compensation * g[0],
            self.gravity_compensation * g[1],
        ];
        let a = self.plant.rates(&s, &tau).qdd;
        dy.copy_from_slice(&[s.qd[0], s.qd[1], a[0], a[1]]);
    }
}

fn plant() -> Plant {
    Plant {
        model: RobotParams::paper().model().unwrap(),
    }
}

fn run(comp: f64, dt: f64, t1: f64) -> Vec<[f64; 4]> {
    let mut sys = Free {
        plant: plant(),
        gravity_compensation: comp,
    };
    let mut y = vec![0.5, 1.0, 1.0, -0.5];
    let mut out = vec![];
    rk4::integrate(&mut sys, &mut y, 0.0, t1, dt, |_, _, y: &[f64]| {
        out.push([y[0], y[1], y[2], y[3]]);
        Ok::<(), ()>(())
    })
    .unwrap();
    out
}

/// With τ = G gravity is cancelled and M q̈ + C q̇ = 0: by the skew symmetry of Ṁ − 2C the
/// kinetic energy ½ q̇ᵀMq̇ is constant. (The *total* energy is constant for τ = 0; both are
/// checked.) RK4 with dt = 1e-4 has a local error ~dt⁵ ≈ 1e-20 per step, so over 10⁵ steps
/// the drift must stay below 1e-9 relative.
#[test]
fn energy_is_conserved_without_control() {
    let model = plant().model;
    let kinetic = |y: &[f64; 4]| {
        generated::energy(&[y[0], y[1]], &[y[2], y[3]], &model.o, model.g)
            - generated::energy(&[y[0], y[1]], &[0.0, 0.0], &model.o, model.g)
    };
    let total = |y: &[f64; 4]| generated::energy(&[y[0], y[1]], &[y[2], y[3]], &model.o, model.g);
    for (comp, energy) in [(1.0, &kinetic as &dyn Fn(&[f64; 4]) -> f64), (0.0, &total)] {
        let traj = run(comp, 1e-4, 10.0);
        let e0 = energy(&[0.5, 1.0, 1.0, -0.5]);
        let drift = traj
            .iter()
            .map(|y| (energy(y) - e0).abs())
            .fold(0.0, f64::max)
            / e0.abs();
        assert!(drift <= 1e-9, "τ = {comp}·G: relative drift {drift:e}");
        // The motion is not trivial: the arm moved.
        assert!((traj.last().unwrap()[1] - 1.0).abs() > 0.1);
    }
}

/// Classical RK4 is fourth order: halving dt divides the global error by ≈ 16. The arm with
/// τ = G (free, gravity cancelled: integrable, so errors grow mildly; with τ = 0 the double
/// pendulum is chaotic and errors are not in the asymptotic regime). Errors at t = 2 s for
/// dt = 0.02, 0.01, 0.005 against dt = 0.0003125 (measured ≈ 1e-7, 7e-9, 4e-10; the
/// reference's own error ~1e-13); the ratios must lie in [14, 18].
#[test]
fn rk4_is_fourth_order() {
    let reference = *run(1.0, 0.0003125, 2.0).last().unwrap();
    let err = |dt: f64| {
        let y = *run(1.0, dt, 2.0).last().unwrap();
        (0..4)
            .map(|k| (y[k] - reference[k]).powi(2))
            .sum::<f64>()
            .sqrt()
    };
    let (e1, e2, e3) = (err(0.02), err(0.01), err(0.005));
    for ratio in [e1 / e2, e2 / e3] {
        assert!(
            (14.0..=18.0).contains(&ratio),
            "ratios {} {}",
            e1 / e2,
            e2 / e3
        );
    }
}
