//! A transfer function Q (sI - M)^-1 P of a real M as a sum over M's
//! eigenvalues (its poles), for many s at O(n inputs outputs) each where a
//! Hessenberg solve costs O(n^2 outputs): the feedback loop's core H(s)
//! (control::structured). Built only where M's eigenvectors are found to
//! rounding and are a well-conditioned basis; each evaluation says how
//! much its sum cancels, so that the caller can check its rounding.

use crate::numeric::hessenberg::Shifted;
use crate::numeric::kernel::dot;
use nalgebra::{Complex, DMatrix};

type C64 = Complex<f64>;

/// A caller uses the pole sum at s only where cond(W) sum_k |a_k| |b_k| /
/// |s - mu_k| stays within this factor of |H(s)|: its rounding is then
/// about this many eps of H (a Hessenberg solve's is a few eps of M).
pub const POLE_SUM_CANCELLATION: f64 = 1e4;

/// M's eigenvectors are a basis the pole sum may use up to this condition
/// number |W|_F |W^-1|_F / n.
const POLE_SUM_CONDITION: f64 = 1e6;

/// Q (sI - M)^-1 P = sum_k a_k b_k^T / (s - mu_k) over M's eigenvalues mu_k
/// (M = W diag(mu) W^-1, a_k = Q w_k, b_k^T the k-th row of W^-1 P): O(n I S)
/// per s instead of a Hessenberg solve's O(n^2 S). Built only where every
/// eigenvector's residual is at rounding and W is well conditioned; the
/// caller checks its rounding at each s with [`POLE_SUM_CANCELLATION`].
pub struct PoleSum {
    mu: Vec<C64>,
    /// the residues a_ki b_kj, entry (i, j) of H after entry (column-major),
    /// each a row over the poles k: real parts, then imaginary
    residue_re: Vec<f64>,
    residue_im: Vec<f64>,
    inputs: usize,
    /// |a_k| |b_k|
    size: Vec<f64>,
    pub condition: f64,
    /// 1 / (s - mu_k) over the poles (real parts, then imaginary)
    scratch: std::cell::RefCell<Vec<f64>>,
}

impl PoleSum {
    /// The eigenvectors of the Hessenberg H at `mu` (all its eigenvalues)
    /// by inverse iteration; None where one is not found to rounding or W
    /// is ill-conditioned.
    pub fn new(shifted: &Shifted, mu: &[C64], p_reduced: &DMatrix<C64>, q_reduced: &DMatrix<C64>, scale: f64) -> Option<PoleSum> {
        let n = shifted.dimension();
        if n == 0 || mu.len() != n {
            return None;
        }
        let mut next = crate::numeric::stream::centred(0x2545_f491_4f6c_dd1d);
        let start = DMatrix::from_fn(n, 1, |_, _| C64::new(next(), next()));
        let unit = |v: DMatrix<C64>| -> Option<DMatrix<C64>> {
            let norm = v.norm();
            (norm.is_finite() && norm > 0.0).then(|| v / C64::new(norm, 0.0))
        };
        let residual =
            |v: &DMatrix<C64>, m: C64| -> f64 { shifted.times(v.as_slice()).iter().zip(v.iter()).map(|(hv, x)| (hv - m * x).norm_sqr()).sum::<f64>().sqrt() };
        let mut w = DMatrix::<C64>::zeros(n, n);
        for (k, &m) in mu.iter().enumerate() {
            // a pair's lower eigenvector is the conjugate of its upper one
            if let Some(j) = (m.im < 0.0).then(|| mu[..k].iter().position(|&x| x == m.conj())).flatten() {
                let upper = w.column(j).map(|z| z.conj());
                w.set_column(k, &upper);
                continue;
            }
            let bound = |factor: f64| factor * f64::EPSILON * (m.norm() + scale);
            let delta = bound(1e2);
            // sI - H eliminated once for both steps
            let factored = shifted.factor(m + C64::new(delta, delta))?;
            let mut v = unit(factored.solve(start.clone()))?;
            if residual(&v, m) > bound(64.0) {
                v = unit(factored.solve(v))?;
                if residual(&v, m) > bound(1e3) {
                    return None;
                }
            }
            w.column_mut(k).copy_from(&v);
        }
        let inverse = basis_inverse(&mut w, mu)?;
        let condition = w.norm() * inverse.norm() / n as f64;
        if !(condition <= POLE_SUM_CONDITION) {
            return None;
        }
        // each pole where M has it to its own rounding: mu + z_k (H
        // w_k - mu w_k) (z_k the k-th row of W^-1, z_k w_k = 1), a first-order
        // correction of the given value by M itself, as a Hessenberg
        // solve holds its pole (the anchors may be a few roundings off it)
        let mut poles: Vec<C64> = mu.to_vec();
        for (k, &m) in mu.iter().enumerate() {
            if let Some(j) = (m.im < 0.0).then(|| mu[..k].iter().position(|&x| x == m.conj())).flatten() {
                poles[k] = poles[j].conj();
                continue;
            }
            let v: Vec<C64> = w.column(k).iter().copied().collect();
            let correction: C64 = shifted.times(&v).iter().zip(&v).zip(inverse.row(k).iter()).map(|((hv, x), z)| z * (hv - m * x)).sum();
            poles[k] = m + if m.im == 0.0 { C64::new(correction.re, 0.0) } else { correction };
        }
        let qw = q_reduced * &w;
        let zp = inverse * p_reduced;
        let a: Vec<Vec<C64>> = (0..n).map(|k| qw.column(k).iter().copied().collect()).collect();
        let b: Vec<Vec<C64>> = (0..n).map(|k| zp.row(k).iter().copied().collect()).collect();
        let norm = |v: &[C64]| v.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
        let size = a.iter().zip(&b).map(|(x, y)| norm(x) * norm(y)).collect();
        let (inputs, sensors) = (q_reduced.nrows(), p_reduced.ncols());
        let residues: Vec<C64> = (0..sensors)
            .flat_map(|j| (0..inputs).map(move |i| (i, j)))
            .flat_map(|(i, j)| (0..n).map(move |k| (i, j, k)))
            .map(|(i, j, k)| a[k][i] * b[k][j])
            .collect();
        Some(PoleSum {
            mu: poles,
            residue_re: residues.iter().map(|z| z.re).collect(),
            residue_im: residues.iter().map(|z| z.im).collect(),
            inputs,
            size,
            condition,
            scratch: Default::default(),
        })
    }

    /// H(s) and sum_k |a_k| |b_k| / |s - mu_k|; None within rounding of a
    /// pole (where sI - M is singular to working precision).
    pub fn at(&self, s: C64, scale: f64) -> Option<(DMatrix<C64>, f64)> {
        let n = self.mu.len();
        let entries = self.residue_re.len() / n;
        let (inputs, sensors) = (self.inputs, entries / self.inputs);
        let singular = f64::EPSILON * (scale + s.norm());
        // within rounding of a pole (nearest by |re| + |im| of s - mu_k;
        // compared, not f64::min, a call to libm's fmin in wasm)
        let nearest = self.mu.iter().map(|m| (s.re - m.re).abs() + (s.im - m.im).abs()).fold(f64::INFINITY, |a, d| if d < a { d } else { a });
        if nearest <= singular {
            return None;
        }
        // 1 / (s - mu_k) = conj(d) / |d|^2 over the poles in a loop that
        // vectorises, then each entry's four real dot products with the
        // residues' rows
        let mut scratch = self.scratch.borrow_mut();
        scratch.resize(2 * n, 0.0);
        let (x, y) = scratch.split_at_mut(n);
        for ((x, y), &m) in x.iter_mut().zip(y.iter_mut()).zip(&self.mu) {
            let (d_re, d_im) = (s.re - m.re, s.im - m.im);
            let scale = 1.0 / (d_re * d_re + d_im * d_im);
            (*x, *y) = (d_re * scale, -d_im * scale);
        }
        // the bound with |1/d| = sqrt(x^2 + y^2) (hypot is a software
        // routine in wasm, and the bound needs no last-ulp accuracy)
        let magnitude: f64 = self.size.iter().zip(x.iter().zip(y.iter())).map(|(size, (x, y))| size * (x * x + y * y).sqrt()).sum();
        let h: Vec<C64> = self
            .residue_re
            .chunks_exact(n)
            .zip(self.residue_im.chunks_exact(n))
            .map(|(re, im)| C64::new(dot(re, x) - dot(im, y), dot(re, y) + dot(im, x)))
            .collect();
        let mut h = DMatrix::from_vec(inputs, sensors, h);
        // M is real: H is real on the real axis (the sum's rounding
        // leaves an imaginary part there, which a real root cannot cancel)
        if s.im == 0.0 {
            h.iter_mut().for_each(|z| z.im = 0.0);
        }
        Some((h, magnitude))
    }
}

/// W^-1 for W the eigenvectors of a real matrix at `mu`: by the inverse of
/// a real matrix where every complex eigenvalue's conjugate follows it,
/// with its eigenvector's conjugate, and every real one's eigenvector is
/// real up to one phase (then made real in `w`): W = R T with R's columns
/// (Re w_k, Im w_k) of a pair, w_k of a real one, T's blocks [[1, 1], [i,
/// -i]], so W^-1 = T^-1 R^-1, a quarter of a complex inverse's
/// operations. Else the complex inverse of W.
fn basis_inverse(w: &mut DMatrix<C64>, mu: &[C64]) -> Option<DMatrix<C64>> {
    let n = mu.len();
    // the pairs (k, k + 1) and the real eigenvalues
    let mut paired = true;
    let mut k = 0;
    while k < n {
        if mu[k].im == 0.0 {
            k += 1;
        } else if k + 1 < n && mu[k].im > 0.0 && mu[k + 1] == mu[k].conj() {
            k += 2;
        } else {
            paired = false;
            break;
        }
    }
    if !paired {
        return crate::numeric::inverse::inverse(w.clone());
    }
    // a real eigenvector's phase: that of its largest entry, taken out;
    // what is left of its imaginary part is rounding
    for k in (0..n).filter(|&k| mu[k].im == 0.0) {
        let largest = w.column(k).iter().copied().fold(C64::new(0.0, 0.0), |m, z| if z.norm_sqr() > m.norm_sqr() { z } else { m });
        let phase = largest.conj() / largest.norm();
        for z in w.column_mut(k).iter_mut() {
            *z = C64::new((*z * phase).re, 0.0);
        }
    }
    let r = DMatrix::from_fn(n, n, |i, k| if mu[k].im < 0.0 { w[(i, k - 1)].im } else { w[(i, k)].re });
    let ri = crate::numeric::inverse::inverse(r)?;
    Some(DMatrix::from_fn(n, n, |k, j| {
        if mu[k].im > 0.0 {
            C64::new(0.5 * ri[(k, j)], -0.5 * ri[(k + 1, j)])
        } else if mu[k].im < 0.0 {
            C64::new(0.5 * ri[(k - 1, j)], 0.5 * ri[(k, j)])
        } else {
            C64::new(ri[(k, j)], 0.0)
        }
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// W^-1 by the real basis: W W^-1 = I for eigenvector matrices of
    /// real ones (pairs (w, conj w) next to each other, real eigenvectors
    /// given with an arbitrary phase, made real in place), and by the
    /// complex inverse where a pair's lower member comes first.
    #[test]
    fn the_real_basis_inverts_the_eigenvectors() {
        let mut next = crate::numeric::stream::centred(29);
        let n = 7;
        let r = DMatrix::from_fn(n, n, |_, _| next());
        // real, pair, real, pair, real
        let mu = [
            C64::new(-1.0, 0.0),
            C64::new(-0.5, 3.0),
            C64::new(-0.5, -3.0),
            C64::new(-2.0, 0.0),
            C64::new(-0.1, 7.0),
            C64::new(-0.1, -7.0),
            C64::new(-4.0, 0.0),
        ];
        let w = DMatrix::from_fn(n, n, |i, k| match mu[k].im {
            x if x > 0.0 => C64::new(r[(i, k)], r[(i, k + 1)]),
            x if x < 0.0 => C64::new(r[(i, k - 1)], -r[(i, k)]),
            _ => C64::new(r[(i, k)], 0.0) * C64::from_polar(1.0 + k as f64, 0.3 * k as f64),
        });
        for (case, order) in [(0, (0..n).collect::<Vec<_>>()), (1, vec![0, 2, 1, 3, 4, 5, 6])] {
            let mu: Vec<C64> = order.iter().map(|&k| mu[k]).collect();
            let mut w = DMatrix::from_fn(n, n, |i, k| w[(i, order[k])]);
            let inverse = basis_inverse(&mut w, &mu).expect("regular");
            let error = (&w * &inverse - DMatrix::<C64>::identity(n, n)).norm();
            assert!(error < 1e-12, "case {case}: {error:e}");
            if case == 0 {
                assert!((0..n).filter(|&k| mu[k].im == 0.0).all(|k| w.column(k).iter().all(|z| z.im == 0.0)), "the real eigenvectors made real");
            }
        }
    }

    /// The pole sum against the dense solve Q (sI - M)^-1 P on random
    /// cores (real, 4 to 24 states, 1 to 3 inputs and sensors), at points
    /// 1e-3 of |mu| + 1 off each pole and far from them (nearer a pole both
    /// hold |H| to about eps |M| / |s - mu|: the pole's own rounding); and
    /// refused for a defective core.
    #[test]
    fn the_pole_sum_is_the_resolvent() {
        let mut next = crate::numeric::stream::centred(17);
        for case in 0..24 {
            let n = 4 + case % 21;
            let (inputs, sensors) = (1 + case % 3, 1 + (case / 3) % 3);
            let m = DMatrix::from_fn(n, n, |_, _| 10.0 * next());
            let p = DMatrix::from_fn(n, sensors, |_, _| next());
            let q = DMatrix::from_fn(inputs, n, |_, _| next());
            let shifted = Shifted::new(m.clone());
            let mu: Vec<C64> = m.complex_eigenvalues().iter().copied().collect();
            let p_reduced = shifted.reduce(&p).map(|v| C64::new(v, 0.0));
            let q_reduced = shifted.expand_left(&q);
            let sum = PoleSum::new(&shifted, &mu, &p_reduced, &q_reduced, m.amax()).expect("a diagonalisable core");
            let points = mu.iter().map(|&z| z + C64::new(1e-3, 3e-4) * (1.0 + z.norm())).chain([C64::new(0.3, 2.0), C64::new(-40.0, 100.0)]);
            for s in points {
                let (h, magnitude) = sum.at(s, m.amax()).expect("off the poles");
                let dense = DMatrix::<C64>::identity(n, n) * s - m.map(|v| C64::new(v, 0.0));
                let exact = q.map(|v| C64::new(v, 0.0)) * dense.lu().solve(&p.map(|v| C64::new(v, 0.0))).expect("regular");
                let error = (&h - &exact).norm();
                // to first order: the eigenvalues' rounding (condition x eps |M|) over the distance to the nearest
                let distance = mu.iter().map(|&z| (s - z).norm()).fold(f64::INFINITY, f64::min);
                let bound = 1e2 * f64::EPSILON * sum.condition * (exact.norm() + magnitude) * (1.0 + m.norm() / distance);
                assert!(error <= bound, "case {case} at {s}: {error:e} (|H| {:e}, sum of sizes {magnitude:e}, bound {bound:e})", exact.norm());
            }
        }
        // a Jordan block: no basis of eigenvectors
        let jordan = DMatrix::from_row_slice(2, 2, &[1.0, 1.0, 0.0, 1.0]);
        let shifted = Shifted::new(jordan.clone());
        let p = shifted.reduce(&DMatrix::from_element(2, 1, 1.0)).map(|v| C64::new(v, 0.0));
        let q = shifted.expand_left(&DMatrix::from_element(1, 2, 1.0));
        assert!(PoleSum::new(&shifted, &[C64::new(1.0, 0.0); 2], &p, &q, 1.0).is_none());
    }
}
