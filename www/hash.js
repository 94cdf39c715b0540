// The URL-hash codec: one `key=value` entry per widget that keeps its
// scenario in the hash (`#scenario=...&left=...`). Pure functions, no DOM.

/**
 * The URL hash as `key=value` entries (`#scenario=...&left=...`): one entry
 * per widget that keeps its scenario in the hash, each under its own key,
 * so that two widgets on one page do not overwrite each other.
 */
function hashEntries(hash) {
  const text = String(hash || "").replace(/^#/, "");
  if (!text) return [];
  return text.split("&").map((part) => {
    const at = part.indexOf("=");
    return at < 0 ? [part, ""] : [part.slice(0, at), part.slice(at + 1)];
  });
}

/**
 * The hash with `scenario` stored under `key` ("#scenario=<JSON,
 * URI-encoded>" for the default key), the other entries kept as they are.
 */
export function encodeHash(scenario, key = "scenario", hash = "") {
  const value = encodeURIComponent(JSON.stringify(scenario));
  const entries = hashEntries(hash).filter(([k]) => k !== key);
  entries.push([key, value]);
  return "#" + entries.map(([k, v]) => `${k}=${v}`).join("&");
}

/**
 * The scenario stored under `key` in a URL hash, or null when the hash
 * carries none. A value that is not a JSON object gives { error } so the
 * page can say so.
 */
export function decodeHash(hash, key = "scenario") {
  const entry = hashEntries(hash).find(([k]) => k === key);
  if (!entry) return null;
  let text;
  try {
    text = decodeURIComponent(entry[1]);
  } catch (e) {
    return { error: `the link's scenario is not valid (${e.message})` };
  }
  try {
    const value = JSON.parse(text);
    if (typeof value !== "object" || value === null || Array.isArray(value)) {
      return { error: "the link's scenario is not a JSON object" };
    }
    return { scenario: value };
  } catch (e) {
    return { error: `the link's scenario is not valid JSON (${e.message})` };
  }
}
