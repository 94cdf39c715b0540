//! Shifted solves (sI - M) X = R at many s for one real matrix M, the
//! frequency response's kernel (Laub, "Efficient multivariable frequency
//! response computations", IEEE TAC 1981): M = Q H Q^T once (Householder,
//! O(n^3)), then each s costs one elimination of the Hessenberg sI - H with
//! partial pivoting between neighbouring rows, O(n^2) per right-hand side,
//! backward stable as Gaussian elimination with partial pivoting is.

use crate::numeric::kernel::dot;
use nalgebra::{Complex, DMatrix};

type C64 = Complex<f64>;

/// M in Hessenberg form, for solves at many shifts.
pub struct Shifted {
    q: DMatrix<f64>,
    n: usize,
    /// -H's rows from the subdiagonal on, one after another ([`row_start`]):
    /// what each solve copies
    rows: Vec<f64>,
    /// the solves' work arrays in the same layout, kept between them
    work: std::cell::RefCell<Split>,
}

/// A complex array as its real and imaginary parts, each contiguous: the
/// elimination's row updates and the substitution's dot products then run
/// in lanes ([`dot`]) instead of on interleaved pairs.
#[derive(Default)]
struct Split {
    re: Vec<f64>,
    im: Vec<f64>,
}

/// Where row i of a Hessenberg matrix stored from its subdiagonal on
/// begins: row 0 holds columns 0.., row i >= 1 columns i - 1.. (n - i + 1
/// entries); row_start(n, n) is the whole length.
fn row_start(n: usize, i: usize) -> usize {
    if i == 0 { 0 } else { n + (i - 1) * (n + 1) - (i - 1) * i / 2 }
}

/// Where entry (i, i) is in that layout.
fn diagonal(n: usize, i: usize) -> usize {
    row_start(n, i) + usize::from(i > 0)
}

impl Shifted {
    pub fn new(m: DMatrix<f64>) -> Self {
        let (q, h) = m.hessenberg().unpack();
        let n = h.nrows();
        let rows = (0..n).flat_map(|i| (i.saturating_sub(1)..n).map(move |j| (i, j))).map(|(i, j)| -h[(i, j)]).collect();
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
        let (re, im): (Vec<f64>, Vec<f64>) = y.iter().map(|z| (z.re, z.im)).unzip();
        (0..n)
            .map(|i| {
                let (first, row) = (i.saturating_sub(1), &self.rows[row_start(n, i)..row_start(n, i + 1)]);
                C64::new(-dot(row, &re[first..]), -dot(row, &im[first..]))
            })
            .collect()
    }

    /// Y = (sI - H)^-1 R for R in the Hessenberg coordinates ([`reduce`]);
    /// None when sI - H is singular to working precision. The elimination
    /// runs on rows held contiguous, pivots compared by |re| + |im| (as
    /// LAPACK's cabs1: no square roots in the sweep), in the work array
    /// kept between solves.
    pub fn solve(&self, s: C64, r: DMatrix<C64>) -> Option<DMatrix<C64>> {
        let mut work = self.work.borrow_mut();
        let steps = self.eliminate(s, &mut work)?;
        Some(substitute(self.n, &work, &steps, r))
    }

    /// sI - H eliminated once, for solves with several right-hand sides
    /// one after another (an inverse iteration's steps): the same
    /// operations as [`Shifted::solve`], so the same numbers.
    pub fn factor(&self, s: C64) -> Option<Factored> {
        let mut a = Split::default();
        let steps = self.eliminate(s, &mut a)?;
        Some(Factored { n: self.n, a, steps })
    }

    /// sI - H into `a` (its rows from the subdiagonal on, [`row_start`])
    /// and its elimination: per column k whether rows k and k + 1 were
    /// swapped and the multiplier of row k taken from row k + 1.
    fn eliminate(&self, s: C64, a: &mut Split) -> Option<Vec<(bool, C64)>> {
        let n = self.n;
        a.re.clear();
        a.re.extend_from_slice(&self.rows);
        a.im.clear();
        a.im.resize(self.rows.len(), 0.0);
        for i in 0..n {
            a.re[diagonal(n, i)] += s.re;
            a.im[diagonal(n, i)] += s.im;
        }
        let scale = a.re.iter().zip(&a.im).fold(0.0f64, |m, (&x, &y)| if x.abs() + y.abs() > m { x.abs() + y.abs() } else { m });
        let at = |re: &[f64], im: &[f64], i: usize| C64::new(re[i], im[i]);
        let mut steps = Vec::with_capacity(n.saturating_sub(1));
        // eliminate the subdiagonal, column by column: row k from column
        // k on, above row k + 1 (which begins at column k)
        for k in 0..n.saturating_sub(1) {
            let (split, from, length) = (row_start(n, k + 1), diagonal(n, k), n - k);
            let (upper_re, lower_re) = a.re.split_at_mut(split);
            let (upper_im, lower_im) = a.im.split_at_mut(split);
            let (upper_re, lower_re) = (&mut upper_re[from..], &mut lower_re[..length]);
            let (upper_im, lower_im) = (&mut upper_im[from..], &mut lower_im[..length]);
            let swapped = cabs1(at(lower_re, lower_im, 0)) > cabs1(at(upper_re, upper_im, 0));
            let (pivot, other) =
                if swapped { (at(lower_re, lower_im, 0), at(upper_re, upper_im, 0)) } else { (at(upper_re, upper_im, 0), at(lower_re, lower_im, 0)) };
            if cabs1(pivot) <= f64::EPSILON * scale {
                return None;
            }
            let factor = other / pivot;
            let (f_re, f_im) = (factor.re, factor.im);
            let rows = lower_re.iter_mut().zip(lower_im.iter_mut()).zip(upper_re.iter_mut().zip(upper_im.iter_mut()));
            if swapped {
                // the rows exchanged and the new lower one reduced, in one
                // pass: upper = lower, lower = upper - factor * lower (the
                // complex product by its parts; an exchange by
                // swap_with_slice went byte by byte)
                for ((b_re, b_im), (u_re, u_im)) in rows {
                    let (p_re, p_im) = (*b_re, *b_im);
                    *b_re = *u_re - (f_re * p_re - f_im * p_im);
                    *b_im = *u_im - (f_re * p_im + f_im * p_re);
                    (*u_re, *u_im) = (p_re, p_im);
                }
            } else if factor != C64::new(0.0, 0.0) {
                // lower -= factor * upper
                for ((b_re, b_im), (u_re, u_im)) in rows {
                    *b_re -= f_re * *u_re - f_im * *u_im;
                    *b_im -= f_re * *u_im + f_im * *u_re;
                }
            }
            steps.push((swapped, factor));
        }
        if n > 0 && cabs1(at(&a.re, &a.im, diagonal(n, n - 1))) <= f64::EPSILON * scale {
            return None;
        }
        Some(steps)
    }
}

/// sI - H eliminated ([`Shifted::factor`]).
pub struct Factored {
    n: usize,
    a: Split,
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
fn substitute(n: usize, a: &Split, steps: &[(bool, C64)], mut r: DMatrix<C64>) -> DMatrix<C64> {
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
    // back substitution on the column's parts, each row's tail four dot
    // products in lanes
    let (mut re, mut im) = (vec![0.0; n], vec![0.0; n]);
    for mut column in r.column_iter_mut() {
        let x = column.as_mut_slice();
        for i in (0..n).rev() {
            // row i from column i on
            let span = diagonal(n, i)..row_start(n, i + 1);
            let (row_re, row_im) = (&a.re[span.clone()], &a.im[span]);
            let (tail_re, tail_im) = (&re[i + 1..], &im[i + 1..]);
            let tail = C64::new(dot(&row_re[1..], tail_re) - dot(&row_im[1..], tail_im), dot(&row_re[1..], tail_im) + dot(&row_im[1..], tail_re));
            let xi = (x[i] - tail) / C64::new(row_re[0], row_im[0]);
            (re[i], im[i]) = (xi.re, xi.im);
            x[i] = xi;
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
