//! The eigenvalues of the `spectral` problem, every one and in order.
//!
//! Instead of the paper's 4x4 determinant (`algsys_shaker`), whose entries
//! overflow and whose roots must be scanned for, the eigenvalues are the roots
//! of the interface equation (model.md)
//!
//! ```text
//! D(lambda) = 1 / (kappa - lambda m) + G(l0, l0; lambda) = 0,
//! ```
//!
//! G the hinged beam's dynamic Green's function. In theta = mu l and scaled
//! by 2 EI / l^3 this reads
//!
//! ```text
//! D(theta) = 1 / (K - M theta^4) + (S(theta) - T(theta)) / theta^3,
//! S = sin(alpha theta) sin(alpha' theta) / sin theta,
//! T = sinh(alpha theta) sinh(alpha' theta) / sinh theta,
//! ```
//!
//! alpha = l0 / l, alpha' = 1 - alpha, K = kappa l^3 / (2 EI), M = m / (2 rho l).
//! D increases strictly between its poles: theta_b = (K/M)^(1/4) (the body)
//! and n pi (the bare beam, unless l0 is a node of mode n). So there is no
//! root below the first pole and exactly one in each interval between
//! consecutive poles; it is found by a safeguarded Newton iteration on the
//! pole-free function (theta - lo)(hi - theta) D(theta), which cannot leave
//! its bracket. Node modes (sin(n pi alpha) = 0) and a body tuned to a beam
//! frequency (theta_b = n pi) add lambda_n^0 itself as an eigenvalue.

use crate::beam::{Beam, sin_n_pi};
use std::f64::consts::PI;

/// How an eigenvalue arises; it decides the closed form of its mode.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ModeKind {
    /// a root of D(theta) between two poles: beam and body move together
    Coupled,
    /// l0 on a node of the bare beam's mode n: lambda_n^0, W = sin(n pi x/l)
    Node(usize),
    /// kappa/m = lambda_n^0: lambda_n^0, W = sin(n pi x/l), body moving with it
    Coincident(usize),
    /// no body at all (m = kappa = 0): lambda_n^0
    Bare(usize),
}

/// One eigenvalue of the `spectral` problem.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Eigenvalue {
    /// theta = mu l = l (lambda rho / EI)^(1/4)
    pub theta: f64,
    /// lambda (1/s^2)
    pub lambda: f64,
    pub kind: ModeKind,
    /// dD/dtheta at the root (Coupled only; it gives the mode's H-norm)
    pub d_prime: f64,
}

/// D(theta) and dD/dtheta of the scaled interface equation (`spectral`).
/// The body term is left out for the bare beam.
pub fn characteristic(beam: &Beam, theta: f64) -> (f64, f64) {
    let (body, d_body) = body_term(beam, theta);
    let (g, d_g) = green_term(beam, theta);
    (body + g, d_body + d_g)
}

/// 1 / (K - M theta^4) and its theta-derivative.
fn body_term(beam: &Beam, theta: f64) -> (f64, f64) {
    let (k, m) = beam.body_coefficients();
    if m == 0.0 {
        return (1.0 / k, 0.0);
    }
    let t2 = theta * theta;
    let den = k - m * t2 * t2;
    (1.0 / den, 4.0 * m * t2 * theta / (den * den))
}

/// (S - T) / theta^3 = 2 EI G(l0, l0) / l^3 and its theta-derivative.
/// The sinh ratio is written with decaying exponentials: no overflow.
fn green_term(beam: &Beam, theta: f64) -> (f64, f64) {
    let (alpha, alpha_bar) = (beam.alpha(), beam.alpha_bar());
    let (sa, sb, sl) = ((theta * alpha).sin(), (theta * alpha_bar).sin(), theta.sin());
    let s = sa * sb / sl;
    let ds = (alpha * sb * sb + alpha_bar * sa * sa) / (sl * sl);
    // 1 - e^(-2x), and e^(-2x)
    let (ea, eb) = ((-2.0 * theta * alpha).exp(), (-2.0 * theta * alpha_bar).exp());
    let (one_a, one_b, one_l) = (
        -(-2.0 * theta * alpha).exp_m1(),
        -(-2.0 * theta * alpha_bar).exp_m1(),
        -(-2.0 * theta).exp_m1(),
    );
    let t = one_a * one_b / (2.0 * one_l);
    let dt = (alpha * ea * one_b * one_b + alpha_bar * eb * one_a * one_a) / (one_l * one_l);
    let t3 = theta * theta * theta;
    ((s - t) / t3, (ds - dt) / t3 - 3.0 * (s - t) / (t3 * theta))
}

/// A pole of D: where an eigenvalue interval begins or ends.
#[derive(Clone, Copy, Debug)]
struct Pole {
    theta: f64,
    /// residue r in D ~ r / (theta_pole - theta); for the body pole at
    /// theta = 0 (kappa = 0) the pole has order 4 and `residue` is 1/M
    residue: f64,
}

/// The N lowest eigenvalues of the `spectral` problem, ascending.
pub fn eigenvalues(beam: &Beam, count: usize) -> Vec<Eigenvalue> {
    let mut found: Vec<Eigenvalue> = Vec::with_capacity(count + 2);
    let pinned = |n: usize, kind: ModeKind| Eigenvalue {
        theta: n as f64 * PI,
        lambda: beam.pinned_eigenvalue(n),
        kind,
        d_prime: 0.0,
    };
    if beam.is_bare() {
        found.extend((1..=count).map(|n| pinned(n, ModeKind::Bare(n))));
        return found;
    }
    let (_, m_body) = beam.body_coefficients();
    let coincident_n = beam.body_pole_theta().and_then(|tb| {
        let n = (tb / PI).round() as usize;
        (n >= 1 && beam.coincides_with_body(n) && !beam.is_node(n)).then_some(n)
    });
    let mut body = beam
        .body_pole_theta()
        .filter(|_| coincident_n.is_none())
        .map(|tb| Pole { theta: tb, residue: body_residue(tb, m_body) });
    let mut previous: Option<Pole> = None;
    let mut n = 1;
    loop {
        let next_pinned = n as f64 * PI;
        let pole = match body {
            Some(b) if b.theta <= next_pinned => {
                body = None;
                b
            }
            _ => {
                n += 1;
                let k = n - 1;
                if beam.is_node(k) {
                    found.push(pinned(k, ModeKind::Node(k)));
                    continue;
                }
                let a = sin_n_pi(k, beam.alpha());
                let mut residue = a * a / (next_pinned * next_pinned * next_pinned);
                if coincident_n == Some(k) {
                    found.push(pinned(k, ModeKind::Coincident(k)));
                    residue += body_residue(next_pinned, m_body);
                }
                Pole { theta: next_pinned, residue }
            }
        };
        if let Some(lo) = previous {
            found.push(root_between(beam, lo, pole));
        }
        previous = Some(pole);
        // every eigenvalue up to this pole is now known
        if found.len() >= count {
            break;
        }
    }
    found.sort_by(|a, b| a.theta.total_cmp(&b.theta));
    found.truncate(count);
    found
}

fn body_residue(theta_b: f64, m_body: f64) -> f64 {
    if theta_b == 0.0 { 1.0 / m_body } else { 1.0 / (4.0 * m_body * theta_b.powi(3)) }
}

/// The one root of D in (lo.theta, hi.theta).
fn root_between(beam: &Beam, lo: Pole, hi: Pole) -> Eigenvalue {
    let (a0, b0) = (lo.theta, hi.theta);
    let width = b0 - a0;
    let order = if a0 == 0.0 { 4 } else { 1 };
    // F = (theta - a0)^order (b0 - theta) D(theta): smooth on [a0, b0],
    // same sign as D inside, with these end values
    let f_lo = if order == 4 { -lo.residue * b0 } else { -lo.residue * width };
    let f_hi = hi.residue * if order == 4 { b0.powi(4) } else { width };
    let eval = |theta: f64| -> (f64, f64, f64) {
        let (d, dd) = characteristic(beam, theta);
        let left = (theta - a0).powi(order);
        let d_left = order as f64 * (theta - a0).powi(order - 1);
        let right = b0 - theta;
        let f = left * right * d;
        let df = (d_left * right - left) * d + left * right * dd;
        (f, df, dd)
    };
    let mut a = a0;
    let mut b = b0;
    let guess = a0 + width * (-f_lo / (f_hi - f_lo));
    let mut x = if guess > a0 && guess < b0 { guess } else { 0.5 * (a0 + b0) };
    let mut last_step = width;
    let mut d_prime = 0.0;
    for _ in 0..200 {
        let (f, df, dd) = eval(x);
        d_prime = dd;
        if f == 0.0 {
            break;
        }
        if f < 0.0 {
            a = x;
        } else {
            b = x;
        }
        let newton = x - f / df;
        if df.is_finite() && (newton - x).abs() <= 2.0 * f64::EPSILON * x {
            // converged: the Newton step is below rounding
            if newton > a && newton < b {
                x = newton;
                d_prime = characteristic(beam, x).1;
            }
            break;
        }
        let next = if df.is_finite() && newton > a && newton < b && (newton - x).abs() < 0.5 * last_step {
            newton
        } else {
            0.5 * (a + b)
        };
        last_step = (next - x).abs();
        let done = last_step <= 2.0 * f64::EPSILON * x || b - a <= 4.0 * f64::EPSILON * b;
        x = next;
        if done {
            d_prime = characteristic(beam, x).1;
            break;
        }
    }
    Eigenvalue { theta: x, lambda: beam.lambda_of_theta(x), kind: ModeKind::Coupled, d_prime }
}

/// The poles of D in ascending order up to `theta_max`: the body's kappa/m
/// and the bare beam's lambda_n^0 that are not node modes. Used to show and
/// test the interlacing.
pub fn poles(beam: &Beam, theta_max: f64) -> Vec<f64> {
    if beam.is_bare() {
        return Vec::new();
    }
    let mut poles: Vec<f64> = (1..)
        .map(|n| n as f64 * PI)
        .take_while(|&t| t <= theta_max)
        .enumerate()
        .filter(|&(k, _)| !beam.is_node(k + 1))
        .map(|(_, t)| t)
        .collect();
    if let Some(tb) = beam.body_pole_theta() {
        let n = (tb / PI).round() as usize;
        let merged = n >= 1 && beam.coincides_with_body(n) && !beam.is_node(n);
        if !merged && tb <= theta_max {
            poles.push(tb);
        }
    }
    poles.sort_by(f64::total_cmp);
    poles
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn characteristic_derivative_matches_a_finite_difference() {
        let beam = Beam::paper();
        for theta in [1.3, 4.0, 7.7, 20.5, 300.2] {
            let h = 1e-6 * theta;
            let fd = (characteristic(&beam, theta + h).0 - characteristic(&beam, theta - h).0) / (2.0 * h);
            let d = characteristic(&beam, theta).1;
            assert!((fd - d).abs() < 1e-6 * d.abs(), "theta {theta}: {fd} vs {d}");
        }
    }

    #[test]
    fn static_limit_is_the_point_load_deflection() {
        // G(a, a; 0) = a^2 b^2 / (3 EI l), i.e. (S - T)/theta^3 -> 2 a^2 b^2 / (3 l^4)
        let beam = Beam::paper();
        let (_, g) = (0.0, green_term(&beam, 0.05).0);
        let (a, b) = (beam.alpha(), beam.alpha_bar());
        let expect = 2.0 * a * a * b * b / 3.0;
        assert!((g - expect).abs() < 1e-5 * expect, "{g} vs {expect}");
    }
}
