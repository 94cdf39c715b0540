// How the form reads and writes numbers (short, exact, stepped by arrow
// keys) and finds the field a refusal is about. Pure functions, no DOM.

/**
 * The control path an error message is about: the message starts with the
 * field ("sensors[0].at: must lie on the beam ..."); the longest prefix of it
 * that a control has wins, so "initial.q[3]" lands on "initial.q".
 */
export function fieldOfError(message, controlPaths) {
  const field = String(message).split(":")[0].trim();
  let candidate = field;
  for (;;) {
    if (controlPaths.includes(candidate)) return candidate;
    const shorter = candidate.replace(/(\[\d+\]|\.[^.[\]]+)$/, "");
    if (shorter === candidate || shorter === "") return null;
    candidate = shorter;
  }
}

/** The field a refusal is about, when it says the field is unknown. */
export function unknownFieldOf(message) {
  const match = /^([^:]+): (unknown field|is not a field of kind)/.exec(String(message));
  return match ? match[1] : null;
}

/**
 * A number as a field shows it: short and whole, in exponent notation
 * outside 1e-3 .. 1e5 ("7.1e10", not "71000000000"); the input reads it back
 * exactly (shortest round-trip digits).
 */
export function formatField(v) {
  if (typeof v !== "number" || !Number.isFinite(v)) return v === undefined || v === null ? "" : String(v);
  const a = Math.abs(v);
  if (v === 0 || (a >= 1e-3 && a < 1e5)) return String(v);
  return v.toExponential().replace("e+", "e");
}

/**
 * The value an arrow key moves a field to: integers by 1 (not below `min`),
 * other numbers by one unit of their second significant digit (0.045 ->
 * 0.046, 7.1e10 -> 7.2e10, 1.6875e-10 -> 1.7875e-10), not below `min`.
 */
export function stepped(value, direction, { integer = false, min } = {}) {
  let next;
  if (integer) next = Math.round(value) + direction;
  else {
    const a = Math.abs(value);
    const unit = a > 0 ? 10 ** (Math.floor(Math.log10(a)) - 1) : 0.01;
    next = Number((value + direction * unit).toPrecision(12));
  }
  return min !== undefined && next < min ? min : next;
}
