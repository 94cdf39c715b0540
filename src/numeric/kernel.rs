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

/// Y = Phi X with Phi in place: register tiles of four rows by four
/// columns (sixteen accumulators, eight vector multiply-adds per two vector
/// loads of Phi), then by two, without packing; the last odd column as a
/// column sweep. Every entry is summed over Phi's columns in order.
fn register_tiles(phi: &[f64], rows: usize, inner: usize, x: &[f64], y: &mut [f64]) {
    let tile_rows = rows - rows % 4;
    let mut columns_x = x.chunks_exact(inner);
    let mut columns_y = y.chunks_exact_mut(rows);
    while columns_x.len() >= 4 {
        let x = [(); 4].map(|_| columns_x.next().unwrap_or_default());
        let mut y = [(); 4].map(|_| columns_y.next().unwrap_or_default());
        for i in (0..tile_rows).step_by(4) {
            let mut acc = [[0.0f64; 4]; 4];
            for ((((column, &b0), &b1), &b2), &b3) in phi.chunks_exact(rows).zip(x[0]).zip(x[1]).zip(x[2]).zip(x[3]) {
                let a = &column[i..i + 4];
                for r in 0..4 {
                    acc[0][r] += a[r] * b0;
                    acc[1][r] += a[r] * b1;
                    acc[2][r] += a[r] * b2;
                    acc[3][r] += a[r] * b3;
                }
            }
            for (y, sums) in y.iter_mut().zip(&acc) {
                y[i..i + 4].copy_from_slice(sums);
            }
        }
        remaining_rows(phi, rows, tile_rows, x, y);
    }
    if columns_x.len() >= 2 {
        let x = [(); 2].map(|_| columns_x.next().unwrap_or_default());
        let mut y = [(); 2].map(|_| columns_y.next().unwrap_or_default());
        for i in (0..tile_rows).step_by(4) {
            let mut acc = [[0.0f64; 4]; 2];
            for ((column, &b0), &b1) in phi.chunks_exact(rows).zip(x[0]).zip(x[1]) {
                let a = &column[i..i + 4];
                for r in 0..4 {
                    acc[0][r] += a[r] * b0;
                    acc[1][r] += a[r] * b1;
                }
            }
            for (y, sums) in y.iter_mut().zip(&acc) {
                y[i..i + 4].copy_from_slice(sums);
            }
        }
        remaining_rows(phi, rows, tile_rows, x, y);
    }
    if let (Some(x0), Some(y0)) = (columns_x.next(), columns_y.next()) {
        apply(phi, x0, y0);
    }
}

/// Rows from `first` on of Y = Phi X for the columns of `x` and `y` (those
/// below a multiple of four rows: the tiles' remainder).
fn remaining_rows<const C: usize>(phi: &[f64], rows: usize, first: usize, x: [&[f64]; C], mut y: [&mut [f64]; C]) {
    for i in first..rows {
        let mut sums = [0.0f64; C];
        for (k, column) in phi.chunks_exact(rows).enumerate() {
            for (s, x) in sums.iter_mut().zip(&x) {
                *s += column[i] * x[k];
            }
        }
        for (y, s) in y.iter_mut().zip(sums) {
            y[i] = s;
        }
    }
}

/// One step of a propagation stored state-major (`d` rows of `stride`
/// samples, one state's series per row): samples `to..to + width` of every
/// row as Phi (d x d, column-major) times samples `from..from + width`
/// (from + width <= to, so that the two do not overlap). Tiles of four
/// rows by four samples (sixteen accumulators, the samples in lanes), each
/// entry summed over Phi's columns in order from zero, as
/// [`block_product`] sums it.
pub fn advance_rows(phi: &[f64], d: usize, states: &mut [f64], stride: usize, from: usize, to: usize, width: usize) {
    debug_assert!(from + width <= to && to + width <= stride && phi.len() == d * d);
    let (tile_rows, tile_samples) = (d - d % 4, width - width % 4);
    for i in (0..tile_rows).step_by(4) {
        for s in (0..tile_samples).step_by(4) {
            let mut acc = [[0.0f64; 4]; 4];
            for (row, column) in states.chunks_exact(stride).zip(phi.chunks_exact(d)) {
                let x = &row[from + s..from + s + 4];
                let a = &column[i..i + 4];
                for r in 0..4 {
                    for c in 0..4 {
                        acc[r][c] += a[r] * x[c];
                    }
                }
            }
            for (r, sums) in acc.iter().enumerate() {
                states[(i + r) * stride + to + s..][..4].copy_from_slice(sums);
            }
        }
    }
    // the rows and samples beyond the tiles, one sum at a time
    for i in 0..d {
        let first = if i < tile_rows { tile_samples } else { 0 };
        for s in first..width {
            let mut sum = 0.0;
            for (k, column) in phi.chunks_exact(d).enumerate() {
                sum += column[i] * states[k * stride + from + s];
            }
            states[i * stride + to + s] = sum;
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

/// True when every value is a finite number: x * 0 is NaN exactly for
/// infinite or NaN x, summed in sixteen independent lanes, so that the sum
/// vectorises and eight vector additions are in flight at once (four lanes
/// waited on the latency of each addition).
pub fn finite(v: &[f64]) -> bool {
    let mut lanes = [0.0f64; 16];
    let chunks = v.chunks_exact(16);
    let rest: f64 = chunks.remainder().iter().map(|x| x * 0.0).sum();
    for chunk in chunks {
        for (lane, x) in lanes.iter_mut().zip(chunk) {
            *lane += x * 0.0;
        }
    }
    lanes.iter().sum::<f64>() + rest == 0.0
}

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
    use super::{CACHE_LINE, advance_rows, block_product, dot, finite};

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
        for (case, &(rows, inner, width)) in [
            (1, 1, 1),
            (3, 5, 7),
            (8, 8, 2),
            (13, 9, 3),
            (40, 40, 37),
            (12, 7, 5),
            (4, 4, 4),
            (130, 130, 9),
            (131, 257, 6),
            (300, 600, 5),
            (7, 3000, 4),
            (4040, 5, 3),
        ]
        .iter()
        .enumerate()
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

    /// The state-major step against the triple loop, on every remainder of
    /// its tiles (rows and samples), the other samples left as they were.
    #[test]
    fn advance_rows_is_the_matrix_product_of_the_rows() {
        for (case, &(d, width)) in [(1, 1), (2, 3), (3, 4), (4, 5), (6, 8), (8, 32), (40, 32), (41, 33), (40, 7)].iter().enumerate() {
            let stride = 3 * width + 5;
            let (from, to) = (2, 2 + width + 1);
            let phi = stream(200 + case as u64, d * d);
            let before = stream(300 + case as u64, d * stride);
            let mut states = before.clone();
            advance_rows(&phi, d, &mut states, stride, from, to, width);
            for i in 0..d {
                for s in 0..stride {
                    let got = states[i * stride + s];
                    if (to..to + width).contains(&s) {
                        let x = |k: usize| before[k * stride + from + s - to];
                        let exact: f64 = (0..d).map(|k| phi[k * d + i] * x(k)).sum();
                        let size: f64 = (0..d).map(|k| (phi[k * d + i] * x(k)).abs()).sum();
                        assert!((got - exact).abs() <= 1e-14 * size, "d {d}, width {width}: row {i}, sample {s}");
                    } else {
                        assert_eq!(got, before[i * stride + s], "d {d}, width {width}: row {i}, sample {s} is not the step's");
                    }
                }
            }
        }
    }

    /// Finite exactly when no value is infinite or NaN, wherever it sits in
    /// the lanes.
    #[test]
    fn finite_finds_every_non_finite_value() {
        for n in [0, 1, 15, 16, 17, 100] {
            let v: Vec<f64> = (0..n).map(|i| 1e300 * (i as f64 - 7.0)).collect();
            assert!(finite(&v), "n {n}");
            for i in 0..n {
                for bad in [f64::INFINITY, f64::NEG_INFINITY, f64::NAN] {
                    let mut w = v.clone();
                    w[i] = bad;
                    assert!(!finite(&w), "n {n}: {bad} at {i}");
                }
            }
        }
    }
}
