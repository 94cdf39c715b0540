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

/// Y = Phi X for a column-major Phi of `rows` rows (rows x inner) and
/// column-major X (inner x w), Y (rows x w): register tiles of four rows by
/// two columns (eight accumulators, six loads per eight multiply-adds)
/// without packing, for targets where matrixmultiply has only its scalar
/// fallback (wasm).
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
