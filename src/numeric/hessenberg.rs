//! Shifted solves (sI - M) X = R at many s for one real matrix M, the
//! frequency response's kernel (Laub, "Efficient multivariable frequency
//! response computations", IEEE TAC 1981): M = Q H Q^T once (Householder,
//! O(n^3)), then each s costs one elimination of the Hessenberg sI - H with
//! partial pivoting between neighbouring rows, O(n^2) per right-hand side,
//! backward stable as Gaussian elimination with partial pivoting is.

use nalgebra::{Complex, DMatrix};

type C64 = Complex<f64>;

/// M in Hessenberg form, for solves at many shifts.
pub struct Shifted {
    q: DMatrix<f64>,
    n: usize,
    /// -H row-major: what each solve copies (from the subdiagonal on)
    rows: Vec<f64>,
    /// the solves' n x n work array, kept between them (only the entries
    /// from the subdiagonal on are written and read: nothing to clear)
    work: std::cell::RefCell<Vec<C64>>,
}

impl Shifted {
    pub fn new(m: DMatrix<f64>) -> Self {
        let (q, h) = m.hessenberg().unpack();
        let n = h.nrows();
        let rows = (0..n).flat_map(|i| (0..n).map(move |j| (i, j))).map(|(i, j)| -h[(i, j)]).collect();
        Shifted { q, n, rows, work: Default::default() }
    }

    /// Q^T R: a right-hand side in the Hessenberg coordinates, computed once.
    pub fn reduce(&self, r: &DMatrix<f64>) -> DMatrix<f64> {
        self.q.transpose() * r
    }

    /// Q^T R for a complex R.
    pub fn reduce_complex(&self, r: &DMatrix<C64>) -> DMatrix<C64> {
        split_product(r, |part| self.q.tr_mul(&part))
    }

    /// L Q: a row block that reads a solution (L (sI - M)^-1 R = (L Q) (sI - H)^-1 (Q^T R)), computed once.
    pub fn expand_left(&self, l: &DMatrix<f64>) -> DMatrix<C64> {
        (l * &self.q).map(|v| C64::new(v, 0.0))
    }

    /// Q Y: a solution back in M's coordinates.
    pub fn expand(&self, y: &DMatrix<C64>) -> DMatrix<C64> {
        split_product(y, |part| &self.q * part)
    }

    /// The dimension of M.
    pub fn dimension(&self) -> usize {
        self.n
    }

    /// H y for y in the Hessenberg coordinates.
    pub fn times(&self, y: &[C64]) -> Vec<C64> {
        let n = self.n;
        let mut out = vec![C64::new(0.0, 0.0); n];
        for (i, o) in out.iter_mut().enumerate() {
            let first = i.saturating_sub(1);
            *o = -self.rows[i * n + first..(i + 1) * n].iter().zip(&y[first..]).map(|(&h, v)| v * h).sum::<C64>();
        }
        out
    }

    /// Y = (sI - H)^-1 R for R in the Hessenberg coordinates ([`reduce`]);
    /// None when sI - H is singular to working precision. The elimination
    /// runs on rows held contiguous, pivots compared by |re| + |im| (as
    /// LAPACK's cabs1: no square roots in the sweep), in the work array
    /// kept between solves.
    pub fn solve(&self, s: C64, r: DMatrix<C64>) -> Option<DMatrix<C64>> {
        let mut work = self.work.borrow_mut();
        work.resize(self.n * self.n, C64::new(0.0, 0.0));
        let steps = self.eliminate(s, &mut work)?;
        Some(substitute(self.n, &work, &steps, r))
    }

    /// sI - H eliminated once, for solves with several right-hand sides
    /// one after another (an inverse iteration's steps): the same
    /// operations as [`Shifted::solve`], so the same numbers.
    pub fn factor(&self, s: C64) -> Option<Factored> {
        let mut a = vec![C64::new(0.0, 0.0); self.n * self.n];
        let steps = self.eliminate(s, &mut a)?;
        Some(Factored { n: self.n, a, steps })
    }

    /// sI - H into `a` (row-major, from the subdiagonal on) and its
    /// elimination: per column k whether rows k and k + 1 were swapped and
    /// the multiplier of row k taken from row k + 1.
    fn eliminate(&self, s: C64, a: &mut [C64]) -> Option<Vec<(bool, C64)>> {
        let n = self.n;
        let mut scale = 0.0f64;
        for i in 0..n {
            let span = i * n + i.saturating_sub(1)..(i + 1) * n;
            for (x, &v) in a[span.clone()].iter_mut().zip(&self.rows[span.clone()]) {
                *x = C64::new(v, 0.0);
            }
            a[i * n + i] += s;
            scale = a[span].iter().fold(scale, |m, &z| if cabs1(z) > m { cabs1(z) } else { m });
        }
        let mut steps = Vec::with_capacity(n.saturating_sub(1));
        // eliminate the subdiagonal, column by column
        for k in 0..n.saturating_sub(1) {
            let swapped = cabs1(a[(k + 1) * n + k]) > cabs1(a[k * n + k]);
            if swapped {
                let (upper, lower) = a.split_at_mut((k + 1) * n);
                upper[k * n + k..].swap_with_slice(&mut lower[k..n]);
            }
            let pivot = a[k * n + k];
            if cabs1(pivot) <= f64::EPSILON * scale {
                return None;
            }
            let factor = a[(k + 1) * n + k] / pivot;
            if factor != C64::new(0.0, 0.0) {
                let (upper, lower) = a.split_at_mut((k + 1) * n);
                for (below, &above) in lower[k..n].iter_mut().zip(&upper[k * n + k..]) {
                    *below -= factor * above;
                }
            }
            steps.push((swapped, factor));
        }
        if n > 0 && cabs1(a[n * n - 1]) <= f64::EPSILON * scale {
            return None;
        }
        Some(steps)
    }
}

/// sI - H eliminated ([`Shifted::factor`]).
pub struct Factored {
    n: usize,
    a: Vec<C64>,
    steps: Vec<(bool, C64)>,
}

impl Factored {
    /// (sI - H)^-1 R.
    pub fn solve(&self, r: DMatrix<C64>) -> DMatrix<C64> {
        substitute(self.n, &self.a, &self.steps, r)
    }
}

fn cabs1(z: C64) -> f64 {
    z.re.abs() + z.im.abs()
}

/// The elimination's steps applied to R, then the back substitution with
/// the eliminated upper triangle.
fn substitute(n: usize, a: &[C64], steps: &[(bool, C64)], mut r: DMatrix<C64>) -> DMatrix<C64> {
    for (k, &(swapped, factor)) in steps.iter().enumerate() {
        if swapped {
            r.swap_rows(k, k + 1);
        }
        if factor != C64::new(0.0, 0.0) {
            for j in 0..r.ncols() {
                let v = r[(k, j)];
                r[(k + 1, j)] -= factor * v;
            }
        }
    }
    for mut column in r.column_iter_mut() {
        let x = column.as_mut_slice();
        for i in (0..n).rev() {
            let row = &a[i * n..(i + 1) * n];
            let tail: C64 = row[i + 1..].iter().zip(&x[i + 1..]).map(|(p, v)| p * v).sum();
            x[i] = (x[i] - tail) / row[i];
        }
    }
    r
}

/// A real matrix times a complex X, as the real products of X's real and
/// imaginary parts (no complex copy of the real matrix per call).
fn split_product(x: &DMatrix<C64>, real: impl Fn(DMatrix<f64>) -> DMatrix<f64>) -> DMatrix<C64> {
    let re = real(x.map(|z| z.re));
    let im = real(x.map(|z| z.im));
    re.zip_map(&im, C64::new)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_shifted_solve_is_the_dense_one() {
        // a fixed pseudo-random M, shifts on and off the imaginary axis
        let mut next = crate::numeric::stream::centred(12345);
        let n = 9;
        let m = DMatrix::from_fn(n, n, |_, _| next());
        let r = DMatrix::from_fn(n, 2, |_, _| next());
        let shifted = Shifted::new(m.clone());
        for s in [C64::new(0.0, 0.3), C64::new(-1.0, 4.0), C64::new(0.2, 0.0), C64::new(0.0, 1e5)] {
            let y = shifted.solve(s, shifted.reduce(&r).map(|v| C64::new(v, 0.0))).expect("regular");
            let x = shifted.expand(&y);
            let mut dense = m.map(|v| C64::new(-v, 0.0));
            for i in 0..n {
                dense[(i, i)] += s;
            }
            let want = dense.lu().solve(&r.map(|v| C64::new(v, 0.0))).expect("regular");
            let error = (&x - &want).norm() / want.norm();
            assert!(error < 1e-13, "s = {s}: {error:e}");
        }
        // singular: s an eigenvalue of a diagonal M
        let d = Shifted::new(DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![1.0, 2.0, 3.0])));
        assert!(d.solve(C64::new(2.0, 0.0), DMatrix::from_element(3, 1, C64::new(1.0, 0.0))).is_none());
    }
}
