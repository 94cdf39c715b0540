//! The dense kernels the propagation and the matrix exponential share:
//! products of column-major blocks (Y = Phi X), tiled for wasm where
//! matrixmultiply has only a scalar fallback.

use nalgebra::{DMatrix, DMatrixView, DMatrixViewMut};

/// From this state dimension on, a block of samples is one matrix product.
const GEMM_DIMENSION: usize = 8;

/// Y = Phi X for column-major Phi (r x n), X (n x w), Y (r x w), written in
/// place: the tiled [`block_product`] in wasm (matrixmultiply has no SIMD
/// kernel there, and its scalar fallback packs and masks every tile),
/// matrixmultiply natively where a product pays, column sweeps below.
pub fn multiply_columns(phi: &DMatrix<f64>, x: &[f64], y: &mut [f64]) {
    let (rows, inner) = phi.shape();
    let width = x.len() / inner;
    if cfg!(target_arch = "wasm32") {
        block_product(phi.as_slice(), rows, x, y);
    } else if rows.max(inner) >= GEMM_DIMENSION && width > 1 {
        phi.mul_to(&DMatrixView::from_slice(x, inner, width), &mut DMatrixViewMut::from_slice(y, rows, width));
    } else {
        for (column_x, column_y) in x.chunks_exact(inner).zip(y.chunks_exact_mut(rows)) {
            apply(phi.as_slice(), column_x, column_y);
        }
    }
}

/// A B through [`multiply_columns`] (wasm: the tiled kernel instead of
/// matrixmultiply's scalar fallback).
pub fn product(a: &DMatrix<f64>, b: &DMatrix<f64>) -> DMatrix<f64> {
    assert_eq!(a.ncols(), b.nrows(), "the inner dimensions agree");
    let mut y = DMatrix::zeros(a.nrows(), b.ncols());
    multiply_columns(a, b.as_slice(), y.as_mut_slice());
    y
}

/// Products with Phi up to this many entries (128 KiB, within a core's L2)
/// run as [`register_tiles`]; larger ones as [`packed_panels`], which keep
/// a panel of Phi in L1 for a whole block of columns.
const CACHED_ENTRIES: usize = 16384;

/// Y = Phi X for a column-major Phi of `rows` rows (rows x inner) and
/// column-major X (inner x w), Y (rows x w), for targets where
/// matrixmultiply has only its scalar fallback (wasm): register tiles over
/// Phi in place where it stays in cache, packed panels where it does not
/// (a loop's eigenvectors, d up to 4040: 130 MB, once per block of samples
/// instead of once per two samples).
pub fn block_product(phi: &[f64], rows: usize, x: &[f64], y: &mut [f64]) {
    if rows == 0 {
        return;
    }
    let inner = phi.len() / rows;
    debug_assert_eq!(rows * inner, phi.len());
    if inner == 0 {
        y.fill(0.0);
        return;
    }
    if phi.len() <= CACHED_ENTRIES {
        register_tiles(phi, rows, inner, x, y);
    } else if (phi.as_ptr() as usize).is_multiple_of(CACHE_LINE) {
        packed_panels(phi, rows, inner, x, y);
    } else {
        // the panels read four rows of every column: off a cache line's
        // start the same sweep ran 25 % slower in wasm (the whole analysis
        // of a 1000-mode loop, Phi its 2040 x 2040 eigenvectors), so Phi is
        // copied to one first (a copy of Phi per block of columns: a few
        // percent of the product's own reads of it)
        let mut copy: Vec<f64> = Vec::with_capacity(phi.len() + CACHE_LINE / 8);
        let offset = copy.as_ptr().align_offset(CACHE_LINE);
        copy.resize(offset, 0.0);
        copy.extend_from_slice(phi);
        packed_panels(&copy[offset..], rows, inner, x, y);
    }
}

/// Bytes per cache line.
const CACHE_LINE: usize = 64;

/// Rows of a packed panel, columns of X per register tile, and the depth of
/// a panel (PANEL_ROWS x PANEL_DEPTH doubles: 8 KiB).
const PANEL_ROWS: usize = 4;
const PANEL_COLUMNS: usize = 4;
const PANEL_DEPTH: usize = 256;

/// Y = Phi X by panels: Phi's rows i..i+4 over inner columns k..k+256
/// copied contiguous (8 KiB, in L1), then swept against every column of X
/// in tiles of four (sixteen accumulators, two vector loads of Phi and four
/// of X per sixteen multiply-adds); Y accumulates over the depth.
fn packed_panels(phi: &[f64], rows: usize, inner: usize, x: &[f64], y: &mut [f64]) {
    let width = x.len() / inner;
    y[..rows * width].fill(0.0);
    let mut panel = [0.0f64; PANEL_ROWS * PANEL_DEPTH];
    for k0 in (0..inner).step_by(PANEL_DEPTH) {
        let depth = PANEL_DEPTH.min(inner - k0);
        for i0 in (0..rows).step_by(PANEL_ROWS) {
            let height = PANEL_ROWS.min(rows - i0);
            for (kk, packed) in panel.chunks_exact_mut(PANEL_ROWS).take(depth).enumerate() {
                let column = &phi[(k0 + kk) * rows + i0..][..height];
                packed[..height].copy_from_slice(column);
                packed[height..].fill(0.0);
            }
            let a = &panel[..depth * PANEL_ROWS];
            let segment = |j: usize| &x[j * inner + k0..][..depth];
            let mut j = 0;
            while j + PANEL_COLUMNS <= width {
                let mut acc = [[0.0f64; PANEL_ROWS]; PANEL_COLUMNS];
                for ((((a4, &b0), &b1), &b2), &b3) in a.chunks_exact(PANEL_ROWS).zip(segment(j)).zip(segment(j + 1)).zip(segment(j + 2)).zip(segment(j + 3)) {
                    for r in 0..PANEL_ROWS {
                        acc[0][r] += a4[r] * b0;
                        acc[1][r] += a4[r] * b1;
                        acc[2][r] += a4[r] * b2;
                        acc[3][r] += a4[r] * b3;
                    }
                }
                for (c, sums) in acc.iter().enumerate() {
                    for (yi, s) in y[(j + c) * rows + i0..][..height].iter_mut().zip(sums) {
                        *yi += s;
                    }
                }
                j += PANEL_COLUMNS;
            }
            for j in j..width {
                let mut sums = [0.0f64; PANEL_ROWS];
                for (a4, &b) in a.chunks_exact(PANEL_ROWS).zip(segment(j)) {
                    for r in 0..PANEL_ROWS {
                        sums[r] += a4[r] * b;
                    }
                }
                for (yi, s) in y[j * rows + i0..][..height].iter_mut().zip(&sums) {
                    *yi += s;
                }
            }
        }
    }
}

/// Y = Phi X with Phi in place: register tiles of four rows by two columns
/// (eight accumulators, six loads per eight multiply-adds) without packing.
fn register_tiles(phi: &[f64], rows: usize, inner: usize, x: &[f64], y: &mut [f64]) {
    let tile_rows = rows - rows % 4;
    let mut columns_x = x.chunks_exact(inner);
    let mut columns_y = y.chunks_exact_mut(rows);
    loop {
        match (columns_x.next(), columns_x.next()) {
            (Some(x0), Some(x1)) => {
                let (Some(y0), Some(y1)) = (columns_y.next(), columns_y.next()) else { return };
                for i in (0..tile_rows).step_by(4) {
                    let (mut acc0, mut acc1) = ([0.0f64; 4], [0.0f64; 4]);
                    for ((column, &b0), &b1) in phi.chunks_exact(rows).zip(x0).zip(x1) {
                        let a = &column[i..i + 4];
                        for r in 0..4 {
                            acc0[r] += a[r] * b0;
                            acc1[r] += a[r] * b1;
                        }
                    }
                    y0[i..i + 4].copy_from_slice(&acc0);
                    y1[i..i + 4].copy_from_slice(&acc1);
                }
                for i in tile_rows..rows {
                    let (mut s0, mut s1) = (0.0, 0.0);
                    for ((column, &b0), &b1) in phi.chunks_exact(rows).zip(x0).zip(x1) {
                        s0 += column[i] * b0;
                        s1 += column[i] * b1;
                    }
                    y0[i] = s0;
                    y1[i] = s1;
                }
            }
            (Some(x0), None) => {
                if let Some(y0) = columns_y.next() {
                    apply(phi, x0, y0);
                }
                return;
            }
            _ => return,
        }
    }
}

/// y = Phi x for a column-major Phi of y.len() rows and x.len() columns, as
/// column sweeps that vectorise (into a register-sized accumulator for
/// short y).
fn apply(phi: &[f64], x: &[f64], y: &mut [f64]) {
    let rows = y.len();
    if rows <= SMALL_DIMENSION {
        let mut acc = [0.0f64; SMALL_DIMENSION];
        let acc = &mut acc[..rows];
        for (column, &xj) in phi.chunks_exact(rows).zip(x) {
            for (a, &p) in acc.iter_mut().zip(column) {
                *a += p * xj;
            }
        }
        y.copy_from_slice(acc);
        return;
    }
    y.fill(0.0);
    for (column, &xj) in phi.chunks_exact(rows).zip(x) {
        for (yi, &p) in y.iter_mut().zip(column) {
            *yi += p * xj;
        }
    }
}

/// Outputs up to this length accumulate on the stack in [`apply`].
const SMALL_DIMENSION: usize = 16;

/// sum a_i b_i over equal-length slices, in eight independent lanes (the
/// sum vectorises, and four vector additions are in flight at once): not
/// the sequential order, so its last bits differ from a plain loop's.
pub fn dot(a: &[f64], b: &[f64]) -> f64 {
    debug_assert_eq!(a.len(), b.len());
    let mut lanes = [0.0f64; 8];
    let (chunks_a, chunks_b) = (a.chunks_exact(8), b.chunks_exact(8));
    let rest: f64 = chunks_a.remainder().iter().zip(chunks_b.remainder()).map(|(x, y)| x * y).sum();
    for (ca, cb) in chunks_a.zip(chunks_b) {
        for ((lane, x), y) in lanes.iter_mut().zip(ca).zip(cb) {
            *lane += x * y;
        }
    }
    lanes.iter().sum::<f64>() + rest
}

#[cfg(test)]
mod tests {
    use super::{CACHE_LINE, block_product, dot};

    /// A fixed pseudo-random stream in [-1, 1).
    fn stream(seed: u64, count: usize) -> Vec<f64> {
        let mut next = crate::numeric::stream::centred(seed);
        (0..count).map(|_| 2.0 * next()).collect()
    }

    /// The lane sum: exact where every product and partial sum is an
    /// integer (any order gives it), within n eps of the absolute sum
    /// otherwise (the bound of every summation order).
    #[test]
    fn the_lane_dot_is_the_exact_sum_to_rounding() {
        for n in [0, 1, 7, 8, 9, 100, 1001] {
            let a: Vec<f64> = (0..n).map(|i| ((i * 7919) % 1000) as f64 - 500.0).collect();
            let b: Vec<f64> = (0..n).map(|i| ((i * 104729) % 777) as f64 - 300.0).collect();
            let exact: i64 = a.iter().zip(&b).map(|(x, y)| (*x as i64) * (*y as i64)).sum();
            assert_eq!(dot(&a, &b), exact as f64, "n {n}: integer products are exact in any order");
            let c: Vec<f64> = a.iter().map(|x| x / 3.0).collect();
            let size: f64 = c.iter().zip(&b).map(|(x, y)| (x * y).abs()).sum();
            assert!((dot(&c, &b) - exact as f64 / 3.0).abs() <= (n as f64 + 2.0) * f64::EPSILON * size, "n {n}");
        }
    }

    /// Both kernels (in place and packed) against the triple loop, on shapes
    /// with every remainder of the tiles and depths beyond one panel.
    #[test]
    fn block_product_is_the_matrix_product() {
        for (case, &(rows, inner, width)) in
            [(1, 1, 1), (3, 5, 7), (8, 8, 2), (13, 9, 3), (130, 130, 9), (131, 257, 6), (300, 600, 5), (7, 3000, 4), (4040, 5, 3)].iter().enumerate()
        {
            // Phi from every offset of a cache line (the panels' path copies
            // it to a line's start where it is off one)
            let stored = stream(case as u64, rows * inner + CACHE_LINE / 8);
            let x = stream(100 + case as u64, inner * width);
            for shift in 0..CACHE_LINE / 8 {
                let phi = &stored[shift..shift + rows * inner];
                let mut y = vec![f64::NAN; rows * width];
                block_product(phi, rows, &x, &mut y);
                for j in 0..width {
                    for i in 0..rows {
                        let exact: f64 = (0..inner).map(|k| phi[k * rows + i] * x[j * inner + k]).sum();
                        let size: f64 = (0..inner).map(|k| (phi[k * rows + i] * x[j * inner + k]).abs()).sum();
                        assert!((y[j * rows + i] - exact).abs() <= 1e-14 * size, "{rows} x {inner} x {width} at ({i}, {j}), Phi {shift} doubles off");
                    }
                }
            }
        }
    }
}
