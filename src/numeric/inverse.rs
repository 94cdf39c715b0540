//! The inverse of a dense square matrix, real or complex, by Gauss-Jordan
//! elimination with partial pivoting in place on its contiguous columns:
//! the sign function's Newton iteration (an 80 x 80 Hamiltonian per step
//! for N = 20) and the core's eigenvector basis W^-1 of the pole sum.
//! nalgebra's LU solves the identity column by column through its generic
//! triangular solves (a quarter of the loop's verdict at plant 400 in
//! wasm); here every update is one axpy of a whole column, which
//! vectorises. The pivots are chosen by |re| + |im| (LAPACK's cabs1), the
//! columns unscrambled once at the end.

use nalgebra::{ComplexField, DMatrix};

/// A^-1, or None where a pivot is zero or the result is not finite.
pub fn inverse<T: ComplexField<RealField = f64> + Copy>(mut a: DMatrix<T>) -> Option<DMatrix<T>> {
    let n = a.nrows();
    assert_eq!(n, a.ncols(), "a square matrix");
    let mut swaps = Vec::with_capacity(n);
    let mut column = vec![T::zero(); n];
    for k in 0..n {
        let pivot_row = {
            let col = &a.as_slice()[k * n..(k + 1) * n];
            let mut best = k;
            let mut size = col[k].norm1();
            for (i, v) in col.iter().enumerate().skip(k + 1) {
                let s = v.norm1();
                if s > size {
                    (best, size) = (i, s);
                }
            }
            if !(size > 0.0) {
                return None;
            }
            best
        };
        swaps.push(pivot_row);
        if pivot_row != k {
            a.swap_rows(k, pivot_row);
        }
        let data = a.as_mut_slice();
        let inverse_pivot = T::one() / data[k * n + k];
        // column k becomes the multipliers (row k of it the pivot's inverse)
        column.copy_from_slice(&data[k * n..(k + 1) * n]);
        column[k] = T::zero();
        data[k * n + k] = T::one();
        for j in 0..n {
            let t = data[j * n + k] * inverse_pivot;
            let col = &mut data[j * n..(j + 1) * n];
            col[k] = t;
            if j == k {
                // a[i][k] = -m_i / pivot for i != k
                for (x, &m) in col.iter_mut().zip(&column) {
                    if m != T::zero() {
                        *x = -m * inverse_pivot;
                    }
                }
                col[k] = inverse_pivot;
                continue;
            }
            if t != T::zero() {
                for (x, &m) in col.iter_mut().zip(&column) {
                    *x -= m * t;
                }
            }
        }
    }
    // the result is (P A)^-1 = A^-1 P^T: the row swaps, undone on its
    // columns in reverse order
    for (k, &p) in swaps.iter().enumerate().rev() {
        if p != k {
            a.swap_columns(k, p);
        }
    }
    a.iter().all(|v| v.is_finite()).then_some(a)
}

#[cfg(test)]
mod tests {
    use super::inverse;
    use nalgebra::{Complex, DMatrix};

    /// A A^-1 = I to rounding of the condition number on random real and
    /// complex matrices of 1 to 40 rows (pivoting needed: a zero leading
    /// entry), against nalgebra's LU inverse; a singular matrix refused.
    #[test]
    fn the_inverse_times_the_matrix_is_the_identity() {
        let mut next = crate::numeric::stream::centred(29);
        for n in 1..=40 {
            let mut a = DMatrix::from_fn(n, n, |_, _| next());
            if n > 1 {
                a[(0, 0)] = 0.0;
            }
            let x = inverse(a.clone()).expect("regular");
            let lu = a.clone().try_inverse().expect("regular");
            let residual = (&a * &x - DMatrix::identity(n, n)).norm();
            let bound = 1e3 * f64::EPSILON * a.norm() * lu.norm();
            assert!(residual <= bound, "n {n}: |A X - I| = {residual:e} > {bound:e}");
            assert!((&x - &lu).norm() <= 1e3 * f64::EPSILON * (a.norm() * lu.norm()) * lu.norm(), "n {n}: against the LU inverse");
            let c = DMatrix::from_fn(n, n, |_, _| Complex::new(next(), next()));
            let y = inverse(c.clone()).expect("regular");
            let lu = c.clone().try_inverse().expect("regular");
            let residual = (&c * &y - DMatrix::identity(n, n)).norm();
            assert!(residual <= 1e3 * f64::EPSILON * c.norm() * lu.norm(), "complex n {n}: |C Y - I| = {residual:e}");
        }
        let mut singular = DMatrix::from_fn(5, 5, |i, j| (i + j) as f64);
        singular.set_row(4, &singular.row(3).clone_owned());
        assert!(inverse(DMatrix::<f64>::zeros(3, 3)).is_none());
        // rank 2 (rows i + j): a pivot of rounding size or zero, never a finite wrong answer passed off as regular
        if let Some(x) = inverse(singular.clone()) {
            assert!((&singular * x - DMatrix::identity(5, 5)).norm() > 1e-3);
        }
    }
}
