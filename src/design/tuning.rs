//! The gain sweep: the slowest error decay of Theorem 1's observer as a
//! function of a common scale of its gains, its best point, and why the
//! scenario's observer is as slow as it is.

use crate::error::InputError;
use crate::estimate::observability::sensor_margin;
use crate::estimate::observer::observer;
use crate::model::galerkin::{Galerkin, Sensor};
use crate::model::modes::Mode;
use crate::scenario::TuningSpec;
use serde::Serialize;

/// The gain sweep gamma = sigma gamma^0 and its best point.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Tuning {
    /// sigma, log-spaced
    pub scale: Vec<f64>,
    /// slowest decay rate of A - FC at each sigma (null where it could not be computed)
    pub slowest_decay_rate: Vec<Option<f64>>,
    /// the mode decaying slowest at each sigma (1-based)
    pub slowest_mode: Vec<usize>,
    /// the maximiser of the slowest decay rate, refined between grid points
    pub best_scale: f64,
    pub best_gamma: Vec<f64>,
    pub best_rate: f64,
    pub best_mode: usize,
    /// at sigma = 1 (the scenario's gamma)
    pub base_rate: f64,
    pub why: Why,
}

/// Why the scenario's observer is as slow as it is.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Why {
    /// the slowest mode at the scenario's gamma (1-based)
    pub mode: usize,
    pub rate: f64,
    /// sum_s gamma_s c_sj^2 / (2 lambda_j): the weak-gain estimate of its rate
    pub rate_estimate: f64,
    /// its scale-free observability margin per sensor
    pub margin: Vec<f64>,
    /// per sensor: distance (m) from the sensor to the nearest interior node
    /// of what it measures (W_j for displacement, W_j'' for strain), null
    /// for patches or when there is none
    pub nearest_node: Vec<Option<f64>>,
    pub text: String,
}

/// The slowest decay rate and its mode for gains `gamma`, None when the
/// error spectrum cannot be computed.
fn slowest(galerkin: &Galerkin, gamma: &[f64]) -> Option<(f64, usize)> {
    let o = observer(galerkin, gamma).ok()?;
    let (j, rate) = o.decay_rate.iter().enumerate().min_by(|a, b| a.1.total_cmp(b.1))?;
    Some((*rate, j + 1))
}

fn scaled(gamma: &[f64], sigma: f64) -> Vec<f64> {
    gamma.iter().map(|g| g * sigma).collect()
}

/// Sweeps sigma over `spec`, finds the maximiser of the slowest decay rate
/// (grid, then golden section in log sigma between the grid neighbours)
/// and explains the rate at sigma = 1.
pub fn tune(galerkin: &Galerkin, modes: &[Mode], sensors: &[Sensor], gamma: &[f64], amplitude: f64, spec: &TuningSpec) -> Result<Tuning, InputError> {
    let (a, b) = (spec.from.ln(), spec.to.ln());
    let scale: Vec<f64> = (0..spec.points).map(|i| (a + (b - a) * i as f64 / (spec.points - 1) as f64).exp()).collect();
    let sweep: Vec<Option<(f64, usize)>> = scale
        .iter()
        .enumerate()
        .map(|(i, &s)| {
            crate::progress::report(i as f64 / scale.len() as f64);
            slowest(galerkin, &scaled(gamma, s))
        })
        .collect();
    let rate_at = |log_sigma: f64| slowest(galerkin, &scaled(gamma, log_sigma.exp())).map_or(f64::NEG_INFINITY, |r| r.0);

    let best_index = sweep
        .iter()
        .enumerate()
        .filter_map(|(i, r)| r.map(|(rate, _)| (i, rate)))
        .max_by(|x, y| x.1.total_cmp(&y.1))
        .map(|(i, _)| i)
        .ok_or_else(|| InputError::new("design.tuning", "the error spectrum could not be computed at any gain of the sweep"))?;
    // golden section on [sigma_{i-1}, sigma_{i+1}] in log sigma
    let (mut lo, mut hi) = (scale[best_index.saturating_sub(1)].ln(), scale[(best_index + 1).min(spec.points - 1)].ln());
    let ratio = 0.5 * (5f64.sqrt() - 1.0);
    let (mut x1, mut x2) = (hi - ratio * (hi - lo), lo + ratio * (hi - lo));
    let (mut f1, mut f2) = (rate_at(x1), rate_at(x2));
    for _ in 0..60 {
        if hi - lo < 1e-9 {
            break;
        }
        if f1 < f2 {
            lo = x1;
            x1 = x2;
            f1 = f2;
            x2 = lo + ratio * (hi - lo);
            f2 = rate_at(x2);
        } else {
            hi = x2;
            x2 = x1;
            f2 = f1;
            x1 = hi - ratio * (hi - lo);
            f1 = rate_at(x1);
        }
    }
    let grid_best = sweep[best_index].map_or(f64::NEG_INFINITY, |r| r.0);
    let refined = if f1 >= f2 { x1 } else { x2 };
    let (best_scale, (best_rate, best_mode)) = match slowest(galerkin, &scaled(gamma, refined.exp())) {
        Some(r) if r.0 >= grid_best => (refined.exp(), r),
        _ => (scale[best_index], sweep[best_index].unwrap_or((0.0, 0))),
    };

    let (base_rate, base_mode) = slowest(galerkin, gamma).ok_or_else(|| InputError::new("observer.gamma", "the error spectrum could not be computed"))?;
    let why = explain(galerkin, modes, sensors, gamma, amplitude, base_mode, base_rate);
    Ok(Tuning {
        slowest_decay_rate: sweep.iter().map(|r| r.map(|x| x.0)).collect(),
        slowest_mode: sweep.iter().map(|r| r.map_or(0, |x| x.1)).collect(),
        scale,
        best_scale,
        best_gamma: scaled(gamma, best_scale),
        best_rate,
        best_mode,
        base_rate,
        why,
    })
}

fn explain(galerkin: &Galerkin, modes: &[Mode], sensors: &[Sensor], gamma: &[f64], amplitude: f64, mode: usize, rate: f64) -> Why {
    let j = mode - 1;
    let m = &modes[j];
    let c = &galerkin.c_row(j);
    let rate_estimate: f64 = c.iter().zip(gamma).map(|(c, g)| g * c * c).sum::<f64>() / (2.0 * galerkin.lambda[j]);
    let margin: Vec<f64> = sensors.iter().zip(c).map(|(s, &cs)| sensor_margin(m, s, cs, amplitude)).collect();
    let nearest_node: Vec<Option<f64>> = sensors
        .iter()
        .map(|s| match *s {
            Sensor::Displacement { at } => nearest_zero(|x| m.shape(x).w, m, at),
            Sensor::Strain { at } => nearest_zero(|x| m.shape(x).ddw, m, at),
            Sensor::StrainPatch { .. } => None,
        })
        .collect();
    let mut text = if rate == 0.0 {
        format!("mode {mode} is not observed: its error does not decay")
    } else {
        format!(
            "mode {mode} decays slowest, at {rate:.3e} 1/s (weak-gain estimate sum gamma c^2 / (2 lambda) = {rate_estimate:.3e}): \
             the sensors see it with margin {:.3e}",
            margin.iter().copied().fold(0.0, f64::max)
        )
    };
    for (s, (sensor, node)) in sensors.iter().zip(&nearest_node).enumerate() {
        if let (Some(d), Sensor::Displacement { at } | Sensor::Strain { at }) = (node, sensor) {
            text.push_str(&format!("; sensor {} at x = {at} m is {d:.3e} m from a node of mode {mode}", s + 1));
        }
    }
    Why { mode, rate, rate_estimate, margin, nearest_node, text }
}

/// Distance from `at` to the nearest interior zero of f on (0, l): sampled
/// at 16 points per half-wave, each sign change refined by bisection.
fn nearest_zero(f: impl Fn(f64) -> f64, mode: &Mode, at: f64) -> Option<f64> {
    let l = mode.length();
    let half_waves = (mode.wavenumber() * l / std::f64::consts::PI).ceil() as usize + 1;
    let n = 16 * half_waves + 16;
    let mut best: Option<f64> = None;
    let mut keep = |x: f64| {
        let d = (x - at).abs();
        if best.is_none_or(|b| d < b) {
            best = Some(d);
        }
    };
    let edge = 1e-9 * l;
    let mut x0 = edge;
    let mut f0 = f(x0);
    for i in 1..=n {
        let x1 = if i == n { l - edge } else { l * i as f64 / n as f64 };
        let f1 = f(x1);
        if f0 == 0.0 {
            keep(x0);
        } else if f0 * f1 < 0.0 {
            let (mut a, mut b, mut fa) = (x0, x1, f0);
            for _ in 0..60 {
                let mid = 0.5 * (a + b);
                let fm = f(mid);
                if fm == 0.0 || b - a < 1e-15 * l {
                    a = mid;
                    b = mid;
                    break;
                }
                if fa * fm < 0.0 {
                    b = mid;
                } else {
                    a = mid;
                    fa = fm;
                }
            }
            keep(0.5 * (a + b));
        }
        x0 = x1;
        f0 = f1;
    }
    best
}
