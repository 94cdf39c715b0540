// Paths into a scenario ("sensors[1].at"), read, set and removed on copies.
// Pure functions, no DOM.

/** A deep copy of a JSON value. */
export function clone(value) {
  return JSON.parse(JSON.stringify(value));
}

/** Splits "sensors[1].at" into ["sensors", 1, "at"]. */
export function parsePath(path) {
  const parts = [];
  for (const piece of path.split(".")) {
    const match = /^([^[\]]+)((?:\[\d+\])*)$/.exec(piece);
    if (!match) throw new Error(`bad path ${path}`);
    parts.push(match[1]);
    for (const index of match[2].matchAll(/\[(\d+)\]/g)) parts.push(Number(index[1]));
  }
  return parts;
}

/** The value at a path, or undefined. */
export function getPath(object, path) {
  let value = object;
  for (const key of parsePath(path)) {
    if (value === undefined || value === null) return undefined;
    value = value[key];
  }
  return value;
}

/** A copy of `object` with the value at `path` replaced. */
export function setPath(object, path, value) {
  const copy = clone(object);
  const keys = parsePath(path);
  let target = copy;
  for (const key of keys.slice(0, -1)) target = target[key];
  target[keys[keys.length - 1]] = value;
  return copy;
}

/** A copy of `object` without the value at `path` (a field the core does not know). */
export function withoutPath(object, path) {
  const copy = clone(object);
  const keys = parsePath(path);
  let target = copy;
  for (const key of keys.slice(0, -1)) {
    if (target === undefined || target === null) return copy;
    target = target[key];
  }
  if (target && typeof target === "object") {
    if (Array.isArray(target)) target.splice(keys[keys.length - 1], 1);
    else delete target[keys[keys.length - 1]];
  }
  return copy;
}
