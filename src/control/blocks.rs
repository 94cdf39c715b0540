//! The feedback loop's blocks in balanced coordinates x = (omega_j q_j,
//! p_j), each product formed once (feedback.rs's module doc has the loop),
//! the whole loop as one matrix where a method needs it, and whether double
//! precision resolves the loop's eigenvalues at all.

use crate::error::InputError;
use crate::estimate::observer::Observer;
use crate::model::balanced::Balanced;
use crate::model::galerkin::{Galerkin, row_products};
use nalgebra::DMatrix;

/// The loop's blocks in balanced coordinates, each product formed once.
pub(super) struct Blocks {
    /// K_x = K D_N^-1 (inputs x 2N)
    pub(super) k: DMatrix<f64>,
    /// F_x = D_N F (2N x S)
    pub(super) f: DMatrix<f64>,
    /// b_j . K_x, row j for every plant mode (plant_modes x 2N): the p row
    /// of mode j in B K_x
    pub(super) bk: DMatrix<f64>,
    /// F_x c_j / omega_j, column j for every plant mode (2N x plant_modes,
    /// zero in the p rows): the x column of mode j in F_x C
    pub(super) fc: DMatrix<f64>,
    /// A - BK = J_N - B_N K_x (2N x 2N)
    pub(super) a_bk: DMatrix<f64>,
    /// A_hat = J_N - B_N K_x - F_x C_N (2N x 2N)
    pub(super) a_hat: DMatrix<f64>,
}

impl Blocks {
    pub(super) fn new(plant: &Galerkin, n: usize, observer: &Observer, gain: &DMatrix<f64>) -> Blocks {
        let balanced = Balanced::of(plant);
        let omega = &balanced.omega;
        let (inputs, sensors) = (plant.inputs(), plant.sensors());
        let k = DMatrix::from_fn(inputs, 2 * n, |i, c| if c % 2 == 0 { gain[(i, c)] / omega[c / 2] } else { gain[(i, c)] });
        let f = DMatrix::from_fn(2 * n, sensors, |r, s| if r % 2 == 0 { omega[r / 2] * observer.f[(r / 2, s)] } else { 0.0 });
        let bk = row_products(&plant.b, &k.transpose());
        let fc =
            DMatrix::from_fn(
                2 * n,
                plant.modes(),
                |r, j| if r % 2 == 0 { (0..sensors).map(|s| f[(r, s)] * plant.c[(j, s)] / omega[j]).sum::<f64>() } else { 0.0 },
            );
        // J_N, then -B_N K_x in the p rows, then -F_x C_N in the x rows
        let mut a_bk = Balanced::of(&plant.truncated(n)).a();
        for j in 0..n {
            for c in 0..2 * n {
                a_bk[(2 * j + 1, c)] -= bk[(j, c)];
            }
        }
        let a_hat = DMatrix::from_fn(2 * n, 2 * n, |r, c| if c % 2 == 0 { a_bk[(r, c)] - fc[(r, c / 2)] } else { a_bk[(r, c)] });
        Blocks { k, f, bk, fc, a_bk, a_hat }
    }
}

/// Refuses a loop matrix `m` (balanced coordinates) whose eigenvalues a
/// dense Schur decomposition cannot tell from rounding: it is backward
/// stable, exact for a matrix within about eps ||m||_F, and that must stay
/// below [`crate::scenario::limits::LOOP_RESOLUTION`] of the plant's lowest
/// frequency. The field named is the larger part of ||m||: the gain's
/// (B K, `control`) or the observer's (F C, `observer.gamma`).
pub(super) fn resolvable(m: &DMatrix<f64>, plant: &Galerkin, n: usize, blocks: &Blocks, given: bool) -> Result<(), InputError> {
    resolvable_size(m.norm(), plant, n, blocks, given, m.nrows() > 2 * n)
}

/// [`resolvable`] for a loop of Frobenius norm `size` (`whole`: the loop
/// with the plant's modes, which holds F C_P; A - BK alone holds none).
pub(super) fn resolvable_size(size: f64, plant: &Galerkin, n: usize, blocks: &Blocks, given: bool, whole: bool) -> Result<(), InputError> {
    let omega_1 = plant.lambda[0].sqrt();
    let allowed = crate::scenario::limits::LOOP_RESOLUTION * omega_1 / f64::EPSILON;
    if size <= allowed {
        return Ok(());
    }
    let gain_part = blocks.bk.rows(0, n).norm();
    let observer_part = if whole { blocks.fc.norm() } else { 0.0 };
    let reason = format!(
        "its matrix (norm {size:.2e} in the balanced coordinates (omega q, p)) exceeds {allowed:.1e}, beyond which double precision no longer resolves the plant's slowest mode ({omega_1:.4} rad/s) and the eigenvalues would be rounding"
    );
    Err(if gain_part >= observer_part {
        if given {
            InputError::new("control.K", format!("is too large for the loop's eigenvalues to be computed: {reason}; lower K"))
        } else {
            InputError::new(
                "control",
                format!(
                    "the LQR gain of these weights is too large for the loop's eigenvalues to be computed: {reason}; lower control.state_weight or raise control.input_weight"
                ),
            )
        }
    } else {
        InputError::new(
            "observer.gamma",
            format!(
                "is too large for the feedback loop with unmodelled plant modes, which is solved whole: {reason}; lower observer.gamma, or set simulation.plant_modes = modes (the loop then separates and is exact)"
            ),
        )
    })
}

pub(super) fn unsolved() -> InputError {
    InputError::new("control", "the closed loop's eigenvalues could not be computed for this gain; lower the weights or the gain")
}

/// The whole loop in balanced coordinates (module doc).
pub(super) fn balanced_loop(plant: &Galerkin, n: usize, blocks: &Blocks) -> DMatrix<f64> {
    let total = plant.modes();
    let d = 2 * total + 2 * n;
    let mut m = DMatrix::zeros(d, d);
    m.view_mut((0, 0), (2 * total, 2 * total)).copy_from(&Balanced::of(plant).a());
    for j in 0..total {
        for c in 0..2 * n {
            m[(2 * j + 1, 2 * total + c)] = -blocks.bk[(j, c)];
        }
    }
    for r in (0..2 * n).step_by(2) {
        for j in 0..total {
            m[(2 * total + r, 2 * j)] = blocks.fc[(r, j)];
        }
    }
    m.view_mut((2 * total, 2 * total), (2 * n, 2 * n)).copy_from(&blocks.a_hat);
    m
}
