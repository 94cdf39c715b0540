//! The exosystem of the inputs: every input signal as states of a linear
//! system that the propagation carries along (sines rotate, steps switch on
//! at their time), so that plant, observer and inputs form one autonomous
//! system, propagated exactly.

use crate::model::galerkin::Galerkin;
use crate::scenario::{Input, Signal};
use nalgebra::DMatrix;

/// The exosystem of the inputs: two states per sine (A sin(nu t + phi),
/// A cos(nu t + phi)), one per step (0 before its onset, A after);
/// `input_state[i]` is the state that equals u_i (None for a zero input).
pub struct Exosystem {
    pub dimension: usize,
    input_state: Vec<Option<usize>>,
    onsets: Vec<Onset>,
    /// (sin state, omega) of each rotation
    pub rotations: Vec<(usize, f64)>,
    pub initial: Vec<f64>,
}

/// A state set to `amplitude` at time `at` (a step input switching on).
#[derive(Clone, Copy, Debug)]
pub struct Onset {
    pub at: f64,
    pub state: usize,
    pub amplitude: f64,
}

impl Onset {
    /// The sample k whose interval (t_{k-1}, t_k] holds the onset, on the
    /// grid t_k = k h of `samples` samples (the first at or after it).
    pub fn sample(&self, h: f64, samples: usize) -> usize {
        ((self.at / h).ceil() as usize).clamp(1, samples - 1)
    }
}

impl Exosystem {
    pub fn new(input: &Input) -> Exosystem {
        let mut exo = Exosystem { dimension: 0, input_state: Vec::new(), onsets: Vec::new(), rotations: Vec::new(), initial: Vec::new() };
        for signal in input.signals() {
            match *signal {
                Signal::Zero => exo.input_state.push(None),
                Signal::Sine { amplitude, omega, phase } => {
                    exo.input_state.push(Some(exo.dimension));
                    exo.rotations.push((exo.dimension, omega));
                    exo.initial.push(amplitude * phase.sin());
                    exo.initial.push(amplitude * phase.cos());
                    exo.dimension += 2;
                }
                Signal::Step { amplitude, at } => {
                    exo.input_state.push(Some(exo.dimension));
                    exo.onsets.push(Onset { at, state: exo.dimension, amplitude });
                    exo.initial.push(if at <= 0.0 { amplitude } else { 0.0 });
                    exo.dimension += 1;
                }
            }
        }
        exo
    }

    /// Writes s' = S s into m at rows/columns offset..offset + dimension.
    pub fn write(&self, m: &mut DMatrix<f64>, offset: usize) {
        for &(state, omega) in &self.rotations {
            let (s, c) = (offset + state, offset + state + 1);
            m[(s, c)] = omega;
            m[(c, s)] = -omega;
        }
    }

    /// Writes mode j of `plant` as the oscillator [q, p]' = [[0, 1], [-lambda,
    /// -d]] [q, p] plus [0, b_j . u] at rows/columns row, row + 1 of m, its
    /// inputs read from the exosystem at `offset`.
    pub fn write_mode(&self, m: &mut DMatrix<f64>, row: usize, plant: &Galerkin, j: usize, offset: usize) {
        m[(row, row + 1)] = 1.0;
        m[(row + 1, row)] = -plant.lambda[j];
        if plant.damping[j] != 0.0 {
            m[(row + 1, row + 1)] = -plant.damping[j];
        }
        self.write_drive(m, row + 1, &plant.b_row(j), offset);
    }

    /// The rotation blocks (first state, omega) moved by `offset`.
    pub fn rotations_at(&self, offset: usize) -> impl Iterator<Item = (usize, f64, f64)> + '_ {
        self.rotations.iter().map(move |&(state, omega)| (state + offset, omega, 0.0))
    }

    /// The exosystem's state at t_k = k h, k < samples, in closed form (one
    /// series per state): A sin(nu t + phi), A cos(nu t + phi) per sine (its
    /// initial state rotated); a step's amplitude from the first sample at
    /// or after its onset, as [`propagate`] switches it on.
    pub fn states(&self, h: f64, samples: usize) -> Vec<Vec<f64>> {
        let mut s: Vec<Vec<f64>> = self.initial.iter().map(|&x0| vec![x0; samples]).collect();
        for &(state, omega) in &self.rotations {
            // the initial (A sin phi, A cos phi) rotated by nu t
            let (s0, c0) = (self.initial[state], self.initial[state + 1]);
            let (sines, cosines) = s[state..state + 2].split_at_mut(1);
            for (k, (sine, cosine)) in sines[0].iter_mut().zip(cosines[0].iter_mut()).enumerate() {
                let (sin, cos) = (omega * (k as f64 * h)).sin_cos();
                *sine = s0 * cos + c0 * sin;
                *cosine = c0 * cos - s0 * sin;
            }
        }
        let last = (samples - 1) as f64 * h;
        for o in self.onsets.iter().filter(|o| o.at > 0.0 && o.at <= last) {
            s[o.state][o.sample(h, samples)..].fill(o.amplitude);
        }
        s
    }

    /// u_i(t_k) of every input (zero where the input is zero), from
    /// [`Exosystem::states`].
    pub fn inputs(&self, h: f64, samples: usize) -> Vec<Vec<f64>> {
        let states = self.states(h, samples);
        self.input_state.iter().map(|state| state.map_or_else(|| vec![0.0; samples], |s| states[s].clone())).collect()
    }

    /// Writes the inputs' drive b_j . u into the state `row` of m (a p row
    /// of a mode with input coefficients b), read from the exosystem at
    /// `offset`.
    pub fn write_drive(&self, m: &mut DMatrix<f64>, row: usize, b: &[f64], offset: usize) {
        for (i, state) in self.input_state.iter().enumerate() {
            if let Some(state) = state {
                m[(row, offset + state)] += b[i];
            }
        }
    }

    /// The onsets with their states moved by `offset`.
    pub fn onsets_at(&self, offset: usize) -> Vec<Onset> {
        self.onsets.iter().map(|o| Onset { state: o.state + offset, ..*o }).collect()
    }
}
