// Damping and the frequency domain in the page (issue 21): the Bode figure
// of the paper preset shows where the 6-mode model stops being the beam,
// its antiresonances are the beam pinned at l0 (a 50-digit computation),
// the pair picker changes pair and unit, feedback adds the loop's response;
// alpha and beta give every mode its zeta_j, and zeta_1 typed sets them.

import assert from "node:assert/strict";
import { readFileSync } from "node:fs";

const REFERENCE = JSON.parse(readFileSync(new URL("../fixtures/frequency-reference.json", import.meta.url), "utf8"));

export async function frequencyTests({ test, newPage, ready, artifacts, fill }) {
  const analysis = (page, pick) => page.evaluate(pick, null);
  const text = (page) => page.textContent('[data-role="bode-text"]');
  const version = (page) => page.getAttribute('[data-role="bode"] .bo-plot', "data-version");
  const redrawn = async (page, before) => {
    await page.waitForFunction((v) => document.querySelector('[data-role="bode"] .bo-plot').dataset.version !== v, before);
    await ready(page);
  };

  await test("the Bode figure: the beam beside the 6-mode model, parting at mode 7; its antiresonances are the beam pinned at l0", async () => {
    const page = await newPage();
    for (const name of ["bode-magnitude", "bode-phase"]) assert.equal(await page.getAttribute(`[data-role="bode"] figure:has(canvas[aria-label^="Frequency response: ${name.slice(5)}"])`, "data-state"), "drawn", name);
    const f = await analysis(page, () => {
      const a = document.querySelector(".bo-widget").beamObserver.analysis;
      return { omega: [a.frequency.omega[0], a.frequency.omega.at(-1)], zeros: a.frequency.zeros[0][0], poles: a.frequency.poles };
    });
    assert.deepEqual(f.omega, [1, 1e4], "the contract's default range for the paper");
    const pinned = REFERENCE.pinned_at_l0;
    const below = f.zeros.filter((z) => z < 2000);
    assert.equal(below.length, pinned.length);
    below.forEach((z, k) => assert.ok(Math.abs(z - pinned[k]) / pinned[k] < 1e-11, `zero ${k}: ${z} vs ${pinned[k]}`));
    // mode 7's frequency from the table at N = 7 is the one the text names
    const before = await version(page);
    await fill(page, "modes", 7);
    await redrawn(page, before);
    const lambda7 = Number(await page.textContent('[data-role="mode-table"] tr[data-mode="7"] td[data-col="lambda"]'));
    assert.match(await text(page), /7-mode model 7 of them\. The first it leaves out is mode 8/);
    const again = await version(page);
    await fill(page, "modes", 6);
    await redrawn(page, again);
    const said = Number((await text(page)).match(/leaves out is mode 7 at ([0-9.]+) rad\/s/)[1]);
    assert.ok(Math.abs(said - Math.sqrt(lambda7)) / said < 1e-5, `${said} vs sqrt(${lambda7})`);
    assert.equal(f.poles.length, Number((await text(page)).match(/the beam has (\d+) resonances/)[1]));
    await page.locator('[data-role="bode"]').screenshot({ path: `${artifacts}bode-paper.png` });
    await page.close();
  });

  await test("the pair picker changes pair and unit; with feedback the loop's response joins", async () => {
    const page = await newPage();
    await page.click('[data-role="add-strain"]');
    await ready(page);
    const options = await page.$$eval('[data-role="bode-sensor"] option', (o) => o.map((x) => x.textContent));
    assert.equal(options.length, 2);
    assert.equal(options[0], "1. displacement at 1.4 m");
    assert.match(options[1], /^2\. strain gauge at [0-9.]+ m$/);
    const before = await version(page);
    await page.selectOption('[data-role="bode-sensor"]', "1");
    await page.waitForFunction((v) => document.querySelector('[data-role="bode"] .bo-plot').dataset.version !== v, before);
    assert.match(await text(page), /^From the shaker force u₀ to the strain gauge at/);
    assert.match(await page.getAttribute('[data-role="bode"] canvas', "aria-label"), /magnitude/);
    assert.doesNotMatch(await text(page), /With feedback/);
    await page.selectOption('[data-role="control-kind"]', "lqr");
    await ready(page);
    await page.waitForFunction(() => /With feedback/.test(document.querySelector('[data-role="bode-text"]').textContent));
    assert.equal(await page.inputValue('[data-role="bode-sensor"]'), "1", "the pair chosen stays");
    const loop = await analysis(page, () => document.querySelector(".bo-widget").beamObserver.analysis.frequency.closed_loop.length);
    assert.equal(loop, 2, "the loop's response for both sensors");
    await page.close();
  });

  await test("alpha and beta give each mode zeta_j = (alpha/omega_j + beta omega_j)/2; zeta_1 typed sets them; a negative one is refused by name", async () => {
    const page = await newPage();
    await fill(page, "beam.damping.alpha", 0.5);
    await ready(page);
    await page.waitForFunction(() => document.querySelector('[data-role="mode-table"] tr[data-mode="1"]').textContent.includes("0.0"));
    const rows = async () => page.$$eval('[data-role="mode-table"] tbody tr[data-mode]', (trs) => trs.map((tr) => {
      const cells = [...tr.querySelectorAll("td")].map((td) => td.textContent);
      return { lambda: Number(tr.querySelector('td[data-col="lambda"]').textContent), zeta: Number(cells[cells.length - 2]) };
    }));
    for (const { lambda, zeta } of await rows()) {
      const want = 0.5 / Math.sqrt(lambda) / 2;
      assert.ok(Math.abs(zeta - want) / want < 1e-5, `lambda ${lambda}: zeta ${zeta} vs ${want}`);
    }
    // zeta_1 = 0.01 typed: alpha and beta scaled together (beta was 0: it stays 0)
    await page.fill('[data-role="zeta1"]', "0.01");
    await page.press('[data-role="zeta1"]', "Enter");
    await ready(page);
    await page.waitForFunction(() => Number(document.querySelector('[data-path="beam.damping.alpha"]').value) > 0.5);
    await ready(page);
    const [first] = await rows();
    assert.ok(Math.abs(first.zeta - 0.01) < 1e-6, `zeta_1 = ${first.zeta}`);
    assert.equal(await page.inputValue('[data-role="zeta1"]'), "0.01");
    // the damped beam's response has finite peaks: its largest |H| is finite and the figure says nothing is wrong
    const peak = await analysis(page, () => {
      const r = document.querySelector(".bo-widget").beamObserver.analysis.frequency.exact[0][0];
      return Math.max(...r.re.map((re, k) => Math.hypot(re, r.im[k])));
    });
    assert.ok(Number.isFinite(peak) && peak > 0);
    await page.locator('[data-section="beam"]').screenshot({ path: `${artifacts}damping-fields.png` });
    await fill(page, "beam.damping.beta", -1);
    await page.waitForFunction(() => document.querySelector('[data-error-for="beam.damping.beta"]').textContent.length > 0);
    assert.match(await page.textContent('[data-error-for="beam.damping.beta"]'), /^beam\.damping\.beta: /);
    assert.equal(await page.getAttribute(".bo-widget", "data-current"), "false", "the figures are marked old");
    await page.close();
  });
}
