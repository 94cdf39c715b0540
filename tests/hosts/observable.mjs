// The Observable example (docs/observable/index.html), built to static files
// by Notebook Kit (`notebooks build`, scripts/build.sh) and opened in
// chromium from a local server: the view renders, a cell that reads its
// value shows the eigenvalues and follows an edit, and no request leaves
// the host.

import assert from "node:assert/strict";
import { PAPER, port as pickPort, root, serve } from "../browser.mjs";
import { isLocal } from "./servers.mjs";

export async function observableTests(suite, browser) {
  const port = pickPort(21000);
  const origin = `http://127.0.0.1:${port}`;
  const server = await serve(port);
  try {
    await suite.test("Observable: the built notebook's view renders offline and a reactive cell follows it", async () => {
      const outside = [];
      const page = suite.watch(await browser.newPage({ viewport: { width: 1200, height: 1600 } }), { allowed: (url) => !isLocal(url, origin) });
      await page.route(/^https?:/, (route) => {
        const url = route.request().url();
        if (isLocal(url, origin)) return route.continue();
        outside.push(url);
        return route.abort();
      });
      await page.goto(`${origin}/docs/observable/.observable/dist/index.html`);
      const summary = page.locator('[data-role="observable-summary"]');
      await page.waitForFunction(() => /eigenvalues/.test((document.querySelector('[data-role="observable-summary"]') || {}).textContent || ""), null, { timeout: 60000 });
      const numbers = (await summary.textContent()).match(/eigenvalues ([^;]*) 1\/s²/)[1].split(",").map(Number);
      assert.equal(numbers.length, 6);
      numbers.forEach((l, j) => assert.ok(Math.abs(l - PAPER[j]) / PAPER[j] < 1e-5, `lambda_${j + 1} = ${l}`));
      assert.match(await summary.textContent(), /observable \(rank 12\)/);
      await page.locator('beam-observer-widget [data-path="modes"]').fill("3");
      await page.waitForFunction(() => /^N = 3:/.test(document.querySelector('[data-role="observable-summary"]').textContent), null, { timeout: 60000 });
      assert.equal(await page.locator("#bo-served-note").count(), 0, "served: no note about serving it");
      await page.screenshot({ path: `${suite.artifacts}observable.png`, fullPage: true });
      assert.deepEqual(outside, [], "no request leaves the host");
      await page.close();
    });
    await suite.test("Observable: the built notebook opened from disk says it must be served", async () => {
      // file:// blocks the notebook's modules (their errors are what this page is about)
      const page = suite.watch(await browser.newPage(), { allowed: () => true });
      await page.goto(`file://${root}docs/observable/.observable/dist/index.html`);
      const note = page.locator("#bo-served-note");
      assert.ok(await note.isVisible(), "the note shows");
      assert.match(await note.textContent(), /must be served, not opened from disk.*python3 -m http\.server/);
      await page.close();
    });
  } finally {
    server.kill();
  }
}
