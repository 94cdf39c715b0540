// The standalone page of the Python package (`BeamObserver.to_html`,
// beam_observer.page): written by the kernel, opened from a file with
// every network request refused, it renders the scenario live (the front
// end and the core are inline) and an edit recomputes.

import assert from "node:assert/strict";
import { execFileSync } from "node:child_process";
import { mkdtempSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";
import { pathToFileURL } from "node:url";
import { venv } from "./servers.mjs";

export async function standaloneTests(suite, browser) {
  await suite.test("to_html: one standalone page renders the scenario offline, from a file, and stays live", async () => {
    const path = join(mkdtempSync(join(tmpdir(), "beam-observer-page-")), "beam.html");
    const script = `from beam_observer import BeamObserver\nBeamObserver(scenario={"modes": 4, "beam": {"l0": 0.9375}}).to_html(${JSON.stringify(path)}, title="Four modes")`;
    execFileSync(`${venv}python`, ["-c", script]);
    const outside = [];
    const page = suite.watch(await browser.newPage({ viewport: { width: 1200, height: 1400 } }), { allowed: (url) => /^https?:/.test(url) });
    await page.route(/^https?:/, (route) => {
      outside.push(route.request().url());
      return route.abort();
    });
    await page.goto(pathToFileURL(path).href);
    await page.waitForFunction(() => {
      const w = document.querySelector("beam-observer-widget.bo-widget");
      return w && w.dataset.state === "ready";
    }, null, { timeout: 60000 });
    assert.equal(await page.locator("h1").textContent(), "Four modes");
    const kinds = await page.$$eval('[data-role="mode-table"] tbody tr', (rows) => rows.length);
    assert.equal(kinds, 4);
    // l0 = l/2: the node modes are unobserved, as the kernel said
    assert.match(await page.locator('[data-role="status"]').textContent(), /computed in/);
    await page.locator('[data-path="modes"]').fill("5");
    await page.waitForFunction(() => document.querySelectorAll('[data-role="mode-table"] tbody tr').length === 5, null, { timeout: 60000 });
    await page.screenshot({ path: `${suite.artifacts}standalone.png` });
    assert.deepEqual(outside, [], "no request leaves the page");
    await page.close();
  });
}
