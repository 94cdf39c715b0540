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
        return Err(InputError::new("frequency", "the transfer function is not finite on this grid (a frequency on a pole of the undamped beam); move frequency.from or frequency.to, or add damping"));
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
            let t = response.at(s);
            for si in 0..count {
                for ii in 0..m {
                    closed[si][ii].re.push(t[(si, ii)].re);
                    closed[si][ii].im.push(t[(si, ii)].im);
                }
            }
        }
    }
    if !galerkin.iter().flatten().all(|r| r.re.iter().chain(&r.im).all(|v| v.is_finite())) {
        return Err(InputError::new("frequency", "the model's transfer function is not finite on this grid (a frequency on one of its undamped poles); move frequency.from or frequency.to, or add damping"));
    }
    Ok(Frequency { omega, exact, galerkin, zeros, poles, closed_loop: closed, searched_to })
}

/// sum_{j < count} c_sj b_ji / (s^2 + d_j s + lambda_j) of a Galerkin model.
fn modal(model: &Galerkin, sensor: usize, input: usize, s: C64, count: usize) -> C64 {
    (0..count).map(|j| (s * s + model.damping[j] * s + model.lambda[j]).inv() * (model.c[(j, sensor)] * model.b[(j, input)])).sum()
}

/// The loop's response from u_ext to y (sensors x inputs): the plant's
/// T(s) (plant_modes modes), the observer z_hat = (sI - M)^-1 (B u + F y)
/// of the first N, M = A - FC, u = u_ext - K z_hat: y = T (I + K X)^-1 u_ext
/// with X = (sI - M)^-1 (B + F T). M is brought to Hessenberg form once, so
/// that each frequency costs O(N^2) ([`Shifted`]).
struct LoopResponse<'a> {
    parts: &'a LoopParts<'a>,
    shifted: Shifted,
    /// Q^T B and Q^T F (B in the p rows, F in the q rows)
    qb: DMatrix<f64>,
    qf: DMatrix<f64>,
}

impl<'a> LoopResponse<'a> {
    fn new(parts: &'a LoopParts<'a>) -> Self {
        let plant = parts.plant;
        let n = parts.observer.f.nrows();
        let model = plant.truncated(n);
        let shifted = Shifted::new(crate::estimate::observer::error_matrix(&model, &parts.observer.f));
        let b = DMatrix::from_fn(2 * n, plant.inputs(), |r, i| if r % 2 == 1 { model.b[(r / 2, i)] } else { 0.0 });
        let f = DMatrix::from_fn(2 * n, plant.sensors(), |r, a| if r % 2 == 0 { parts.observer.f[(r / 2, a)] } else { 0.0 });
        let (qb, qf) = (shifted.reduce(&b), shifted.reduce(&f));
        LoopResponse { parts, shifted, qb, qf }
    }

    fn at(&self, s: C64) -> DMatrix<C64> {
        let plant = self.parts.plant;
        let (sensors, inputs) = (plant.sensors(), plant.inputs());
        let t = DMatrix::from_fn(sensors, inputs, |a, b| modal(plant, a, b, s, plant.modes()));
        let rhs = self.qb.map(|v| C64::new(v, 0.0)) + self.qf.map(|v| C64::new(v, 0.0)) * &t;
        let Some(y) = self.shifted.solve(s, rhs) else { return DMatrix::from_element(sensors, inputs, C64::new(f64::NAN, 0.0)) };
        let x = self.shifted.expand(&y);
        let mut inner = self.parts.gain.map(|v| C64::new(v, 0.0)) * x;
        for i in 0..inputs {
            inner[(i, i)] += C64::new(1.0, 0.0);
        }
        match inner.lu().try_inverse() {
            Some(inverse) => t * inverse,
            None => DMatrix::from_element(sensors, inputs, C64::new(f64::NAN, 0.0)),
        }
    }
}
