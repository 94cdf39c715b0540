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
//!
//! ## The root as an offset from n pi
//!
//! Next to a node of mode n (l0 a hair off k l / n) the pole n pi has the
//! tiny residue sin^2(n pi alpha) / (n pi)^3, and the root sits closer to n
//! pi than theta can resolve (1e-23 for l0 = 1.4 + 100 ulps, N = 75); a
//! body tuned near lambda_n^0 squeezes a root between two poles 1e-12
//! apart. So every root is refined, and then kept, as theta = n pi + delta
//! with n pi exact and delta a double of its own, D evaluated from the
//! exactly reduced sin(n pi alpha) ([`crate::model::beam::sin_n_pi`]), small-angle
//! functions of delta, and the body pole's offset theta_b - n pi
//! ([`Beam::body_pole_offset`]): with S = sin(theta alpha) sin(theta
//! alpha') / sin theta,
//!
//! ```text
//! sin(delta) S = -P_a P_b,  P_a = s cos(delta alpha) + c sin(delta alpha),
//!                           P_b = s cos(delta alpha') - c sin(delta alpha'),
//! 1 / (K - M theta^4) = 1 / (M (delta_b - delta)(theta_b + theta)(theta_b^2 + theta^2)),
//! ```
//!
//! s, c = sin, cos(n pi alpha). Newton's iteration runs on sin(delta)
//! (delta_b - delta) D, without the poles at the interval's ends, so delta comes out
//! to full relative accuracy; [`crate::model::modes`] builds the shape from the same
//! (n, delta).

use crate::model::beam::{Beam, cos_n_pi};
use std::f64::consts::PI;

/// pi's rounding: PI + PI_LO is pi to about 32 digits.
const PI_LO: f64 = 1.2246467991473532e-16;

/// theta - n pi for a double theta, n pi taken exactly (n PI + n PI_LO).
pub fn offset_from_multiple(theta: f64, n: usize) -> f64 {
    let nf = n as f64;
    let p = nf * PI;
    let e = nf.mul_add(PI, -p);
    ((theta - p) - e) - nf * PI_LO
}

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
    /// theta = n pi + delta, n pi exact: the representation the mode's shape
    /// is built from (delta = 0 for node, coincident and bare modes)
    pub n: usize,
    pub delta: f64,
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
    let (t, dt) = sinh_part(alpha, alpha_bar, theta);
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
    /// n for the bare beam's pole n pi, None for the body's
    pinned: Option<usize>,
}

/// The N lowest eigenvalues of the `spectral` problem, ascending.
pub fn eigenvalues(beam: &Beam, count: usize) -> Vec<Eigenvalue> {
    let mut found: Vec<Eigenvalue> = Vec::with_capacity(count + 2);
    let pinned = |n: usize, kind: ModeKind| Eigenvalue { theta: n as f64 * PI, lambda: beam.pinned_eigenvalue(n), kind, d_prime: 0.0, n, delta: 0.0 };
    if beam.is_bare() {
        found.extend((1..=count).map(|n| pinned(n, ModeKind::Bare(n))));
        return found;
    }
    let (_, m_body) = beam.body_coefficients();
    let coincident_n = beam.body_pole_theta().and_then(|tb| {
        let n = (tb / PI).round() as usize;
        (n >= 1 && beam.coincides_with_body(n) && !beam.is_node(n)).then_some(n)
    });
    let mut body = beam.body_pole_theta().filter(|_| coincident_n.is_none()).map(|tb| Pole { theta: tb, residue: body_residue(tb, m_body), pinned: None });
    let mut previous: Option<Pole> = None;
    let mut n = 1;
    // each pinned pole that is not a node closes an interval holding one
    // eigenvalue, and each node adds one: count + 2 pinned poles always
    // suffice (the bound only guards the loop)
    while n <= count + 2 {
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
                let a = beam.sin_n_pi_l0(k);
                let mut residue = a * a / (next_pinned * next_pinned * next_pinned);
                if coincident_n == Some(k) {
                    found.push(pinned(k, ModeKind::Coincident(k)));
                    residue += body_residue(next_pinned, m_body);
                }
                Pole { theta: next_pinned, residue, pinned: Some(k) }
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

/// True when `pole` (an end of an interval `width` wide; `side` +1 for the
/// lower end, -1 for the upper) is a bare-beam pole n pi of so small a
/// residue that its near root, at delta* = -F(0) / F'(0) in the reduced
/// F = sin(delta) D (module doc: F(0) is minus the residue, exactly; F'(0)
/// the rest of D), lies within 1e-9 of the width and on the other side:
/// the root of this interval is then away from the pole.
fn near_root_beyond(beam: &Beam, pole: Pole, width: f64, side: f64) -> bool {
    let Some(n) = pole.pinned else { return false };
    if pole.residue >= 1e-12 * width {
        return false;
    }
    let (f, df) = Reduced::new(beam, n, true, false).regularised(0.0);
    let near = -f / df;
    near.is_finite() && near.abs() < 1e-9 * width && near * side < 0.0
}

fn body_residue(theta_b: f64, m_body: f64) -> f64 {
    if theta_b == 0.0 { 1.0 / m_body } else { 1.0 / (4.0 * m_body * theta_b.powi(3)) }
}

/// The one root of D in (lo.theta, hi.theta): located in theta, then
/// refined as n pi + delta ([`refine`]).
fn root_between(beam: &Beam, lo: Pole, hi: Pole) -> Eigenvalue {
    let (a0, b0) = (lo.theta, hi.theta);
    let width = b0 - a0;
    // an end pole whose residue is so small (l0 a hair off a node of its
    // mode) that its root lies within rounding of it, on the other side:
    // regularised by (theta - pole) that end would look like a root (F
    // vanishes there to working precision), so it is left as it is (D is
    // the rest of D there, but for a layer no double resolves)
    let (far_lo, far_hi) = (near_root_beyond(beam, lo, width, 1.0), near_root_beyond(beam, hi, width, -1.0));
    let order = if a0 == 0.0 {
        4
    } else if far_lo {
        0
    } else {
        1
    };
    let right_order = if far_hi { 0 } else { 1 };
    // F = (theta - a0)^order (b0 - theta)^right_order D(theta): smooth on
    // [a0, b0], same sign as D inside, with these end values
    let f_lo = if order == 4 { -lo.residue * b0 } else { -lo.residue * width };
    let f_hi = hi.residue * if order == 4 { b0.powi(4) } else { width };
    let eval = |theta: f64| -> (f64, f64) {
        let (d, dd) = characteristic(beam, theta);
        let left = (theta - a0).powi(order);
        let d_left = if order == 0 { 0.0 } else { order as f64 * (theta - a0).powi(order - 1) };
        let (right, d_right) = if right_order == 0 { (1.0, 0.0) } else { (b0 - theta, -1.0) };
        (left * right * d, (d_left * right + left * d_right) * d + left * right * dd)
    };
    let mut a = a0;
    let mut b = b0;
    let guess = if far_lo || far_hi { 0.5 * (a0 + b0) } else { a0 + width * (-f_lo / (f_hi - f_lo)) };
    let mut x = if guess > a0 && guess < b0 { guess } else { 0.5 * (a0 + b0) };
    let mut last_step = width;
    for _ in 0..200 {
        let (f, df) = eval(x);
        if f == 0.0 {
            break;
        }
        if f < 0.0 {
            a = x;
        } else {
            b = x;
        }
        let newton = x - f / df;
        // converged where the Newton step is below rounding and stays in
        // the bracket: one that leaves it points at an end pole whose
        // residue is so small (l0 a hair off a node) that F nearly
        // vanishes there, and the root is elsewhere in the interval (the
        // bisection goes on)
        if df.is_finite() && (newton - x).abs() <= 2.0 * f64::EPSILON * x && newton > a && newton < b {
            x = newton;
            break;
        }
        let next = if df.is_finite() && newton > a && newton < b && (newton - x).abs() < 0.5 * last_step { newton } else { 0.5 * (a + b) };
        last_step = (next - x).abs();
        let done = last_step <= 2.0 * f64::EPSILON * x || b - a <= 4.0 * f64::EPSILON * b;
        x = next;
        if done {
            break;
        }
    }
    refine(beam, x, lo, hi)
}

/// The root found near `theta` in (lo, hi), refined as n pi + delta (module
/// doc): Newton's iteration on w(delta) D, w = sin(delta) when n pi is an end
/// of the interval, times (delta_b - delta) when the body's pole is a near end.
fn refine(beam: &Beam, theta: f64, lo: Pole, hi: Pole) -> Eigenvalue {
    let n = (theta / PI).round() as usize;
    let reduced = Reduced::new(beam, n, [lo, hi].iter().any(|p| p.pinned == Some(n)), [lo, hi].iter().any(|p| p.pinned.is_none()));
    let ends = [lo, hi].map(|p| match p.pinned {
        Some(k) if k == n => 0.0,
        Some(k) => offset_from_multiple(k as f64 * PI, n) + (k as f64 - n as f64) * PI_LO,
        None => reduced.body_offset.unwrap_or(offset_from_multiple(p.theta, n)),
    });
    let (mut a, mut b) = (ends[0], ends[1]);
    let mut delta = offset_from_multiple(theta, n).clamp(a, b);
    let (mut f, mut df) = reduced.regularised(delta);
    for _ in 0..60 {
        if f == 0.0 {
            break;
        }
        // keep a bracket: F has the sign of D inside (w > 0 on the side of
        // n pi the root is on, or both signs agree for the interval)
        let step = f / df;
        let mut next = delta - step;
        // a NaN step leaves the bracket too (the comparisons are false for it)
        #[allow(clippy::nonminimal_bool)]
        if !(next > a && next < b) || !step.is_finite() {
            next = 0.5 * (delta + if next <= a { a } else { b });
        }
        if (next - delta).abs() <= 2.0 * f64::EPSILON * delta.abs() || next == delta {
            delta = next;
            break;
        }
        let (f_next, df_next) = reduced.regularised(next);
        if f_next.signum() != f.signum() {
            // the root lies between delta and next
            if delta < next {
                a = a.max(delta);
                b = b.min(next);
            } else {
                a = a.max(next);
                b = b.min(delta);
            }
        }
        delta = next;
        f = f_next;
        df = df_next;
    }
    let (_, df) = reduced.regularised(delta);
    let theta = n as f64 * PI + delta;
    Eigenvalue { theta, lambda: beam.lambda_of_theta(theta), kind: ModeKind::Coupled, d_prime: df / reduced.weight(delta), n, delta }
}

/// D(theta) in the coordinates theta = n pi + delta (module doc).
struct Reduced<'a> {
    beam: &'a Beam,
    n: usize,
    /// sin, cos(n pi alpha), exactly reduced
    s: f64,
    c: f64,
    alpha: f64,
    alpha_bar: f64,
    /// multiply by sin(delta): n pi is a pole at an end of the interval
    pinned_end: bool,
    /// theta_b - n pi, when the body has mass
    body_offset: Option<f64>,
    /// multiply by (delta_b - delta): the body's pole is a near end
    body_end: bool,
    m_body: f64,
    k_body: f64,
}

impl<'a> Reduced<'a> {
    fn new(beam: &'a Beam, n: usize, pinned_end: bool, body_end: bool) -> Reduced<'a> {
        let (k_body, m_body) = beam.body_coefficients();
        let body_offset = beam.body_pole_offset(n);
        Reduced {
            beam,
            n,
            s: beam.sin_n_pi_l0(n),
            c: cos_n_pi(n, beam.l0, beam.l),
            alpha: beam.alpha(),
            alpha_bar: beam.alpha_bar(),
            pinned_end: pinned_end && beam.sin_n_pi_l0(n) != 0.0,
            body_end: body_end && body_offset.is_some_and(|d| d.abs() < 0.5),
            body_offset,
            m_body,
            k_body,
        }
    }

    /// The factor that removes the interval's near poles.
    fn weight(&self, delta: f64) -> f64 {
        let w = if self.pinned_end { delta.sin() } else { 1.0 };
        match (self.body_end, self.body_offset) {
            (true, Some(db)) => w * (db - delta),
            _ => w,
        }
    }

    /// F = weight D and dF/ddelta, without cancellation next to the poles.
    fn regularised(&self, delta: f64) -> (f64, f64) {
        let theta = self.n as f64 * PI + delta;
        let (a, ab) = (self.alpha, self.alpha_bar);
        let (sa, ca) = (delta * a).sin_cos();
        let (sb, cb) = (delta * ab).sin_cos();
        let pa = self.s * ca + self.c * sa;
        let dpa = a * (self.c * ca - self.s * sa);
        let pb = self.s * cb - self.c * sb;
        let dpb = -ab * (self.s * sb + self.c * cb);
        let n = pa * pb;
        let dn = dpa * pb + pa * dpb;
        let (t, dt) = sinh_part(self.alpha, self.alpha_bar, theta);
        let t3 = theta * theta * theta;
        let (sd, cd) = delta.sin_cos();
        // the Green part (S - T) / theta^3, times sin(delta) when n pi is an end
        let (g, dg) = if self.pinned_end {
            let g = (-n - sd * t) / t3;
            (g, (-dn - cd * t - sd * dt) / t3 - 3.0 * g / theta)
        } else {
            let s = -n / sd;
            let ds = -dn / sd + n * cd / (sd * sd);
            let g = (s - t) / t3;
            (g, (ds - dt) / t3 - 3.0 * g / theta)
        };
        let w = if self.pinned_end { sd } else { 1.0 };
        let dw = if self.pinned_end { cd } else { 0.0 };
        // the body part 1 / (K - M theta^4) = 1 / (M (delta_b - delta) q)
        let Some(db) = self.body_offset.filter(|_| self.m_body > 0.0) else {
            let body = if self.beam.m == 0.0 { 1.0 / self.k_body } else { 0.0 };
            return (w * body + g, dw * body + dg);
        };
        let tb = theta - delta + db;
        let q = (tb + theta) * (tb * tb + theta * theta);
        let dq = (tb * tb + theta * theta) + 2.0 * theta * (tb + theta);
        let e = 1.0 / (self.m_body * q);
        let de = -dq / (self.m_body * q * q);
        if self.body_end {
            // (delta_b - delta) [w body + g] = w e + (delta_b - delta) g
            let r = db - delta;
            (w * e + r * g, dw * e + w * de - g + r * dg)
        } else {
            let body = e / (db - delta);
            let dbody = de / (db - delta) + e / ((db - delta) * (db - delta));
            (w * body + g, dw * body + w * dbody + dg)
        }
    }
}

/// T = sinh(theta alpha) sinh(theta alpha') / sinh(theta) and dT/dtheta,
/// written with decaying exponentials (no overflow).
fn sinh_part(alpha: f64, alpha_bar: f64, theta: f64) -> (f64, f64) {
    let (ea, eb) = ((-2.0 * theta * alpha).exp(), (-2.0 * theta * alpha_bar).exp());
    let (one_a, one_b, one_l) = (-(-2.0 * theta * alpha).exp_m1(), -(-2.0 * theta * alpha_bar).exp_m1(), -(-2.0 * theta).exp_m1());
    let t = one_a * one_b / (2.0 * one_l);
    let dt = (alpha * ea * one_b * one_b + alpha_bar * eb * one_a * one_a) / (one_l * one_l);
    (t, dt)
}

/// The poles of D in ascending order up to `theta_max`: the body's kappa/m
/// and the bare beam's lambda_n^0 that are not node modes. Used to show and
/// test the interlacing.
pub fn poles(beam: &Beam, theta_max: f64) -> Vec<f64> {
    if beam.is_bare() {
        return Vec::new();
    }
    let mut poles: Vec<f64> =
        (1..).map(|n| n as f64 * PI).take_while(|&t| t <= theta_max).enumerate().filter(|&(k, _)| !beam.is_node(k + 1)).map(|(_, t)| t).collect();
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
