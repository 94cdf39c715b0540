// Observer-based feedback in the page (issue 14): a student switches the
// feedback on and sees the beam calm down, drops observer modes and sees
// spillover destabilise the loop, moves the LQR's weights, writes a gain of
// their own; the figures always show the current loop or say why not.

import assert from "node:assert/strict";

export async function controlTests({ test, newPage, ready, artifacts, fill, base }) {
  const figure = (page, role) => page.locator(`[data-role="${role}"] .bo-plot`).first();
  const verdict = (page) => page.textContent('[data-role="control-verdict"]');
  const analysis = (page, pick) => page.evaluate(pick, null);
  const preset = async (page, id) => {
    await page.selectOption('[data-role="preset"]', id);
    await page.waitForFunction(() => document.querySelector(".bo-widget").dataset.state !== "ready");
    await ready(page);
  };

  await test("feedback on: the verdict, the loop's eigenvalues and the beam calming down", async () => {
    const page = await newPage();
    assert.equal(await page.isVisible('[data-role="closed-loop"]'), true, "shown while the feedback is off: the open loop");
    assert.match(await verdict(page), /^Open loop: feedback is off/);
    await preset(page, "feedback");
    assert.match(await verdict(page), /^Stable: every one of the loop's 24 eigenvalues has Re < 0/);
    for (const role of ["closed-loop", "control-energy"]) assert.equal(await figure(page, role).getAttribute("data-state"), "drawn", role);
    const [last, open] = await analysis(page, () => {
      const s = document.querySelector(".bo-widget").beamObserver.analysis.simulation;
      return [s.energy[s.energy.length - 1], s.open_loop_energy[s.open_loop_energy.length - 1]];
    });
    assert.ok(last < 0.2 * open, `the energy ends at ${last}, without feedback at ${open}`);
    assert.equal(await page.inputValue('[data-role="control-kind"]'), "lqr");
    await page.locator('[data-role="closed-loop"]').screenshot({ path: `${artifacts}control-feedback.png` });
    await page.close();
  });

  await test("dropping observer modes lets spillover destabilise the loop, and the verdict names the modes", async () => {
    const page = await newPage();
    await preset(page, "spillover_stable");
    assert.match(await verdict(page), /^Stable/);
    assert.match(await verdict(page), /modes 5–12, which the observer does not model, all stay in the left half plane/);
    await fill(page, "modes", 2);
    await page.waitForFunction(() => /Unstable/.test(document.querySelector('[data-role="control-verdict"]').textContent));
    await ready(page);
    const text = await verdict(page);
    const spilled = await analysis(page, () => document.querySelector(".bo-widget").beamObserver.analysis.control.spillover_modes.map((m) => m.mode));
    assert.ok(spilled.length > 0 && spilled.every((m) => m > 2), String(spilled));
    assert.ok(text.includes(spilled.length > 1 ? `modes ${spilled.slice(0, -1).join(", ")} and ${spilled[spilled.length - 1]}` : `mode ${spilled[0]}`), text);
    assert.equal(await page.inputValue('[data-role="preset"]'), "spillover_unstable", "the same scenario as the preset");
    const [last, first] = await analysis(page, () => {
      const s = document.querySelector(".bo-widget").beamObserver.analysis.simulation;
      return [s.energy[s.energy.length - 1], s.energy[0]];
    });
    assert.ok(last > 10 * first, "the unstable loop's energy grows in the figure's data");
    // the spillover modes are seen right of the imaginary axis: their red dots stand clear of the
    // column where the axis and the open loop's dashes are (a linear Re axis spanning the damped
    // modes put them within a pixel of it)
    const gap = () => page.evaluate(() => {
      const canvas = document.querySelector('[data-role="closed-loop"] canvas');
      const dpr = canvas.width / canvas.clientWidth;
      const { data, width, height } = canvas.getContext("2d").getImageData(0, 0, canvas.width, canvas.height);
      const grey = new Array(width).fill(0);
      let red = Infinity;
      for (let y = Math.round(60 * dpr); y < height - Math.round(42 * dpr); y++) {
        for (let x = Math.round(64 * dpr); x < width; x++) {
          const [r, g, b] = data.subarray(4 * (y * width + x), 4 * (y * width + x) + 3);
          if (Math.abs(r - g) < 6 && Math.abs(g - b) < 6 && r >= 110 && r <= 170) grey[x]++;
          if (r > 180 && g < 130 && b < 60) red = Math.min(red, x);
        }
      }
      return (red - grey.indexOf(Math.max(...grey))) / dpr;
    });
    const clear = await gap();
    assert.ok(clear > 6, `the leftmost spillover dot starts ${clear} px right of the axis`);
    assert.doesNotMatch(await verdict(page), /outside the view/, "the signed log axis spans every eigenvalue");
    await page.locator('[data-role="closed-loop"]').screenshot({ path: `${artifacts}control-spillover.png` });
    await page.click('[data-role="closed-loop"] button:has-text("linear x")');
    await page.waitForFunction(() => /outside the view/.test(document.querySelector('[data-role="control-verdict"]').textContent));
    assert.ok((await gap()) < clear, "the linear axis squeezes them to the axis");
    await page.click('[data-role="closed-loop"] button:has-text("signed log x")');
    assert.doesNotMatch(await verdict(page), /outside the view/);
    await page.close();
  });

  await test("the LQR's log slider sets its weight, the field follows, the gain is recomputed", async () => {
    const page = await newPage();
    await page.selectOption('[data-role="control-kind"]', "lqr");
    await ready(page);
    const before = await analysis(page, () => document.querySelector(".bo-widget").beamObserver.analysis.control.K[0][0]);
    await page.locator('input[data-log-path="control.state_weight"]').fill("2");
    await page.waitForFunction(() => document.querySelector('[data-path="control.state_weight"]').value === "100");
    await ready(page);
    const [after, weight] = await analysis(page, () => {
      const w = document.querySelector(".bo-widget").beamObserver;
      return [w.analysis.control.K[0][0], w.getScenario().control.state_weight];
    });
    assert.equal(weight, 100);
    assert.notEqual(after, before);
    // typing in the field moves the slider
    await fill(page, "control.state_weight", "1e-4");
    await page.waitForFunction(() => document.querySelector('input[data-log-path="control.state_weight"]').value === "-4");
    await page.close();
  });

  await test("an own gain starts from the LQR's K; a K of the wrong shape is refused naming control.K and the figures say they are old", async () => {
    const page = await newPage();
    await preset(page, "feedback");
    const k = await analysis(page, () => document.querySelector(".bo-widget").beamObserver.analysis.control.K);
    await page.selectOption('[data-role="control-kind"]', "gain");
    await ready(page);
    const given = JSON.parse(await page.inputValue("textarea[data-gain]"));
    assert.equal(given.length, k.length);
    given[0].forEach((v, j) => assert.ok(Math.abs(v - k[0][j]) <= 1e-5 * Math.abs(k[0][j]), `K[0][${j}]`));
    assert.match(await verdict(page), /K is the gain given/);
    assert.match(await verdict(page), /^Stable/, "the LQR's own gain, rounded, still stabilises");
    await page.locator("textarea[data-gain]").fill("[[1, 2]]");
    await ready(page, ["refused"]);
    assert.match(await page.textContent('[data-error-for="control.K[0]"], [data-error-for="control.K"]'), /control\.K/);
    assert.ok(await page.isVisible('[data-role="stale"]'));
    await page.locator("textarea[data-gain]").fill("[[1, 2");
    await page.waitForFunction(() => /JSON list/.test(document.querySelector('[data-error-for="control.K"]').textContent));
    // N changes: the gain is reshaped (kept where it exists), not refused
    await page.locator("textarea[data-gain]").fill(JSON.stringify(given));
    await ready(page);
    await fill(page, "modes", 4);
    await ready(page);
    const reshaped = await analysis(page, () => document.querySelector(".bo-widget").beamObserver.getScenario().control.K);
    assert.deepEqual(reshaped.map((r) => r.length), [8]);
    assert.deepEqual(reshaped[0], given[0].slice(0, 8));
    await page.close();
  });

  await test("a plant of 1200 modes with feedback: hundreds of spillover modes summarised, the worst named, the figure thinned", async () => {
    const scenario = {
      modes: 2, actuators: [{ kind: "piezo_patch", from: 0.2, to: 0.9 }], input: { torques: [{ kind: "zero" }] }, observer: { gamma: [3e5] },
      control: { kind: "lqr", state_weight: 1e4, input_weight: 1e-4 }, simulation: { plant_modes: 1200, horizon: 0.01, samples: 101 },
    };
    const page = await newPage(`${base}#scenario=${encodeURIComponent(JSON.stringify(scenario))}`);
    const c = await analysis(page, () => document.querySelector(".bo-widget").beamObserver.analysis.control);
    assert.equal(c.closed_loop_eigenvalues.length, 2 * 1200 + 4);
    assert.ok(c.spillover_modes.length > 100, `${c.spillover_modes.length} spillover modes`);
    const worst = c.spillover_modes.reduce((a, b) => (b.shift > a.shift ? b : a));
    const text = await verdict(page);
    assert.ok(text.includes(`Spillover destabilises ${c.spillover_modes.length} plant modes (`), text);
    assert.ok(text.includes(`those that moved furthest numbered in the figure; the worst, mode ${worst.mode},`), text);
    const upper = c.closed_loop_eigenvalues.filter(([, im]) => im >= 0).length;
    const drawn = Number(/The figure draws (\d+) of the (\d+) eigenvalues/.exec(text)?.[1]);
    assert.ok(drawn >= c.spillover_modes.length && drawn < upper, `${drawn} of ${upper} drawn`);
    assert.equal(await figure(page, "closed-loop").getAttribute("data-state"), "drawn");
    await page.locator('[data-role="closed-loop"]').screenshot({ path: `${artifacts}control-1200-modes.png` });
    await page.close();
  });

  await test("a plant of 2000 modes with feedback in the page: progress, the loop's verdict while the simulation still runs, then everything", async () => {
    const scenario = {
      modes: 6, actuators: [{ kind: "piezo_patch", from: 0.2, to: 0.9 }], input: { torques: [{ kind: "zero" }] }, observer: { gamma: [3e5] },
      control: { kind: "lqr", state_weight: 1e4, input_weight: 1e-4 }, simulation: { plant_modes: 2000, horizon: 0.01, samples: 201 },
    };
    const page = await newPage();
    // the status line while it computes (a percentage once it has run 100
    // ms), and what the page shows while the loop is simulated: the loop's
    // verdict for this scenario, the simulation's figures said to be old
    const seen = page.evaluate(() => new Promise((resolve) => {
      const texts = new Set();
      const simulating = [];
      let computing = false;
      const timer = setInterval(() => {
        const state = document.querySelector(".bo-widget").dataset.state;
        texts.add(document.querySelector('[data-role="status"]').textContent);
        if (state === "computing") computing = true;
        if (state === "simulating") {
          const stale = document.querySelector('[data-role="stale"]');
          simulating.push({ verdict: document.querySelector('[data-role="control-verdict"]').textContent, note: stale.hidden ? "" : stale.textContent });
        }
        if (computing && state === "ready") {
          clearInterval(timer);
          resolve({ texts: [...texts], simulating });
        }
      }, 20);
    }));
    await page.evaluate((s) => (location.hash = `#scenario=${encodeURIComponent(JSON.stringify(s))}`), scenario);
    await page.waitForFunction(() => document.querySelector(".bo-widget").dataset.state !== "computing");
    if ((await page.evaluate(() => document.querySelector(".bo-widget").dataset.state)) === "simulating") {
      await page.screenshot({ path: `${artifacts}control-2000-modes-simulating.png` });
    }
    const { texts, simulating } = await seen;
    assert.ok(texts.some((t) => /computing… \d+ %/.test(t)), `progress shown: ${texts.slice(0, 6).join(" | ")}`);
    assert.ok(simulating.length > 0, "the loop's figures shown before the simulation ended");
    assert.match(simulating[0].verdict, /The figure draws \d+ of the 20\d\d eigenvalues/, "the verdict of this loop (2000 plant modes), not the last one");
    assert.match(simulating[0].note, /simulation's are still being computed/);
    assert.ok(texts.some((t) => /^the loop computed in \d+\.\d+ s; simulating…/.test(t)), `the status says so: ${texts.join(" | ")}`);
    await ready(page);
    const c = await analysis(page, () => document.querySelector(".bo-widget").beamObserver.analysis.control);
    assert.equal(c.closed_loop_eigenvalues.length, 2 * 2000 + 12);
    assert.match(await verdict(page), /^(Stable|Unstable|Marginal)/);
    assert.match(await verdict(page), /The figure draws \d+ of the \d+ eigenvalues/);
    assert.equal(await figure(page, "closed-loop").getAttribute("data-state"), "drawn");
    await page.close();
  });

  await test("a loop too large for double precision is refused at the field the user edited, the figures kept and marked old", async () => {
    const page = await newPage();
    await preset(page, "spillover_stable");
    await fill(page, "observer.gamma[0]", "1e20");
    await ready(page, ["refused"]);
    const slot = await page.textContent('[data-error-for="observer.gamma[0]"]');
    assert.match(slot, /^observer\.gamma: is too large for the feedback loop with unmodelled plant modes/);
    assert.match(slot, /simulation\.plant_modes = modes/, "the way out is named");
    assert.ok(await page.isVisible('[data-role="stale"]'));
    assert.equal(await figure(page, "closed-loop").getAttribute("data-state"), "drawn", "the last loop stays drawn");
    assert.match(await verdict(page), /^Stable/, "the last good verdict, not a new one");
    await page.close();
  });

  await test("feedback off shows the open loop again, and says how to switch it on", async () => {
    const page = await newPage();
    await preset(page, "feedback");
    await page.selectOption('[data-role="control-kind"]', "off");
    await ready(page);
    assert.equal(await page.isVisible('[data-role="closed-loop"]'), true);
    assert.equal(await page.isVisible('[data-role="control-energy"]'), true);
    assert.equal(await figure(page, "closed-loop").getAttribute("data-state"), "drawn");
    assert.match(await verdict(page), /^Open loop: feedback is off: switch on the LQR in Control/);
    const open = await analysis(page, () => {
      const w = document.querySelector(".bo-widget").beamObserver;
      const d = w.figure("control-energy").plot.data;
      const a = w.analysis;
      // the plant's energy at t = 0 from the initial state q = p = 0.1 (contract: every mode)
      const start = a.modes.reduce((e, m) => e + 0.5 * (m.lambda * 0.01 + 0.01), 0);
      return { series: d.series.length, first: d.series[0].y[0], start };
    });
    assert.equal(open.series, 1, "the plant's own energy alone");
    assert.ok(Math.abs(open.first - open.start) < 1e-9 * open.start, `${open.first} J = ½ Σ (λⱼ q² + p²) at t = 0, ${open.start} J`);
    await page.close();
  });
}
