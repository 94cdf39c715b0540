//! exp(A) of a small dense matrix, for the exact time propagation of
//! [`crate::simulate`] (model.md, "Time propagation").
//!
//! Scaling and squaring with the diagonal Padé approximant r_m of degree
//! m in {3, 5, 7, 9, 13} (Higham, "The scaling and squaring method for the
//! matrix exponential revisited", SIAM J. Matrix Anal. Appl. 26, 2005):
//! the lowest degree whose theta_m bounds ||A||_1 gives exp(A) to unit
//! roundoff in exact arithmetic; beyond theta_13, A is scaled by 2^-s and
//! r_13(A 2^-s) squared s times. The products are the propagation's
//! ([`crate::numeric::kernel::block_product`] in wasm, matrixmultiply natively), so
//! that they vectorise in wasm too (nalgebra's `exp` estimates norms of
//! powers with extra products and multiplies through matrixmultiply's scalar
//! fallback there).

use crate::numeric::kernel::product;
use nalgebra::DMatrix;

/// theta_m of Higham (2005), Table 2.3: ||A||_1 <= theta_m bounds the
/// backward error of r_m by unit roundoff.
const THETA: [(usize, f64); 5] =
    [(3, 1.495_585_217_958_292e-2), (5, 2.539_398_330_063_23e-1), (7, 9.504_178_996_162_932e-1), (9, 2.097_847_961_257_068e0), (13, 5.371_920_351_148_152e0)];

/// The coefficients b_0..b_m of the Padé numerator p_m(x) = sum b_k x^k
/// (the denominator is p_m(-x)).
fn pade_coefficients(m: usize) -> &'static [f64] {
    match m {
        3 => &[120.0, 60.0, 12.0, 1.0],
        5 => &[30240.0, 15120.0, 3360.0, 420.0, 30.0, 1.0],
        7 => &[17_297_280.0, 8_648_640.0, 1_995_840.0, 277_200.0, 25_200.0, 1512.0, 56.0, 1.0],
        9 => &[17_643_225_600.0, 8_821_612_800.0, 2_075_673_600.0, 302_702_400.0, 30_270_240.0, 2_162_160.0, 110_880.0, 3960.0, 90.0, 1.0],
        _ => &[
            64_764_752_532_480_000.0,
            32_382_376_266_240_000.0,
            7_771_770_303_897_600.0,
            1_187_353_796_428_800.0,
            129_060_195_264_000.0,
            10_559_470_521_600.0,
            670_442_572_800.0,
            33_522_128_640.0,
            1_323_241_920.0,
            40_840_800.0,
            960_960.0,
            16_380.0,
            182.0,
            1.0,
        ],
    }
}

/// exp(M t) of one system in closed form (the observer's error in its own
/// modes, `estimate::modal`), exact where scaling and squaring would round
/// with ||M t||: the propagation uses it instead of [`expm`] where given.
pub trait Propagator {
    fn propagator(&self, t: f64) -> DMatrix<f64>;
}

/// sum_i w_i T_i + diagonal I over the (T_i, w_i) of `terms`.
fn combination<'a>(d: usize, terms: impl IntoIterator<Item = (&'a DMatrix<f64>, f64)>, diagonal: f64) -> DMatrix<f64> {
    let mut out = DMatrix::from_diagonal_element(d, d, diagonal);
    for (term, w) in terms {
        out.zip_apply(term, |o, t| *o += w * t);
    }
    out
}

/// exp(A) of a square matrix with finite entries (a non-finite entry gives
/// a non-finite result, which the simulation's finiteness check refuses).
pub fn expm(a: &DMatrix<f64>) -> DMatrix<f64> {
    let d = a.nrows();
    if d == 0 {
        return a.clone();
    }
    let norm = a.column_iter().map(|c| c.iter().map(|x| x.abs()).sum::<f64>()).fold(0.0, f64::max);
    let (m, squarings) = match THETA.iter().find(|(_, theta)| norm <= *theta) {
        Some(&(m, _)) => (m, 0),
        // ||A 2^-s||_1 <= theta_13; a non-finite norm takes degree 13 unscaled
        None => (13, if norm.is_finite() { (norm / THETA[4].1).log2().ceil().max(0.0) as i32 } else { 0 }),
    };
    let a = a * 2f64.powi(-squarings);
    let b = pade_coefficients(m);
    // A^2, A^4, A^6 (A^8 for m = 9)
    let mut powers = vec![product(&a, &a)];
    if m >= 5 {
        powers.push(product(&powers[0], &powers[0]));
    }
    if m >= 7 {
        powers.push(product(&powers[1], &powers[0]));
    }
    if m == 9 {
        powers.push(product(&powers[1], &powers[1]));
    }
    // p_m(A) = V + U with U = A (odd part / A) and V the even part;
    // p_m(-A) = V - U
    let (u, v) = if m == 13 {
        let (a2, a4, a6) = (&powers[0], &powers[1], &powers[2]);
        let u_high = product(a6, &combination(d, [(a6, b[13]), (a4, b[11]), (a2, b[9])], 0.0));
        let u_inner = combination(d, [(&u_high, 1.0), (a6, b[7]), (a4, b[5]), (a2, b[3])], b[1]);
        let v_high = product(a6, &combination(d, [(a6, b[12]), (a4, b[10]), (a2, b[8])], 0.0));
        let v = combination(d, [(&v_high, 1.0), (a6, b[6]), (a4, b[4]), (a2, b[2])], b[0]);
        (product(&a, &u_inner), v)
    } else {
        // A^(2i) pairs with b_(2i+1) in U and b_(2i) in V
        let odd = powers.iter().enumerate().map(|(i, p)| (p, b[2 * i + 3]));
        let even = powers.iter().enumerate().map(|(i, p)| (p, b[2 * i + 2]));
        (product(&a, &combination(d, odd, b[1])), combination(d, even, b[0]))
    };
    let numerator = &v + &u;
    let denominator = &v - &u;
    let mut x = denominator.lu().solve(&numerator).unwrap_or_else(|| DMatrix::from_element(d, d, f64::NAN));
    for _ in 0..squarings {
        x = product(&x, &x);
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Deterministic entries in [-1, 1).
    fn matrix(d: usize, seed: u64, norm: f64) -> DMatrix<f64> {
        let mut next = crate::numeric::stream::centred(seed);
        let a = DMatrix::from_fn(d, d, |_, _| 2.0 * next());
        let one_norm = a.column_iter().map(|c| c.abs().sum()).fold(0.0, f64::max);
        a * (norm / one_norm)
    }

    fn relative_difference(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
        (a - b).amax() / b.amax()
    }

    #[test]
    fn agrees_with_nalgebra_for_every_degree_and_scaling() {
        // norms below each theta_m, and beyond theta_13 (scaled and squared)
        for (i, norm) in [1e-3, 0.2, 0.9, 2.0, 5.0, 40.0, 700.0].into_iter().enumerate() {
            for d in [1, 2, 5, 12, 23] {
                let a = matrix(d, 17 + i as u64 * 31 + d as u64, norm);
                let ours = expm(&a);
                let reference = a.exp();
                let tolerance = 1e-13 * (1.0 + norm);
                assert!(relative_difference(&ours, &reference) < tolerance, "||A||_1 = {norm}, d = {d}: {}", relative_difference(&ours, &reference));
            }
        }
    }

    #[test]
    fn rotations_and_nilpotent_matrices_in_closed_form() {
        // exp([[0, w], [-w, 0]] t) = [[cos, sin], [-sin, cos]] (w t)
        for wt in [1e-4, 0.3, 1.0, 3.0, 30.0, 400.0] {
            let a = DMatrix::from_row_slice(2, 2, &[0.0, wt, -wt, 0.0]);
            let e = expm(&a);
            let exact = DMatrix::from_row_slice(2, 2, &[wt.cos(), wt.sin(), -wt.sin(), wt.cos()]);
            assert!((e - exact).amax() < 1e-14 * (1.0 + wt), "w t = {wt}");
        }
        // a strictly upper triangular N: exp(N) = I + N + N^2/2 + N^3/6 exactly
        let n = DMatrix::from_fn(4, 4, |i, j| if j > i { (1 + i + 2 * j) as f64 } else { 0.0 });
        let exact = DMatrix::identity(4, 4) + &n + &n * &n / 2.0 + &n * &n * &n / 6.0;
        assert!(relative_difference(&expm(&n), &exact) < 1e-14);
    }
}
