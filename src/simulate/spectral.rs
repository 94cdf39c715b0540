//! The feedback loop with spillover propagated in its own eigenvectors,
//! found by the loop's structure instead of a dense exponential.
//!
//! In balanced coordinates and the state [z_N; e; z_R] (the plant's first N
//! modes, the observer's error e = z_N - z_hat, the plant's other modes) the
//! loop is a core of 4N states, [[A_N - B_N K_x, B_N K_x], [0, A_N - F_x
//! C_N]], bordered by the residual modes' 2 x 2 blocks: they are driven by
//! u = u_ext - K_x (z_N - e) and seen by the error through -F_x y_R
//! ([`crate::numeric::bordered`]). Its eigenvalues are the loop's
//! (control::structured, or the dense fallback); each eigenvector, right
//! and left, is one inverse iteration of that shape, O((4N)^2 + plant_modes
//! S I) per eigenvalue, so that all of them cost O(d ((4N)^2 + plant_modes
//! S I)) instead of the exponential's O(d^3) (d = 2 plant_modes + 2N).
//!
//! With them the state is exact at every sample,
//!
//! ```text
//! x(t) = sum_k v_k z_k(t) + X_sines s(t) + X_steps u_steps(t),
//! ```
//!
//! the homogeneous coordinates z_k = c_k e^(lambda_k t) (c = W^T x_h(0),
//! biorthogonal left eigenvectors), a sine's particular solution
//! Re X' A sin + Im X' A cos with (i nu - L) X' = f, a step's constant
//! (-L)^-1 f switched on at its onset, where the homogeneous part takes the
//! jump back (so that x is continuous, as the exponential keeps it). One
//! sample is one product of V (d x d, real: a conjugate pair's columns 2
//! Re v, -2 Im v) with the coordinates, BLOCK samples at a time.
//!
//! Exact as long as the eigenvectors are a well-conditioned basis: where
//! x(0) is not rebuilt from them to 1e-9, or the sum of |c_k| |v_k| exceeds
//! 1e6 |x(0)| (rounding amplified beyond 1e-10), or an eigenvector's
//! residual is not at rounding, this returns None and the caller
//! propagates the dense exponential (model.md, "Time propagation").

use crate::model::balanced;
use crate::numeric::bordered::{Bordered, eigenvector};
use crate::numeric::kernel::multiply_columns;
use crate::scenario::Signal;
use crate::simulate::exosystem::Exosystem;
use crate::simulate::series::{initial_error, time_grid};
use crate::simulate::{Filling, Loop, Rows, Run};
use nalgebra::{Complex, DMatrix};

type C64 = Complex<f64>;

/// Samples per product.
const BLOCK: usize = 64;

/// The largest amplification of rounding, sum |c_k| |v_k| / |x(0)|, trusted.
pub const MAX_AMPLIFICATION: f64 = 1e6;

/// The loop's states: per plant mode q_j, p_j (model coordinates,
/// [mode][sample]) and the error in balanced coordinates (samples x 2N,
/// one column per state).
pub struct States {
    pub q: Rows,
    pub p: Rows,
    pub errors: DMatrix<f64>,
}

/// The loop (module doc) as a bordered system, and the external inputs'
/// drive f_i (one vector of the state per input).
fn bordered(lp: &Loop, gain: &DMatrix<f64>, rest: &balanced::Balanced) -> (Bordered, Vec<Vec<f64>>) {
    let (plant, n) = (lp.plant, lp.n());
    let total = plant.modes();
    let (inputs, sensors) = (plant.inputs(), plant.sensors());
    let model = plant.truncated(n);
    let bal = balanced::Balanced::of(&model);
    let a = bal.a();
    let b_x = bal.b(&model);
    let c_x = bal.c(&model);
    // K_x = K D^-1, F_x = D F
    let k_x = DMatrix::from_fn(inputs, 2 * n, |i, c| gain[(i, c)] / bal.scale[c]);
    let f_x = DMatrix::from_fn(2 * n, sensors, |r, s| if r % 2 == 0 { bal.scale[r] * lp.observer.f[(r / 2, s)] } else { 0.0 });
    let bk = &b_x * &k_x;
    let mut core = DMatrix::zeros(4 * n, 4 * n);
    core.view_mut((0, 0), (2 * n, 2 * n)).copy_from(&(&a - &bk));
    core.view_mut((0, 2 * n), (2 * n, 2 * n)).copy_from(&bk);
    core.view_mut((2 * n, 2 * n), (2 * n, 2 * n)).copy_from(&(&a - &f_x * &c_x));
    // y_R enters the error as -F_x y_R; u = u_ext - Q [z_N; e], Q = [K_x, -K_x]
    let p = DMatrix::from_fn(4 * n, sensors, |r, s| if r >= 2 * n { -f_x[(r - 2 * n, s)] } else { 0.0 });
    let q = DMatrix::from_fn(inputs, 4 * n, |i, c| if c < 2 * n { k_x[(i, c)] } else { -k_x[(i, c - 2 * n)] });
    let blocks: Vec<[[f64; 2]; 2]> = (n..total).map(|j| [[0.0, rest.omega[j]], [-rest.omega[j], -rest.damping[j]]]).collect();
    // read q_x = omega_j q_j: y = sum c_j q_j = sum (c_j / omega_j) q_x
    let c = DMatrix::from_fn(total - n, sensors, |j, s| plant.c[(n + j, s)] / rest.omega[n + j]);
    let b = DMatrix::from_fn(total - n, inputs, |j, i| plant.b[(n + j, i)]);
    let drives = (0..inputs)
        .map(|i| {
            let mut f = vec![0.0; 4 * n + 2 * (total - n)];
            for j in 0..n {
                f[2 * j + 1] = plant.b[(j, i)];
            }
            for j in n..total {
                f[4 * n + 2 * (j - n) + 1] = plant.b[(j, i)];
            }
            f
        })
        .collect();
    (Bordered::new(core, p, q, blocks, c, b, [1.0, 0.0], [0.0, 1.0]), drives)
}

/// What a simulation by eigenvectors computes at each sample.
#[derive(Clone, Copy, PartialEq, Eq)]
pub enum Wanted {
    /// every plant mode and the error (the loop with feedback)
    All,
    /// the error alone, without feedback (K = 0): the plant's first N modes
    /// then move on their own (z_N = 0 is invariant under the loop and its
    /// transpose), so the expansion runs in that subspace, over the error's
    /// and the residual modes' eigenvalues only (`Loop::eigenvalues` lists
    /// just those), and reads 2N rows of V per sample instead of d. A
    /// plant mode barely seen has an error eigenvalue next to its own: kept
    /// out, they cannot mix.
    Error,
}

/// The loop simulated by its eigenvectors (module doc), or None where they
/// are not a trusted basis. With [`Wanted::Error`] the states' q and p are
/// empty.
pub fn simulate(lp: &Loop, run: &Run, gain: &DMatrix<f64>, wanted: Wanted) -> Option<States> {
    let (plant, n) = (lp.plant, lp.n());
    let total = plant.modes();
    let samples = run.spec.samples;
    let (_, h) = time_grid(run.spec);
    let eigenvalues = lp.eigenvalues;
    let bal = balanced::Balanced::of(plant);
    let (system, drives) = bordered(lp, gain, &bal);
    let d = system.dimension();
    let transposed = system.transpose();
    let scale = eigenvalues.iter().map(|z| z.norm()).fold(0.0, f64::max);
    // the rows held at 0: z_N's without feedback (Wanted::Error)
    let fixed = if wanted == Wanted::Error { 0..2 * n } else { 0..0 };
    let skipped = fixed.len();
    // the particular solutions: one or two columns per input signal, in
    // the exosystem's state order
    let exo = Exosystem::new(run.input);
    let mut particular: Vec<Vec<f64>> = Vec::with_capacity(exo.dimension);
    for (i, signal) in run.input.signals().enumerate() {
        let mut f: Vec<C64> = drives[i].iter().map(|&v| C64::new(v, 0.0)).collect();
        f[fixed.clone()].fill(C64::new(0.0, 0.0));
        match *signal {
            Signal::Zero => {}
            Signal::Sine { omega, .. } => {
                let mut x = system.at(C64::new(0.0, omega))?.solve(&f)?;
                x[fixed.clone()].fill(C64::new(0.0, 0.0));
                particular.push(x.iter().map(|z| z.re).collect());
                particular.push(x.iter().map(|z| z.im).collect());
            }
            Signal::Step { .. } => {
                let mut x = system.at(C64::new(0.0, 0.0))?.solve(&f)?;
                x[fixed.clone()].fill(C64::new(0.0, 0.0));
                particular.push(x.iter().map(|z| z.re).collect());
            }
        }
    }
    // the state at 0 in [z_N; e; z_R], balanced
    let mut x0 = vec![0.0; d];
    for j in 0..total {
        let row = if j < n { 2 * j } else { 4 * n + 2 * (j - n) };
        x0[row] = bal.omega[j] * run.initial.q.value(j);
        x0[row + 1] = run.initial.p.value(j);
    }
    for (r, e) in initial_error(run.initial, n).into_iter().enumerate() {
        x0[2 * n + r] = bal.scale[r] * e;
    }
    x0[fixed.clone()].fill(0.0);
    // the homogeneous part's initial state, and its jumps at the onsets
    let mut homogeneous = x0.clone();
    for (column, &value) in particular.iter().zip(&exo.initial) {
        for (x, c) in homogeneous.iter_mut().zip(column) {
            *x -= value * c;
        }
    }
    let last = (samples - 1) as f64 * h;
    // (sample, onset, jump) of each step that switches on within the grid:
    // a step's column is its exosystem state
    let jumps: Vec<(usize, f64, Vec<f64>)> = exo
        .onsets_at(0)
        .into_iter()
        .filter(|o| o.at > 0.0 && o.at <= last)
        .map(|o| (o.sample(h, samples), o.at, particular[o.state].iter().map(|c| -o.amplitude * c).collect()))
        .collect();
    // the eigenvectors: the upper half plane's and the real ones
    let chosen: Vec<C64> = eigenvalues.iter().copied().filter(|z| z.im >= 0.0).collect();
    let columns: usize = chosen.iter().map(|z| if z.im > 0.0 { 2 } else { 1 }).sum();
    if columns + skipped != d {
        return None;
    }
    let basis = d - skipped;
    let width = basis + particular.len();
    let mut v_real = DMatrix::<f64>::zeros(d, width);
    let mut coefficients: Vec<C64> = Vec::with_capacity(chosen.len());
    let mut jump_coefficients: Vec<Vec<C64>> = vec![Vec::with_capacity(chosen.len()); jumps.len()];
    let mut amplification = 0.0;
    let mut column = 0;
    for (k, &lambda) in chosen.iter().enumerate() {
        if k % 64 == 0 {
            crate::progress::report(0.5 * k as f64 / chosen.len() as f64);
        }
        let (mut v, rv) = eigenvector(&system, lambda, fixed.clone())?;
        let (mut w, rw) = eigenvector(&transposed, lambda, fixed.clone())?;
        let tolerance = 1e-8 * (lambda.norm() + scale);
        if !(rv <= tolerance && rw <= tolerance) {
            return None;
        }
        let real = lambda.im == 0.0;
        if real {
            for x in [&mut v, &mut w] {
                let largest = x.iter().copied().max_by(|a, b| a.norm_sqr().total_cmp(&b.norm_sqr()))?;
                let phase = largest.conj() / largest.norm();
                x.iter_mut().for_each(|z| *z = C64::new((*z * phase).re, 0.0));
            }
        }
        let dot = |a: &[C64], b: &[f64]| -> C64 { a.iter().zip(b).map(|(x, y)| x * y).sum() };
        let norm: C64 = w.iter().zip(&v).map(|(a, b)| a * b).sum();
        if norm == C64::new(0.0, 0.0) {
            return None;
        }
        let c = dot(&w, &homogeneous) / norm;
        for (coefficient, jump) in jump_coefficients.iter_mut().zip(&jumps) {
            coefficient.push(dot(&w, &jump.2) / norm);
        }
        let largest = v.iter().map(|z| z.norm_sqr()).fold(0.0, f64::max).sqrt();
        amplification += (if real { 1.0 } else { 2.0 }) * c.norm() * largest;
        coefficients.push(c);
        if real {
            for (r, z) in v.iter().enumerate() {
                v_real[(r, column)] = z.re;
            }
            column += 1;
        } else {
            for (r, z) in v.iter().enumerate() {
                v_real[(r, column)] = 2.0 * z.re;
                v_real[(r, column + 1)] = -2.0 * z.im;
            }
            column += 2;
        }
    }
    for (k, p) in particular.iter().enumerate() {
        for (r, &x) in p.iter().enumerate() {
            v_real[(r, basis + k)] = x;
        }
    }
    // the basis trusted: x(0) rebuilt, rounding not amplified
    let size = homogeneous.iter().fold(0.0f64, |m, x| m.max(x.abs())).max(f64::MIN_POSITIVE);
    let coordinates = |z: &[C64], out: &mut [f64]| {
        let mut c = 0;
        for (zk, lambda) in z.iter().zip(&chosen) {
            if lambda.im == 0.0 {
                out[c] = zk.re;
                c += 1;
            } else {
                out[c] = zk.re;
                out[c + 1] = zk.im;
                c += 2;
            }
        }
    };
    // (the particular columns' coordinates stay 0)
    let mut zeta = vec![0.0; width];
    coordinates(&coefficients, &mut zeta);
    let mut rebuilt = vec![0.0; d];
    multiply_columns(&v_real, &zeta, &mut rebuilt);
    let error = rebuilt.iter().zip(&homogeneous).fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    if !(error <= 1e-9 * size && amplification <= MAX_AMPLIFICATION * size) {
        return None;
    }
    for (jump, coefficient) in jumps.iter().zip(&jump_coefficients) {
        let jump_size = jump.2.iter().fold(0.0f64, |m, x| m.max(x.abs())).max(f64::MIN_POSITIVE);
        coordinates(coefficient, &mut zeta);
        multiply_columns(&v_real, &zeta, &mut rebuilt);
        let error = rebuilt.iter().zip(&jump.2).fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        if !(error <= 1e-9 * jump_size) {
            return None;
        }
    }
    // the samples, BLOCK at a time; the rows of V that are read
    let all = wanted == Wanted::All;
    let v_error;
    let (v_read, rows) = if all {
        (&v_real, d)
    } else {
        v_error = v_real.rows(2 * n, 2 * n).clone_owned();
        (&v_error, 2 * n)
    };
    let exo_states = exo.states(h, samples);
    let growth: Vec<C64> = chosen.iter().map(|l| (l * h).exp()).collect();
    let mut z = coefficients;
    let stored = if all { total } else { 0 };
    let mut q = Filling::new(stored, samples);
    let mut p = Filling::new(stored, samples);
    let mut errors = DMatrix::zeros(samples, 2 * n);
    let mut block = vec![0.0; width * BLOCK];
    let mut states = vec![0.0; rows * BLOCK];
    let inverse_omega: Vec<f64> = bal.omega.iter().map(|w| 1.0 / w).collect();
    let mut start = 0;
    while start < samples {
        crate::progress::report(0.5 + 0.5 * start as f64 / samples as f64);
        let count = BLOCK.min(samples - start);
        for b in 0..count {
            let k = start + b;
            if k > 0 {
                for (zk, g) in z.iter_mut().zip(&growth) {
                    *zk *= g;
                }
                for (jump, coefficient) in jumps.iter().zip(&jump_coefficients) {
                    if jump.0 == k {
                        let since = (k as f64 * h - jump.1).max(0.0);
                        for ((zk, c), lambda) in z.iter_mut().zip(coefficient).zip(&chosen) {
                            *zk += c * (lambda * since).exp();
                        }
                    }
                }
            }
            let column = &mut block[b * width..(b + 1) * width];
            coordinates(&z, &mut column[..basis]);
            for (e, state) in column[basis..].iter_mut().zip(&exo_states) {
                *e = state[k];
            }
        }
        multiply_columns(v_read, &block[..width * count], &mut states[..rows * count]);
        let states = &states[..rows * count];
        for (j, &inverse_omega) in inverse_omega.iter().enumerate().take(stored) {
            let row = if j < n { 2 * j } else { 4 * n + 2 * (j - n) };
            q.extend(j, count, |b| states[b * rows + row] * inverse_omega);
            p.extend(j, count, |b| states[b * rows + row + 1]);
        }
        let first_error = if all { 2 * n } else { 0 };
        for (b, x) in states.chunks_exact(rows).enumerate() {
            for (r, x) in x[first_error..first_error + 2 * n].iter().enumerate() {
                errors[(start + b, r)] = *x;
            }
        }
        start += count;
    }
    Some(States { q: q.rows(), p: p.rows(), errors })
}
