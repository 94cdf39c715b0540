//! The poles of one damped oscillator, s^2 + d s + omega^2 = 0, without
//! cancellation: the model's modes (`model::balanced`) and the secular
//! equation's factors (`secular`) share them.

use nalgebra::Complex;

type C64 = Complex<f64>;

/// The roots of s^2 + d s + omega^2, the upper (or the larger real) first:
/// +-i omega undamped, -d/2 +- i sqrt(omega^2 - d^2/4) underdamped, two real
/// roots overdamped (the smaller in size as c / q, without cancellation).
pub fn poles(omega: f64, d: f64) -> [C64; 2] {
    if d == 0.0 {
        return [C64::new(0.0, omega), C64::new(0.0, -omega)];
    }
    let half = 0.5 * d;
    let discriminant = (omega - half) * (omega + half);
    if discriminant >= 0.0 {
        let nu = discriminant.sqrt();
        [C64::new(-half, nu), C64::new(-half, -nu)]
    } else {
        let large = -(half + (-discriminant).sqrt());
        [C64::new(omega * omega / large, 0.0), C64::new(large, 0.0)]
    }
}
