//! The continuum's transfer function: the dynamic Green's function of the
//! hinged beam at a complex Laplace variable s, with Rayleigh damping and the
//! body (model.md, "Damping and the frequency response"), every mode
//! included, no truncation.
//!
//! In the Laplace domain EIc w'''' + rhoc w = f with EIc = EI (1 + beta s),
//! rhoc = rho (s^2 + alpha s), so with mu^4 = -rhoc / EIc (complex)
//!
//! ```text
//! G(x, xi) = ( g_-(x, xi) - g_+(x, xi) ) / (2 EIc mu^2),
//! g_- = sin(mu x<) sin(mu (l - x>)) / (mu sin(mu l)),
//! g_+ = sinh(mu x<) sinh(mu (l - x>)) / (mu sinh(mu l)),
//! ```
//!
//! and the body at a, pushing with -kc w(a), kc = kappa (1 + beta s) + m (s^2
//! + alpha s), corrects it by one rank-one term:
//!
//! ```text
//! H(x, xi) = G(x, xi) - G(x, a) G(a, xi) / (1/kc + G(a, a)).
//! ```
//!
//! Undamped at s = i omega this is the modal sum sum_j W_j(x) W_j(xi) /
//! (lambda_j - omega^2) of the unit H-norm modes, so H is in the units of the
//! Galerkin model's transfer function sum_j c_sj b_ji / (s^2 + d_j s +
//! lambda_j). Derivatives in x (a strain gauge reads d^2/dx^2, a strain patch
//! the difference of d/dx) and in xi (a patch's torque is the moment pair at
//! its ends: the difference of d/dxi) act on the factor that holds the
//! variable.
//!
//! Nothing overflows: every sin and sinh is carried as its bounded part
//! times e^|Im| (e^|Re|), and the exponents of each ratio add up to
//! -|Im mu| (x> - x<) <= 0 (-|Re mu| (x> - x<)). Where |mu l| < 0.05 the
//! difference g_- - g_+ would cancel (both tend to the static deflection),
//! and G comes instead from the static Green's function plus the bare
//! beam's modal series of the rest, which converges like n^(k+m-8).

use crate::model::beam::Beam;
use nalgebra::Complex;
use std::f64::consts::PI;

type C64 = Complex<f64>;

/// Below this |mu l| the series form is used (module doc): the two forms
/// agree to 1e-11 from 0.05 to 0.5, and the closed form's cancellation
/// grows below it.
const SERIES_BELOW: f64 = 0.05;

/// The continuum at one s.
pub struct Continuum {
    l: f64,
    a: f64,
    mu: C64,
    /// EIc = EI (1 + beta s)
    eic: C64,
    /// 1 / kc, None without a body (m = kappa = 0)
    compliance: Option<C64>,
    /// G(a, a)
    g_aa: C64,
}

/// sin z e^(-|Im z|) and cos z e^(-|Im z|): bounded for every z.
fn sin_cos_scaled(z: C64) -> (C64, C64) {
    if z.im.abs() < 20.0 {
        let scale = (-z.im.abs()).exp();
        return (z.sin() * scale, z.cos() * scale);
    }
    // e^(iz) = e^-y e^(ix), e^(-iz) = e^y e^(-ix): the larger factored out
    let (s, c) = z.re.sin_cos();
    let (plus, minus) = (C64::new(c, s), C64::new(c, -s));
    let small = (-2.0 * z.im.abs()).exp();
    let (e_iz, e_miz) = if z.im >= 0.0 { (plus * small, minus) } else { (plus, minus * small) };
    ((e_iz - e_miz) / C64::new(0.0, 2.0), (e_iz + e_miz) * 0.5)
}

/// sinh z e^(-|Re z|) and cosh z e^(-|Re z|).
fn sinh_cosh_scaled(z: C64) -> (C64, C64) {
    if z.re.abs() < 20.0 {
        let scale = (-z.re.abs()).exp();
        return (z.sinh() * scale, z.cosh() * scale);
    }
    let (s, c) = z.im.sin_cos();
    let (plus, minus) = (C64::new(c, s), C64::new(c, -s));
    let small = (-2.0 * z.re.abs()).exp();
    let (e_z, e_mz) = if z.re >= 0.0 { (plus, minus * small) } else { (plus * small, minus) };
    ((e_z - e_mz) * 0.5, (e_z + e_mz) * 0.5)
}

/// The k-th derivative of sin(mu u) (or of sin(mu (l - u)) with `mirror`),
/// scaled by e^(-|Im mu u|): mu^k sin(mu u + k pi/2) ((-mu)^k ... ).
fn trig(mu: C64, u: f64, k: usize, mirror: bool) -> C64 {
    let (s, c) = sin_cos_scaled(mu * u);
    let base = match k % 4 {
        0 => s,
        1 => c,
        2 => -s,
        _ => -c,
    };
    let factor = if mirror { -mu } else { mu };
    base * factor.powu(k as u32)
}

/// The k-th derivative of sinh(mu u) (or sinh(mu (l - u)) with `mirror`),
/// scaled by e^(-|Re mu u|).
fn hyperbolic(mu: C64, u: f64, k: usize, mirror: bool) -> C64 {
    let (s, c) = sinh_cosh_scaled(mu * u);
    let base = if k.is_multiple_of(2) { s } else { c };
    let factor = if mirror { -mu } else { mu };
    base * factor.powu(k as u32)
}

impl Continuum {
    /// The beam (with its damping and its body) at the Laplace variable s.
    pub fn new(beam: &Beam, s: C64) -> Continuum {
        let (alpha, beta) = (beam.damping.alpha, beam.damping.beta);
        let eic = beam.ei() * (C64::new(1.0, 0.0) + beta * s);
        let rhoc = beam.rho * (s * s + alpha * s);
        let mu4 = -rhoc / eic;
        // the root with the largest real part: mu real and positive undamped
        let mu = mu4.sqrt().sqrt();
        let compliance = (!beam.is_bare()).then(|| (beam.kappa * (C64::new(1.0, 0.0) + beta * s) + beam.m * (s * s + alpha * s)).inv());
        let mut continuum = Continuum { l: beam.l, a: beam.l0, mu, eic, compliance, g_aa: C64::new(0.0, 0.0) };
        continuum.g_aa = continuum.bare(beam.l0, 0, beam.l0, 0);
        continuum
    }

    /// d^k/dx^k d^m/dxi^m G(x, xi) of the beam without its body.
    pub fn bare(&self, x: f64, k: usize, xi: f64, m: usize) -> C64 {
        if (self.mu * self.l).norm() < SERIES_BELOW {
            return self.series(x, k, xi, m);
        }
        self.closed(x, k, xi, m)
    }

    /// The closed form (module doc).
    fn closed(&self, x: f64, k: usize, xi: f64, m: usize) -> C64 {
        // x< carries its own derivative order, x> the other's
        let ((lo, k_lo), (hi, k_hi)) = if x <= xi { ((x, k), (xi, m)) } else { ((xi, m), (x, k)) };
        let mu = self.mu;
        let l = self.l;
        let (sin_l, _) = sin_cos_scaled(mu * l);
        let (sinh_l, _) = sinh_cosh_scaled(mu * l);
        // the scaled parts' exponents: -|Im mu| (hi - lo) and -|Re mu| (hi - lo)
        let trig_decay = (-mu.im.abs() * (hi - lo)).exp();
        let hyper_decay = (-mu.re.abs() * (hi - lo)).exp();
        let minus = trig(mu, lo, k_lo, false) * mirrored(trig, mu, l, hi, k_hi) / sin_l * trig_decay;
        let plus = hyperbolic(mu, lo, k_lo, false) * mirrored(hyperbolic, mu, l, hi, k_hi) / sinh_l * hyper_decay;
        (minus - plus) / (2.0 * self.eic * mu * mu * mu)
    }

    /// The same from the static Green's function of EIc d^4/dx^4 and the
    /// bare beam's modal series of the rest (small |mu l|): with k_n = n pi /
    /// l, G = G_0 / EIc + mu^4 / EIc sum_n (2/l) sin(k_n x) sin(k_n xi) /
    /// (k_n^4 (k_n^4 - mu^4)).
    fn series(&self, x: f64, k: usize, xi: f64, m: usize) -> C64 {
        let l = self.l;
        let mu4 = self.mu.powu(4);
        let derivative = |kn: f64, u: f64, order: usize| -> f64 {
            let (s, c) = (kn * u).sin_cos();
            let base = match order % 4 {
                0 => s,
                1 => c,
                2 => -s,
                _ => -c,
            };
            base * kn.powi(order as i32)
        };
        let mut sum = C64::new(0.0, 0.0);
        for n in 1..=200_000 {
            let kn = n as f64 * PI / l;
            let k4 = kn.powi(4);
            let term = (2.0 / l) * derivative(kn, x, k) * derivative(kn, xi, m) / (k4 * (C64::new(k4, 0.0) - mu4));
            sum += term;
            // the terms fall like n^(k+m-8): stop where the rest is below rounding
            let tail = term.norm() * n as f64 / (7.0 - (k + m) as f64);
            if n > 8 && tail <= 1e-17 * sum.norm() {
                break;
            }
        }
        (C64::new(statics(l, x, k, xi, m), 0.0) + mu4 * sum) / self.eic
    }

    /// d^k/dx^k d^m/dxi^m H(x, xi): the beam with its body.
    pub fn with_body(&self, x: f64, k: usize, xi: f64, m: usize) -> C64 {
        self.with_body_sized(x, k, xi, m).0
    }

    /// [`with_body`](Self::with_body) and the size its rounding is relative
    /// to: |G| plus the body's correction's size. Next to a frequency of the
    /// bare beam both are large and H their difference, so there H has
    /// fewer correct digits than the closed form's others.
    pub fn with_body_sized(&self, x: f64, k: usize, xi: f64, m: usize) -> (C64, f64) {
        let g = self.bare(x, k, xi, m);
        match self.compliance {
            None => (g, g.norm()),
            Some(compliance) => {
                let correction = self.bare(x, k, self.a, 0) * self.bare(self.a, 0, xi, m) / (compliance + self.g_aa);
                (g - correction, g.norm() + correction.norm())
            }
        }
    }

    /// G(a, a) of the bare beam (its zeros are the frequencies of the beam
    /// pinned at a).
    pub fn g_aa(&self) -> C64 {
        self.g_aa
    }
}

/// The derivative of the mirrored factor sin(mu (l - u)) (or sinh) of order
/// k in u, scaled.
fn mirrored(f: fn(C64, f64, usize, bool) -> C64, mu: C64, l: f64, u: f64, k: usize) -> C64 {
    f(mu, l - u, k, true)
}

/// d^k/dx^k d^m/dxi^m of the static Green's function of d^4/dx^4 on the
/// hinged beam: with u = x<, v = x>, P(u, v) = u (l - v) (2 l v - v^2 - u^2)
/// / (6 l) = (u A(v) - u^3 B(v)) / (6 l), A = 2 l^2 v - 3 l v^2 + v^3, B = l - v.
fn statics(l: f64, x: f64, k: usize, xi: f64, m: usize) -> f64 {
    let ((u, i), (v, j)) = if x <= xi { ((x, k), (xi, m)) } else { ((xi, m), (x, k)) };
    let a = match j {
        0 => 2.0 * l * l * v - 3.0 * l * v * v + v * v * v,
        1 => 2.0 * l * l - 6.0 * l * v + 3.0 * v * v,
        2 => -6.0 * l + 6.0 * v,
        3 => 6.0,
        _ => 0.0,
    };
    let b = match j {
        0 => l - v,
        1 => -1.0,
        _ => 0.0,
    };
    let (du, du3) = match i {
        0 => (u, u * u * u),
        1 => (1.0, 3.0 * u * u),
        2 => (0.0, 6.0 * u),
        3 => (0.0, 6.0),
        _ => (0.0, 0.0),
    };
    (du * a - du3 * b) / (6.0 * l)
}
