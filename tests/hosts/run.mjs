// The notebook hosts' browser tests: the self-contained bundle from blob:
// and data: URLs (bundle.mjs), real JupyterLab (jupyterlab.mjs), marimo
// (marimo.mjs), the built Observable notebook (observable.mjs) and the
// Python package's standalone page (standalone.mjs).
// Usage: node tests/hosts/run.mjs [bundle|jupyterlab|marimo|observable|standalone ...]
import { Suite, launch } from "../browser.mjs";
import { bundleTests } from "./bundle.mjs";
import { jupyterlabTests } from "./jupyterlab.mjs";
import { marimoTests } from "./marimo.mjs";
import { observableTests } from "./observable.mjs";
import { standaloneTests } from "./standalone.mjs";

const suites = { bundle: bundleTests, jupyterlab: jupyterlabTests, marimo: marimoTests, observable: observableTests, standalone: standaloneTests };
const wanted = process.argv.slice(2).length ? process.argv.slice(2) : Object.keys(suites);
const suite = new Suite("hosts");
const browser = await launch();
for (const name of wanted) {
  if (!suites[name]) throw new Error(`no host suite ${name}`);
  await suites[name](suite, browser);
}
await browser.close();
process.exit(suite.finish());
