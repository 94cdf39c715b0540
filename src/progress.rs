//! How far a long analysis is, for a front end to show in percent: the long
//! loops (the plant's groups, the propagation's blocks, the gain sweep's
//! points) call [`report`] with their own fraction, mapped into the share
//! of the whole that [`stage`] gave them; a front end installs a hook with
//! [`with_hook`] (the wasm layer passes a JS callback). Without a hook a
//! report costs a thread-local read.

use std::cell::{Cell, RefCell};

type Hook = Box<dyn FnMut(f64)>;

thread_local! {
    static HOOK: RefCell<Option<Hook>> = const { RefCell::new(None) };
    /// the current stage's share of the whole, [from, to]
    static STAGE: Cell<(f64, f64)> = const { Cell::new((0.0, 1.0)) };
    /// the last fraction reported, so that the hook hears each percent once
    static LAST: Cell<f64> = const { Cell::new(-1.0) };
}

/// Runs `body` with `hook` hearing its progress (0 to 1, rising).
pub fn with_hook<R>(hook: impl FnMut(f64) + 'static, body: impl FnOnce() -> R) -> R {
    HOOK.with(|h| *h.borrow_mut() = Some(Box::new(hook)));
    LAST.with(|l| l.set(-1.0));
    STAGE.with(|s| s.set((0.0, 1.0)));
    let result = body();
    HOOK.with(|h| *h.borrow_mut() = None);
    result
}

/// The share [from, to] of the whole that the next reports fill.
pub fn stage(from: f64, to: f64) {
    STAGE.with(|s| s.set((from, to)));
    report(0.0);
}

/// Runs `body` as the i-th of `count` equal parts of the current stage (its
/// reports fill that part), then restores the stage.
pub fn part<R>(i: usize, count: usize, body: impl FnOnce() -> R) -> R {
    let (from, to) = STAGE.with(Cell::get);
    let width = (to - from) / count.max(1) as f64;
    STAGE.with(|s| s.set((from + width * i as f64, from + width * (i + 1) as f64)));
    let result = body();
    STAGE.with(|s| s.set((from, to)));
    result
}

/// The current stage is this far (0 to 1).
pub fn report(fraction: f64) {
    let (from, to) = STAGE.with(Cell::get);
    let whole = from + (to - from) * fraction.clamp(0.0, 1.0);
    if whole < LAST.with(Cell::get) + 0.01 {
        return;
    }
    LAST.with(|l| l.set(whole));
    HOOK.with(|h| {
        if let Some(hook) = h.borrow_mut().as_mut() {
            hook(whole);
        }
    });
}
