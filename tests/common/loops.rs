//! The feedback loop of a scenario as one matrix built here from A, B, C, F
//! and K (the paper's equations, independent of the core's structured and
//! balanced forms), for the suites that check the loop's spectrum and its
//! simulation against dense computations.

use beam_observer::Model;
use beam_observer::model::galerkin::Galerkin;
use beam_observer::report::Analysis;
use nalgebra::DMatrix;

pub fn matrix(rows: &[Vec<f64>]) -> DMatrix<f64> {
    DMatrix::from_fn(rows.len(), rows[0].len(), |i, j| rows[i][j])
}

/// The plant of `plant_modes` modes (damped as the scenario says), the
/// observer's F and the gain K of a scenario (0 without feedback).
pub struct Loop {
    pub plant: Galerkin,
    pub n: usize,
    pub f: DMatrix<f64>,
    pub k: DMatrix<f64>,
}

impl Loop {
    pub fn of(json: &str, analysis: &Analysis) -> Loop {
        let s = super::scenario(json);
        let plant_modes = s.simulation.as_ref().map_or(s.modes, |sim| sim.plant_modes);
        let model = Model::new(&s.beam, plant_modes);
        let plant = Galerkin::new(&model.modes, s.beam.l0, &s.sensors, &s.actuators).damped(&s.beam.damping);
        // without feedback, K = 0
        let k = analysis.control.as_ref().map_or_else(|| DMatrix::zeros(plant.inputs(), 2 * s.modes), |control| matrix(&control.K));
        Loop { plant, n: s.modes, f: matrix(&analysis.observer.F), k }
    }

    pub fn omega(&self) -> Vec<f64> {
        self.plant.lambda.iter().map(|l| l.sqrt()).collect()
    }

    /// A, B, C of the first `modes` modes in model coordinates (A with
    /// -d_j in each p row's diagonal).
    pub fn abc(&self, modes: usize) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
        let p = &self.plant;
        let a = DMatrix::from_fn(2 * modes, 2 * modes, |i, j| {
            if i % 2 == 0 && j == i + 1 {
                1.0
            } else if i % 2 == 1 && j + 1 == i {
                -p.lambda[i / 2]
            } else if i % 2 == 1 && j == i {
                -p.damping[i / 2]
            } else {
                0.0
            }
        });
        let b = DMatrix::from_fn(2 * modes, p.inputs(), |i, u| if i % 2 == 1 { p.b[(i / 2, u)] } else { 0.0 });
        let c = DMatrix::from_fn(p.sensors(), 2 * modes, |s, j| if j % 2 == 0 { p.c[(j / 2, s)] } else { 0.0 });
        (a, b, c)
    }

    /// [z; z_hat]' = [[A_P, -B_P K], [F C_P, A_N - B_N K - F C_N]] [z; z_hat]
    pub fn matrix(&self) -> DMatrix<f64> {
        let total = self.plant.modes();
        let (ap, bp, cp) = self.abc(total);
        let (an, bn, cn) = self.abc(self.n);
        let (np, nn) = (2 * total, 2 * self.n);
        let mut m = DMatrix::zeros(np + nn, np + nn);
        m.view_mut((0, 0), (np, np)).copy_from(&ap);
        m.view_mut((0, np), (np, nn)).copy_from(&(-&bp * &self.k));
        m.view_mut((np, 0), (nn, np)).copy_from(&(&self.f * &cp));
        m.view_mut((np, np), (nn, nn)).copy_from(&(&an - &bn * &self.k - &self.f * &cn));
        m
    }

    /// The loop with the force's exosystem appended: two states (A sin, A
    /// cos) of a sine of `omega`, one (its amplitude) of a step for None;
    /// the force drives every plant mode and the observer's model alike.
    pub fn forced(&self, omega: Option<f64>) -> DMatrix<f64> {
        let (total, n) = (self.plant.modes(), self.n);
        let ex = 2 * total + 2 * n;
        let d = ex + if omega.is_some() { 2 } else { 1 };
        let mut m = DMatrix::zeros(d, d);
        m.view_mut((0, 0), (ex, ex)).copy_from(&self.matrix());
        for j in 0..total {
            m[(2 * j + 1, ex)] += self.plant.b[(j, 0)];
        }
        for j in 0..n {
            m[(2 * total + 2 * j + 1, ex)] += self.plant.b[(j, 0)];
        }
        if let Some(omega) = omega {
            m[(ex, ex + 1)] = omega;
            m[(ex + 1, ex)] = -omega;
        }
        m
    }
}
