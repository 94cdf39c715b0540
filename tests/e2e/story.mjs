// The story shows itself (issue 22): themes that follow the host, with text
// at 4.5:1 and controls at 3:1 measured from computed styles; a host's CSS
// reset that leaves fields looking like fields; exports for print (PNG at
// the chosen scale, one sheet of every figure, the mode table and the
// eigenvalues as CSV); the guided path from the paper to spillover; the
// words that agree with the numbers; narrow screens, touch, the keyboard,
// axe in both themes.

import assert from "node:assert/strict";
import { readFileSync } from "node:fs";
import { auditContrast } from "../contrast.mjs";

const AXE = readFileSync(new URL("../../node_modules/axe-core/axe.min.js", import.meta.url), "utf8");

export async function storyTests({ test, newPage, ready, base, artifacts, browser, suite }) {
  /** A page in a colour scheme (and viewport) of its own. */
  const schemePage = async (url, { colorScheme = "light", viewport = { width: 1400, height: 1700 }, wait = true, ...more } = {}) => {
    const page = suite.watch(await browser.newPage({ viewport, deviceScaleFactor: 1, colorScheme, ...more }));
    await page.goto(url);
    if (wait) await ready(page);
    return page;
  };
  const audit = (page) => page.evaluate(auditContrast, ".bo-widget");
  const assertContrast = (result, what) => {
    assert.ok(result.widgets >= 1, `${what}: a widget`);
    assert.ok(result.texts > 100 && result.controls > 30, `${what}: ${result.texts} texts and ${result.controls} controls audited`);
    assert.deepEqual(result.failures, [], `${what}: every text 4.5:1, every field and button 3:1`);
  };
  const dark = ([r, g, b]) => 0.2126 * r + 0.7152 * g + 0.0722 * b < 60;

  await test("dark page: the widget follows prefers-color-scheme, every text and control in contrast, figures drawn dark", async () => {
    const page = await schemePage(base, { colorScheme: "dark" });
    const result = await audit(page);
    assert.deepEqual(result.themes, ["dark"]);
    assertContrast(result, "dark");
    assert.ok(result.canvases.length >= 9 && result.canvases.every(dark), `dark canvases: ${JSON.stringify(result.canvases)}`);
    await page.screenshot({ path: `${artifacts}dark.png`, fullPage: true });
    await page.close();
    const light = await schemePage(base, { colorScheme: "light" });
    const lit = await audit(light);
    assert.deepEqual(lit.themes, ["light"]);
    assertContrast(lit, "light");
    assert.ok(lit.canvases.every((c) => !dark(c)), "light canvases");
    await light.close();
  });

  await test("JupyterLab's and VS Code's dark themes are followed, and a theme switch redraws without recomputing", async () => {
    for (const host of ["jupyter-dark", "vscode-dark"]) {
      const page = await schemePage(`${base}tests/e2e/hosts.html?host=${host}`, { colorScheme: "light" });
      const result = await audit(page);
      assert.deepEqual(result.themes, ["dark"], host);
      assertContrast(result, host);
      await page.close();
    }
    const page = await schemePage(`${base}tests/e2e/hosts.html?host=jupyter-dark`, { colorScheme: "dark" });
    const versions = () => page.$$eval(".bo-plot", (figures) => figures.map((f) => f.dataset.version || ""));
    const before = await versions();
    await page.evaluate(() => (document.body.dataset.jpThemeLight = "true"));
    await page.waitForFunction(() => document.querySelector(".bo-widget").dataset.theme === "light");
    const result = await audit(page);
    assertContrast(result, "switched to light");
    assert.ok(result.canvases.every((c) => !dark(c)), "redrawn light");
    assert.deepEqual(await versions(), before, "the figures drawn again from the data they had: nothing recomputed");
    await page.close();
  });

  await test("under a marimo-like CSS reset in a shadow root, fields and buttons keep their borders and look, in both themes", async () => {
    for (const [host, theme] of [["marimo", "light"], ["marimo-dark", "dark"]]) {
      const page = await schemePage(`${base}tests/e2e/hosts.html?host=${host}`, { colorScheme: "light", wait: false });
      await page.waitForFunction(() => {
        const w = document.getElementById("host").shadowRoot.querySelector(".bo-widget");
        return w && w.dataset.state === "ready";
      }, null, { timeout: 30000 });
      const result = await audit(page);
      assert.deepEqual(result.themes, [theme], host);
      assertContrast(result, host);
      const look = await page.evaluate(() => {
        const w = document.getElementById("host").shadowRoot.querySelector(".bo-widget");
        const s = (el) => getComputedStyle(el);
        const input = w.querySelector('input[data-path="beam.l0"]');
        const button = w.querySelector('[data-role="undo"]');
        return { input: s(input).borderTopWidth, inputPad: s(input).paddingLeft, button: s(button).borderTopWidth, buttonBg: s(button).backgroundColor };
      });
      assert.equal(look.input, "1px", `${host}: the field has its border`);
      assert.notEqual(look.inputPad, "0px", `${host}: and its padding`);
      assert.equal(look.button, "1px", `${host}: the button its border`);
      assert.notEqual(look.buttonBg, "rgba(0, 0, 0, 0)", `${host}: and its face`);
      await page.screenshot({ path: `${artifacts}${host}.png` });
      await page.close();
    }
  });
}
