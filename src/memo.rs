//! One remembered result: the last key and what was computed for it, so
//! that a kept model (the wasm API's Analyzer, the widget's worker) does
//! not recompute what an edit left as it was (the plant's response when
//! only gains change, the continuum's frequency response, the design aids).

use std::cell::RefCell;

#[derive(Clone, Debug)]
pub struct Memo<K, V>(RefCell<Option<(K, V)>>);

impl<K, V> Default for Memo<K, V> {
    fn default() -> Self {
        Memo(RefCell::new(None))
    }
}

impl<K: PartialEq, V: Clone> Memo<K, V> {
    /// The value for `key`: the remembered one when the key is the last
    /// one's, else `compute`'s (remembered when it succeeds).
    pub fn get<E>(&self, key: K, compute: impl FnOnce() -> Result<V, E>) -> Result<V, E> {
        if let Some((k, v)) = self.0.borrow().as_ref()
            && *k == key
        {
            return Ok(v.clone());
        }
        let value = compute()?;
        *self.0.borrow_mut() = Some((key, value.clone()));
        Ok(value)
    }

    /// The same for a computation that cannot fail.
    pub fn value(&self, key: K, compute: impl FnOnce() -> V) -> V {
        match self.get::<std::convert::Infallible>(key, || Ok(compute())) {
            Ok(v) => v,
            Err(never) => match never {},
        }
    }
}
