//! The observer's error system e' = (A - FC) e in its own modes, in closed
//! form, so that its propagator exp((A - FC) t) is exact for every t: no
//! scaling and squaring, whose roundings grow with ||(A - FC) t|| (a gain of
//! 1e20, or omega h of 1e16 between samples, made Theorem 1's V(e) grow by
//! orders of magnitude).
//!
//! In balanced coordinates (omega_j Delta_j, delta_j) the error matrix is
//! B = J - G G^T (`observer`). For a root s of the secular equation with
//! M(s) u = 0, the right and left eigenvectors are, mode by mode,
//!
//! ```text
//! v_j = -(g_j . u) / (s^2 + omega_j^2) [s, -omega_j],
//! w_j = -(g_j . u) / (s^2 + omega_j^2) [s,  omega_j],
//! w^T v = sum_j (g_j . u)^2 (s^2 - omega_j^2) / (s^2 + omega_j^2)^2,
//! ```
//!
//! (from (sI - J) v = -G u with u = G^T v), the factor s^2 + omega_a^2 of a
//! root's own anchor taken as tau (tau + 2 i omega_a) from its offset; a
//! mode no sensor sees keeps its own block, [1, +-i]. Then
//! exp(B t) = sum_k e^(s_k t) v_k w_k^T / (w_k^T v_k), real as the roots
//! come in conjugate pairs. Near critical damping the eigenvectors become
//! parallel; [`Modal::new`] checks that the decomposition rebuilds I and B
//! to 1e-9 and gives up otherwise (the caller then uses the matrix
//! exponential).

use crate::estimate::observer::ErrorSpectrum;
use crate::numeric::secular;
use nalgebra::{Complex, DMatrix};

type C64 = Complex<f64>;

/// exp(B t) = sum_k e^(s_k t) v_k w_k^T, w_k scaled by 1 / (w_k^T v_k).
#[derive(Clone, Debug)]
pub struct Modal {
    s: Vec<C64>,
    /// column k: v_k (2N); the roots with Im >= 0 only, conjugates implied
    v: DMatrix<C64>,
    /// row k: w_k^T / (w_k^T v_k), real and imaginary parts
    w_re: DMatrix<f64>,
    w_im: DMatrix<f64>,
    /// 1 for a real root, 2 for a root standing for its conjugate pair too
    weight: Vec<f64>,
}

/// How well the decomposition must rebuild I and B (relative, max norm).
const RECONSTRUCTION: f64 = 1e-9;

impl Modal {
    /// The decomposition of B = J - G G^T, or None where its eigenvectors
    /// are too close to parallel for it to be trusted.
    pub fn new(spectrum: &ErrorSpectrum) -> Option<Modal> {
        let n = spectrum.omega.len();
        let roots: Vec<_> = spectrum.roots.iter().filter(|r| r.s.im >= 0.0).collect();
        let count = roots.len();
        let mut v = DMatrix::zeros(2 * n, count);
        let mut w = DMatrix::zeros(count, 2 * n);
        let mut s = Vec::with_capacity(count);
        let mut weight = Vec::with_capacity(count);
        let i = C64::new(0.0, 1.0);
        for (k, root) in roots.iter().enumerate() {
            s.push(root.s);
            weight.push(if root.s.im > 0.0 { 2.0 } else { 1.0 });
            if root.u.is_empty() {
                // an unseen mode: its own block; undamped its rotation's
                // eigenvector [1, i], damped [omega, s] with the left one
                // [s + d, omega] / (omega (2 s + d))
                let (j, _, _) = root.anchor?;
                let (omega, d) = (spectrum.omega[j], spectrum.damping[j]);
                if d == 0.0 {
                    v[(2 * j, k)] = C64::new(1.0, 0.0);
                    v[(2 * j + 1, k)] = i;
                    w[(k, 2 * j)] = C64::new(0.5, 0.0);
                    w[(k, 2 * j + 1)] = -0.5 * i;
                } else {
                    let norm = (omega * (2.0 * root.s + d)).inv();
                    v[(2 * j, k)] = C64::new(omega, 0.0);
                    v[(2 * j + 1, k)] = root.s;
                    w[(k, 2 * j)] = (root.s + d) * norm;
                    w[(k, 2 * j + 1)] = omega * norm;
                }
                continue;
            }
            let mut norm = C64::new(0.0, 0.0);
            for (j, (gj, &omega)) in spectrum.g.iter().zip(&spectrum.omega).enumerate() {
                let gu: C64 = gj.iter().zip(&root.u).map(|(&x, &y)| y * x).sum();
                if gu == C64::new(0.0, 0.0) {
                    continue;
                }
                let d = spectrum.damping[j];
                let denominator = match root.anchor {
                    Some((a, sign, tau)) if a == j => tau * (tau + C64::new(0.0, 2.0 * sign * omega)),
                    _ => root.s * root.s + d * root.s + omega * omega,
                };
                // v_j = c [s + d, -omega], w_j = c [s + d, omega]: (sI - J_j) v_j = -(g_j . u) e_1
                let c = -gu / denominator;
                let first = root.s + d;
                v[(2 * j, k)] = c * first;
                v[(2 * j + 1, k)] = -c * omega;
                w[(k, 2 * j)] = c * first;
                w[(k, 2 * j + 1)] = c * omega;
                norm += c * c * (first * first - omega * omega);
            }
            if !(norm.norm() > 0.0 && norm.re.is_finite() && norm.im.is_finite()) {
                return None;
            }
            let scale = norm.inv();
            for col in 0..2 * n {
                w[(k, col)] *= scale;
            }
        }
        let modal = Modal { s, v, w_re: w.map(|z| z.re), w_im: w.map(|z| z.im), weight };
        modal.rebuilds(spectrum).then_some(modal)
    }

    /// sum_k weight_k Re(f(s_k) v_k w_k^T), the real matrix of a function of
    /// B: Re(A W) = A_re W_re - A_im W_im with A = V diag(weight f(s)), two
    /// real products (fast kernels) instead of one complex one.
    fn function(&self, f: impl Fn(C64) -> C64) -> DMatrix<f64> {
        let (d, count) = self.v.shape();
        let mut a_re = DMatrix::zeros(d, count);
        let mut a_im = DMatrix::zeros(d, count);
        for k in 0..count {
            let factor = f(self.s[k]) * self.weight[k];
            for r in 0..d {
                let z = self.v[(r, k)] * factor;
                a_re[(r, k)] = z.re;
                a_im[(r, k)] = z.im;
            }
        }
        let mut out = a_re * &self.w_re;
        out.gemm(-1.0, &a_im, &self.w_im, 1.0);
        out
    }

    /// True when sum_k v_k w_k^T = I and sum_k s_k v_k w_k^T = B to
    /// [`RECONSTRUCTION`] of their size.
    fn rebuilds(&self, spectrum: &ErrorSpectrum) -> bool {
        let exact = secular::matrix(&spectrum.omega, &spectrum.damping, &spectrum.g);
        let identity = self.function(|_| C64::new(1.0, 0.0));
        let b = self.function(|s| s);
        let d = exact.nrows();
        let worst_i = (&identity - DMatrix::<f64>::identity(d, d)).amax();
        let worst_b = (&b - &exact).amax();
        let finite = identity.iter().chain(b.iter()).all(|x| x.is_finite());
        finite && worst_i <= RECONSTRUCTION && worst_b <= RECONSTRUCTION * exact.amax()
    }
}

impl crate::numeric::expm::Propagator for Modal {
    /// exp(B t), exact but for rounding whatever ||B t||.
    fn propagator(&self, t: f64) -> DMatrix<f64> {
        self.function(|s| {
            let magnitude = (s.re * t).exp();
            let (sin, cos) = (s.im * t).sin_cos();
            C64::new(magnitude * cos, magnitude * sin)
        })
    }
}
