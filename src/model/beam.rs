//! Beam parameters of section 2 (`kinetic_K`, `potential_U`) and the derived
//! quantities every later stage shares: the bare pinned beam's eigenvalues
//! lambda_n^0, the dimensionless frequency theta = mu l, node detection, and
//! the exact argument reduction that keeps sin(n pi x / l) and the body
//! pole's distance from n pi accurate however close they come to zero.
//!
//! A [`Beam`] is always valid: it is built only by [`Beam::new`], which checks
//! every parameter and names the offending field on failure.

use crate::error::{InputError, short};
use serde::Serialize;
use std::f64::consts::PI;

/// l0 sits on an interior node k l / n of the bare beam's mode n when it lies
/// within this many ulps of l (times n, in n l0 - k l) of it. Users type
/// `l0 = 1.4`, `l = 1.875` and mean `l0 / l = 56/75`: the rounding of those
/// decimals is a fraction of an ulp.
const NODE_ULPS: f64 = 8.0;

/// Relative tolerance under which kappa/m and lambda_n^0 are one pole.
const COINCIDENCE_ULPS: f64 = 32.0;

/// The hinged beam with a rigid body (shaker) of mass `m` on a spring `kappa`
/// attached at `l0`: the paper's section 7 symbols, SI units.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Beam {
    /// beam length l (m)
    pub l: f64,
    /// attachment point of the shaker l0 (m), 0 < l0 < l
    pub l0: f64,
    /// Young modulus E (Pa)
    #[serde(rename = "E")]
    pub e: f64,
    /// area moment of the cross section I (m^4)
    #[serde(rename = "I")]
    pub i: f64,
    /// mass per unit length rho (kg/m)
    pub rho: f64,
    /// moving mass of the shaker m (kg), m >= 0
    pub m: f64,
    /// shaker stiffness kappa (N/m), kappa >= 0
    pub kappa: f64,
    /// Rayleigh damping of the beam and the body (none by default)
    #[serde(skip_serializing_if = "Damping::is_none")]
    pub damping: Damping,
}

/// Rayleigh (proportional) damping, model.md: every inertia term gets alpha
/// times its velocity and every stiffness term beta times its rate, the
/// body's m and kappa included, rho (w_tt + alpha w_t) + EI (w + beta w_t)''''
/// = f. The undamped modes stay modes, and mode j's equation is q_j'' +
/// (alpha + beta lambda_j) q_j' + lambda_j q_j = b_j . u.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Damping {
    /// alpha (1/s), of the inertia terms
    pub alpha: f64,
    /// beta (s), of the stiffness terms
    pub beta: f64,
}

impl Damping {
    /// 2 zeta omega = alpha + beta lambda of a mode of eigenvalue lambda.
    pub fn of(&self, lambda: f64) -> f64 {
        self.alpha + self.beta * lambda
    }

    /// zeta = (alpha / omega + beta omega) / 2 of a mode of eigenvalue lambda.
    pub fn zeta(&self, lambda: f64) -> f64 {
        let omega = lambda.sqrt();
        0.5 * (self.alpha / omega + self.beta * omega)
    }

    pub fn is_none(&self) -> bool {
        self.alpha == 0.0 && self.beta == 0.0
    }
}

impl Beam {
    /// The paper's section 7 parameters.
    pub fn paper() -> Beam {
        Beam { l: 1.875, l0: 1.4, e: 7.1e10, i: 1.6875e-10, rho: 2660.0 * 2.25e-4, m: 0.045, kappa: 2630.0, damping: Damping::default() }
    }

    /// Checks every parameter; the error names the field (`beam.l0`, ...).
    pub fn new(b: Beam) -> Result<Beam, InputError> {
        positive("beam.l", b.l)?;
        positive("beam.E", b.e)?;
        positive("beam.I", b.i)?;
        positive("beam.rho", b.rho)?;
        non_negative("beam.m", b.m)?;
        non_negative("beam.kappa", b.kappa)?;
        non_negative("beam.damping.alpha", b.damping.alpha)?;
        non_negative("beam.damping.beta", b.damping.beta)?;
        finite("beam.l0", b.l0)?;
        if !(b.l0 > 0.0 && b.l0 < b.l) {
            return Err(InputError::new("beam.l0", format!("must lie strictly between 0 and l (got {}; l = {})", short(b.l0), short(b.l))));
        }
        if b.m > 0.0 && !(b.kappa / b.m).is_finite() {
            return Err(InputError::new(
                "beam.m",
                format!("kappa / m = {} / {} overflows: the body's own frequency is beyond the numbers this tool computes in", short(b.kappa), short(b.m)),
            ));
        }
        let beam = b;
        // Ranges where f64 cannot represent the spectrum: refuse rather than
        // return infinities. theta = mu l stays far inside f64 for modes
        // below 10^4, so only the scale EI / (rho l^4) can break it.
        let scale = beam.ei() / (beam.rho * beam.l.powi(4));
        if !(scale.is_finite() && scale > 1e-200 && scale < 1e200) {
            return Err(InputError::new("beam", format!("EI / (rho l^4) = {scale:e} is outside the range this tool computes in (1e-200 .. 1e200)")));
        }
        Ok(beam)
    }

    /// The same beam without damping: what its modes depend on.
    pub fn undamped(&self) -> Beam {
        Beam { damping: Damping::default(), ..self.clone() }
    }

    /// Bending stiffness EI.
    pub fn ei(&self) -> f64 {
        self.e * self.i
    }

    /// alpha = l0 / l in (0, 1).
    pub fn alpha(&self) -> f64 {
        self.l0 / self.l
    }

    /// 1 - alpha = (l - l0) / l, computed without cancellation.
    pub fn alpha_bar(&self) -> f64 {
        (self.l - self.l0) / self.l
    }

    /// True when there is no body at all (m = kappa = 0): the bare beam.
    pub fn is_bare(&self) -> bool {
        self.m == 0.0 && self.kappa == 0.0
    }

    /// lambda = (EI / rho) (theta / l)^4, the eigenvalue for theta = mu l.
    pub fn lambda_of_theta(&self, theta: f64) -> f64 {
        let k = theta / self.l;
        (self.ei() / self.rho) * (k * k) * (k * k)
    }

    /// theta = l (lambda rho / EI)^(1/4).
    pub fn theta_of_lambda(&self, lambda: f64) -> f64 {
        self.l * (lambda * self.rho / self.ei()).sqrt().sqrt()
    }

    /// lambda_n^0 = (EI/rho) (n pi / l)^4, the bare pinned beam's eigenvalues.
    pub fn pinned_eigenvalue(&self, n: usize) -> f64 {
        self.lambda_of_theta(n as f64 * PI)
    }

    /// The dimensionless body stiffness K = kappa l^3 / (2 EI) and mass
    /// M = m / (2 rho l) in `D(theta) = 1 / (K - M theta^4) + (S - T) / theta^3`
    /// (the `spectral` problem's interface condition, scaled).
    pub fn body_coefficients(&self) -> (f64, f64) {
        (self.kappa * self.l.powi(3) / (2.0 * self.ei()), self.m / (2.0 * self.rho * self.l))
    }

    /// theta of the body pole kappa / m, when the body has mass.
    pub fn body_pole_theta(&self) -> Option<f64> {
        if self.m > 0.0 {
            let (k, m) = self.body_coefficients();
            Some((k / m).sqrt().sqrt())
        } else {
            None
        }
    }

    /// True when l0 sits on an interior node k l / n (0 < k < n) of the bare
    /// beam's mode n to within rounding ([`NODE_ULPS`]). The hinges at 0 and
    /// l are nobody's node here: l0 may come as close to them as a double
    /// allows and stays a coupled point.
    pub fn is_node(&self, n: usize) -> bool {
        let (offset, k) = multiple_offset(n, self.l0, self.l);
        k > 0 && (k as usize) < n && offset.abs() <= NODE_ULPS * f64::EPSILON * self.l * n as f64
    }

    /// sin(n pi l0 / l), exactly reduced (0 on a node).
    pub fn sin_n_pi_l0(&self, n: usize) -> f64 {
        if self.is_node(n) { 0.0 } else { sin_n_pi(n, self.l0, self.l) }
    }

    /// True when kappa/m coincides with lambda_n^0 to within rounding.
    pub fn coincides_with_body(&self, n: usize) -> bool {
        self.body_pole_offset(n).is_some_and(|d| d.abs() <= COINCIDENCE_ULPS * f64::EPSILON * n as f64 * PI)
    }

    /// theta_b - n pi, the body pole's distance from the bare beam's pole n
    /// pi, to full relative accuracy however small (None without mass):
    /// theta_b^4 = K / M = kappa l^4 rho / (m E I) and (n pi)^4 in
    /// double-double arithmetic, then a^4 - b^4 = (a - b)(a^3 + a^2 b + a b^2 + b^3).
    pub fn body_pole_offset(&self, n: usize) -> Option<f64> {
        let tb = self.body_pole_theta()?;
        if n == 0 {
            return Some(tb);
        }
        let l2 = Dd::product(self.l, self.l);
        let numerator = Dd::from(self.kappa).mul(l2).mul(l2).mul_f64(self.rho);
        let denominator = Dd::product(self.m, self.e).mul_f64(self.i);
        let body4 = numerator.div(denominator);
        let npi = Dd::PI.mul_f64(n as f64);
        let npi2 = npi.mul(npi);
        let difference = body4.sub(npi2.mul(npi2));
        let b = n as f64 * PI;
        Some(difference.value() / (tb * tb * tb + tb * tb * b + tb * b * b + b * b * b))
    }
}

/// n x - k l for the multiple k l of l nearest to n x, and k: computed from
/// error-free products (fused multiply-add), so that it keeps full relative
/// accuracy however close n x comes to k l.
pub fn multiple_offset(n: usize, x: f64, l: f64) -> (f64, i64) {
    let nf = n as f64;
    let k = (nf * x / l).round();
    let (p, pe) = two_product(nf, x);
    let (q, qe) = two_product(k, l);
    ((p - q) + (pe - qe), k as i64)
}

/// sin(n pi x / l) = (-1)^k sin(pi (n x - k l) / l), reduced exactly
/// ([`multiple_offset`]): full relative accuracy next to every zero.
pub fn sin_n_pi(n: usize, x: f64, l: f64) -> f64 {
    let (offset, k) = multiple_offset(n, x, l);
    let s = (PI * (offset / l)).sin();
    if k % 2 == 0 { s } else { -s }
}

/// cos(n pi x / l), with the reduction of [`sin_n_pi`].
pub fn cos_n_pi(n: usize, x: f64, l: f64) -> f64 {
    let (offset, k) = multiple_offset(n, x, l);
    let c = (PI * (offset / l)).cos();
    if k % 2 == 0 { c } else { -c }
}

/// a b = hi + lo exactly.
fn two_product(a: f64, b: f64) -> (f64, f64) {
    let p = a * b;
    (p, a.mul_add(b, -p))
}

/// A double-double number hi + lo (about 32 digits), for the few
/// differences of nearly equal products that decide a coincident pole.
#[derive(Clone, Copy, Debug)]
struct Dd(f64, f64);

impl Dd {
    /// pi as a double-double
    const PI: Dd = Dd(PI, 1.2246467991473532e-16);

    fn from(x: f64) -> Dd {
        Dd(x, 0.0)
    }

    fn product(a: f64, b: f64) -> Dd {
        let (p, e) = two_product(a, b);
        Dd(p, e)
    }

    fn normalise(hi: f64, lo: f64) -> Dd {
        let s = hi + lo;
        Dd(s, lo - (s - hi))
    }

    fn mul(self, o: Dd) -> Dd {
        let (p, e) = two_product(self.0, o.0);
        Dd::normalise(p, e + (self.0 * o.1 + self.1 * o.0))
    }

    fn mul_f64(self, x: f64) -> Dd {
        let (p, e) = two_product(self.0, x);
        Dd::normalise(p, e + self.1 * x)
    }

    fn div(self, o: Dd) -> Dd {
        let q = self.0 / o.0;
        // the remainder self - q o, exactly enough, then one correction
        let r = self.sub(o.mul_f64(q));
        Dd::normalise(q, r.0 / o.0)
    }

    fn sub(self, o: Dd) -> Dd {
        // two-sum of the high parts, then the low parts
        let s = self.0 - o.0;
        let v = s - self.0;
        let e = (self.0 - (s - v)) - (o.0 + v);
        Dd::normalise(s, e + (self.1 - o.1))
    }

    fn value(self) -> f64 {
        self.0 + self.1
    }
}

fn finite(field: &str, v: f64) -> Result<(), InputError> {
    if v.is_finite() { Ok(()) } else { Err(InputError::new(field, format!("must be a finite number (got {})", short(v)))) }
}

/// Refuses NaN, infinities and values <= 0.
pub fn positive(field: &str, v: f64) -> Result<(), InputError> {
    finite(field, v)?;
    if v > 0.0 { Ok(()) } else { Err(InputError::new(field, format!("must be positive (got {})", short(v)))) }
}

/// Refuses NaN, infinities and values < 0.
pub fn non_negative(field: &str, v: f64) -> Result<(), InputError> {
    finite(field, v)?;
    if v >= 0.0 { Ok(()) } else { Err(InputError::new(field, format!("must not be negative (got {})", short(v)))) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_l0_is_a_node_of_mode_75_only_among_the_first_149() {
        let beam = Beam::paper();
        let nodes: Vec<usize> = (1..=160).filter(|&n| beam.is_node(n)).collect();
        assert_eq!(nodes, vec![75, 150]);
    }

    #[test]
    fn half_span_is_a_node_of_every_even_mode() {
        let beam = Beam { l0: 1.875 / 2.0, ..Beam::paper() };
        for n in 1..=2000 {
            assert_eq!(beam.is_node(n), n % 2 == 0, "mode {n}");
        }
    }

    #[test]
    fn sin_n_pi_matches_the_direct_formula_away_from_nodes() {
        for n in [1usize, 7, 64, 999] {
            for r in [0.1, 0.33, 0.5001, 0.9] {
                let direct = (n as f64 * PI * r).sin();
                assert!((sin_n_pi(n, r * 2.0, 2.0) - direct).abs() < 1e-12 * n as f64);
                let direct = (n as f64 * PI * r).cos();
                assert!((cos_n_pi(n, r * 2.0, 2.0) - direct).abs() < 1e-12 * n as f64);
            }
        }
    }

    #[test]
    fn the_reduction_keeps_its_digits_next_to_a_node() {
        // 75 l0 - 56 l for l0 = 1.4 + k ulps is k 75 ulp(1.4) plus 75 times
        // the rounding of 1.4 (1.4 - 1.4_double = 8.881784197001252e-17)
        let ulp = 2.220446049250313e-16;
        for k in [1i64, 3, 100, 10_000] {
            let l0 = f64::from_bits(1.4f64.to_bits() + k as u64);
            let (offset, m) = multiple_offset(75, l0, 1.875);
            assert_eq!(m, 56);
            let exact = 75.0 * (k as f64 * ulp - 8.881784197001252e-17);
            assert!((offset - exact).abs() <= 1e-3 * exact.abs(), "k = {k}: {offset} vs {exact}");
        }
    }

    #[test]
    fn the_hinges_are_nobodys_node() {
        for l0 in [1e-300, 1e-23, 1e-9, 1.875 - 2.220446049250313e-16, 1.874999999999997] {
            let beam = Beam { l0, ..Beam::paper() };
            assert!((1..=3000).all(|n| !beam.is_node(n)), "l0 = {l0}");
        }
    }

    #[test]
    fn the_body_pole_offset_is_exact_to_rounding() {
        // kappa/m = lambda_3^0 (1 + eps): theta_b - 3 pi = 3 pi ((1 + eps)^(1/4) - 1)
        let paper = Beam::paper();
        let lambda3 = paper.pinned_eigenvalue(3);
        for eps in [1e-13, 1e-10, 1e-6] {
            let beam = Beam { kappa: paper.m * lambda3 * (1.0 + eps), ..paper.clone() };
            // what the doubles really hold: kappa / m / lambda_3^0 - 1
            let actual = beam.kappa / beam.m / lambda3 - 1.0;
            let expect = 3.0 * PI * ((1.0 + actual).powf(0.25) - 1.0);
            let offset = beam.body_pole_offset(3).unwrap();
            assert!((offset - expect).abs() < 1e-3 * expect.abs() + 1e-15, "eps {eps}: {offset} vs {expect}");
        }
    }
}
