//! The placement map: the observability margin of a displacement sensor
//! and of a strain gauge as a function of their position, for every mode.

use crate::estimate::observability::sensor_margin;
use crate::model::galerkin::{Sensor, sensor_coefficient};
use crate::model::modes::Mode;
use crate::scenario::PlacementSpec;
use serde::Serialize;

/// The observability margin of one sensor at x_i for every mode.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Placement {
    pub x: Vec<f64>,
    /// displacement[j][i]: margin of a displacement sensor at x_i for mode j
    pub displacement: Vec<Vec<f64>>,
    /// strain[j][i]: the same for a strain gauge
    pub strain: Vec<Vec<f64>>,
}

/// The placement map: margin_j(x) = |c_j(x)| / scale for a displacement
/// sensor and a strain gauge at x.
pub fn placement(modes: &[Mode], l0: f64, amplitude: f64, spec: &PlacementSpec) -> Placement {
    let l = modes.first().map_or(1.0, Mode::length);
    let x: Vec<f64> = (0..spec.points).map(|i| l * i as f64 / (spec.points - 1) as f64).collect();
    let map = |make: fn(f64) -> Sensor| -> Vec<Vec<f64>> {
        modes
            .iter()
            .map(|m| {
                x.iter()
                    .map(|&xi| {
                        let sensor = make(xi);
                        sensor_margin(m, &sensor, sensor_coefficient(m, &sensor, l0), amplitude)
                    })
                    .collect()
            })
            .collect()
    };
    Placement { displacement: map(|at| Sensor::Displacement { at }), strain: map(|at| Sensor::Strain { at }), x }
}
