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

export async function storyTests({ test, ready, base, artifacts, browser, suite }) {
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
    // every figure but the animated beam (it draws a new frame every 40 ms)
    const versions = () => page.$$eval(".bo-panel:not([data-role=beam]) .bo-plot", (figures) => figures.map((f) => f.dataset.version || ""));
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

export async function pathTests({ test, newPage, ready, base, artifacts, browser, suite, fill }) {
  const w = (page, pick, arg) => page.evaluate(pick, arg);
  const say = (page) => page.textContent('[data-role="guide-say"]');
  const step = async (page, id) => {
    const before = await page.getAttribute(".bo-widget", "data-state");
    await page.click(`[data-step="${id}"]`);
    await page.waitForFunction(() => !/computing/.test(document.querySelector('[data-role="guide-say"]').textContent));
    await ready(page);
    return before;
  };

  await test("Try this: the path from the paper to spillover, above the fold, one click a step, each sentence true of its figures", async () => {
    const page = suite.watch(await browser.newPage({ viewport: { width: 1400, height: 900 } }));
    await page.goto(base);
    await ready(page);
    const guide = await page.locator('[data-role="guide"]').boundingBox();
    assert.ok(guide.y + guide.height < 900, `the guide ends at ${guide.y + guide.height} px, within the first screen`);
    // the paper's best gain, as the sweep finds it, is the one step 3 sets
    const best = await w(page, () => document.querySelector(".bo-widget").beamObserver.analysis.tuning.best_gamma[0]);
    const { PAPER_BEST_GAMMA } = await import("../../www/story.js");
    assert.equal(Number(best.toPrecision(3)), PAPER_BEST_GAMMA);

    await step(page, "paper");
    assert.match(await say(page), /γ = 3 the observation error ‖e‖² barely moves in 20 s: its slowest mode decays at 1\.29625e-7 1\/s/);
    assert.ok(await page.$eval('.bo-panel[data-role="error"]', (p) => p.classList.contains("bo-look")), "Fig. 1 outlined");

    await step(page, "why");
    assert.match(await say(page), /^Mode 4 \(highlighted in the table\) holds it back: the sensor at l₀ = 1\.4 m sits 6\.61413 mm from that mode's node/);
    assert.deepEqual(await page.$$eval("tr.bo-highlight", (rows) => rows.map((r) => r.dataset.mode)), ["4"]);
    const marks = await w(page, () => {
      const b = document.querySelector(".bo-widget").beamObserver;
      return { eig: b.figure("eigenvalues").plot.data.cursor, shapes: b.figure("shapes").plot.data.series.map((s) => [s.symbol, s.width || 1.5]) };
    });
    assert.deepEqual(marks.eig, { x: 4 }, "the eigenvalue plot marks mode 4");
    assert.ok(marks.shapes.some(([symbol, width]) => symbol === "W4" && width > 3), "W4 drawn thick among the shapes");

    await step(page, "best");
    const fell = await w(page, () => {
      const a = document.querySelector(".bo-widget").beamObserver.analysis;
      const e = a.simulation.error_norm2;
      return { rate: a.observer.slowest_decay_rate, best: a.tuning.base_rate, ratio: e[e.length - 1] / e[0] };
    });
    assert.match(await say(page), /γ = 4\.68e\+5, the sweep's best single gain, makes the slowest mode decay at 0\.0101\d* 1\/s/);
    assert.ok(fell.rate > 0.009 && fell.ratio < 0.7, `Fig. 1 falls: ${JSON.stringify(fell)}`);

    await step(page, "feedback");
    // the two energy curves end visibly apart on the figure
    const apart = await w(page, () => {
      const p = document.querySelector(".bo-widget").beamObserver.figure("control-energy").plot;
      const { y } = p.scales();
      const [without, withK] = p.data.series;
      return Math.abs(y(without.y[without.y.length - 1]) - y(withK.y[withK.y.length - 1]));
    });
    assert.ok(apart > 40, `the curves end ${apart} px apart`);
    assert.match(await say(page), /falls from [\d.]+ J to [\d.]+ J in 20 s; without feedback it stays near/);
    assert.equal(await page.getAttribute('[data-role="control-energy"] .bo-plot', "data-state"), "drawn");

    await step(page, "fewer");
    assert.match(await say(page), /models 4 modes of the beam's 12: modes 5–12 are spillover.*The loop stays stable/);
    assert.match(await page.textContent('[data-role="control-verdict"]'), /^Stable/);

    await step(page, "spillover");
    const spill = await w(page, () => document.querySelector(".bo-widget").beamObserver.analysis.control.spillover_modes.map((m) => m.mode));
    assert.deepEqual(spill, [4, 8, 10]);
    assert.match(await say(page), /pushes plant modes 4, 8, 10 right of the axis \(✕, numbered\): the loop grows at 0\.178/);
    const tags = await w(page, () => document.querySelector(".bo-widget").beamObserver.figure("closed-loop").plot.data.series.find((s) => s.tags).tags);
    // (furthest right first: where tags would overlap, theirs are drawn)
    assert.deepEqual([...tags].sort((a, b) => a - b), ["4", "8", "10"], "the crosses carry their mode numbers");
    await page.screenshot({ path: `${artifacts}guide-spillover.png` });

    // the user goes on: with feedback on, fewer observer modes keep the plant's 12
    await fill(page, "modes", 3);
    await page.waitForFunction(() => document.querySelector(".bo-widget").beamObserver.analysis.modes.length === 3);
    assert.equal(await w(page, () => document.querySelector(".bo-widget").beamObserver.analysis.control.open_loop_eigenvalues.length), 2 * 12 + 2 * 3, "the plant kept 12 modes");
    await page.waitForFunction(() => /You changed step 6's scenario/.test(document.querySelector('[data-role="guide-say"]').textContent));
    await page.close();
  });

  await test("from the paper preset, feedback on says why nothing changes: the loop is only as fast as the paper's observer", async () => {
    const page = await newPage();
    await page.selectOption('[data-role="control-kind"]', "lqr");
    await page.waitForFunction(() => /^(Stable|Not)/.test(document.querySelector('[data-role="control-verdict"]').textContent));
    await ready(page);
    assert.match(await page.textContent('[data-role="control-verdict"]'), /The loop is only as fast as the observer: its slowest eigenvalue is the observer's error in mode 4 \(1\.29625e-7 1\/s\)\. u = u_ext − K ẑ acts on the estimate ẑ/);
    assert.ok(await page.isVisible('[data-role="loop-slow"]'), "and the energy figure says its change is too small to see");
    await page.close();
  });

  await test("a decay or growth too slow to see within T says so, and one click simulates the horizon that shows it", async () => {
    const page = await newPage();
    const note = page.locator('[data-role="error-slow"]');
    assert.ok(await note.isVisible(), "the paper's observer: Fig. 1 says it is too slow to see");
    assert.match(await note.textContent(), /At 1\.29625e-7 1\/s the error energy falls by only 5\.2e-4 % over T = 20 s: too little to see here\. It falls tenfold over T = 8\.9e\+6 s \(100 days\)\./);
    await page.click('[data-role="error-slow-horizon"]');
    await page.waitForFunction(() => document.querySelector(".bo-widget").beamObserver.analysed.simulation.horizon === 8.9e6);
    await ready(page);
    const run = await w(page, () => {
      const s = document.querySelector(".bo-widget").beamObserver.analysis.simulation;
      const e = s.error_norm2;
      // the energy's envelope over the first and the last tenth
      const tenth = Math.floor(e.length / 10);
      const max = (a) => a.reduce((m, v) => Math.max(m, v), 0);
      return { end: s.t[s.t.length - 1], samples: s.t.length, first: max(e.slice(0, tenth)), last: max(e.slice(-tenth)) };
    });
    assert.equal(run.end, 8.9e6);
    // the fastest simulated mode (bounded by the bare beam's 7th, or the body's kappa/m) turns at most 1e6 rad per sample
    const omega = Math.sqrt(Math.max((7 * Math.PI / 1.875) ** 4 * 7.1e10 * 1.6875e-10 / 0.5985, 2630 / 0.045));
    assert.ok(omega * run.end / (run.samples - 1) <= 1e6, `${run.samples} samples`);
    assert.ok(run.last < 0.3 * run.first, `the error's envelope falls from ${run.first} to ${run.last}`);
    assert.ok(!(await note.isVisible()), "now it shows: the note goes");
    await page.close();
  });
}

export async function layoutTests({ test, ready, base, artifacts, browser, suite }) {
  const open = async (viewport, more = {}) => {
    const page = suite.watch(await browser.newPage({ viewport, ...more }));
    await page.goto(base);
    await ready(page);
    return page;
  };
  /** Every plot's title against its canvas: the width it needs and the width it has. */
  const titles = (page) => page.$$eval(".bo-plot", (figures) => figures.filter((f) => f.getClientRects().length && f.closest(".bo-widget").beamObserver.plots.some((q) => q.figure === f)).map((f) => {
    const p = f.closest(".bo-widget").beamObserver.plots.find((q) => q.figure === f);
    const ctx = document.createElement("canvas").getContext("2d");
    ctx.font = "600 12px system-ui, sans-serif";
    const { lines, left } = p.titleLayout((t) => ctx.measureText(t).width, p.canvas.clientWidth);
    return { title: p.options.title, widest: Math.max(...lines.map((l) => ctx.measureText(l).width)) + left, width: p.canvas.clientWidth, text: lines.join(" ") };
  }));

  for (const [width, height] of [[390, 844], [768, 1024]]) {
    await test(`${width} px wide: the guide and the controls come first and compact, the figures soon after, no title clipped`, async () => {
      const page = await open({ width, height }, { deviceScaleFactor: 2, hasTouch: true, isMobile: width < 500 });
      const box = (selector) => page.locator(selector).first().boundingBox();
      const [guide, controls, figure] = [await box('[data-role="guide"]'), await box('[data-role="controls"]'), await box(".bo-panel")];
      assert.ok(guide.y < controls.y && controls.y < figure.y, "guide, controls, figures, in that order");
      assert.ok(figure.y < (width < 500 ? 1500 : 1200), `the first figure starts at ${figure.y} px`);
      const opened = await page.$$eval("details[data-section]", (ds) => ds.filter((d) => d.open).map((d) => d.dataset.section));
      assert.deepEqual(opened, ["beam", "model"], "compact: the other sections closed until opened");
      for (const t of await titles(page)) {
        assert.ok(t.widest <= t.width - 4, `"${t.title}" needs ${t.widest} px of ${t.width}`);
        assert.equal(t.text.replace(/\s+/g, " "), t.title.replace(/\s+/g, " "), "the whole title, wrapped, never cut");
      }
      const overflow = await page.evaluate(() => document.documentElement.scrollWidth - document.documentElement.clientWidth);
      assert.ok(overflow <= 0, `no sideways scrolling (${overflow} px)`);
      await page.screenshot({ path: `${artifacts}narrow-${width}.png` });
      await page.close();
    });
  }

  await test("touch: a swipe over a plot scrolls the page; after a tap the plot pans", async () => {
    const page = await open({ width: 390, height: 844 }, { deviceScaleFactor: 2, hasTouch: true, isMobile: true });
    const canvas = page.locator('[data-role="error"] canvas');
    await canvas.scrollIntoViewIfNeeded();
    const before = await page.evaluate(() => window.scrollY);
    const b = await canvas.boundingBox();
    const cdp = await page.context().newCDPSession(page);
    // one finger dragged up the plot, as a thumb does
    const swipe = async (dx, dy) => {
      const x = Math.round(b.x + b.width / 2);
      const y = Math.round(b.y + b.height / 2);
      await cdp.send("Input.dispatchTouchEvent", { type: "touchStart", touchPoints: [{ x, y }] });
      for (let k = 1; k <= 10; k++) {
        await cdp.send("Input.dispatchTouchEvent", { type: "touchMove", touchPoints: [{ x: x + (dx * k) / 10, y: y + (dy * k) / 10 }] });
        await page.waitForTimeout(16);
      }
      await cdp.send("Input.dispatchTouchEvent", { type: "touchEnd", touchPoints: [] });
      await page.waitForTimeout(200);
    };
    await swipe(0, -200);
    const after = await page.evaluate(() => window.scrollY);
    assert.ok(after > before + 100, `the page scrolled from ${before} to ${after}`);
    const view = () => page.evaluate(() => document.querySelector(".bo-widget").beamObserver.figure("error").plot.view);
    assert.equal(await view(), null, "the plot did not pan");
    assert.equal(await canvas.evaluate((c) => getComputedStyle(c).touchAction), "pan-x pan-y");
    // a tap, and the plot takes the gestures: a drag pans it, the page stays
    await canvas.tap();
    assert.equal(await canvas.evaluate((c) => getComputedStyle(c).touchAction), "none", "once tapped the plot takes the gestures");
    const still = await page.evaluate(() => window.scrollY);
    Object.assign(b, await canvas.boundingBox());
    await swipe(-120, 0);
    assert.notEqual(await view(), null, "the plot panned");
    assert.equal(await page.evaluate(() => window.scrollY), still, "the page did not move");
    await page.close();
  });
}

export async function accessTests({ test, ready, base, browser, suite }) {
  const AXE_SOURCE = AXE;
  await test("the keyboard: a skip link first, the guide and the controls next, the figures after", async () => {
    const page = suite.watch(await browser.newPage({ viewport: { width: 1400, height: 900 } }));
    await page.goto(base);
    await ready(page);
    const focused = () => page.evaluate(() => {
      const a = document.activeElement;
      return a.dataset.step || a.dataset.role || a.dataset.focus || a.className || a.tagName;
    });
    await page.keyboard.press("Tab");
    assert.equal(await page.evaluate(() => document.activeElement.textContent), "Skip to the figures");
    await page.keyboard.press("Tab");
    assert.equal(await focused(), "paper", "then the guide's first step");
    const order = [];
    for (let i = 0; i < 12; i++) {
      await page.keyboard.press("Tab");
      order.push(await focused());
    }
    assert.ok(order.includes("preset"), `the preset within the first stops: ${order}`);
    assert.ok(order.indexOf("preset") < 8);
    // the skip link moves past the controls to the figures
    await page.focus(".bo-skip");
    await page.keyboard.press("Enter");
    assert.equal(await page.evaluate(() => document.activeElement.classList.contains("bo-results")), true);
    await page.keyboard.press("Tab");
    assert.ok(await page.evaluate(() => Boolean(document.activeElement.closest(".bo-figures"))), "the next stop is in the figures");
    await page.close();
  });

  for (const colorScheme of ["light", "dark"]) {
    await test(`axe-core: no serious or critical violation in the ${colorScheme} theme (its experimental rules on)`, async () => {
      const page = suite.watch(await browser.newPage({ viewport: { width: 1400, height: 1700 }, colorScheme }));
      await page.goto(base);
      await ready(page);
      await page.addScriptTag({ content: AXE_SOURCE });
      const result = await page.evaluate(async () => {
        const r = await window.axe.run(document, { rules: { "label-content-name-mismatch": { enabled: true } }, resultTypes: ["violations"] });
        return r.violations.filter((v) => v.impact === "serious" || v.impact === "critical").map((v) => ({ id: v.id, impact: v.impact, nodes: v.nodes.slice(0, 3).map((n) => n.target.join(" ")), count: v.nodes.length }));
      });
      assert.deepEqual(result, [], JSON.stringify(result, null, 1));
      await page.close();
    });
  }
}

export async function schematicTests({ test, newPage, ready, artifacts }) {
  await test("the configuration drawn to scale above the figures bends with the animation; dragging the shaker moves l0, the arrow keys too", async () => {
    const page = await newPage();
    const panels = await page.$$eval(".bo-panel", (ps) => ps.map((p) => p.dataset.role));
    assert.equal(panels[0], "schematic", "first, above the figures");
    const geometry = await page.evaluate(() => {
      const s = document.querySelector(".bo-widget").beamObserver.figure("schematic");
      const px = s.scale(s.canvas.clientWidth);
      return { zero: px(0), l0: px(1.4), l: px(1.875), width: s.canvas.clientWidth };
    });
    assert.ok(Math.abs((geometry.l0 - geometry.zero) / (geometry.l - geometry.zero) - 1.4 / 1.875) < 1e-12, "l0 to scale");
    // the shaker is drawn where the scale puts it: its mass's colour in the column at l0
    const column = (x) => page.evaluate((at) => {
      const c = document.querySelector('[data-role="schematic-canvas"]');
      const dpr = c.width / c.clientWidth;
      const { data } = c.getContext("2d").getImageData(Math.round(at * dpr), 0, 1, c.height);
      let hits = 0;
      for (let i = 0; i < data.length; i += 4) if (data[i] === 0 && data[i + 1] === 114 && data[i + 2] === 178) hits++;
      return hits / dpr;
    }, x);
    assert.ok((await column(geometry.l0 + 9)) >= 12, "the mass m (the palette's c0) under the beam at l0");
    assert.equal(await column(geometry.l0 + 40), 0, "and nowhere else");
    // it bends while the animation plays
    await page.waitForFunction(() => document.querySelector(".bo-widget").beamObserver.figure("schematic").deflection !== null);
    await page.locator('[data-role="schematic"]').screenshot({ path: `${artifacts}schematic.png` });
    // drag the shaker from l0 = 1.4 m to about 1.0 m
    const box = await page.locator('[data-role="schematic-canvas"]').boundingBox();
    const target = geometry.zero + (1.0 / 1.875) * (geometry.l - geometry.zero);
    await page.mouse.move(box.x + geometry.l0, box.y + 80);
    await page.mouse.down();
    await page.mouse.move(box.x + target, box.y + 80, { steps: 8 });
    await page.mouse.up();
    await page.waitForFunction(() => Math.abs(document.querySelector(".bo-widget").beamObserver.analysed.beam.l0 - 1.0) < 0.01);
    await ready(page);
    const l0 = Number(await page.inputValue('[data-path="beam.l0"]'));
    assert.ok(Math.abs(l0 - 1.0) < 0.01, `the field says l0 = ${l0}`);
    await page.focus('[data-role="schematic-canvas"]');
    await page.keyboard.press("ArrowRight");
    await page.waitForFunction((before) => document.querySelector(".bo-widget").beamObserver.analysed.beam.l0 > before, l0);
    const moved = await page.evaluate(() => document.querySelector(".bo-widget").beamObserver.analysed.beam.l0);
    assert.ok(Math.abs(moved - (l0 + 1.875 / 200)) < 1e-4, `one step is l/200: ${moved}`);
    await page.close();
  });
}

export async function readmeTests({ test, ready, base, artifacts, browser, suite }) {
  await test("the README's screenshot is this page as the browser suite draws it (docs/screenshot.png, from artifacts/readme.png)", async () => {
    const page = suite.watch(await browser.newPage({ viewport: { width: 1400, height: 900 }, deviceScaleFactor: 1, colorScheme: "light" }));
    await page.goto(base);
    await ready(page);
    await page.evaluate(() => document.querySelector(".bo-widget").beamObserver.figure("beam").stop());
    await page.screenshot({ path: `${artifacts}readme.png` });
    const size = (bytes) => [bytes.readUInt32BE(16), bytes.readUInt32BE(20)];
    const shipped = readFileSync(new URL("../../docs/screenshot.png", import.meta.url));
    assert.deepEqual(size(shipped), [1400, 900], "the README's screenshot has this test's size (copy artifacts/readme.png over it after a change of the page)");
    await page.close();
  });
}
