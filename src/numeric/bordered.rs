//! A block-diagonal system of 2 x 2 blocks bordered by a dense core through
//! low-rank couplings, the shape of a feedback loop whose plant modes beyond
//! the observer's meet it only through the inputs and the sensors:
//!
//! ```text
//! L = [[core, P C_R], [-B_R Q, A_R]],
//! A_R = blockdiag(A_j),  C_R r = sum_j c_j (read . r_j),  B_R u = (drive (b_j . u))_j,
//! ```
//!
//! with P (core x S), Q (I x core), c_j an S-vector and b_j an I-vector per
//! block, `read` and `drive` two fixed 2-vectors (which component of a
//! block is read, which is driven). Solves (sI - L) x = r cost one shifted
//! Hessenberg solve of the core, O(core^2), and O(blocks (S I)) for the
//! blocks, by the Woodbury identity on the I x I coupling: with T = sI -
//! core, rho_j(s) = read^T (sI - A_j)^-1 drive and G(s) = sum_j c_j b_j^T
//! rho_j(s),
//!
//! ```text
//! (T + P G Q) w = r_core + P g,   g = sum_j c_j read^T (sI - A_j)^-1 r_j,
//! Q w = (I + H G)^-1 Q T^-1 (r_core + P g),  H = Q T^-1 P,
//! w = T^-1 (r_core + P g) - T^-1 P G (Q w),
//! x_j = (sI - A_j)^-1 (r_j - drive (b_j . Q w)).
//! ```
//!
//! L^T has the same shape (core^T, P' = -Q^T, Q' = -P^T, c_j and b_j
//! exchanged, `read` and `drive` exchanged, A_j^T), so left eigenvectors
//! come from the same code. An eigenvector at a known eigenvalue is found by
//! inverse iteration with these solves, a shift a few roundings off it.

use crate::numeric::hessenberg::{Factored, Shifted};
use nalgebra::{Complex, DMatrix, DVector};

type C64 = Complex<f64>;

/// The bordered system (module doc).
pub struct Bordered {
    core: DMatrix<f64>,
    shifted: Shifted,
    p: DMatrix<f64>,
    q: DMatrix<f64>,
    /// Q^T P and Q Q_h: P and Q in the core's Hessenberg coordinates
    p_reduced: DMatrix<C64>,
    q_expanded: DMatrix<C64>,
    /// A_j, row-major
    blocks: Vec<[[f64; 2]; 2]>,
    /// c_j (blocks x S) and b_j (blocks x I)
    c: DMatrix<f64>,
    b: DMatrix<f64>,
    read: [f64; 2],
    drive: [f64; 2],
    /// the inverse iteration's start (a fixed sequence, made once)
    start: Vec<C64>,
}

/// (sI - A)^-1 of a 2 x 2 block, or None where s is its eigenvalue.
fn resolvent(a: &[[f64; 2]; 2], s: C64) -> Option<[[C64; 2]; 2]> {
    let (d00, d11) = (s - a[0][0], s - a[1][1]);
    let det = d00 * d11 - a[0][1] * a[1][0];
    if det == C64::new(0.0, 0.0) {
        return None;
    }
    let inv = det.inv();
    Some([[d11 * inv, inv * a[0][1]], [inv * a[1][0], d00 * inv]])
}

fn apply2(m: &[[C64; 2]; 2], x: [C64; 2]) -> [C64; 2] {
    [m[0][0] * x[0] + m[0][1] * x[1], m[1][0] * x[0] + m[1][1] * x[1]]
}

/// The solves at one shift s (module doc): T^-1 P, H, G and the LU of I + H G, once.
pub struct At<'a> {
    system: &'a Bordered,
    /// sI - core eliminated once for every solve at s
    factored: Factored,
    /// T^-1 P in the Hessenberg coordinates (core x S)
    y: DMatrix<C64>,
    /// (sI - A_j)^-1 per block
    resolvents: Vec<[[C64; 2]; 2]>,
    /// G(s) (S x I)
    g: DMatrix<C64>,
    /// I + H G, factored
    coupling: nalgebra::LU<C64, nalgebra::Dyn, nalgebra::Dyn>,
}

impl Bordered {
    /// The system of `core` bordered by blocks A_j with P, Q, c_j, b_j (module doc).
    #[allow(clippy::too_many_arguments)] // the parts of the module doc's system, each named
    pub fn new(
        core: DMatrix<f64>,
        p: DMatrix<f64>,
        q: DMatrix<f64>,
        blocks: Vec<[[f64; 2]; 2]>,
        c: DMatrix<f64>,
        b: DMatrix<f64>,
        read: [f64; 2],
        drive: [f64; 2],
    ) -> Bordered {
        let shifted = Shifted::new(core.clone());
        let p_reduced = shifted.reduce(&p).map(|v| C64::new(v, 0.0));
        let q_expanded = shifted.expand_left(&q);
        // a start with no structure the loop could share (a fixed sequence)
        let mut next = crate::numeric::stream::centred(0x9e37_79b9_7f4a_7c15);
        let start = (0..core.nrows() + 2 * blocks.len()).map(|_| C64::new(next(), next())).collect();
        Bordered { core, shifted, p, q, p_reduced, q_expanded, blocks, c, b, read, drive, start }
    }

    /// L^T in the same shape (module doc).
    pub fn transpose(&self) -> Bordered {
        let blocks = self.blocks.iter().map(|a| [[a[0][0], a[1][0]], [a[0][1], a[1][1]]]).collect();
        Bordered::new(self.core.transpose(), -self.q.transpose(), -self.p.transpose(), blocks, self.b.clone(), self.c.clone(), self.drive, self.read)
    }

    /// The core's dimension, and the whole system's.
    pub fn core_dimension(&self) -> usize {
        self.core.nrows()
    }

    pub fn dimension(&self) -> usize {
        self.core.nrows() + 2 * self.blocks.len()
    }

    /// (L - lambda I) x, one row at a time to `row(i, value)` (x = [core; blocks]).
    fn shifted_apply(&self, x: &[C64], lambda: C64, mut row: impl FnMut(usize, C64)) {
        let nc = self.core.nrows();
        let (sensors, inputs) = (self.c.ncols(), self.b.ncols());
        let (w, r) = x.split_at(nc);
        let mut y = vec![C64::new(0.0, 0.0); sensors];
        for (j, rj) in r.chunks_exact(2).enumerate() {
            let read = rj[0] * self.read[0] + rj[1] * self.read[1];
            for (a, ya) in y.iter_mut().enumerate() {
                *ya += read * self.c[(j, a)];
            }
        }
        for i in 0..nc {
            let mut v = -lambda * w[i];
            for (k, wk) in w.iter().enumerate() {
                v += wk * self.core[(i, k)];
            }
            for (a, ya) in y.iter().enumerate() {
                v += ya * self.p[(i, a)];
            }
            row(i, v);
        }
        let qw: Vec<C64> = (0..inputs).map(|i| (0..nc).map(|k| w[k] * self.q[(i, k)]).sum()).collect();
        for (j, rj) in r.chunks_exact(2).enumerate() {
            let a = &self.blocks[j];
            let drive: C64 = (0..inputs).map(|i| qw[i] * self.b[(j, i)]).sum();
            row(nc + 2 * j, rj[0] * a[0][0] + rj[1] * a[0][1] - drive * self.drive[0] - lambda * rj[0]);
            row(nc + 2 * j + 1, rj[0] * a[1][0] + rj[1] * a[1][1] - drive * self.drive[1] - lambda * rj[1]);
        }
    }

    /// |L x - lambda x|, without forming L x.
    pub fn residual(&self, x: &[C64], lambda: C64) -> f64 {
        let mut sum = 0.0;
        self.shifted_apply(x, lambda, |_, v| sum += v.norm_sqr());
        sum.sqrt()
    }

    /// L x (x = [core; blocks]).
    #[cfg(test)]
    fn apply(&self, x: &[C64]) -> Vec<C64> {
        let mut out = vec![C64::new(0.0, 0.0); x.len()];
        self.shifted_apply(x, C64::new(0.0, 0.0), |i, v| out[i] = v);
        out
    }

    /// The solves at s, or None where sI - core, a block or the coupling is singular.
    pub fn at(&self, s: C64) -> Option<At<'_>> {
        let factored = self.shifted.factor(s)?;
        let y = factored.solve(self.p_reduced.clone());
        let h = &self.q_expanded * &y;
        let resolvents: Vec<[[C64; 2]; 2]> = self.blocks.iter().map(|a| resolvent(a, s)).collect::<Option<_>>()?;
        let (sensors, inputs) = (self.c.ncols(), self.b.ncols());
        let mut g = DMatrix::<C64>::zeros(sensors, inputs);
        for (j, r) in resolvents.iter().enumerate() {
            let rd = apply2(r, [C64::new(self.drive[0], 0.0), C64::new(self.drive[1], 0.0)]);
            let rho = rd[0] * self.read[0] + rd[1] * self.read[1];
            for a in 0..sensors {
                let ca = rho * self.c[(j, a)];
                for i in 0..inputs {
                    g[(a, i)] += ca * self.b[(j, i)];
                }
            }
        }
        let mut m = &h * &g;
        for i in 0..inputs {
            m[(i, i)] += C64::new(1.0, 0.0);
        }
        let coupling = m.lu();
        if inputs > 0 && coupling.determinant() == C64::new(0.0, 0.0) {
            return None;
        }
        Some(At { system: self, factored, y, resolvents, g, coupling })
    }
}

impl At<'_> {
    /// x = (sI - L)^-1 r.
    pub fn solve(&self, r: &[C64]) -> Option<Vec<C64>> {
        let sys = self.system;
        let nc = sys.core.nrows();
        let (sensors, inputs) = (sys.c.ncols(), sys.b.ncols());
        let (rc, rr) = r.split_at(nc);
        // g = sum_j c_j read^T (sI - A_j)^-1 r_j
        let mut g = DVector::<C64>::zeros(sensors);
        for (j, rj) in rr.chunks_exact(2).enumerate() {
            let x = apply2(&self.resolvents[j], [rj[0], rj[1]]);
            let read = x[0] * sys.read[0] + x[1] * sys.read[1];
            for a in 0..sensors {
                g[a] += read * sys.c[(j, a)];
            }
        }
        let mut rhs = DMatrix::<C64>::from_column_slice(nc, 1, rc);
        for i in 0..nc {
            for a in 0..sensors {
                rhs[(i, 0)] += g[a] * sys.p[(i, a)];
            }
        }
        let t0 = self.factored.solve(sys.shifted.reduce_complex(&rhs));
        let qt0 = &sys.q_expanded * &t0;
        let qw = self.coupling.solve(&qt0)?;
        let w_reduced = t0 - &self.y * (&self.g * &qw);
        let w = sys.shifted.expand(&w_reduced);
        let mut out: Vec<C64> = w.iter().copied().collect();
        out.reserve(rr.len());
        for (j, rj) in rr.chunks_exact(2).enumerate() {
            let drive: C64 = (0..inputs).map(|i| qw[(i, 0)] * sys.b[(j, i)]).sum();
            let x = apply2(&self.resolvents[j], [rj[0] - drive * sys.drive[0], rj[1] - drive * sys.drive[1]]);
            out.extend_from_slice(&x);
        }
        Some(out)
    }
}

/// The eigenvector of L at its eigenvalue `lambda` (known to rounding), by
/// inverse iteration from a fixed start a few roundings off it: the
/// vector, normalised to unit 2-norm, and its residual |L v - lambda v|;
/// None where every shift tried is singular. The rows `fixed` are held at
/// 0 (the iteration runs in that invariant subspace, where L has one).
pub fn eigenvector(system: &Bordered, lambda: C64, fixed: std::ops::Range<usize>) -> Option<(Vec<C64>, f64)> {
    let start: std::borrow::Cow<[C64]> = if fixed.is_empty() {
        (&system.start[..]).into()
    } else {
        let mut s = system.start.clone();
        s[fixed.clone()].fill(C64::new(0.0, 0.0));
        s.into()
    };
    let unit = |mut v: Vec<C64>| -> Option<Vec<C64>> {
        v[fixed.clone()].fill(C64::new(0.0, 0.0));
        let norm = v.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
        if !(norm.is_finite() && norm > 0.0) {
            return None;
        }
        let inverse = 1.0 / norm;
        v.iter_mut().for_each(|z| *z *= inverse);
        Some(v)
    };
    // the shift a few roundings off lambda where the solve sees it: the
    // core's entries or lambda's own size, not the loop's largest
    // eigenvalue (`scale`, 5e7 at 2000 plant modes), so that a neighbour a
    // small gap away (a slow observer's error eigenvalue beside its plant
    // mode's) is damped by gap / delta per step; two steps (a small
    // residual after one does not say the neighbour is gone)
    let local = lambda.norm() + system.core.amax();
    for offset in [1e2, 1e4, 1e6] {
        let delta = offset * f64::EPSILON * local;
        let shift = lambda + C64::new(delta, delta);
        let Some(at) = system.at(shift) else { continue };
        let Some(first) = at.solve(&start).and_then(unit) else { continue };
        let Some(second) = at.solve(&first).and_then(unit) else { continue };
        let r = system.residual(&second, lambda);
        return Some((second, r));
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A small bordered system: its solves against the dense matrix's, its
    /// transpose the dense transpose, its eigenvectors those of the dense matrix.
    #[test]
    fn bordered_solves_and_eigenvectors_are_the_dense_ones() {
        let mut next = crate::numeric::stream::centred(7);
        let (nc, nb, sensors, inputs) = (4, 3, 2, 1);
        let core = DMatrix::from_fn(nc, nc, |_, _| next());
        let p = DMatrix::from_fn(nc, sensors, |_, _| next());
        let q = DMatrix::from_fn(inputs, nc, |_, _| next());
        let blocks: Vec<[[f64; 2]; 2]> = (0..nb).map(|j| [[0.0, 2.0 + j as f64], [-(2.0 + j as f64), -0.1]]).collect();
        let c = DMatrix::from_fn(nb, sensors, |_, _| next());
        let b = DMatrix::from_fn(nb, inputs, |_, _| next());
        let (read, drive) = ([1.0, 0.0], [0.0, 1.0]);
        let sys = Bordered::new(core.clone(), p.clone(), q.clone(), blocks.clone(), c.clone(), b.clone(), read, drive);
        let d = nc + 2 * nb;
        let mut dense = DMatrix::<f64>::zeros(d, d);
        dense.view_mut((0, 0), (nc, nc)).copy_from(&core);
        for j in 0..nb {
            for i in 0..nc {
                let pc: f64 = (0..sensors).map(|a| p[(i, a)] * c[(j, a)]).sum();
                dense[(i, nc + 2 * j)] += pc * read[0];
                dense[(i, nc + 2 * j + 1)] += pc * read[1];
                let bq: f64 = (0..inputs).map(|u| b[(j, u)] * q[(u, i)]).sum();
                dense[(nc + 2 * j, i)] -= drive[0] * bq;
                dense[(nc + 2 * j + 1, i)] -= drive[1] * bq;
            }
            for r in 0..2 {
                for k in 0..2 {
                    dense[(nc + 2 * j + r, nc + 2 * j + k)] = blocks[j][r][k];
                }
            }
        }
        for (system, matrix) in [(sys.transpose(), dense.transpose()), (sys, dense.clone())] {
            let x: Vec<C64> = (0..d).map(|i| C64::new(i as f64 * 0.3 - 1.0, 0.5)).collect();
            let lx = system.apply(&x);
            let complex = matrix.map(|v| C64::new(v, 0.0));
            let want = &complex * DVector::from_column_slice(&x);
            for i in 0..d {
                assert!((lx[i] - want[i]).norm() < 1e-13, "apply {i}");
            }
            let mu = C64::new(-0.4, 2.2);
            let dense_residual = want.iter().zip(&x).map(|(lx, x)| (lx - mu * x).norm_sqr()).sum::<f64>().sqrt();
            assert!((system.residual(&x, mu) - dense_residual).abs() < 1e-12 * dense_residual, "residual");
            let s = C64::new(0.3, 1.7);
            let solved = system.at(s).expect("regular").solve(&x).expect("solve");
            let shifted = DMatrix::<C64>::identity(d, d) * s - &complex;
            let back = shifted * DVector::from_column_slice(&solved);
            for i in 0..d {
                assert!((back[i] - x[i]).norm() < 1e-12, "solve {i}: {} vs {}", back[i], x[i]);
            }
            for lambda in matrix.complex_eigenvalues().iter() {
                let (v, r) = eigenvector(&system, *lambda, 0..0).expect("eigenvector");
                assert!(r < 1e-12, "{lambda}: residual {r}");
                assert!((v.iter().map(|z| z.norm_sqr()).sum::<f64>() - 1.0).abs() < 1e-12);
            }
        }
    }
}
