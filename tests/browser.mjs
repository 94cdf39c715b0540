// What the browser suites share: Debian's chromium through playwright-core
// (flags for this machine's closed network), a page that records every
// console error, page error and failed request as a problem, a static
// server for the project root, a test recorder and the summary line that
// scripts/test.sh checks.

import { chromium } from "playwright-core";
import { spawn } from "node:child_process";
import { mkdirSync, readFileSync } from "node:fs";

export const root = new URL("../", import.meta.url).pathname;

/** The paper preset's eigenvalues (model.md), from the fixture every suite reads. */
export const PAPER = JSON.parse(readFileSync(new URL("./fixtures/paper.json", import.meta.url), "utf8")).eigenvalues;

export function launch() {
  return chromium.launch({
    executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
    args: ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking", "--disable-component-update", "--no-first-run", "--disable-sync", "--disable-quic"],
  });
}

/** A free-ish port in a range of its own per suite. */
export function port(base) {
  return base + Math.floor(Math.random() * 1000);
}

/** Serves the project root (or `directory`) on 127.0.0.1:port (scripts/serve.py); resolves when it listens. */
export async function serve(port, directory) {
  const args = ["scripts/serve.py", String(port), "-q", ...(directory ? ["--root", directory] : [])];
  const server = spawn("python3", args, { cwd: root, stdio: ["ignore", "pipe", "inherit"] });
  await new Promise((resolve, reject) => {
    server.stdout.once("data", resolve);
    server.once("exit", (code) => reject(new Error(`server exited ${code}`)));
  });
  return server;
}

export class Suite {
  constructor(name) {
    this.name = name;
    this.problems = [];
    this.results = [];
    this.artifacts = new URL(`./${name}/artifacts/`, import.meta.url).pathname;
    mkdirSync(this.artifacts, { recursive: true });
  }

  /** Records console errors, page errors and failed or refused requests of a page. */
  watch(page, { allowed = () => false } = {}) {
    page.on("console", (m) => {
      if (m.type() === "error" && !allowed(m.text())) this.problems.push(`console error: ${m.text()}`);
    });
    page.on("pageerror", (e) => this.problems.push(`page error: ${e.message}`));
    page.on("requestfailed", (r) => {
      if (!allowed(r.url())) this.problems.push(`request failed: ${r.url()} ${r.failure() && r.failure().errorText}`);
    });
    page.on("response", (r) => {
      if (r.status() >= 400 && !allowed(r.url())) this.problems.push(`HTTP ${r.status()}: ${r.url()}`);
    });
    return page;
  }

  async test(name, body) {
    // TEST_ONLY=regex runs the matching tests alone (while developing); the summary then
    // starts with "partial run", which the test script does not take for a pass
    if (process.env.TEST_ONLY && !new RegExp(process.env.TEST_ONLY).test(name)) {
      this.notRun = (this.notRun || 0) + 1;
      return;
    }
    const started = Date.now();
    try {
      await body();
      this.results.push(`ok   ${name} (${((Date.now() - started) / 1000).toFixed(1)} s)`);
    } catch (e) {
      this.results.push(`FAIL ${name}\n     ${e.stack}`);
    }
  }

  /** Prints the results and the summary line; the exit status says whether all passed. */
  finish() {
    for (const r of this.results) console.log(r);
    if (this.problems.length) console.log("console errors or failed requests:\n  " + this.problems.join("\n  "));
    const failed = this.results.filter((r) => r.startsWith("FAIL")).length;
    const partial = this.notRun ? `partial run (TEST_ONLY, ${this.notRun} not run): ` : "";
    console.log(`${partial}${this.results.length - failed} passed, ${failed} failed, ${this.problems.length} page problems; screenshots in tests/${this.name}/artifacts/`);
    return failed || this.problems.length || this.results.length === 0 ? 1 : 0;
  }
}
