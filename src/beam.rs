//! Beam parameters of section 2 (`kinetic_K`, `potential_U`) and the derived
//! quantities every later stage shares: the bare pinned beam's eigenvalues
//! lambda_n^0, the dimensionless frequency theta = mu l, and node detection.
//!
//! A [`Beam`] is always valid: it is built only by [`Beam::new`], which checks
//! every parameter and names the offending field on failure.

use crate::error::InputError;
use serde::Serialize;
use std::f64::consts::PI;

/// Relative tolerance under which `n l0 / l` counts as an integer, i.e. l0 sits
/// on a node of the bare beam's mode n. Users type `l0 = 1.4`, `l = 1.875`
/// and mean `l0 / l = 56/75`: the rounding of those decimals is a few ulps.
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
}

impl Beam {
    /// The paper's section 7 parameters.
    pub fn paper() -> Beam {
        Beam {
            l: 1.875,
            l0: 1.4,
            e: 7.1e10,
            i: 1.6875e-10,
            rho: 2660.0 * 2.25e-4,
            m: 0.045,
            kappa: 2630.0,
        }
    }

    /// Checks every parameter; the error names the field (`beam.l0`, ...).
    pub fn new(b: Beam) -> Result<Beam, InputError> {
        positive("beam.l", b.l)?;
        positive("beam.E", b.e)?;
        positive("beam.I", b.i)?;
        positive("beam.rho", b.rho)?;
        non_negative("beam.m", b.m)?;
        non_negative("beam.kappa", b.kappa)?;
        finite("beam.l0", b.l0)?;
        if !(b.l0 > 0.0 && b.l0 < b.l) {
            return Err(InputError::new(
                "beam.l0",
                format!("must lie strictly between 0 and l (got {}; l = {})", b.l0, b.l),
            ));
        }
        let beam = b;
        // Ranges where f64 cannot represent the spectrum: refuse rather than
        // return infinities. theta = mu l stays far inside f64 for modes
        // below 10^4, so only the scale EI / (rho l^4) can break it.
        let scale = beam.ei() / (beam.rho * beam.l.powi(4));
        if !(scale.is_finite() && scale > 1e-200 && scale < 1e200) {
            return Err(InputError::new(
                "beam",
                format!(
                    "EI / (rho l^4) = {scale:e} is outside the range this tool computes in (1e-200 .. 1e200)"
                ),
            ));
        }
        Ok(beam)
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
        (
            self.kappa * self.l.powi(3) / (2.0 * self.ei()),
            self.m / (2.0 * self.rho * self.l),
        )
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

    /// True when l0 sits on a node of the bare beam's mode n
    /// (sin(n pi l0 / l) = 0 to within rounding).
    pub fn is_node(&self, n: usize) -> bool {
        sin_n_pi(n, self.alpha()) == 0.0
    }

    /// True when kappa/m coincides with lambda_n^0 to within rounding.
    pub fn coincides_with_body(&self, n: usize) -> bool {
        match self.body_pole_theta() {
            Some(tb) => {
                let tn = n as f64 * PI;
                (tb - tn).abs() <= COINCIDENCE_ULPS * f64::EPSILON * tn
            }
            None => false,
        }
    }
}

/// sin(n pi r) with exact argument reduction, snapped to exactly 0 when
/// `n r` is an integer to within rounding (a point on a node of mode n).
pub fn sin_n_pi(n: usize, r: f64) -> f64 {
    let t = n as f64 * r;
    let k = t.round();
    let f = t - k;
    if f.abs() <= NODE_ULPS * f64::EPSILON * t.abs().max(1.0) {
        return 0.0;
    }
    let s = (PI * f).sin();
    if (k as i64) % 2 == 0 { s } else { -s }
}

/// cos(n pi r) with the same argument reduction as [`sin_n_pi`].
pub fn cos_n_pi(n: usize, r: f64) -> f64 {
    let t = n as f64 * r;
    let k = t.round();
    let c = (PI * (t - k)).cos();
    if (k as i64) % 2 == 0 { c } else { -c }
}

fn finite(field: &str, v: f64) -> Result<(), InputError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(InputError::new(field, format!("must be a finite number (got {v})")))
    }
}

/// Refuses NaN, infinities and values <= 0.
pub fn positive(field: &str, v: f64) -> Result<(), InputError> {
    finite(field, v)?;
    if v > 0.0 {
        Ok(())
    } else {
        Err(InputError::new(field, format!("must be positive (got {v})")))
    }
}

/// Refuses NaN, infinities and values < 0.
pub fn non_negative(field: &str, v: f64) -> Result<(), InputError> {
    finite(field, v)?;
    if v >= 0.0 {
        Ok(())
    } else {
        Err(InputError::new(field, format!("must not be negative (got {v})")))
    }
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
                assert!((sin_n_pi(n, r) - direct).abs() < 1e-12 * n as f64);
                let direct = (n as f64 * PI * r).cos();
                assert!((cos_n_pi(n, r) - direct).abs() < 1e-12 * n as f64);
            }
        }
    }
}
