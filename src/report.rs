//! The analysis of `contract.md`: everything the tool reports about one
//! scenario, in the JSON shape shared by the command line, the wasm API and
//! Python, assembled from the wings' results ([`analysis`]), with the notes
//! on what the tool decided on the user's behalf.

use crate::control::feedback::Feedback;
use crate::design::{Kalman, Placement, Tuning};
use crate::estimate::observability::Observability;
use crate::estimate::observer::Observer;
use crate::frequency::Frequency;
use crate::model::galerkin::Galerkin;
use crate::model::modes::Mode;
use crate::model::spectrum::ModeKind;
use crate::scenario::Scenario;
use crate::scenario::limits::{MAX_SIMULATED_MODES, TRUSTED_RESIDUAL};
use crate::simulate::{Rows, Simulation};
use serde::Serialize;

/// The analysis JSON (contract.md, "Analysis").
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Analysis {
    /// lambda_1 < ... < lambda_N (1/s^2)
    pub eigenvalues: Vec<f64>,
    /// lambda_n^0 of the bare pinned beam, n = 1..N
    pub pinned_eigenvalues: Vec<f64>,
    /// kappa/m, the body's own pole of D (absent when m = 0)
    pub body_eigenvalue: Option<f64>,
    pub modes: Vec<ModeReport>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub galerkin: Option<GalerkinReport>,
    pub observability: ObservabilityReport,
    pub observer: ObserverReport,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub simulation: Option<Simulation>,
    /// W_j(x) and W_j''(x) on a grid, when `output.shapes` asks for them
    #[serde(skip_serializing_if = "Option::is_none")]
    pub shapes: Option<Shapes>,
    /// the gain sweep, when `design.tuning` asks for it
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tuning: Option<Tuning>,
    /// the placement map, when `design.placement` asks for it
    #[serde(skip_serializing_if = "Option::is_none")]
    pub placement: Option<Placement>,
    /// the Kalman-Bucy filter for comparison, when `design.kalman` asks for it
    #[serde(skip_serializing_if = "Option::is_none")]
    pub kalman: Option<Kalman>,
    /// observer-based feedback, when `control` asks for it
    #[serde(skip_serializing_if = "Option::is_none")]
    pub control: Option<crate::control::feedback::ControlReport>,
    /// the frequency response, when `frequency` asks for it
    #[serde(skip_serializing_if = "Option::is_none")]
    pub frequency: Option<Frequency>,
    /// what the tool decided on the user's behalf (e.g. a skipped simulation)
    pub notes: Vec<String>,
}

/// One row of the mode table.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ModeReport {
    /// 1-based j
    pub index: usize,
    pub lambda: f64,
    /// sqrt(lambda) (rad/s)
    pub omega: f64,
    /// omega / (2 pi)
    pub hz: f64,
    /// W_j(l0)
    pub w_l0: f64,
    /// c_sj per sensor
    pub c: Vec<f64>,
    /// b_ji per input (0: shaker force, then the piezo patches)
    pub b: Vec<f64>,
    /// "coupled", "node" (l0 on a node), "coincident" (kappa/m = lambda_n^0)
    /// or "bare" (no body)
    pub kind: &'static str,
    /// scale-free observability margin, max_s |c_sj| / scale
    pub margin: f64,
    pub observed: bool,
    /// -Re of the mode's error eigenvalue (1/s)
    pub decay_rate: f64,
    /// zeta_j = (alpha / omega_j + beta omega_j) / 2, the mode's damping ratio
    /// (`beam.damping`; 0 undamped)
    pub zeta: f64,
}

/// Dense A, B, C, row-major.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[allow(non_snake_case)]
pub struct GalerkinReport {
    pub A: Vec<Vec<f64>>,
    pub B: Vec<Vec<f64>>,
    pub C: Vec<Vec<f64>>,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ObservabilityReport {
    pub observable: bool,
    pub rank: usize,
    pub dimension: usize,
    pub unobservable_modes: Vec<usize>,
    pub distinct_eigenvalues: bool,
    /// the smallest margin over the modes, and its mode (1-based)
    pub weakest_margin: f64,
    pub weakest_mode: usize,
}

impl From<&Observability> for ObservabilityReport {
    fn from(o: &Observability) -> ObservabilityReport {
        let (weakest_mode, weakest_margin) = o.margin.iter().enumerate().min_by(|a, b| a.1.total_cmp(b.1)).map_or((0, 0.0), |(j, &m)| (j + 1, m));
        ObservabilityReport {
            observable: o.observable,
            rank: o.rank,
            dimension: o.dimension,
            unobservable_modes: o.unobservable_modes.clone(),
            distinct_eigenvalues: o.distinct_eigenvalues,
            weakest_margin,
            weakest_mode,
        }
    }
}

#[derive(Clone, Debug, PartialEq, Serialize)]
#[allow(non_snake_case)]
pub struct ObserverReport {
    /// 2N x S, rows q_j = gamma_s c_sj / lambda_j, rows p_j = 0
    pub F: Vec<Vec<f64>>,
    pub gamma: Vec<f64>,
    /// [re, im] of the 2N eigenvalues of A - FC, mode by mode
    pub error_eigenvalues: Vec<[f64; 2]>,
    pub slowest_decay_rate: f64,
    /// the mode whose error decays slowest (1-based)
    pub slowest_mode: usize,
    /// "secular" or "dense", how the error eigenvalues were computed
    pub method: &'static str,
}

impl ObserverReport {
    pub fn new(o: &Observer, gamma: &[f64]) -> ObserverReport {
        let sensors = gamma.len();
        let mut f = Vec::with_capacity(2 * o.f.nrows());
        for row in o.f.row_iter() {
            f.push(row.iter().copied().collect());
            f.push(vec![0.0; sensors]);
        }
        let slowest_mode = o.decay_rate.iter().enumerate().min_by(|a, b| a.1.total_cmp(b.1)).map_or(0, |(j, _)| j + 1);
        ObserverReport {
            F: f,
            gamma: gamma.to_vec(),
            error_eigenvalues: o.error_eigenvalues.iter().map(|z| [z.re, z.im]).collect(),
            slowest_decay_rate: o.slowest_decay_rate,
            slowest_mode,
            method: o.method,
        }
    }
}

/// Sampled mode shapes: w[j][i] = W_j(x_i), ddw[j][i] = W_j''(x_i).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Shapes {
    pub x: Vec<f64>,
    pub w: Rows,
    pub ddw: Rows,
}

impl Shapes {
    pub fn sample(modes: &[crate::model::modes::Mode], l: f64, points: usize) -> Shapes {
        let x: Vec<f64> = (0..points).map(|i| l * i as f64 / (points - 1) as f64).collect();
        let shapes: Vec<crate::model::modes::Shape> = modes.iter().flat_map(|m| x.iter().map(|&xi| m.shape(xi))).collect();
        Shapes { w: Rows::from_values(shapes.iter().map(|p| p.w).collect(), points), ddw: Rows::from_values(shapes.iter().map(|p| p.ddw).collect(), points), x }
    }
}

/// The contract's name for a mode kind.
pub fn kind_name(kind: ModeKind) -> &'static str {
    match kind {
        ModeKind::Coupled => "coupled",
        ModeKind::Node(_) => "node",
        ModeKind::Coincident(_) => "coincident",
        ModeKind::Bare(_) => "bare",
    }
}

/// What the wings computed for one scenario, for [`analysis`].
pub struct Parts<'a> {
    pub scenario: &'a Scenario,
    /// the observer's N modes
    pub modes: &'a [Mode],
    /// the observer's Galerkin model
    pub galerkin: &'a Galerkin,
    pub observability: Observability,
    pub observer: &'a Observer,
    pub feedback: Option<Feedback>,
    pub simulation: Option<Simulation>,
    pub kalman: Option<Kalman>,
    pub tuning: Option<Tuning>,
    pub placement: Option<Placement>,
    pub frequency: Option<Frequency>,
}

/// The analysis JSON of the wings' results: the mode table, the reports,
/// the series the scenario keeps, and the notes.
pub fn analysis(parts: Parts) -> Analysis {
    let Parts { scenario, modes, galerkin, observability, observer, feedback, mut simulation, kalman, tuning, placement, frequency } = parts;
    let (n, beam) = (scenario.modes, &scenario.beam);
    let mut notes = Vec::new();
    if scenario.simulation.is_none() && n > MAX_SIMULATED_MODES {
        notes.push(format!("no simulation: {n} modes exceed the {MAX_SIMULATED_MODES} a simulation propagates"));
    }
    if let Some(residual) = feedback.as_ref().and_then(|f| f.report.residual)
        && residual > TRUSTED_RESIDUAL
    {
        notes.push(format!(
            "control: the Riccati residual is {residual:.1e} (above {TRUSTED_RESIDUAL:.0e}): weights this far apart make the regulator equation stiff, so K is only near the optimum; the loop's eigenvalues and simulation are those of this K"
        ));
    }
    if let Some(k) = &kalman
        && k.residual > TRUSTED_RESIDUAL
    {
        notes.push(format!(
            "design.kalman: the Riccati residual is {:.1e} (above {TRUSTED_RESIDUAL:.0e}): noise intensities this far apart make the filter equation stiff, so its gain is approximate",
            k.residual
        ));
    }
    if let Some(known) = frequency.as_ref().and_then(|f| f.searched_to) {
        notes.push(format!(
            "frequency: poles and zeros are listed up to {known:.6} rad/s, where the first 2000 modes end; above it the responses are computed, but no resonance or antiresonance is searched for"
        ));
    }
    if let Some(s) = simulation.as_mut()
        && !scenario.output.modal_series
    {
        s.q = Default::default();
        s.p = Default::default();
        s.q_hat = Default::default();
        s.p_hat = Default::default();
    }
    let mode_rows = modes
        .iter()
        .enumerate()
        .map(|(j, mode)| {
            let omega = mode.lambda.sqrt();
            ModeReport {
                index: mode.index,
                lambda: mode.lambda,
                omega,
                hz: omega / (2.0 * std::f64::consts::PI),
                w_l0: galerkin.b[(j, 0)],
                c: galerkin.c_row(j),
                b: galerkin.b_row(j),
                kind: kind_name(mode.kind),
                margin: observability.margin[j],
                observed: !observability.unobservable_modes.contains(&(j + 1)),
                decay_rate: observer.decay_rate[j],
                zeta: beam.damping.zeta(mode.lambda),
            }
        })
        .collect();
    Analysis {
        eigenvalues: galerkin.lambda.clone(),
        pinned_eigenvalues: (1..=n).map(|k| beam.pinned_eigenvalue(k)).collect(),
        body_eigenvalue: (beam.m > 0.0).then(|| beam.kappa / beam.m),
        modes: mode_rows,
        galerkin: scenario.output.galerkin.then(|| GalerkinReport { A: galerkin.a_dense(), B: galerkin.b_dense(), C: galerkin.c_dense() }),
        observability: ObservabilityReport::from(&observability),
        observer: ObserverReport::new(observer, &scenario.gamma),
        simulation,
        shapes: scenario.output.shapes.map(|points| Shapes::sample(modes, beam.l, points)),
        tuning,
        placement,
        kalman,
        control: feedback.map(|f| f.report),
        frequency,
        notes,
    }
}
