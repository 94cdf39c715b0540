//! Series of equal length stored one after another in one buffer: the
//! per-mode, per-sensor and per-frame series of a simulation (and the mode
//! shapes). A host copies each kind in one piece (the wasm layer makes one
//! Float64Array of all of it, its rows views of that), and the simulation
//! writes each row's chunk of samples in place as it is computed
//! ([`Filling`]: without zeroing the buffer first).

use serde::ser::{Serialize, SerializeSeq, Serializer};
use std::ops::{Index, IndexMut};

/// `count` rows of `width` values each, row-major.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Rows {
    values: Vec<f64>,
    count: usize,
    width: usize,
}

impl Rows {
    /// `count` rows of `width` zeros.
    pub fn zeros(count: usize, width: usize) -> Rows {
        Rows { values: vec![0.0; count * width], count, width }
    }

    /// The rows of `values` (row-major, `width` each; a length that is not a
    /// multiple of `width` is a caller's error).
    pub fn from_values(values: Vec<f64>, width: usize) -> Rows {
        let count = values.len().checked_div(width).unwrap_or(0);
        assert_eq!(count * width, values.len(), "whole rows of {width} values");
        Rows { values, count, width }
    }

    /// Rows of equal length, copied into one buffer.
    pub fn from_rows<R: AsRef<[f64]>>(rows: &[R]) -> Rows {
        let width = rows.first().map_or(0, |r| r.as_ref().len());
        let mut values = Vec::with_capacity(rows.len() * width);
        for row in rows {
            assert_eq!(row.as_ref().len(), width, "rows of equal length");
            values.extend_from_slice(row.as_ref());
        }
        Rows { values, count: rows.len(), width }
    }

    /// How many rows.
    pub fn len(&self) -> usize {
        self.count
    }

    pub fn is_empty(&self) -> bool {
        self.count == 0
    }

    /// The length of each row.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Every value, row after row.
    pub fn as_slice(&self) -> &[f64] {
        &self.values
    }

    /// The rows in order.
    pub fn iter(&self) -> RowIter<'_> {
        RowIter { rows: self, next: 0, end: self.count }
    }

    /// The rows in order, mutably.
    pub fn iter_mut(&mut self) -> impl Iterator<Item = &mut [f64]> {
        // rows of no values have no chunks: they are empty slices
        let count = self.count;
        self.values.chunks_mut(self.width.max(1)).chain(std::iter::repeat_with(|| &mut [][..])).take(count)
    }
}

/// [`Rows`] being written, each row from its first value on, a stretch at
/// a time, without being zeroed first (a simulation's rows are megabytes:
/// zeroing them costs a pass over memory as long as writing them). Every
/// value is written once, by [`Filling::extend`] or
/// [`Filling::extend_each`], before it can be read;
/// [`Filling::rows`] requires every row full.
pub struct Filling {
    /// capacity count * width, length 0: row j's first `filled[j]` values
    /// (at j * width) are written, the rest is not
    values: Vec<f64>,
    width: usize,
    filled: Vec<usize>,
}

impl Filling {
    /// `count` rows of `width` values, none written yet.
    pub fn new(count: usize, width: usize) -> Filling {
        Filling { values: Vec::with_capacity(count * width), width, filled: vec![0; count] }
    }

    /// Writes the next `len` values of row `j`, the i-th of them `value(i)`.
    #[inline]
    pub fn extend(&mut self, j: usize, len: usize, mut value: impl FnMut(usize) -> f64) {
        Filling::extend_each([self], j, len, |i| [value(i)]);
    }

    /// Writes the next `len` values of row `j` of each of `fillings` in one
    /// pass, the i-th of them `values(i)` (one per filling, in order).
    #[inline]
    pub fn extend_each<const K: usize>(fillings: [&mut Filling; K], j: usize, len: usize, mut values: impl FnMut(usize) -> [f64; K]) {
        let mut rows = fillings.map(|f| {
            let Filling { values, width, filled } = f;
            let start = filled[j];
            assert!(len <= *width - start, "row {j} has {start} of {width} values written: no room for {len} more");
            (&mut values.spare_capacity_mut()[j * *width + start..][..len], &mut filled[j])
        });
        for i in 0..len {
            let v = values(i);
            for ((slots, _), v) in rows.iter_mut().zip(v) {
                slots[i].write(v);
            }
        }
        // counted as written once they are (not if `values` panics)
        for (_, filled) in rows {
            *filled += len;
        }
    }

    /// The values of row `j` written so far.
    pub fn written(&self, j: usize) -> &[f64] {
        let filled = self.filled[j];
        // SAFETY: row j's first `filled` values, at j * width within the
        // allocation's capacity, were each written by `extend_each` (and the
        // vector's length stays 0, so nothing else aliases or frees them
        // while this borrow of self lives)
        unsafe { std::slice::from_raw_parts(self.values.as_ptr().add(j * self.width), filled) }
    }

    /// The rows, every one of them written in full (else a caller's error:
    /// it panics).
    pub fn rows(mut self) -> Rows {
        let count = self.filled.len();
        for (j, &filled) in self.filled.iter().enumerate() {
            assert_eq!(filled, self.width, "row {j} of {count} has {filled} of {} values written", self.width);
        }
        // SAFETY: every row's `width` values, count * width in all (within
        // the capacity), were written by `extend_each`
        unsafe { self.values.set_len(count * self.width) };
        Rows { values: self.values, count, width: self.width }
    }
}

/// The rows of [`Rows`] in order.
pub struct RowIter<'a> {
    rows: &'a Rows,
    next: usize,
    end: usize,
}

impl<'a> Iterator for RowIter<'a> {
    type Item = &'a [f64];
    fn next(&mut self) -> Option<&'a [f64]> {
        (self.next < self.end).then(|| {
            self.next += 1;
            &self.rows[self.next - 1]
        })
    }
    fn size_hint(&self) -> (usize, Option<usize>) {
        (self.end - self.next, Some(self.end - self.next))
    }
}

impl ExactSizeIterator for RowIter<'_> {}

impl DoubleEndedIterator for RowIter<'_> {
    fn next_back(&mut self) -> Option<Self::Item> {
        (self.next < self.end).then(|| {
            self.end -= 1;
            &self.rows[self.end]
        })
    }
}

impl<'a> IntoIterator for &'a Rows {
    type Item = &'a [f64];
    type IntoIter = RowIter<'a>;
    fn into_iter(self) -> RowIter<'a> {
        self.iter()
    }
}

impl Index<usize> for Rows {
    type Output = [f64];
    fn index(&self, i: usize) -> &[f64] {
        assert!(i < self.count, "row {i} of {}", self.count);
        &self.values[i * self.width..(i + 1) * self.width]
    }
}

impl IndexMut<usize> for Rows {
    fn index_mut(&mut self, i: usize) -> &mut [f64] {
        assert!(i < self.count, "row {i} of {}", self.count);
        &mut self.values[i * self.width..(i + 1) * self.width]
    }
}

/// As an array of arrays (the JSON of contract.md).
impl Serialize for Rows {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut seq = serializer.serialize_seq(Some(self.count))?;
        for row in self.iter() {
            seq.serialize_element(row)?;
        }
        seq.end()
    }
}

#[cfg(test)]
mod tests {
    use super::{Filling, Rows};

    /// Rows filled a stretch at a time, in any order of the rows, are the
    /// rows of those values; reading a row sees what was written so far.
    #[test]
    fn filled_rows_are_what_was_written() {
        let mut f = Filling::new(3, 5);
        for (start, len) in [(0, 2), (2, 0), (2, 3)] {
            for j in [2, 0, 1] {
                f.extend(j, len, |i| (10 * j + start + i) as f64);
                assert_eq!(f.written(j), (0..start + len).map(|k| (10 * j + k) as f64).collect::<Vec<_>>());
            }
        }
        let rows = f.rows();
        assert_eq!(rows, Rows::from_rows(&[[0.0, 1.0, 2.0, 3.0, 4.0], [10.0, 11.0, 12.0, 13.0, 14.0], [20.0, 21.0, 22.0, 23.0, 24.0]]));
        assert_eq!(Filling::new(2, 0).rows(), Rows::from_rows(&[Vec::<f64>::new(), Vec::new()]));
    }

    /// Rows filled together get their own values; a pass that panics
    /// leaves its stretch unwritten.
    #[test]
    fn rows_filled_together_are_each_their_own() {
        let (mut a, mut b) = (Filling::new(2, 4), Filling::new(2, 4));
        for j in 0..2 {
            Filling::extend_each([&mut a, &mut b], j, 4, |i| [(j * 4 + i) as f64, -((j * 4 + i) as f64)]);
        }
        assert_eq!(a.rows().as_slice(), &[0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0]);
        assert_eq!(b.rows().as_slice(), &[-0.0, -1.0, -2.0, -3.0, -4.0, -5.0, -6.0, -7.0]);
        let mut c = Filling::new(1, 4);
        c.extend(0, 1, |_| 9.0);
        let unwound = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| c.extend(0, 3, |i| if i < 2 { 1.0 } else { panic!("the third value") })));
        assert!(unwound.is_err());
        assert_eq!(c.written(0), &[9.0]);
    }

    #[test]
    #[should_panic(expected = "row 1 of 2 has 2 of 3 values written")]
    fn a_row_not_filled_is_refused() {
        let mut f = Filling::new(2, 3);
        f.extend(0, 3, |i| i as f64);
        f.extend(1, 2, |i| i as f64);
        f.rows();
    }

    #[test]
    #[should_panic(expected = "no room for 2 more")]
    fn a_row_is_not_written_past_its_end() {
        let mut f = Filling::new(1, 3);
        f.extend(0, 2, |i| i as f64);
        f.extend(0, 2, |i| i as f64);
    }

    #[test]
    fn rows_are_the_rows_they_were_made_of() {
        let rows = vec![vec![1.0, 2.0, 3.0], vec![4.0, 5.0, 6.0]];
        let r = Rows::from_rows(&rows);
        assert_eq!((r.len(), r.width()), (2, 3));
        assert_eq!(&r[1], &[4.0, 5.0, 6.0]);
        assert_eq!(r.iter().collect::<Vec<_>>(), vec![&rows[0][..], &rows[1][..]]);
        assert_eq!(r.iter().next_back(), Some(&rows[1][..]));
        assert_eq!((&r).into_iter().len(), 2);
        assert_eq!(serde_json::to_string(&r).unwrap(), serde_json::to_string(&rows).unwrap());
        assert_eq!(Rows::from_values(vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0], 3), Rows::from_rows(&[[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]]));
        // no rows, and rows of no values, serialise as their arrays
        assert_eq!(serde_json::to_string(&Rows::default()).unwrap(), "[]");
        let empty = Rows::from_rows(&[Vec::<f64>::new(), Vec::new()]);
        assert_eq!(serde_json::to_string(&empty).unwrap(), "[[],[]]");
        let mut empty = empty;
        assert_eq!(empty.iter_mut().count(), 2);
        let mut z = Rows::zeros(2, 2);
        z[1][0] = 7.0;
        for row in z.iter_mut() {
            row[1] += 1.0;
        }
        assert_eq!(z.as_slice(), &[0.0, 1.0, 7.0, 1.0]);
    }
}
