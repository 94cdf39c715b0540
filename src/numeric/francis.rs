//! The eigenvalues of a real matrix by Francis's implicit double-shift QR
//! iteration on its Hessenberg form, with the exceptional shifts of
//! EISPACK's `hqr` (Martin, Peters and Wilkinson, Numer. Math. 14, 1970;
//! LAPACK's `dlahqr` keeps them): after 10 and 20 sweeps without a
//! deflation the shifts are taken from the size of the last subdiagonal
//! entries instead of the trailing 2 x 2 block. Without them the iteration
//! can cycle for ever on matrices whose trailing blocks carry eigenvalues
//! of one modulus (a rotation, a skew matrix minus a small update: the
//! undamped observer's error matrix), which is where nalgebra's Schur
//! decomposition, which has none, gives up.

use nalgebra::{Complex, DMatrix};

type C64 = Complex<f64>;

/// Sweeps per eigenvalue before giving up (EISPACK's 30; LAPACK allows 30 n
/// in all, which this is for a matrix that deflates one value at a time).
const SWEEPS_PER_VALUE: usize = 30;

/// The eigenvalues of `m` (any square real matrix), None where the
/// iteration does not converge.
pub fn eigenvalues(m: DMatrix<f64>) -> Option<Vec<C64>> {
    let n = m.nrows();
    if n == 0 {
        return Some(Vec::new());
    }
    let mut a = m.hessenberg().h();
    hqr(&mut a)
}

fn sign(a: f64, b: f64) -> f64 {
    if b >= 0.0 { a.abs() } else { -a.abs() }
}

/// EISPACK's `hqr` on an upper Hessenberg `a` (overwritten), 0-based.
fn hqr(a: &mut DMatrix<f64>) -> Option<Vec<C64>> {
    let n = a.nrows();
    let mut values = vec![C64::new(0.0, 0.0); n];
    let mut norm = 0.0;
    for i in 0..n {
        for j in i.saturating_sub(1)..n {
            norm += a[(i, j)].abs();
        }
    }
    if norm == 0.0 {
        return Some(values);
    }
    // nn: the last row of the active block, l its first; t the shifts taken
    let mut nn = n as isize - 1;
    let mut t = 0.0;
    while nn >= 0 {
        let mut its = 0;
        loop {
            let e = nn as usize;
            // a small subdiagonal entry splits the active block
            let mut l = e;
            while l >= 1 {
                let mut s = a[(l - 1, l - 1)].abs() + a[(l, l)].abs();
                if s == 0.0 {
                    s = norm;
                }
                if a[(l, l - 1)].abs() + s == s {
                    a[(l, l - 1)] = 0.0;
                    break;
                }
                l -= 1;
            }
            let mut x = a[(e, e)];
            if l == e {
                // one real value
                values[e] = C64::new(x + t, 0.0);
                nn -= 1;
                break;
            }
            let mut y = a[(e - 1, e - 1)];
            let mut w = a[(e, e - 1)] * a[(e - 1, e)];
            if l == e - 1 {
                // a 2 x 2 block: two real values or a conjugate pair
                let p = 0.5 * (y - x);
                let q = p * p + w;
                let z = q.abs().sqrt();
                x += t;
                if q >= 0.0 {
                    let z = p + sign(z, p);
                    values[e - 1] = C64::new(x + z, 0.0);
                    values[e] = C64::new(if z != 0.0 { x - w / z } else { x + z }, 0.0);
                } else {
                    values[e - 1] = C64::new(x + p, z);
                    values[e] = C64::new(x + p, -z);
                }
                nn -= 2;
                break;
            }
            if its == SWEEPS_PER_VALUE {
                return None;
            }
            if its == 10 || its == 20 {
                // the exceptional shift
                t += x;
                for i in 0..=e {
                    a[(i, i)] -= x;
                }
                let s = a[(e, e - 1)].abs() + a[(e - 1, e - 2)].abs();
                x = 0.75 * s;
                y = x;
                w = -0.4375 * s * s;
            }
            its += 1;
            // where the double shift's bulge may start: two consecutive
            // small subdiagonal entries
            let (mut p, mut q, mut r);
            let mut m = e - 2;
            loop {
                let z = a[(m, m)];
                let rr = x - z;
                let ss = y - z;
                p = (rr * ss - w) / a[(m + 1, m)] + a[(m, m + 1)];
                q = a[(m + 1, m + 1)] - z - rr - ss;
                r = a[(m + 2, m + 1)];
                let s = p.abs() + q.abs() + r.abs();
                p /= s;
                q /= s;
                r /= s;
                if m == l {
                    break;
                }
                let u = a[(m, m - 1)].abs() * (q.abs() + r.abs());
                let v = p.abs() * (a[(m - 1, m - 1)].abs() + z.abs() + a[(m + 1, m + 1)].abs());
                if u + v == v {
                    break;
                }
                m -= 1;
            }
            for i in m + 2..=e {
                a[(i, i - 2)] = 0.0;
                if i != m + 2 {
                    a[(i, i - 3)] = 0.0;
                }
            }
            // chase the bulge down with 3 x 3 Householder reflections
            let mut k = m;
            while k < e {
                if k != m {
                    p = a[(k, k - 1)];
                    q = a[(k + 1, k - 1)];
                    r = if k != e - 1 { a[(k + 2, k - 1)] } else { 0.0 };
                    x = p.abs() + q.abs() + r.abs();
                    if x != 0.0 {
                        p /= x;
                        q /= x;
                        r /= x;
                    }
                }
                let s = sign((p * p + q * q + r * r).sqrt(), p);
                if s != 0.0 {
                    if k == m {
                        if l != m {
                            a[(k, k - 1)] = -a[(k, k - 1)];
                        }
                    } else {
                        a[(k, k - 1)] = -s * x;
                    }
                    p += s;
                    x = p / s;
                    y = q / s;
                    let z = r / s;
                    q /= p;
                    r /= p;
                    for j in k..=e {
                        let mut pj = a[(k, j)] + q * a[(k + 1, j)];
                        if k != e - 1 {
                            pj += r * a[(k + 2, j)];
                            a[(k + 2, j)] -= pj * z;
                        }
                        a[(k + 1, j)] -= pj * y;
                        a[(k, j)] -= pj * x;
                    }
                    let last = e.min(k + 3);
                    for i in l..=last {
                        let mut pi = x * a[(i, k)] + y * a[(i, k + 1)];
                        if k != e - 1 {
                            pi += z * a[(i, k + 2)];
                            a[(i, k + 2)] -= pi * r;
                        }
                        a[(i, k + 1)] -= pi * q;
                        a[(i, k)] -= pi;
                    }
                }
                k += 1;
            }
        }
    }
    Some(values)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numeric::stream::centred;

    fn sorted(mut v: Vec<C64>) -> Vec<C64> {
        v.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
        v
    }

    /// Against nalgebra's Schur decomposition on generated matrices, and on
    /// the characteristic polynomial's identities (the trace, the sum of
    /// squares: tr A^2).
    #[test]
    fn agrees_with_a_schur_decomposition_and_the_traces() {
        let mut next = centred(7);
        for n in [1usize, 2, 3, 5, 8, 13, 21, 40] {
            let m = DMatrix::from_fn(n, n, |_, _| 2.0 * next());
            let ours = sorted(eigenvalues(m.clone()).expect("converges"));
            let theirs = sorted(m.clone().complex_eigenvalues().iter().copied().collect());
            for (a, b) in ours.iter().zip(&theirs) {
                assert!((a - b).norm() < 1e-10, "n = {n}: {a} vs {b}");
            }
            let trace: C64 = ours.iter().sum();
            assert!((trace.re - m.trace()).abs() < 1e-12 * n as f64 && trace.im.abs() < 1e-12 * n as f64);
            let squares: C64 = ours.iter().map(|z| z * z).sum();
            assert!((squares.re - (&m * &m).trace()).abs() < 1e-11 * n as f64, "n = {n}");
        }
    }

    /// The cyclic permutation: every eigenvalue of modulus 1, where the
    /// Francis iteration without exceptional shifts makes no progress.
    #[test]
    fn converges_on_a_rotation_where_the_plain_iteration_cycles() {
        for n in [3usize, 4, 6, 10, 20] {
            let m = DMatrix::from_fn(n, n, |i, j| if i == (j + 1) % n { 1.0 } else { 0.0 });
            let values = eigenvalues(m).expect("converges");
            for z in &values {
                assert!((z.norm() - 1.0).abs() < 1e-12, "n = {n}: {z}");
                assert!((z.powu(n as u32) - 1.0).norm() < 1e-11, "n = {n}: {z} is not an n-th root of 1");
            }
        }
    }
}
