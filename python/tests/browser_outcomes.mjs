// The page's core (pkg/, wasm-bindgen, the build the browser runs) on
// scenarios read as JSON lines from standard input: one line out per
// scenario, {"error": message} or {"analysis": ...} with every typed array
// as an array of numbers (NaN as null), for python/tests/test_core.py to
// compare with the kernel's core bit for bit.
// Usage: node python/tests/browser_outcomes.mjs < scenarios.jsonl
import init, { analyze } from "../../pkg/beam_observer.js";
import { readFileSync } from "node:fs";

await init({ module_or_path: readFileSync(new URL("../../pkg/beam_observer_bg.wasm", import.meta.url)) });

const plain = (value) => {
  if (ArrayBuffer.isView(value)) return Array.from(value, (x) => (Number.isFinite(x) ? x : null));
  if (Array.isArray(value)) return value.map(plain);
  if (value && typeof value === "object") return Object.fromEntries(Object.entries(value).map(([k, v]) => [k, plain(v)]));
  return value;
};

const lines = readFileSync(0, "utf8").split("\n").filter((line) => line.trim());
for (const line of lines) {
  let out;
  try {
    out = { analysis: plain(analyze(JSON.parse(line))) };
  } catch (e) {
    out = { error: e instanceof Error ? e.message : String(e) };
  }
  process.stdout.write(JSON.stringify(out) + "\n");
}
