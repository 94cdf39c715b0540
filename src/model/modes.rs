//! Eigenfunctions W_j of the `spectral` problem with their derivatives W_j',
//! W_j'' at any x in [0, l], normalised to unit H-norm (`bilinearform`) and
//! signed so that W_j'(0) > 0 (W_j'''(0) > 0 if W_j'(0) = 0).
//!
//! A coupled mode is the Green's function G(x, l0; lambda_j) (model.md):
//! with xi = x / l and x<, x> the smaller and larger of x and l0,
//!
//! ```text
//! W   =  C (s - t),   W' = C (theta/l) (s1 - t1),   W'' = -C (theta/l)^2 (s + t),
//! s   =  sin(theta xi<) sin(theta (1 - xi>)) / sin(theta),
//! t   =  sinh(theta xi<) sinh(theta (1 - xi>)) / sinh(theta)  (decaying exponentials),
//! ```
//!
//! and ||G||_H^2 = dD/dlambda gives C = sqrt(2 / (rho l theta^3 dD/dtheta)).
//! Node, coincident and bare-beam modes are sin(n pi x / l) times a constant.
//!
//! The trigonometric part is evaluated in the eigenvalue's own coordinates
//! theta = n pi + delta ([`crate::model::spectrum`]): sin(theta xi) = sin(n pi xi)
//! cos(delta xi) + cos(n pi xi) sin(delta xi) with sin, cos(n pi xi) exactly
//! reduced, and sin(theta alpha') / sin(theta) = -P_b / sin(delta),
//! sin(theta alpha) / sin(theta) = (-1)^n P_a / sin(delta) with P_a, P_b of the
//! spectrum's module doc. Next to a node of mode n both the numerator and
//! sin(delta) are tiny, and both are known to full relative accuracy: the
//! shape does not depend on digits theta cannot hold.

use crate::model::beam::{Beam, cos_n_pi, sin_n_pi};
use crate::model::spectrum::{Eigenvalue, ModeKind};

/// W, W', W'' at one point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shape {
    pub w: f64,
    pub dw: f64,
    pub ddw: f64,
}

/// One normalised eigenfunction W_j.
#[derive(Clone, Debug)]
pub struct Mode {
    /// 1-based mode number j
    pub index: usize,
    pub lambda: f64,
    pub theta: f64,
    pub kind: ModeKind,
    /// sqrt(2 / (rho l)): the size of W_j away from its nodes (a bare-beam
    /// mode's amplitude), the scale of the observability and
    /// controllability margins
    pub amplitude: f64,
    form: Form,
}

#[derive(Clone, Debug)]
enum Form {
    /// amplitude * sin(n pi x / l)
    Sine { n: usize, amplitude: f64, l: f64 },
    /// the Green's function form, constants precomputed
    Green(Green),
}

#[derive(Clone, Debug)]
struct Green {
    /// C with the sign, so that W'(0) > 0
    scale: f64,
    l: f64,
    l0: f64,
    theta: f64,
    /// theta = n pi + delta
    n: usize,
    delta: f64,
    /// sin(theta alpha') / sin(theta) and sin(theta alpha) / sin(theta) times
    /// (-1)^n (module doc)
    ratio_b: f64,
    ratio_a: f64,
    /// 1 - e^(-2 theta alpha), 1 - e^(-2 theta alpha'), 2 (1 - e^(-2 theta))
    one_a: f64,
    one_b: f64,
    two_one_l: f64,
}

impl Green {
    /// (s, s1, t, t1): s1 = ds/dxi / theta, t1 = dt/dxi / theta.
    fn parts(&self, x: f64) -> (f64, f64, f64, f64) {
        self.parts_on(x, x <= self.l0)
    }

    /// [`Green::parts`] by the formula of one side of l0 (`left`: x <= l0),
    /// wherever x is: s1 and t1 are each discontinuous at l0, s1 - t1 is
    /// not.
    fn parts_on(&self, x: f64, left: bool) -> (f64, f64, f64, f64) {
        let th = self.theta;
        let (sx, cx) = (sin_n_pi(self.n, x, self.l), cos_n_pi(self.n, x, self.l));
        if left {
            // sin, cos(theta x / l) from n pi x / l (reduced) and delta x / l
            let (sd, cd) = (self.delta * (x / self.l)).sin_cos();
            let (sin_u, cos_u) = (sx * cd + cx * sd, cx * cd - sx * sd);
            let u = th * x / self.l;
            let decay = (-th * (self.l0 - x) / self.l).exp();
            let e2u = (-2.0 * u).exp();
            let s = sin_u * self.ratio_b;
            let s1 = cos_u * self.ratio_b;
            let t = decay * (-(-2.0 * u).exp_m1()) * self.one_b / self.two_one_l;
            let t1 = decay * (1.0 + e2u) * self.one_b / self.two_one_l;
            (s, s1, t, t1)
        } else {
            // sin, cos(theta (l - x) / l) = (-1)^n (cos(n pi xi) sin(delta xi')
            // - sin(n pi xi) cos(delta xi')), (-1)^n (cos cos + sin sin)
            let v = th * (self.l - x) / self.l;
            let (sd, cd) = (self.delta * ((self.l - x) / self.l)).sin_cos();
            let decay = (-th * (x - self.l0) / self.l).exp();
            let e2v = (-2.0 * v).exp();
            let s = self.ratio_a * (cx * sd - sx * cd);
            let s1 = -self.ratio_a * (cx * cd + sx * sd);
            let t = decay * self.one_a * (-(-2.0 * v).exp_m1()) / self.two_one_l;
            let t1 = -decay * self.one_a * (1.0 + e2v) / self.two_one_l;
            (s, s1, t, t1)
        }
    }
}

impl Green {
    /// W'(to) - W'(from) with from and to on one side of l0
    /// ([`Mode::slope_difference`]): with k = theta / l, d = to - from and
    /// s, t the parts at the midpoint, Delta s1 = -2 s sin(k d / 2) and
    /// Delta t1 = 2 t sinh(k d / 2) on either side; a patch wider than 1 / k
    /// takes the hyperbolic part's difference directly (its two ends differ
    /// by more than a factor e^(1/2) there, and sinh(k d / 2) would
    /// overflow for the high modes).
    fn slope_difference(&self, from: f64, to: f64) -> f64 {
        let k = self.theta / self.l;
        let half = 0.5 * k * (to - from);
        let mid = 0.5 * (from + to);
        let left = mid <= self.l0;
        let (s, _, t, _) = self.parts_on(mid, left);
        let ds1 = -2.0 * s * half.sin();
        let dt1 = if half < 0.5 { 2.0 * t * half.sinh() } else { self.parts_on(to, left).3 - self.parts_on(from, left).3 };
        self.scale * k * (ds1 - dt1)
    }
}

impl Mode {
    /// The normalised mode of one eigenvalue (1-based `index`).
    pub fn new(beam: &Beam, index: usize, eig: &Eigenvalue) -> Mode {
        let form = match eig.kind {
            ModeKind::Node(n) | ModeKind::Bare(n) => Form::Sine { n, amplitude: (2.0 / (beam.rho * beam.l)).sqrt(), l: beam.l },
            ModeKind::Coincident(n) => {
                let s = beam.sin_n_pi_l0(n);
                let norm2 = 0.5 * beam.rho * beam.l + beam.m * s * s;
                Form::Sine { n, amplitude: 1.0 / norm2.sqrt(), l: beam.l }
            }
            ModeKind::Coupled => {
                let th = eig.theta;
                let (alpha, alpha_bar) = (beam.alpha(), beam.alpha_bar());
                let (sa, ca) = (beam.sin_n_pi_l0(eig.n), cos_n_pi(eig.n, beam.l0, beam.l));
                let (s_alpha, c_alpha) = (eig.delta * alpha).sin_cos();
                let (s_bar, c_bar) = (eig.delta * alpha_bar).sin_cos();
                let sin_delta = eig.delta.sin();
                let mut green = Green {
                    scale: (2.0 / (beam.rho * beam.l * th.powi(3) * eig.d_prime)).sqrt(),
                    l: beam.l,
                    l0: beam.l0,
                    theta: th,
                    n: eig.n,
                    delta: eig.delta,
                    ratio_b: -(sa * c_bar - ca * s_bar) / sin_delta,
                    ratio_a: (sa * c_alpha + ca * s_alpha) / sin_delta,
                    one_a: -(-2.0 * th * alpha).exp_m1(),
                    one_b: -(-2.0 * th * alpha_bar).exp_m1(),
                    two_one_l: -2.0 * (-2.0 * th).exp_m1(),
                };
                let (_, s1, _, t1) = green.parts(0.0);
                // W'(0) ~ s1 - t1; if it vanishes, W'''(0) ~ -(s1 + t1)
                let slope = s1 - t1;
                let sign = if slope.abs() > 1e-12 * (s1.abs() + t1.abs()) { slope.signum() } else { -(s1 + t1).signum() };
                green.scale *= sign;
                Form::Green(green)
            }
        };
        Mode { index, lambda: eig.lambda, theta: eig.theta, kind: eig.kind, amplitude: (2.0 / (beam.rho * beam.l)).sqrt(), form }
    }

    /// W_j, W_j', W_j'' at x in [0, l].
    pub fn shape(&self, x: f64) -> Shape {
        match &self.form {
            Form::Sine { n, amplitude, l } => {
                let k = *n as f64 * std::f64::consts::PI / l;
                let (s, c) = (sin_n_pi(*n, x, *l), cos_n_pi(*n, x, *l));
                Shape { w: amplitude * s, dw: amplitude * k * c, ddw: -amplitude * k * k * s }
            }
            Form::Green(g) => {
                let (s, s1, t, t1) = g.parts(x);
                let k = g.theta / g.l;
                Shape { w: g.scale * (s - t), dw: g.scale * k * (s1 - t1), ddw: -g.scale * k * k * (s + t) }
            }
        }
    }

    /// W_j'(to) - W_j'(from) for from <= to, the integral of W_j'' over a
    /// patch, without the cancellation of two nearly equal slopes: on each
    /// side of l0 (W' is continuous there, W''' is not) the trigonometric
    /// part's difference is cos a - cos b = -2 sin((a + b)/2) sin((a - b)/2)
    /// and the hyperbolic part's cosh a - cosh b = 2 sinh((a + b)/2)
    /// sinh((a - b)/2), the midpoint's sine read off the mode's own reduced
    /// shape. A patch of width d has it to the relative accuracy of
    /// W''(mid) d, however small d is.
    pub fn slope_difference(&self, from: f64, to: f64) -> f64 {
        debug_assert!(from <= to);
        match &self.form {
            Form::Sine { n, amplitude, l } => {
                let k = *n as f64 * std::f64::consts::PI / l;
                // W' = A k cos(k x): -2 A k sin(k mid) sin(k d / 2)
                let mid = 0.5 * (from + to);
                -2.0 * k * amplitude * sin_n_pi(*n, mid, *l) * (0.5 * k * (to - from)).sin()
            }
            Form::Green(g) => {
                if from < g.l0 && g.l0 < to {
                    g.slope_difference(g.l0, to) + g.slope_difference(from, g.l0)
                } else {
                    g.slope_difference(from, to)
                }
            }
        }
    }

    /// W_j(x).
    pub fn w(&self, x: f64) -> f64 {
        self.shape(x).w
    }

    /// The wavenumber mu_j = theta_j / l (1/m).
    pub fn wavenumber(&self) -> f64 {
        match &self.form {
            Form::Sine { l, .. } => self.theta / l,
            Form::Green(g) => self.theta / g.l,
        }
    }

    /// The beam length l the mode lives on.
    pub fn length(&self) -> f64 {
        match &self.form {
            Form::Sine { l, .. } => *l,
            Form::Green(g) => g.l,
        }
    }

    /// True for modes whose shape is sin(n pi x / l) with a node at l0.
    pub fn is_node_mode(&self) -> bool {
        matches!(self.kind, ModeKind::Node(_))
    }
}

/// The first `count` normalised modes of the beam.
pub fn modes(beam: &Beam, eigenvalues: &[Eigenvalue]) -> Vec<Mode> {
    eigenvalues.iter().enumerate().map(|(j, e)| Mode::new(beam, j + 1, e)).collect()
}
