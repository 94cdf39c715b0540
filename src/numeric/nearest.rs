//! The nearest of a set of points of the complex plane to each of many
//! targets: the points sorted by Im once, each target searched outward from
//! its own Im until no point left can be nearer. A scan of every point per
//! target is quadratic: the 380 spillover modes of a 400-mode plant against
//! the loop's 840 eigenvalues took an eighth of its whole feedback design.

use nalgebra::Complex;

type C64 = Complex<f64>;

/// The points, sorted by Im (then by their index) for the search.
pub struct Nearest<'a> {
    values: &'a [C64],
    order: Vec<usize>,
}

impl<'a> Nearest<'a> {
    pub fn new(values: &'a [C64]) -> Nearest<'a> {
        let mut order: Vec<usize> = (0..values.len()).collect();
        order.sort_by(|&a, &b| values[a].im.total_cmp(&values[b].im).then(a.cmp(&b)));
        Nearest { values, order }
    }

    /// The index of the point nearest `target` by Euclidean distance; of
    /// points equally near, the first in the given order (what a scan with
    /// `min_by` returns). None for no points.
    pub fn index(&self, target: C64) -> Option<usize> {
        let (values, order) = (self.values, &self.order);
        let start = order.partition_point(|&k| values[k].im < target.im);
        let mut best: Option<(f64, usize)> = None;
        let nearer = |best: &mut Option<(f64, usize)>, k: usize| {
            let d = (values[k] - target).norm_sqr();
            if best.is_none_or(|(bd, bk)| d < bd || (d == bd && k < bk)) {
                *best = Some((d, k));
            }
        };
        // upward, then downward, each side while a point's height alone
        // does not already put it farther than the best (equal: a tie that
        // the index decides)
        for &k in &order[start..] {
            let dy = values[k].im - target.im;
            if best.is_some_and(|(bd, _)| dy * dy > bd) {
                break;
            }
            nearer(&mut best, k);
        }
        for &k in order[..start].iter().rev() {
            let dy = target.im - values[k].im;
            if best.is_some_and(|(bd, _)| dy * dy > bd) {
                break;
            }
            nearer(&mut best, k);
        }
        best.map(|(_, k)| k)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numeric::stream::centred;

    /// Against the scan it replaces, on random sets with repeated points,
    /// shared heights and targets on the points themselves.
    #[test]
    fn the_nearest_is_the_scans() {
        let mut u = centred(7);
        for case in 0..200 {
            let n = 1 + (case % 40);
            let mut values: Vec<C64> = (0..n).map(|_| C64::new((8.0 * u()).round(), (8.0 * u()).round())).collect();
            if case % 3 == 0 {
                values.extend_from_slice(&values.clone()[..n / 2]);
            }
            let near = Nearest::new(&values);
            for t in 0..50 {
                let target = if t % 5 == 0 { values[t % values.len()] } else { C64::new(10.0 * u(), 10.0 * u()) };
                let scan = values.iter().enumerate().min_by(|a, b| (*a.1 - target).norm_sqr().total_cmp(&(*b.1 - target).norm_sqr())).map(|(k, _)| k);
                assert_eq!(near.index(target), scan, "case {case}, target {target}");
            }
        }
        assert_eq!(Nearest::new(&[]).index(C64::new(0.0, 0.0)), None);
    }
}
