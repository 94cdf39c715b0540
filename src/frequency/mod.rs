//! The frequency-response wing (`frequency`): on a log grid of omega, the
//! transfer function from each input (the shaker force u_0, then each
//! patch's torque) to each sensor of
//!
//! - the continuum itself, every mode included, with damping and the body
//!   (`exact`, from `model::green`);
//! - the observer's N-mode Galerkin model, sum_j c_sj b_ji / (s^2 + d_j s +
//!   lambda_j) (`galerkin`): where the two part, the model stops being the
//!   beam;
//! - with feedback, the whole loop from u_ext to y with its plant of
//!   plant_modes modes (`closed_loop`);
//!
//! and the real zeros of the undamped exact transfer function in the range
//! (`zeros`, [`zeros`]).

mod zeros;

use crate::error::InputError;
use crate::estimate::observer::Observer;
use crate::model::beam::Beam;
use crate::model::galerkin::{Actuator, Galerkin, Sensor};
use crate::model::green::Continuum;
use crate::numeric::hessenberg::Shifted;
use crate::scenario::FrequencySpec;
use nalgebra::{Complex, DMatrix};
use serde::Serialize;

type C64 = Complex<f64>;

/// A complex response over the grid.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Response {
    pub re: Vec<f64>,
    pub im: Vec<f64>,
}

/// The analysis's `frequency` (contract.md, "Damping and the frequency domain").
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Frequency {
    /// rad/s, log-spaced, both ends included
    pub omega: Vec<f64>,
    /// exact[s][i]: the continuum's transfer function from input i to sensor s
    pub exact: Vec<Vec<Response>>,
    /// galerkin[s][i]: the observer's N-mode model's
    pub galerkin: Vec<Vec<Response>>,
    /// zeros[s][i]: rad/s, ascending, the real zeros of the undamped exact
    /// transfer function in [from, to]
    pub zeros: Vec<Vec<Vec<f64>>>,
    /// (extension) the undamped beam's eigen-frequencies sqrt(lambda_j) in
    /// (from, to), ascending, every mode's: the exact response's poles
    /// (damped, at -zeta_j omega_j +- i omega_j sqrt(1 - zeta_j^2))
    pub poles: Vec<f64>,
    /// closed_loop[s][i]: from u_ext to y through the whole loop, with feedback
    #[serde(skip_serializing_if = "Option::is_none")]
    pub closed_loop: Option<Vec<Vec<Response>>>,
    /// where the poles and zeros stop being searched for below `to` (the
    /// first 2000 modes end there; a note says so)
    #[serde(skip)]
    pub searched_to: Option<f64>,
}

/// What a sensor reads of the beam, or where an input acts on it: the
/// derivative order and the points with their signs (a patch: the
/// difference between its ends).
#[derive(Clone, Debug)]
pub(crate) struct Reading {
    pub order: usize,
    pub points: Vec<(f64, f64)>,
}

pub(crate) fn sensor_reading(sensor: &Sensor) -> Reading {
    match *sensor {
        Sensor::Displacement { at } => Reading { order: 0, points: vec![(at, 1.0)] },
        Sensor::Strain { at } => Reading { order: 2, points: vec![(at, 1.0)] },
        Sensor::StrainPatch { from, to } => Reading { order: 1, points: vec![(to, 1.0), (from, -1.0)] },
    }
}

pub(crate) fn input_readings(l0: f64, actuators: &[Actuator]) -> Vec<Reading> {
    std::iter::once(Reading { order: 0, points: vec![(l0, 1.0)] })
        .chain(actuators.iter().map(|a| match *a {
            Actuator::PiezoPatch { from, to } => Reading { order: 1, points: vec![(to, 1.0), (from, -1.0)] },
        }))
        .collect()
}

/// The continuum's H from `input` to `sensor` at one s, the body's
/// correction factored (G(x, a) of each sensor point, G(a, xi) of each
/// input point).
pub(crate) fn exact_pair(c: &Continuum, sensor: &Reading, input: &Reading) -> C64 {
    exact_pair_scaled(c, sensor, input).0
}

/// [`exact_pair`] and the sum of its terms' sizes (what its rounding is
/// relative to: a patch's ends cancel where it is narrow, the body's
/// correction cancels G next to the bare beam's frequencies).
pub(crate) fn exact_pair_scaled(c: &Continuum, sensor: &Reading, input: &Reading) -> (C64, f64) {
    let mut total = C64::new(0.0, 0.0);
    let mut size = 0.0;
    for &(x, sx) in &sensor.points {
        for &(xi, si) in &input.points {
            let (term, term_size) = c.with_body_sized(x, sensor.order, xi, input.order);
            total += term * (sx * si);
            size += term_size * (sx * si).abs();
        }
    }
    (total, size)
}

/// The feedback loop the closed-loop response runs through: the plant of
/// plant_modes modes, Theorem 1's observer of its first N and K.
pub struct LoopParts<'a> {
    pub plant: &'a Galerkin,
    pub observer: &'a Observer,
    pub gain: &'a DMatrix<f64>,
}

/// The part of the response that is the continuum's alone (the beam with
/// its damping, the sensors, the inputs and the grid): what a change of
/// gains, of the observer's N or of the feedback leaves as it is.
#[derive(Clone, Debug, PartialEq)]
pub struct ContinuumResponse {
    pub omega: Vec<f64>,
    pub exact: Vec<Vec<Response>>,
    pub zeros: Vec<Vec<Vec<f64>>>,
    pub poles: Vec<f64>,
    pub searched_to: Option<f64>,
}

fn empty(sensors: usize, inputs: usize, points: usize) -> Vec<Vec<Response>> {
    (0..sensors).map(|_| (0..inputs).map(|_| Response { re: Vec::with_capacity(points), im: Vec::with_capacity(points) }).collect()).collect()
}

/// The continuum's response, its zeros and its poles (module doc).
pub fn continuum(beam: &Beam, sensors: &[Sensor], actuators: &[Actuator], spec: &FrequencySpec) -> Result<ContinuumResponse, InputError> {
    let omega = spec.omega();
    let readings: Vec<Reading> = sensors.iter().map(sensor_reading).collect();
    let inputs = input_readings(beam.l0, actuators);
    let mut exact = empty(readings.len(), inputs.len(), omega.len());
    for (k, &w) in omega.iter().enumerate() {
        crate::progress::report(0.5 * k as f64 / omega.len() as f64);
        let continuum = Continuum::new(beam, C64::new(0.0, w));
        for (si, reading) in readings.iter().enumerate() {
            for (ii, input) in inputs.iter().enumerate() {
                let h = exact_pair(&continuum, reading, input);
                exact[si][ii].re.push(h.re);
                exact[si][ii].im.push(h.im);
            }
        }
    }
    if !exact.iter().flatten().all(|r| r.re.iter().chain(&r.im).all(|v| v.is_finite())) {
        return Err(InputError::new(
            "frequency",
            "the transfer function is not finite on this grid (a frequency on a pole of the undamped beam); move frequency.from or frequency.to, or add damping",
        ));
    }
    crate::progress::report(0.5);
    let (poles, known) = zeros::poles(beam, spec.from, spec.to);
    let zeros = zeros::zeros(beam, &poles, &readings, &inputs, spec.from, known);
    Ok(ContinuumResponse { omega, exact, zeros, poles, searched_to: (known < spec.to).then_some(known) })
}

/// The whole frequency response: the continuum's (computed by
/// [`continuum`]), the N-mode model's and, with feedback, the loop's.
pub fn response(continuum: ContinuumResponse, model: &Galerkin, feedback: Option<LoopParts>) -> Result<Frequency, InputError> {
    let ContinuumResponse { omega, exact, zeros, poles, searched_to } = continuum;
    let (count, m) = (model.sensors(), model.inputs());
    let mut galerkin = empty(count, m, omega.len());
    let mut closed = feedback.as_ref().map(|_| empty(count, m, omega.len()));
    let response = feedback.as_ref().map(LoopResponse::new);
    for &w in &omega {
        let s = C64::new(0.0, w);
        for (si, row) in galerkin.iter_mut().enumerate() {
            for (ii, out) in row.iter_mut().enumerate() {
                let g = modal(model, si, ii, s, model.modes());
                out.re.push(g.re);
                out.im.push(g.im);
            }
        }
        if let (Some(response), Some(closed)) = (&response, closed.as_mut()) {
            let Some(t) = response.at(s) else {
                return Err(InputError::new(
                    "frequency",
                    format!(
                        "the closed loop has a pole on the imaginary axis at omega = {} rad/s, on the grid: its response is infinite there; move frequency.from or frequency.to, or add damping",
                        crate::error::short(w)
                    ),
                ));
            };
            for si in 0..count {
                for ii in 0..m {
                    closed[si][ii].re.push(t[(si, ii)].re);
                    closed[si][ii].im.push(t[(si, ii)].im);
                }
            }
        }
    }
    if !galerkin.iter().flatten().all(|r| r.re.iter().chain(&r.im).all(|v| v.is_finite())) {
        return Err(InputError::new(
            "frequency",
            "the model's transfer function is not finite on this grid (a frequency on one of its undamped poles); move frequency.from or frequency.to, or add damping",
        ));
    }
    Ok(Frequency { omega, exact, galerkin, zeros, poles, closed_loop: closed, searched_to })
}

/// sum_{j < count} c_sj b_ji / (s^2 + d_j s + lambda_j) of a Galerkin
/// model (a mode neither moved nor seen adds nothing, on its pole too).
fn modal(model: &Galerkin, sensor: usize, input: usize, s: C64, count: usize) -> C64 {
    (0..count)
        .map(|j| (model.c[(j, sensor)] * model.b[(j, input)], j))
        .filter(|(cb, _)| *cb != 0.0)
        .map(|(cb, j)| oscillator(s, model.damping[j], model.lambda[j]).inv() * cb)
        .sum()
}

/// s^2 + d s + lambda, its real part lambda - Im(s)^2 + Re(s) (Re(s) + d)
/// with lambda - Im(s)^2 rounded once (a fused multiply-add): next to a
/// resonance it is the small difference of two large numbers, and on the
/// grid s = i omega it is then correctly rounded (1e-12 off omega_j, the
/// plain sum kept 4 of its digits).
pub(crate) fn oscillator(s: C64, d: f64, lambda: f64) -> C64 {
    C64::new(s.re.mul_add(s.re + d, (-s.im).mul_add(s.im, lambda)), s.im * (2.0 * s.re + d))
}

/// The loop's response from u_ext to y (sensors x inputs), C_l (sI -
/// M_loop)^-1 B_l of the dense loop over plant_modes (docs/scenario.md),
/// evaluated in the coordinates where nothing in it is large:
///
/// - the observer's error e = x_N - z_hat, in the balanced coordinates
///   (omega_j e_q, e_p) of `model::balanced` (an entry of size lambda_j
///   would make sI - M singular to working precision), obeys e' = M e -
///   F y_R: only the residual modes' output y_R = sum_(j >= N) c_j q_j
///   drives it, so without spillover e = 0 and (sI - M)^-1 is never
///   formed at the observer's slow poles (the loop does not see them from
///   u_ext);
/// - u = u_ext - K x_N + K e, and each plant mode q_j = b_j^T u / d_j(s),
///   d_j(s) = s^2 + d_j s + lambda_j;
/// - the modes next to their resonance (|d_j(s)| < lambda_j / 2) stay
///   unknowns of a small bordered system (d_j q_j - b_j^T u = 0) instead of
///   being divided by d_j(s), so that a resonance on the grid, undamped or
///   lightly damped, gives the loop's finite value without cancellation;
///   the others are summed into T(s) and K's share of them.
///
/// M = A - FC is brought to Hessenberg form once, so that each frequency
/// costs O(N^2) per column ([`Shifted`]) and a sum over the plant's modes.
struct LoopResponse<'a> {
    parts: &'a LoopParts<'a>,
    /// the observer's modes N
    n: usize,
    /// the error matrix in balanced coordinates, reduced; None without
    /// spillover (e = 0)
    shifted: Option<Shifted>,
    /// Q^T F_x (F_x = D F: omega_j f_j in the q rows)
    qf: DMatrix<f64>,
    /// K_x = K D^-1 (inputs x 2N)
    k_x: DMatrix<f64>,
}

impl<'a> LoopResponse<'a> {
    fn new(parts: &'a LoopParts<'a>) -> Self {
        let plant = parts.plant;
        let n = parts.observer.f.nrows();
        let omega: Vec<f64> = plant.lambda[..n].iter().map(|l| l.sqrt()).collect();
        let k_x = DMatrix::from_fn(plant.inputs(), 2 * n, |i, col| if col % 2 == 0 { parts.gain[(i, col)] / omega[col / 2] } else { parts.gain[(i, col)] });
        let f_x = DMatrix::from_fn(2 * n, plant.sensors(), |r, a| if r % 2 == 0 { omega[r / 2] * parts.observer.f[(r / 2, a)] } else { 0.0 });
        let spillover = plant.modes() > n;
        let (shifted, qf) = if spillover {
            let model = plant.truncated(n);
            let error = crate::estimate::observer::error_matrix(&model, &parts.observer.f);
            let shifted = Shifted::new(crate::model::balanced::balance(&error, &crate::model::balanced::scale(&model.lambda, 0)));
            let qf = shifted.reduce(&f_x);
            (Some(shifted), qf)
        } else {
            (None, f_x)
        };
        LoopResponse { parts, n, shifted, qf, k_x }
    }

    /// The response at s; None where the loop itself is singular there (a
    /// pole of the closed loop on the grid).
    fn at(&self, s: C64) -> Option<DMatrix<C64>> {
        let plant = self.parts.plant;
        let gain = self.parts.gain;
        let (sensors, inputs, n) = (plant.sensors(), plant.inputs(), self.n);
        let zero = C64::new(0.0, 0.0);
        // what input r applies for mode j's q_j through K: K_q + s K_p (p_j = s q_j)
        let k_of = |r: usize, j: usize| gain[(r, 2 * j)] + s * gain[(r, 2 * j + 1)];
        // T over the modes divided out, T_R its residual part, G = K's share
        let mut t = DMatrix::from_element(sensors, inputs, zero);
        let mut t_r = DMatrix::from_element(sensors, inputs, zero);
        let mut g = DMatrix::from_element(inputs, inputs, zero);
        let mut kept: Vec<(usize, C64)> = Vec::new();
        for j in 0..plant.modes() {
            let driven = (0..inputs).any(|i| plant.b[(j, i)] != 0.0);
            let seen = j < n || (0..sensors).any(|a| plant.c[(j, a)] != 0.0);
            if !(driven && seen) {
                continue;
            }
            let d = oscillator(s, plant.damping[j], plant.lambda[j]);
            if d.norm() < 0.5 * plant.lambda[j] {
                kept.push((j, d));
                continue;
            }
            let inverse = d.inv();
            for i in 0..inputs {
                let bi = inverse * plant.b[(j, i)];
                for a in 0..sensors {
                    let term = bi * plant.c[(j, a)];
                    t[(a, i)] += term;
                    if j >= n {
                        t_r[(a, i)] += term;
                    }
                }
                if j < n {
                    for r in 0..inputs {
                        g[(r, i)] += bi * k_of(r, j);
                    }
                }
            }
        }
        // e = -(sI - M)^-1 F_x (T_R u + sum over the kept residual modes of c_j q_j)
        let residual_kept: Vec<usize> = (0..kept.len()).filter(|&k| kept[k].0 >= n).collect();
        let mut ke_u = DMatrix::from_element(inputs, inputs, zero);
        let mut ke_q = DMatrix::from_element(inputs, kept.len(), zero);
        if let Some(shifted) = &self.shifted {
            let columns = inputs + residual_kept.len();
            let mut y = DMatrix::from_element(sensors, columns, zero);
            y.columns_mut(0, inputs).copy_from(&t_r);
            for (c, &k) in residual_kept.iter().enumerate() {
                for a in 0..sensors {
                    y[(a, inputs + c)] = C64::new(plant.c[(kept[k].0, a)], 0.0);
                }
            }
            let rhs = self.qf.map(|v| C64::new(v, 0.0)) * y;
            let e = shifted.expand(&shifted.solve(s, rhs)?);
            // K_x e = -K_x (sI - M)^-1 F_x (...)
            let ke = -(self.k_x.map(|v| C64::new(v, 0.0)) * e);
            ke_u.copy_from(&ke.columns(0, inputs));
            for (c, &k) in residual_kept.iter().enumerate() {
                ke_q.set_column(k, &ke.column(inputs + c));
            }
        }
        // the bordered system in (u, q_kept): u + K x_N - K e = u_ext and
        // d_j q_j - b_j^T u = 0, each row scaled to its largest entry
        let size = inputs + kept.len();
        let mut m = DMatrix::from_element(size, size, zero);
        let mut rhs = DMatrix::from_element(size, inputs, zero);
        for r in 0..inputs {
            for i in 0..inputs {
                m[(r, i)] = g[(r, i)] - ke_u[(r, i)];
            }
            m[(r, r)] += C64::new(1.0, 0.0);
            rhs[(r, r)] = C64::new(1.0, 0.0);
        }
        for (k, &(j, d)) in kept.iter().enumerate() {
            for r in 0..inputs {
                m[(r, inputs + k)] = if j < n { k_of(r, j) } else { zero } - ke_q[(r, k)];
                m[(inputs + k, r)] = C64::new(-plant.b[(j, r)], 0.0);
            }
            m[(inputs + k, inputs + k)] = d;
        }
        for row in 0..size {
            let largest = (0..size).map(|c| m[(row, c)].norm()).fold(0.0, f64::max);
            if largest > 0.0 {
                let scale = 1.0 / largest;
                for c in 0..size {
                    m[(row, c)] *= scale;
                }
                for c in 0..inputs {
                    rhs[(row, c)] *= scale;
                }
            }
        }
        let x = m.lu().solve(&rhs)?;
        let mut y = &t * x.rows(0, inputs);
        for (k, &(j, _)) in kept.iter().enumerate() {
            for a in 0..sensors {
                for i in 0..inputs {
                    y[(a, i)] += x[(inputs + k, i)] * plant.c[(j, a)];
                }
            }
        }
        y.iter().all(|z| z.re.is_finite() && z.im.is_finite()).then_some(y)
    }
}
