// The small, fixed summary a host reads back (contract.md, "Notebook hosts").

/**
 * The small, fixed summary a notebook host reads back (contract.md,
 * "Notebook hosts"): the same numbers as the analysis. For a refused
 * scenario only `error` is set; the numbers are null, so that nothing old
 * passes for the current scenario.
 */
export function summaryOf(analysis, ms, error = "") {
  if (!analysis) return { eigenvalues: null, observability: null, observer: null, compute_ms: null, error };
  const o = analysis.observability;
  return {
    eigenvalues: [...analysis.eigenvalues],
    observability: { observable: o.observable, rank: o.rank, unobservable_modes: [...o.unobservable_modes] },
    observer: { slowest_decay_rate: analysis.observer.slowest_decay_rate, slowest_mode: analysis.observer.slowest_mode },
    compute_ms: ms,
    error,
  };
}
