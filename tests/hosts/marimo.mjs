// marimo (`marimo run --headless`, the app view) with the example app: the
// widget renders inside marimo's shadow root, styled there, and the second,
// reactive cell shows the eigenvalues it read from the widget's value.

import assert from "node:assert/strict";
import { PAPER, port as pickPort, root } from "../browser.mjs";
import { isLocal, start, venv } from "./servers.mjs";
import { auditContrast } from "../contrast.mjs";

export async function marimoTests(suite, browser) {
  const port = pickPort(20000);
  const origin = `http://127.0.0.1:${port}`;
  const server = await start(`${venv}marimo`, ["run", "--headless", "--host", "127.0.0.1", "--port", String(port), "--no-token", "--no-sandbox", "python/examples/marimo_app.py"], {
    cwd: root,
    url: `${origin}/`,
  });
  try {
    await suite.test("marimo: the widget renders in a shadow root and a reactive cell reads its summary", async () => {
      const outside = [];
      const page = suite.watch(await browser.newPage({ viewport: { width: 1400, height: 1600 } }));
      page.on("request", (r) => {
        if (!isLocal(r.url(), origin)) outside.push(r.url());
      });
      await page.goto(`${origin}/`);
      // playwright's CSS locators pierce open shadow roots
      const widget = page.locator(".bo-widget").first();
      await widget.waitFor({ timeout: 90000 });
      await page.waitForFunction(() => {
        const find = (node) => {
          for (const el of node.querySelectorAll("*")) {
            if (el.classList && el.classList.contains("bo-widget")) return el;
            if (el.shadowRoot) {
              const inner = find(el.shadowRoot);
              if (inner) return inner;
            }
          }
          return null;
        };
        const w = find(document);
        return w && w.dataset.state === "ready";
      }, null, { timeout: 90000 });
      const inShadow = await widget.evaluate((w) => w.getRootNode() instanceof ShadowRoot);
      assert.ok(inShadow, "marimo renders the widget inside a shadow root");
      assert.equal(await widget.evaluate((w) => getComputedStyle(w.querySelector(".bo-layout")).display), "grid", "the stylesheet reached the shadow root");
      // marimo's own stylesheet (a CSS reset) reaches the shadow root: fields and buttons keep their look, in contrast
      const contrast = await page.evaluate(auditContrast, ".bo-widget");
      assert.ok(contrast.widgets === 1 && contrast.texts > 100 && contrast.controls > 30, JSON.stringify({ ...contrast, failures: contrast.failures.length }));
      assert.deepEqual(contrast.failures, []);
      const look = await widget.evaluate((w) => {
        const s = (el) => getComputedStyle(el);
        const input = w.querySelector('input[data-path="beam.l0"]');
        const button = w.querySelector('[data-role="undo"]');
        return [s(input).borderTopWidth, s(input).borderTopStyle, s(button).borderTopWidth, s(button).backgroundColor];
      });
      assert.deepEqual(look.slice(0, 3), ["1px", "solid", "1px"], "fields and buttons keep their borders");
      assert.notEqual(look[3], "rgba(0, 0, 0, 0)", "and buttons their face");
      const lambdas = (await widget.locator('[data-role="mode-table"] td[data-col="lambda"]').allTextContents()).map(Number);
      assert.equal(lambdas.length, 6);
      const reactive = page.locator('[data-role="marimo-eigenvalues"]');
      await reactive.waitFor({ timeout: 60000 });
      const read = (await reactive.textContent()).split(",").map(Number);
      read.forEach((l, j) => assert.ok(Math.abs(l - PAPER[j]) / PAPER[j] < 1e-5, `the reactive cell reads lambda_${j + 1} = ${l}`));
      // an edit in the widget reaches the reactive cell
      await widget.locator('[data-path="modes"]').fill("4");
      await page.waitForFunction(() => {
        const el = [...document.querySelectorAll("*")].flatMap((e) => (e.shadowRoot ? [...e.shadowRoot.querySelectorAll('[data-role="marimo-eigenvalues"]')] : [])).concat([...document.querySelectorAll('[data-role="marimo-eigenvalues"]')])[0];
        return el && el.textContent.split(",").length === 4;
      }, null, { timeout: 60000 });
      await page.screenshot({ path: `${suite.artifacts}marimo.png`, fullPage: true });
      assert.deepEqual(outside, [], "no request leaves the host");
      await page.close();
    });
  } finally {
    await server.stop();
  }
}
