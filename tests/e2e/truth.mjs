// The page tells the truth at every moment: each defect of the audit of the
// page's edges (stale figures, dead links, lost focus, small screens, large
// models, what teachers and researchers asked for) as a browser test.

import assert from "node:assert/strict";
import { PAPER } from "../browser.mjs";

/** Runs the tests with the e2e suite's helpers. */
export async function truthTests({ test, newPage, ready, base, artifacts, fill, tableLambdas }) {
  const widget = (page) => page.locator(".bo-widget").first();
  const figure = (page, role) => page.locator(`[data-role="${role}"] .bo-plot`).first();
  const state = (page, role) => figure(page, role).getAttribute("data-state");
  const reason = (page, role) => figure(page, role).getAttribute("data-reason");
  const importJson = async (page, value) => {
    await page.setInputFiles('input[type="file"]', { name: "scenario.json", mimeType: "application/json", buffer: Buffer.from(JSON.stringify(value)) });
  };
  const noDownload = async (page, click) => {
    const download = page.waitForEvent("download", { timeout: 1500 }).then(() => true, () => false);
    await click();
    return !(await download);
  };

  // -- figures that showed old results as current
  await test("an unsimulated import empties the simulation figures and exports no empty CSV", async () => {
    const page = await newPage();
    await importJson(page, { modes: 6, simulation: false, beam: { m: 1 } });
    await page.waitForFunction(() => document.querySelector('[data-path="beam.m"]').value === "1");
    await ready(page);
    for (const role of ["error", "mode-error", "beam"]) {
      assert.equal(await state(page, role), "empty", role);
      assert.match(await reason(page, role), /not simulated/, role);
    }
    assert.ok(await noDownload(page, () => page.click('[data-role="export-csv"]')), "no file for nothing");
    assert.match(await page.textContent('[data-role="status"]'), /nothing to export/);
    await page.close();
  });

  await test("at N = 50 the gain sweep and the placement map say they are limited, and no old best gamma is offered", async () => {
    const page = await newPage();
    await fill(page, "modes", 50);
    await page.waitForFunction(() => document.querySelector('[data-role="summary"]').textContent.includes("of 100"));
    await ready(page);
    assert.equal(await state(page, "tuning"), "empty");
    assert.match(await reason(page, "tuning"), /N ≤ 40 \(here N = 50\)/);
    assert.equal(await state(page, "placement"), "empty");
    assert.equal(await page.isVisible('[data-role="use-best-gamma"]'), false);
    assert.match(await page.textContent('[data-role="why"]'), /N ≤ 40/);
    await page.close();
  });

  await test("typing 1e400 key by key ends refused, the figures marked old, never ready with 1e40", async () => {
    const page = await newPage();
    const field = page.locator('[data-path="beam.E"]');
    await field.fill("");
    await field.pressSequentially("1e400", { delay: 5 });
    await page.waitForTimeout(1500);
    assert.equal(await widget(page).getAttribute("data-state"), "refused");
    assert.equal(await widget(page).getAttribute("data-current"), "false");
    assert.match(await page.textContent('[data-error-for="beam.E"]'), /beam\.E: must be a finite number/);
    assert.ok(await page.isVisible('[data-role="stale"]'), "the figures say they are old");
    await page.close();
  });

  // -- links and imports that broke the widget
  for (const bad of [{ sensors: 5 }, { sensors: [null] }, { actuators: 5 }]) {
    await test(`a link with ${JSON.stringify(bad)} gives the core's message and a live widget on the preset`, async () => {
      const hash = `#scenario=${encodeURIComponent(JSON.stringify(bad))}`;
      const page = await newPage(`${base}${hash}`);
      const field = Object.keys(bad)[0];
      assert.match(await page.textContent('[data-role="banner"]'), new RegExp(`refused: ${field}(\\[0\\])?: must be`));
      assert.equal((await tableLambdas(page)).length, 6, "the preset is computed");
      assert.ok(await page.isVisible('[data-path="beam.l"]'), "the controls are there");
      assert.equal(await page.evaluate(() => location.hash), hash, "the link is not overwritten");
      await page.close();
    });
  }

  await test("an imported file of the wrong shape gives the core's message and keeps the widget alive", async () => {
    const page = await newPage();
    await importJson(page, { sensors: 5 });
    await page.waitForFunction(() => /refused: sensors: must be/.test(document.querySelector('[data-role="banner"]').textContent));
    await ready(page);
    assert.equal((await tableLambdas(page)).length, 6);
    await fill(page, "modes", 3);
    await ready(page);
    assert.equal((await tableLambdas(page)).length, 3, "the controls still work");
    await page.close();
  });

  await test("a garbage link keeps its message and its hash; a bad hash pasted later is reported", async () => {
    const page = await newPage(`${base}#scenario=%7B%22modes%22%3A`);
    await page.waitForTimeout(800);
    assert.match(await page.textContent('[data-role="banner"]'), /not valid JSON.*could not be read/);
    assert.equal(await page.evaluate(() => location.hash), "#scenario=%7B%22modes%22%3A");
    await fill(page, "modes", 4);
    await ready(page);
    assert.equal(await page.textContent('[data-role="banner"]'), "", "the user acted");
    await page.evaluate(() => (location.hash = "#scenario=%7Bbroken"));
    await page.waitForFunction(() => /ignored/.test(document.querySelector('[data-role="banner"]').textContent));
    await page.close();
  });

  await test("unknown fields are refused at every level, with a way to remove them", async () => {
    const page = await newPage();
    await importJson(page, { beam: { length: 3 } });
    await ready(page, ["refused"]);
    assert.match(await page.textContent('[data-role="banner"]'), /beam\.length: unknown field/);
    await page.click('[data-role="remove-unknown"]');
    await ready(page);
    assert.equal(await page.evaluate(() => "length" in document.querySelector(".bo-widget").beamObserver.getScenario().beam), false);
    await importJson(page, { extra: 1, modes: 3 });
    await ready(page, ["refused"]);
    assert.match(await page.textContent('[data-role="banner"]'), /extra: unknown field/, "not dropped silently");
    await page.click('[data-role="remove-unknown"]');
    await ready(page);
    assert.equal((await tableLambdas(page)).length, 3);
    await page.close();
  });

  await test("l = 1e40 shows the core's message, never a bare trap", async () => {
    const page = await newPage();
    await fill(page, "beam.l", "1e40");
    await page.waitForFunction(() => ["ready", "refused"].includes(document.querySelector(".bo-widget").dataset.state) && !/computing/.test(document.querySelector('[data-role="status"]').textContent));
    const text = await widget(page).textContent();
    assert.doesNotMatch(text, /unreachable|RuntimeError|capacity overflow/);
    if ((await widget(page).getAttribute("data-state")) === "refused") assert.match(text, /(beam|observer)[.a-z]*: /);
    await page.close();
  });

  // -- controls and keyboard
  await test("N above 400: the message at the field edited, in view, and a switch for the simulation", async () => {
    const page = await newPage();
    await fill(page, "modes", 500);
    await ready(page, ["refused"]);
    const own = page.locator('[data-error-for="modes"]');
    assert.match(await own.textContent(), /at most 400 modes/);
    assert.ok(await own.isVisible());
    const box = await own.boundingBox();
    const viewport = page.viewportSize();
    assert.ok(box && box.y >= 0 && box.y < viewport.height, "scrolled into view");
    await page.click('[data-role="simulation-off"]');
    await page.waitForFunction(() => document.querySelectorAll('[data-role="mode-table"] tbody tr:not(.bo-spacer)').length > 0 && document.querySelector(".bo-widget").dataset.state === "ready", null, { timeout: 30000 });
    assert.equal(await page.isChecked('[data-role="simulation-toggle"]'), false);
    await page.close();
  });

  await test("the focus stays on the control used, or moves to the one that replaced it", async () => {
    const page = await newPage();
    const focused = () => page.evaluate(() => {
      const a = document.activeElement;
      return a === document.body ? "body" : a.dataset.focus || a.dataset.mode || a.tagName;
    });
    await page.click('[data-role="add-strain"]');
    await ready(page);
    assert.equal(await focused(), "sensors[1].at", "the new gauge's position");
    await page.focus('[data-role="preset"]');
    await page.selectOption('[data-role="preset"]', "heavy");
    await ready(page);
    assert.equal(await focused(), "preset");
    // the sections that start closed, opened
    await page.evaluate(() => document.querySelectorAll("details[data-section]").forEach((d) => (d.open = true)));
    await page.click('[data-role="kalman-toggle"]');
    await ready(page);
    assert.equal(await focused(), "kalman-toggle");
    await page.selectOption('[data-role="input.force.kind"]', "step");
    await ready(page);
    assert.equal(await focused(), "input.force.kind");
    await page.click('input[data-mode="2"]');
    assert.equal(await focused(), "2");
    await page.close();
  });

  await test("numbers are readable in their fields and arrow keys step them sensibly", async () => {
    const page = await newPage();
    assert.equal(await page.inputValue('[data-path="beam.E"]'), "7.1e10");
    assert.equal(await page.inputValue('[data-path="beam.I"]'), "1.6875e-10");
    await page.focus('[data-path="beam.I"]');
    await page.keyboard.press("ArrowUp");
    assert.equal(await page.inputValue('[data-path="beam.I"]'), "1.7875e-10");
    await page.focus('[data-path="beam.m"]');
    await page.keyboard.press("ArrowDown");
    assert.equal(await page.inputValue('[data-path="beam.m"]'), "0.044", "one unit of the second digit");
    for (let i = 0; i < 60; i++) await page.keyboard.press("ArrowDown");
    assert.ok(Number(await page.inputValue('[data-path="beam.m"]')) > 0, "a relative step never crosses zero");
    await page.focus('[data-path="modes"]');
    await page.keyboard.press("ArrowUp");
    assert.equal(await page.inputValue('[data-path="modes"]'), "7");
    for (let i = 0; i < 10; i++) await page.keyboard.press("ArrowDown");
    assert.equal(await page.inputValue('[data-path="modes"]'), "1", "not below its minimum");
    const width = await page.locator('[data-path="beam.E"]').evaluate((e) => e.scrollWidth <= e.clientWidth + 1);
    assert.ok(width, "the value fits its field");
    await page.close();
  });

  await test("every mode has its checkbox, and none selected says so", async () => {
    const page = await newPage();
    await fill(page, "modes", 30);
    await page.waitForFunction(() => document.querySelectorAll("input[data-mode]").length === 30);
    for (const j of [1, 2, 3]) await page.click(`input[data-mode="${j}"]`);
    assert.equal(await page.locator("input[data-mode]:checked").count(), 0, "nothing re-checked");
    assert.equal(await state(page, "shapes"), "empty");
    assert.match(await reason(page, "shapes"), /no mode selected/);
    await page.click('input[data-mode="30"]');
    assert.equal(await state(page, "shapes"), "drawn");
    await page.close();
  });

  await test("the preset menu shows the active preset, or custom", async () => {
    const page = await newPage();
    assert.equal(await page.inputValue('[data-role="preset"]'), "paper");
    await page.selectOption('[data-role="preset"]', "half");
    await ready(page);
    assert.equal(await page.inputValue('[data-role="preset"]'), "half");
    await fill(page, "beam.m", 0.05);
    await ready(page);
    assert.equal(await page.inputValue('[data-role="preset"]'), "custom");
    await page.close();
  });

  await test("accessible names, linked errors, one announcement per computation, text alternatives, a main landmark", async () => {
    const page = await newPage();
    const names = await page.$$eval(".bo-controls input, .bo-controls select, .bo-controls button, .bo-tools button", (els) => els.filter((e) => e.type !== "file").map((e) => e.getAttribute("aria-label") || (e.labels && e.labels[0] && e.labels[0].textContent) || e.textContent));
    for (const name of names) assert.ok(name && name.trim().length > 3, `a control named only ${JSON.stringify(name)}`);
    assert.ok(names.includes("remove sensor 1"));
    assert.ok(names.includes("gain γ of sensor 1"));
    assert.ok(names.includes("shaker position (m)"));
    const described = await page.$eval('[data-path="beam.l0"]', (e) => Boolean(document.getElementById(e.getAttribute("aria-describedby"))));
    assert.ok(described, "the field is linked to its error slot");
    const announcements = await page.evaluate(async () => {
      const region = document.querySelector('[data-role="announce"]');
      let count = 0;
      new MutationObserver(() => count++).observe(region, { childList: true, characterData: true, subtree: true });
      const input = document.querySelector('[data-path="observer.gamma[0]"]');
      input.value = "30";
      input.dispatchEvent(new Event("input", { bubbles: true }));
      await new Promise((r) => setTimeout(r, 1500));
      return count;
    });
    assert.equal(announcements, 1, "one announcement, not one per status tick");
    const alternatives = await page.$$eval(".bo-plot canvas", (cs) => cs.map((c) => (document.getElementById(c.getAttribute("aria-describedby")) || {}).textContent || ""));
    alternatives.forEach((text, i) => assert.ok(text.length > 20, `figure ${i} has no text alternative`));
    const fig1 = await page.$eval('[data-role="error"] canvas', (c) => document.getElementById(c.getAttribute("aria-describedby")).textContent);
    assert.match(fig1, /J/, "Fig. 1's alternative has its numbers");
    assert.match(alternatives[0], /shaker .* at l₀ = 1\.4 m/, "the configuration's says where everything is");
    assert.equal(await page.locator("main").count(), 1);
    await page.close();
  });

  // -- layout
  for (const [width, label] of [[390, "a 390 px phone"], [600, "a 600 px embed"], [320, "a 320 px container"]]) {
    await test(`the widget fits ${label}: no overflow, results before the controls, the table scrolls visibly`, async () => {
      const page = await newPage(base, { width, height: 900 });
      const overflow = await page.evaluate(() => {
        const w = document.querySelector(".bo-widget");
        return { widget: w.scrollWidth - w.clientWidth, page: document.documentElement.scrollWidth - document.documentElement.clientWidth };
      });
      assert.ok(overflow.widget <= 1 && overflow.page <= 1, `overflow ${JSON.stringify(overflow)}`);
      const [results, controls] = await page.$$eval(".bo-results, .bo-controls", (els) => els.map((e) => e.getBoundingClientRect().top));
      assert.ok(results < controls, "the results come first");
      const cut = await page.$$eval(".bo-plot canvas", (cs) => cs.filter((c) => c.getBoundingClientRect().right > document.documentElement.clientWidth + 1).length);
      assert.equal(cut, 0, "no figure is cut");
      if (width < 500) {
        assert.ok(await page.isVisible(".bo-scroll-cue"), "the table says it scrolls");
      }
      await page.screenshot({ path: `${artifacts}width-${width}.png`, fullPage: true });
      await page.close();
    });
  }

  await test("legends sit above the frame, the eigenvalue legend shows dashes, one notation per axis", async () => {
    const page = await newPage();
    const checks = await page.evaluate(() => {
      const w = document.querySelector(".bo-widget").beamObserver;
      return w.plots.filter((p) => p.data).map((p) => {
        const { frame, legend } = p.scales();
        return { title: p.options.title, ok: frame.top >= 24 + legend.height, markers: legend.rows.flat().map((e) => e.marker) };
      });
    });
    for (const c of checks) assert.ok(c.ok, `${c.title}: the legend overlaps the frame`);
    assert.deepEqual(checks.find((c) => c.title.startsWith("Eigenvalues")).markers, ["circle", "dash", null]);
    const labels = await page.evaluate(() => {
      const svg = document.querySelector(".bo-widget").beamObserver.figure("eigenvalues").plot.toSvg();
      const doc = new DOMParser().parseFromString(svg, "image/svg+xml");
      return [...doc.querySelectorAll('text[text-anchor="end"]')].map((t) => t.textContent);
    });
    assert.ok(labels.length >= 3 && labels.every((t) => /^10/.test(t)), `log ticks in one notation: ${labels}`);
    await page.close();
  });

  // -- large models
  await test("N = 2000 without simulation: the mode table holds a window of rows, rendered where it is scrolled, and every figure is drawn", async () => {
    // what keeps the page responsive at N = 2000 (the longest main-thread
    // task is measured in benches/page.mjs, not asserted here): the table
    // holds 40 rows of 2000 whatever is scrolled, the figures are drawn
    const page = await newPage();
    await page.click('[data-role="simulation-toggle"]');
    await ready(page);
    await fill(page, "modes", 2000);
    await page.waitForFunction(() => document.querySelector('[data-role="summary"]').textContent.includes("of 4000"), null, { timeout: 60000 });
    await ready(page);
    for (const gamma of [4, 5, 6]) {
      await fill(page, "observer.gamma[0]", gamma);
      await ready(page);
    }
    const rows = () => page.$$eval('[data-role="mode-table"] tr[data-mode]', (r) => r.map((row) => Number(row.dataset.mode)));
    const top = await rows();
    assert.deepEqual(top, Array.from({ length: 40 }, (_, j) => j + 1), "the first 40 modes at the top");
    await page.locator(".bo-table-wrap").evaluate((e) => (e.scrollTop = 20000));
    await page.waitForTimeout(300);
    const shown = await rows();
    assert.equal(shown.length, 40, "40 rows of 2000 in the document");
    assert.ok(shown.some((j) => j > 900) && !shown.includes(1), `the table renders where it is scrolled: ${shown[0]}..${shown[shown.length - 1]}`);
    assert.ok(shown.every((j, i) => i === 0 || j === shown[i - 1] + 1), "consecutive modes");
    const eig = await page.evaluate(() => document.querySelector(".bo-widget").beamObserver.figure("eigenvalues").plot.data.series.reduce((n, s) => n + (s.x ? s.x.length : 0), 0));
    assert.ok(eig >= 2000, `the eigenvalue figure holds every mode (${eig})`);
    await page.close();
  });

  await test("a long computation shows its progress in percent, and the figures stay usable", async () => {
    const page = await newPage();
    await fill(page, "simulation.samples", 200001);
    await fill(page, "simulation.plant_modes", 60);
    await page.waitForFunction(() => / \d+ %/.test(document.querySelector('[data-role="status"]').textContent), null, { timeout: 30000 });
    // meanwhile the figures answer
    await page.click('input[data-mode="3"]');
    assert.equal(await page.locator('input[data-mode="3"]').isChecked(), false);
    await ready(page);
    await page.close();
  });

  // -- what teachers and researchers asked for
  await test("zoom and pan on a plot, double-click resets, a log/linear toggle", async () => {
    const page = await newPage();
    const canvas = page.locator('[data-role="error"] canvas');
    await canvas.focus();
    const box = await canvas.boundingBox();
    await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
    await page.mouse.wheel(0, -300);
    const view = () => page.evaluate(() => document.querySelector(".bo-widget").beamObserver.figure("error").plot.view);
    const zoomed = await view();
    assert.ok(zoomed && zoomed.x[1] - zoomed.x[0] < 20, `zoomed in: ${JSON.stringify(zoomed)}`);
    await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
    await page.mouse.down();
    await page.mouse.move(box.x + box.width / 2 - 100, box.y + box.height / 2, { steps: 5 });
    await page.mouse.up();
    const panned = await view();
    assert.ok(panned.x[0] > zoomed.x[0], "panned right in time");
    await canvas.dblclick();
    assert.equal(await view(), null, "reset");
    await page.click('[data-role="error"] .bo-plot-tools button:has-text("linear y")');
    assert.equal(await page.evaluate(() => document.querySelector(".bo-widget").beamObserver.figure("error").plot.scale("y")), "linear");
    await page.close();
  });

  await test("one figure exports as PNG (at 3x, the chosen scale) and SVG, named after the widget; Figures PNG is one sheet of the figures shown; modes and eigenvalues as CSV", async () => {
    const page = await newPage();
    const fs = await import("node:fs/promises");
    const saved = async (click) => {
      const download = page.waitForEvent("download");
      await click();
      return download;
    };
    // a PNG's width and height from its IHDR chunk
    const size = async (d) => {
      const bytes = await fs.readFile(await d.path());
      return [bytes.readUInt32BE(16), bytes.readUInt32BE(20)];
    };
    const css = await page.evaluate(() => {
      const p = document.querySelector(".bo-widget").beamObserver.figure("error").plot;
      return [p.width, p.options.height];
    });
    const png = await saved(() => page.click('[data-role="error"] .bo-plot-tools button:has-text("PNG")'));
    assert.equal(png.suggestedFilename(), "beam-observer-error.png");
    assert.deepEqual(await size(png), css.map((v) => Math.round(3 * v)), "3 pixels per CSS pixel by default");
    await page.selectOption('[data-role="png-scale"]', "2");
    const png2 = await saved(() => page.click('[data-role="error"] .bo-plot-tools button:has-text("PNG")'));
    assert.deepEqual(await size(png2), css.map((v) => Math.round(2 * v)), "the scale chosen");
    const svg = await saved(() => page.click('[data-role="error"] .bo-plot-tools button:has-text("SVG")'));
    assert.equal(svg.suggestedFilename(), "beam-observer-error.svg");
    const text = await fs.readFile(await svg.path(), "utf8");
    assert.match(text, /^<svg [^>]*xmlns="http:\/\/www\.w3\.org\/2000\/svg"/);
    assert.match(text, /Observation error/);
    const names = [];
    page.on("download", (d) => names.push(d.suggestedFilename()));
    const expected = await page.evaluate(async () => {
      const w = document.querySelector(".bo-widget").beamObserver;
      const { sheetLayout } = await import("/www/sheet.js");
      const shown = w.plots.filter((p) => p.shown);
      const l = sheetLayout(shown.map((p) => p.options.height));
      return { shown: shown.length, size: [l.width, l.height] };
    });
    assert.equal(expected.shown, 11, "Fig. 1, the loop's two (the open loop), the modes' errors, the shapes, the beam, the Bode figure's two plots, the eigenvalues, the sweep and the map");
    const sheet = await saved(() => page.click('[data-role="export-png"]'));
    await page.waitForTimeout(500);
    assert.deepEqual(names, ["beam-observer-figures.png"], "one sheet, one download");
    assert.deepEqual(await size(sheet), expected.size.map((v) => Math.round(2 * v)), "every figure shown, at the chosen scale");
    const modes = await saved(() => page.click('[data-role="export-modes"]'));
    const table = (await fs.readFile(await modes.path(), "utf8")).split("\r\n");
    assert.match(table[0], /^# beam-observer modes; scenario: \{/);
    assert.equal(table[1].split(",")[1], "lambda_1_per_s2");
    assert.ok(Math.abs(Number(table[2].split(",")[1]) - PAPER[0]) < 1e-3, table[2]);
    const eig = await saved(() => page.click('[data-role="export-eigenvalues"]'));
    const rows = (await fs.readFile(await eig.path(), "utf8")).trimEnd().split("\r\n");
    assert.equal(rows.length, 2 + 6 + 12, "header, names, 6 eigenvalues and 12 error eigenvalues");
    await page.close();
    const embed = await newPage(`${base}tests/e2e/embed.html`);
    await embed.waitForFunction(() => [...document.querySelectorAll(".bo-widget")].every((w) => w.dataset.state === "ready"));
    const prefixes = await embed.$$eval(".bo-widget", (ws) => ws.map((w) => w.beamObserver.name));
    assert.equal(new Set(prefixes).size, 2, `two widgets, two names: ${prefixes}`);
    await embed.close();
  });

  await test("the placement map has a colour bar and places a sensor from the keyboard", async () => {
    const page = await newPage();
    const bar = await page.evaluate(() => Boolean(document.querySelector(".bo-widget").beamObserver.figure("placement").plot.data.heat.scale));
    assert.ok(bar, "a colour bar");
    const svg = await page.evaluate(() => document.querySelector(".bo-widget").beamObserver.figure("placement").plot.toSvg());
    assert.match(svg, />margin</);
    await page.focus('[data-role="placement"] canvas');
    for (let i = 0; i < 5; i++) await page.keyboard.press("ArrowRight");
    assert.match(await page.textContent('[data-role="placement"] .bo-readout'), /cursor at x = /);
    await page.keyboard.press("Enter");
    await page.waitForFunction(() => document.querySelectorAll("[data-sensor]").length === 2);
    await ready(page);
    await page.close();
  });

  await test("undo the last change, and reset to the starting scenario", async () => {
    const page = await newPage();
    await fill(page, "beam.m", 0.07);
    await ready(page);
    await page.click('[data-role="undo"]');
    await ready(page);
    assert.equal(await page.inputValue('[data-path="beam.m"]'), "0.045");
    await fill(page, "modes", 3);
    await ready(page);
    await page.click('[data-role="reset"]');
    await ready(page);
    assert.equal(await page.inputValue('[data-path="modes"]'), "6");
    await page.close();
  });

  await test("hover read-outs carry units", async () => {
    const page = await newPage();
    const box = await page.locator('[data-role="error"] canvas').boundingBox();
    await page.mouse.move(box.x + box.width * 0.4, box.y + box.height * 0.6);
    assert.match(await page.textContent('[data-role="error"] .bo-readout'), /t = [-\d.e]+ s, (‖e‖²|V) = [-\d.e]+ J/);
    await page.close();
  });

  await test("the series CSV carries its scenario", async () => {
    const page = await newPage();
    const download = page.waitForEvent("download");
    await page.click('[data-role="export-csv"]');
    const text = await (await import("node:fs/promises")).readFile(await (await download).path(), "utf8");
    const first = text.split("\r\n")[0];
    assert.match(first, /^# beam-observer series; scenario: \{/);
    assert.equal(JSON.parse(first.replace(/^# beam-observer series; scenario: /, "")).beam.l0, 1.4);
    await page.close();
  });

  await test("on first load, Fig. 1 says why the error barely decays, with the best gain right there", async () => {
    const page = await newPage();
    const why = page.locator('[data-role="error"] [data-role="why"]');
    assert.match(await why.textContent(), /Mode 4 decays slowest, at 1\.29625e-7 1\/s \(the weak-gain estimate Σₛ γₛ c²ₛⱼ \/ \(2λⱼ\) gives 1\.29625e-7 1\/s\); the sensors see it with margin 0\.0442555; sensor 1 at x = 1\.4 m is 6\.61413 mm from a node of mode 4\./);
    assert.match(await why.textContent(), /6\.61413 mm from a node of mode 4/);
    assert.ok(await page.isVisible('[data-role="error"] [data-role="use-best-gamma"]'));
    await page.close();
  });
}
