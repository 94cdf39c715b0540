// dist/beam-observer.js in chromium as the notebook hosts load it: imported
// from a blob: and a data: URL into a page that answers no request at all,
// rendered inside a shadow root (marimo), driven through the anywidget
// protocol with a model like Jupyter's, as an Observable view, and as the
// custom element whose attribute changes and removal matter.

import assert from "node:assert/strict";
import { copyFileSync, mkdtempSync, readFileSync, writeFileSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";
import { PAPER, port as pickPort, root, serve } from "../browser.mjs";

/** Runs the bundle's tests in `suite` with `browser`. */
export async function bundleTests(suite, browser) {
  const bundle = readFileSync(`${root}dist/beam-observer.js`, "utf8");

  /** A page on about:blank where every http(s) request is refused and recorded. */
  async function isolatedPage() {
    const page = suite.watch(await browser.newPage({ viewport: { width: 1200, height: 1400 } }));
    const requests = [];
    await page.route("**/*", (route) => {
      requests.push(route.request().url());
      return route.abort();
    });
    await page.setContent("<!doctype html><html><body><div id='host'></div></body></html>");
    await page.evaluate((text) => {
      window.bundleUrl = URL.createObjectURL(new Blob([text], { type: "text/javascript" }));
    }, bundle);
    return { page, requests };
  }

  /** The lambdas in the mode table of the widget under `selector` (shadow roots pierced). */
  const lambdas = (page, selector = "") =>
    page.locator(`${selector} [data-role="mode-table"] td[data-col="lambda"]`.trim()).allTextContents().then((cells) => cells.map(Number));

  await suite.test("the bundle imported from a blob: URL renders in a shadow root, styled, with no request", async () => {
    const { page, requests } = await isolatedPage();
    await page.evaluate(async () => {
      const { mount } = await import(window.bundleUrl);
      const host = document.getElementById("host");
      const shadow = host.attachShadow({ mode: "open" });
      const el = document.createElement("div");
      shadow.append(el);
      window.widget = mount(el, {});
    });
    await page.waitForFunction(() => document.getElementById("host").shadowRoot.querySelector(".bo-widget").dataset.state === "ready", null, { timeout: 30000 });
    const found = await lambdas(page, "#host");
    assert.equal(found.length, 6);
    found.forEach((l, j) => assert.ok(Math.abs(l - PAPER[j]) / PAPER[j] < 1e-5, `lambda_${j + 1} = ${l}`));
    // the stylesheet reached the shadow root: the layout is a grid
    const display = await page.evaluate(() => getComputedStyle(document.getElementById("host").shadowRoot.querySelector(".bo-layout")).display);
    assert.equal(display, "grid");
    const colours = await page.evaluate(() => [...document.getElementById("host").shadowRoot.querySelectorAll("canvas")].slice(0, 3).map((c) => {
      const data = c.getContext("2d").getImageData(0, 0, c.width, c.height).data;
      const set = new Set();
      for (let i = 0; i < data.length; i += 4 * 97) set.add((data[i] << 16) | (data[i + 1] << 8) | data[i + 2]);
      return set.size;
    }));
    colours.forEach((n, i) => assert.ok(n > 3, `canvas ${i} drawn`));
    assert.deepEqual(requests, [], "no request leaves the page");
    await page.screenshot({ path: `${suite.artifacts}bundle-shadow-root.png`, fullPage: true });
    await page.close();
  });

  await suite.test("the bundle imported from a data: URL renders too", async () => {
    const { page, requests } = await isolatedPage();
    await page.evaluate(async (text) => {
      const url = "data:text/javascript;base64," + btoa(unescape(encodeURIComponent(text)));
      const { mount } = await import(url);
      mount(document.getElementById("host"), { modes: 4 });
    }, bundle);
    await page.waitForFunction(() => document.querySelector(".bo-widget").dataset.state === "ready", null, { timeout: 30000 });
    assert.equal((await lambdas(page)).length, 4);
    assert.deepEqual(requests, []);
    await page.close();
  });

  await suite.test("the anywidget protocol: the kernel's scenario shown, edits merged into it, summary left to the kernel, cleanup ends the worker", async () => {
    const { page, requests } = await isolatedPage();
    const workers = [];
    page.on("worker", (w) => workers.push(w));
    await page.evaluate(async () => {
      const widget = (await import(window.bundleUrl)).default;
      // a model as Jupyter's widget manager gives one: get/set/on/off/save_changes
      const listeners = {};
      const state = { scenario: { modes: 6 }, summary: { set: "by the kernel" }, error: "" };
      window.saved = [];
      window.model = {
        get: (k) => state[k],
        set: (k, v) => {
          state[k] = v;
          for (const f of listeners[`change:${k}`] || []) f();
        },
        on: (e, f) => (listeners[e] = [...(listeners[e] || []), f]),
        off: (e, f) => (listeners[e] = (listeners[e] || []).filter((g) => g !== f)),
        save_changes: () => window.saved.push(JSON.parse(JSON.stringify(state))),
        state,
      };
      const el = document.getElementById("host");
      window.cleanup = await widget.render({ model: window.model, el });
    });
    await page.waitForFunction(() => document.querySelector(".bo-widget").dataset.state === "ready", null, { timeout: 30000 });
    (await lambdas(page)).forEach((l, j) => assert.ok(Math.abs(l - PAPER[j]) / PAPER[j] < 1e-5, `lambda_${j + 1} = ${l}`));
    // the kernel sets a refused scenario: the message at its field, the figures kept
    await page.evaluate(() => window.model.set("scenario", { beam: { l0: 2.5 } }));
    await page.waitForFunction(() => document.querySelector('[data-error-for="beam.l0"]') && document.querySelector('[data-error-for="beam.l0"]').textContent !== "", null, { timeout: 30000 });
    assert.match(await page.locator('[data-error-for="beam.l0"]').textContent(), /^beam\.l0:/);
    assert.equal((await lambdas(page)).length, 6, "the last good table stays");
    // then a good one: the figures follow
    await page.evaluate(() => window.model.set("scenario", { modes: 3, beam: { l0: 0.9 } }));
    await page.waitForFunction(() => document.querySelectorAll('[data-role="mode-table"] tbody tr').length === 3 && document.querySelector(".bo-widget").dataset.state === "ready", null, { timeout: 30000 });
    // an edit in the widget comes back to the kernel, debounced, as the
    // kernel's scenario with the edited field changed (not the full form)
    await page.locator('[data-path="modes"]').fill("5");
    await page.waitForFunction(() => window.model.state.scenario.modes === 5, null, { timeout: 5000 });
    assert.deepEqual(await page.evaluate(() => window.model.state.scenario), { modes: 5, beam: { l0: 0.9 } });
    await page.locator('[data-path="beam.m"]').fill("0.05");
    await page.waitForFunction(() => window.model.state.scenario.beam.m === 0.05, null, { timeout: 5000 });
    assert.deepEqual(await page.evaluate(() => window.model.state.scenario), { modes: 5, beam: { l0: 0.9, m: 0.05 } });
    // the summary and the error are the kernel's: the view never writes them
    assert.deepEqual(await page.evaluate(() => window.model.state.summary), { set: "by the kernel" });
    assert.ok((await page.evaluate(() => window.saved)).every((s) => s.summary.set === "by the kernel" && s.error === ""));
    // cleanup ends the worker and empties the element
    assert.ok(workers.length >= 1);
    const closed = Promise.all(workers.map((w) => new Promise((r) => w.on("close", r))));
    await page.evaluate(() => window.cleanup());
    await Promise.race([closed, new Promise((_, reject) => setTimeout(() => reject(new Error("a worker outlived the cleanup")), 5000))]);
    assert.equal(await page.evaluate(() => document.getElementById("host").childElementCount), 0);
    assert.deepEqual(requests, []);
    await page.close();
  });

  await suite.test("view(): an Observable value {scenario, summary} with input events, ended by invalidation", async () => {
    const { page, requests } = await isolatedPage();
    const workers = [];
    page.on("worker", (w) => workers.push(w));
    await page.evaluate(async () => {
      const { view } = await import(window.bundleUrl);
      let invalidate;
      const invalidation = new Promise((r) => (invalidate = r));
      window.invalidate = invalidate;
      window.inputs = 0;
      const el = view({ modes: 5 }, { invalidation });
      el.addEventListener("input", () => window.inputs++);
      document.getElementById("host").append(el);
      window.viewElement = el;
    });
    await page.waitForFunction(() => window.viewElement.value.summary && window.viewElement.value.summary.eigenvalues, null, { timeout: 30000 });
    const value = await page.evaluate(() => window.viewElement.value);
    assert.equal(value.scenario.modes, 5);
    assert.equal(value.summary.eigenvalues.length, 5);
    const inputs = await page.evaluate(() => window.inputs);
    assert.ok(inputs >= 1, "an input event per computation");
    // an edit inside: its own input events stay inside, one input event when the result is there
    await page.locator('[data-path="modes"]').fill("7");
    await page.waitForFunction(() => window.viewElement.value.summary.eigenvalues.length === 7, null, { timeout: 30000 });
    assert.equal(await page.evaluate(() => window.viewElement.value.scenario.modes), 7);
    assert.equal(await page.evaluate(() => window.inputs), inputs + 1, "the field's own input event did not escape");
    const closed = Promise.all(workers.map((w) => new Promise((r) => w.on("close", r))));
    await page.evaluate(() => window.invalidate());
    await Promise.race([closed, new Promise((_, reject) => setTimeout(() => reject(new Error("a worker outlived the invalidation")), 5000))]);
    assert.deepEqual(requests, []);
    await page.close();
  });

  await suite.test("the custom element recomputes when its scenario attribute changes and ends its worker when removed", async () => {
    const { page, requests } = await isolatedPage();
    const workers = [];
    page.on("worker", (w) => workers.push(w));
    await page.evaluate(async () => {
      await import(window.bundleUrl);
      document.getElementById("host").innerHTML = `<beam-observer-widget id="one" scenario='{"modes": 3}'></beam-observer-widget>`;
    });
    await page.waitForFunction(() => document.querySelectorAll('#one [data-role="mode-table"] tbody tr').length === 3, null, { timeout: 30000 });
    await page.evaluate(() => document.getElementById("one").setAttribute("scenario", '{"modes": 5}'));
    await page.waitForFunction(() => document.querySelectorAll('#one [data-role="mode-table"] tbody tr').length === 5, null, { timeout: 30000 });
    // a move within the page keeps the widget
    await page.evaluate(() => document.body.append(document.getElementById("one")));
    await page.waitForTimeout(100);
    assert.equal(await page.evaluate(() => document.querySelectorAll('#one [data-role="mode-table"] tbody tr').length), 5);
    const closed = Promise.all(workers.map((w) => new Promise((r) => w.on("close", r))));
    await page.evaluate(() => document.getElementById("one").remove());
    await Promise.race([closed, new Promise((_, reject) => setTimeout(() => reject(new Error("the removed element's worker lives on")), 5000))]);
    assert.deepEqual(requests, []);
    await page.close();
  });

  await suite.test("a course page with the bundle beside it: two widgets keep their own hash keys, a widget without `hash` leaves the URL alone", async () => {
    const dir = mkdtempSync(join(tmpdir(), "beam-observer-course-"));
    copyFileSync(`${root}dist/beam-observer.js`, join(dir, "beam-observer.js"));
    writeFileSync(join(dir, "index.html"), `<!doctype html><html><head><meta charset="utf-8"><title>Course</title><link rel="icon" href="data:,">
<script type="module" src="beam-observer.js"></script></head><body>
<beam-observer-widget id="left" hash scenario='{"modes": 3, "simulation": false}'></beam-observer-widget>
<beam-observer-widget id="right" hash scenario='{"modes": 4, "simulation": false}'></beam-observer-widget>
<beam-observer-widget id="plain" scenario='{"modes": 2, "simulation": false}'></beam-observer-widget>
</body></html>`);
    const port = pickPort(22000);
    const origin = `http://127.0.0.1:${port}`;
    const server = await serve(port, dir);
    try {
      const page = suite.watch(await browser.newPage({ viewport: { width: 1200, height: 1400 } }));
      const outside = [];
      page.on("request", (r) => {
        if (!r.url().startsWith(origin) && !/^(blob|data):/.test(r.url())) outside.push(r.url());
      });
      const rows = (id) => page.locator(`#${id} [data-role="mode-table"] tbody tr`).count();
      const allReady = () => page.waitForFunction(() => {
        const widgets = [...document.querySelectorAll(".bo-widget")];
        return widgets.length === 3 && widgets.every((w) => w.dataset.state === "ready");
      }, null, { timeout: 30000 });
      await page.goto(`${origin}/index.html`);
      await allReady();
      assert.deepEqual([await rows("left"), await rows("right"), await rows("plain")], [3, 4, 2]);
      await page.locator('#left [data-path="modes"]').fill("5");
      await page.waitForFunction(() => document.querySelectorAll('#left [data-role="mode-table"] tbody tr').length === 5, null, { timeout: 30000 });
      await page.locator('#right [data-path="modes"]').fill("7");
      await page.waitForFunction(() => document.querySelectorAll('#right [data-role="mode-table"] tbody tr').length === 7, null, { timeout: 30000 });
      await page.locator('#plain [data-path="modes"]').fill("1");
      await page.waitForFunction(() => document.querySelectorAll('#plain [data-role="mode-table"] tbody tr').length === 1, null, { timeout: 30000 });
      const hash = await page.evaluate(() => location.hash);
      const keys = hash.slice(1).split("&").map((e) => e.split("=")[0]);
      assert.deepEqual(keys.sort(), ["left", "right"], "one key per widget with `hash`, none for the plain one");
      // the link restores both
      await page.reload();
      await allReady();
      assert.deepEqual([await rows("left"), await rows("right"), await rows("plain")], [5, 7, 2]);
      assert.deepEqual(outside, []);
      await page.close();
    } finally {
      server.kill();
    }
  });
}
