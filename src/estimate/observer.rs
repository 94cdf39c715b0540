//! The Luenberger observer of Theorem 1 (`observer`) and the spectrum of its
//! error matrix A - FC.
//!
//! F has rows q_j: f_js = gamma_s c_sj / (lambda_j ||W_j||_H^2) = gamma_s c_sj
//! / lambda_j (unit H-norm), zero rows p_j. The error e = z - zbar obeys
//! e' = (A - FC) e and V = 1/2 sum (delta_j^2 + lambda_j Delta_j^2) decays:
//! dV/dt = -sum_s gamma_s (C_s e)^2.
//!
//! ## Error eigenvalues without a dense eigensolver
//!
//! In the balanced coordinates (omega_j Delta_j, delta_j) (`model::balanced`),
//! A - FC = J - G G^T with g_js = sqrt(gamma_s) c_sj / omega_j in the first
//! row of each block: its roots come from a secular equation
//! (`numeric::secular`), each next to its pole i omega_j and carried as its
//! offset, so that a decay rate of 1e-16 next to omega = 1e7 keeps its
//! digits. Modes that no sensor sees (g_j = 0) keep their eigenvalues +-i
//! omega_j. Where that iteration cannot converge (repeated eigenvalues,
//! gains so large that modes become overdamped) a dense Schur decomposition
//! locates the roots and the secular equation refines them.

use crate::error::InputError;
use crate::model::balanced::{Balanced, poles};
use crate::model::galerkin::{Galerkin, row_products};
use crate::numeric::eigen::slowest_decay_rate;
use crate::numeric::secular;
use crate::scenario::limits::DENSE_LIMIT;
use nalgebra::{Complex, DMatrix};

type C64 = Complex<f64>;

/// The observer gain and the error spectrum.
#[derive(Clone, Debug, PartialEq)]
pub struct Observer {
    /// f[(j, s)] = f_js, the q_j row of F (the p_j rows are zero): modes x sensors
    pub f: DMatrix<f64>,
    /// the 2N eigenvalues of A - FC, in mode order: for mode j the root near
    /// +i omega_j, then its conjugate
    pub error_eigenvalues: Vec<C64>,
    /// per mode: -Re of its error eigenvalue
    pub decay_rate: Vec<f64>,
    /// -max Re over all error eigenvalues
    pub slowest_decay_rate: f64,
    /// "secular" (Aberth on the secular equation) or "dense" (Schur)
    pub method: &'static str,
    /// what the eigenvectors of A - FC are built from ([`crate::estimate::modal`])
    pub spectrum: ErrorSpectrum,
}

/// The error matrix in balanced coordinates, J - G G^T, and its roots with
/// what gives their eigenvectors in closed form ([`crate::estimate::modal`]).
#[derive(Clone, Debug, PartialEq)]
pub struct ErrorSpectrum {
    /// omega_j of every mode
    pub omega: Vec<f64>,
    /// d_j of every mode (its damping; 0 undamped)
    pub damping: Vec<f64>,
    /// g_j (one row per mode, min(S, N) columns; zero for an unseen mode)
    pub g: Vec<Vec<f64>>,
    /// the 2N roots
    pub roots: Vec<Root>,
}

/// One root s of the error's secular equation.
#[derive(Clone, Debug, PartialEq)]
pub struct Root {
    pub s: C64,
    /// (mode j, sign, tau) with s = sign i omega_j + tau, tau carried on its
    /// own (the anchored iteration); for a mode no sensor sees (j, sign, 0)
    /// and s its own pole (damped: -d_j/2 +- i sqrt(omega_j^2 - d_j^2/4))
    pub anchor: Option<(usize, f64, C64)>,
    /// the null vector u of M(s) (G^T v = u for the eigenvector v); empty
    /// for an unseen mode, whose eigenvectors are its own block
    pub u: Vec<C64>,
}

/// F of Theorem 1: f_js = gamma_s c_sj / lambda_j (the q rows; modes x sensors).
pub fn gain(galerkin: &Galerkin, gamma: &[f64]) -> DMatrix<f64> {
    DMatrix::from_fn(galerkin.modes(), galerkin.sensors(), |j, s| gamma[s] * galerkin.c[(j, s)] / galerkin.lambda[j])
}

/// The dense A - XC (2N x 2N, state order (q_1, p_1, ...)) of a gain X in
/// the q rows (modes x sensors): F of Theorem 1.
pub fn error_matrix(galerkin: &Galerkin, f: &DMatrix<f64>) -> DMatrix<f64> {
    let n = galerkin.modes();
    let fc = row_products(f, &galerkin.c);
    let mut m = DMatrix::zeros(2 * n, 2 * n);
    for j in 0..n {
        m[(2 * j, 2 * j + 1)] = 1.0;
        m[(2 * j + 1, 2 * j)] = -galerkin.lambda[j];
        if galerkin.damping[j] != 0.0 {
            m[(2 * j + 1, 2 * j + 1)] = -galerkin.damping[j];
        }
        for k in 0..n {
            m[(2 * j, 2 * k)] -= fc[(j, k)];
        }
    }
    m
}

/// Builds the observer of Theorem 1 for gains gamma (one per sensor) and
/// computes the eigenvalues of A - FC.
pub fn observer(galerkin: &Galerkin, gamma: &[f64]) -> Result<Observer, InputError> {
    let f = gain(galerkin, gamma);
    let n = galerkin.modes();
    let omega = Balanced::new(&galerkin.lambda).omega;
    let g: Vec<Vec<f64>> = (0..n).map(|j| (0..galerkin.sensors()).map(|s| gamma[s].sqrt() * galerkin.c[(j, s)] / omega[j]).collect()).collect();
    let g = fewer_sensors(g);
    let seen: Vec<usize> = (0..n).filter(|&j| g[j].iter().any(|&x| x != 0.0)).collect();

    let damping = &galerkin.damping;
    let seen_omega: Vec<f64> = seen.iter().map(|&j| omega[j]).collect();
    let seen_damping: Vec<f64> = seen.iter().map(|&j| damping[j]).collect();
    let seen_g: Vec<Vec<f64>> = seen.iter().map(|&j| g[j].clone()).collect();
    let mut roots: Vec<Root> = Vec::with_capacity(2 * n);
    // a mode no sensor sees keeps its own poles
    let mut pairs: Vec<[C64; 2]> = omega.iter().zip(damping).map(|(&w, &d)| poles(w, d)).collect();
    for j in (0..n).filter(|j| !seen.contains(j)) {
        for (sign, pole) in [1.0, -1.0].into_iter().zip(pairs[j]) {
            roots.push(Root { s: pole, anchor: Some((j, sign, C64::new(0.0, 0.0))), u: Vec::new() });
        }
    }
    // the anchored iteration is that of undamped poles; with damping the
    // dense fallback (a Schur decomposition refined on the secular equation)
    let anchored = if galerkin.is_damped() { None } else { secular::anchored_roots(&seen_omega, &seen_g) };
    let method = match anchored {
        Some(tau) => {
            for (k, (&j, &t)) in seen.iter().zip(&tau).enumerate() {
                let root = C64::new(t.re, omega[j] + t.im);
                pairs[j] = [root, root.conj()];
                let u = secular::anchored_null_vector(&seen_omega, &seen_g, k, t);
                let conj: Vec<C64> = u.iter().map(|x| x.conj()).collect();
                roots.push(Root { s: root, anchor: Some((j, 1.0, t)), u });
                roots.push(Root { s: root.conj(), anchor: Some((j, -1.0, t.conj())), u: conj });
            }
            "secular"
        }
        None => {
            let refuse = |why: &str| {
                InputError::new(
                    "observer.gamma",
                    format!(
                        "the error eigenvalues of A - FC cannot be resolved in double precision for {} observed modes at this gain ({why}); lower gamma or the number of modes",
                        seen.len()
                    ),
                )
            };
            if 2 * seen.len() > DENSE_LIMIT {
                if galerkin.is_damped() {
                    return Err(InputError::new(
                        "beam.damping",
                        format!(
                            "with damping the error spectrum comes from a dense decomposition, for at most {} observed modes (got {}); lower modes, or remove the damping",
                            DENSE_LIMIT / 2,
                            seen.len()
                        ),
                    ));
                }
                return Err(refuse("too many modes for the dense fallback"));
            }
            let found = secular::dense_roots(&seen_omega, &seen_damping, &seen_g).map_err(refuse)?;
            for (&j, pair) in seen.iter().zip(&found) {
                pairs[j] = *pair;
            }
            for z in found.iter().flatten() {
                roots.push(Root { s: *z, anchor: None, u: secular::null_vector(&seen_omega, &seen_damping, &seen_g, *z) });
            }
            "dense"
        }
    };
    let spectrum = ErrorSpectrum { omega: omega.clone(), damping: damping.clone(), g, roots };
    let error_eigenvalues: Vec<C64> = pairs.iter().flatten().copied().collect();
    let decay_rate: Vec<f64> = pairs.iter().map(|[x, y]| -x.re.max(y.re)).collect();
    let slowest_decay_rate = slowest_decay_rate(&error_eigenvalues);
    Ok(Observer { f, error_eigenvalues, decay_rate, slowest_decay_rate, method, spectrum })
}

/// The error matrix depends on the sensors only through G G^T (N x N): with
/// more sensors than modes, G (N x S) is replaced by R^T of the QR
/// decomposition G^T = Q R (N x N), which has the same G G^T, so that the
/// secular equation's matrices are min(S, N) square and the cost does not
/// grow with the cube of the sensor count. A mode no sensor sees keeps a
/// zero row (Householder reflections leave a zero column zero).
fn fewer_sensors(g: Vec<Vec<f64>>) -> Vec<Vec<f64>> {
    let (n, sensors) = (g.len(), g.first().map_or(0, Vec::len));
    if sensors <= n {
        return g;
    }
    let gt = DMatrix::from_fn(sensors, n, |s, j| g[j][s]);
    let r = gt.qr().r();
    (0..n).map(|j| (0..r.nrows()).map(|i| r[(i, j)]).collect()).collect()
}
