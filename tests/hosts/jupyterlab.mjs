// Real JupyterLab on 127.0.0.1 (no token), a notebook run cell by cell
// through JupyterLab's own commands: the widget renders with the paper's
// eigenvalues, the summary reaches Python, a scenario set from Python
// changes the figures, the feedback set from Python shows its verdict
// (spillover names the plant modes it destabilises), and a refused
// scenario shows its message in the widget and in `error`.

import assert from "node:assert/strict";
import { mkdtempSync, writeFileSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";
import { PAPER, port as pickPort } from "../browser.mjs";
import { isLocal, start, venv } from "./servers.mjs";

const CELLS = [
  "from beam_observer import BeamObserver\nw = BeamObserver()\nw",
  "print('EIG', w.summary['eigenvalues'])",
  "w.scenario = {'modes': 3, 'simulation': {'horizon': 5, 'samples': 501}}",
  "print('COUNT', len(w.summary['eigenvalues']), w.summary['observability']['rank'])",
  "w.scenario = {'modes': 2, 'actuators': [{'kind': 'piezo_patch', 'from': 0.2, 'to': 0.9}], 'input': {'torques': [{'kind': 'zero'}]},"
    + " 'observer': {'gamma': [3e5]}, 'control': {'kind': 'lqr', 'state_weight': 1e4, 'input_weight': 1e-4}, 'simulation': {'plant_modes': 12}}",
  "w.scenario = {'beam': {'l0': 2.5}}",
  "print('ERROR', repr(w.error), w.summary['eigenvalues'])",
];

function notebook() {
  return {
    cells: CELLS.map((source) => ({ cell_type: "code", execution_count: null, metadata: {}, outputs: [], source })),
    metadata: { kernelspec: { name: "python3", display_name: "Python 3", language: "python" } },
    nbformat: 4,
    nbformat_minor: 5,
  };
}

export async function jupyterlabTests(suite, browser) {
  const dir = mkdtempSync(join(tmpdir(), "beam-observer-lab-"));
  writeFileSync(join(dir, "widget.ipynb"), JSON.stringify(notebook()));
  const port = pickPort(19000);
  const origin = `http://127.0.0.1:${port}`;
  const server = await start(`${venv}jupyter`, [
    "lab", "--no-browser", "--ServerApp.ip=127.0.0.1", `--ServerApp.port=${port}`, "--ServerApp.token=", "--ServerApp.password=",
    "--ServerApp.allow_root=True", "--LabApp.expose_app_in_browser=True", "--LabApp.extension_manager=readonly",
    `--ServerApp.root_dir=${dir}`, "--LabApp.news_url=", "--ServerApp.open_browser=False",
  ], { cwd: dir, url: `${origin}/api/status` });
  try {
    await suite.test("JupyterLab: the widget renders, summary and scenario cross between Python and the page, the feedback shows its spillover, refusals are shown", async () => {
      const outside = [];
      const page = suite.watch(await browser.newPage({ viewport: { width: 1400, height: 1600 } }), {
        // JupyterLab itself asks its server for optional things it may not have
        allowed: (text) => /\/api\/(workspaces|lab\/api\/news|settings)|Failed to load resource/.test(text),
      });
      page.on("request", (r) => {
        if (!isLocal(r.url(), origin)) outside.push(r.url());
      });
      await page.goto(`${origin}/lab/tree/widget.ipynb`);
      await page.waitForFunction(() => window.jupyterapp && window.jupyterapp.shell.currentWidget && window.jupyterapp.shell.currentWidget.sessionContext, null, { timeout: 90000 });
      await page.evaluate(async () => {
        const panel = window.jupyterapp.shell.currentWidget;
        await panel.context.ready;
        await panel.sessionContext.ready;
        const kernel = panel.sessionContext.session.kernel;
        for (let i = 0; i < 600 && kernel.status !== "idle"; i++) await new Promise((r) => setTimeout(r, 100));
      });
      const run = (i) => page.evaluate(async (index) => {
        const app = window.jupyterapp;
        const panel = app.shell.currentWidget;
        panel.content.activeCellIndex = index;
        await app.commands.execute("notebook:run-cell");
      }, i);
      const output = (i) => page.evaluate((index) => window.jupyterapp.shell.currentWidget.content.widgets[index].outputArea.node.innerText, i);
      const waitOutput = (i, pattern) => page.waitForFunction(([index, source]) => new RegExp(source).test(window.jupyterapp.shell.currentWidget.content.widgets[index].outputArea.node.innerText), [i, pattern.source], { timeout: 60000 });

      await run(0);
      const widget = page.locator(".jp-OutputArea .bo-widget").first();
      await page.waitForFunction(() => {
        const w = document.querySelector(".jp-OutputArea .bo-widget");
        return w && w.dataset.state === "ready";
      }, null, { timeout: 60000 });
      const lambdas = (await widget.locator('[data-role="mode-table"] td[data-col="lambda"]').allTextContents()).map(Number);
      assert.equal(lambdas.length, 6);
      lambdas.forEach((l, j) => assert.ok(Math.abs(l - PAPER[j]) / PAPER[j] < 1e-5, `lambda_${j + 1} = ${l}`));
      assert.equal(await widget.evaluate((w) => getComputedStyle(w.querySelector(".bo-layout")).display), "grid", "styled");
      await page.screenshot({ path: `${suite.artifacts}jupyterlab-paper.png` });

      await run(1);
      await waitOutput(1, /EIG \[/);
      const printed = JSON.parse((await output(1)).match(/EIG (\[.*\])/)[1]);
      printed.forEach((l, j) => assert.ok(Math.abs(l - PAPER[j]) / PAPER[j] < 1e-12, `Python reads lambda_${j + 1} = ${l}`));

      await run(2);
      await page.waitForFunction(() => document.querySelectorAll('.jp-OutputArea .bo-widget [data-role="mode-table"] tbody tr').length === 3, null, { timeout: 60000 });
      await page.waitForFunction(() => document.querySelector(".jp-OutputArea .bo-widget").dataset.state === "ready");
      await run(3);
      await waitOutput(3, /COUNT/);
      assert.match(await output(3), /COUNT 3 6/);

      await run(4);
      await page.waitForFunction(() => /^Unstable/.test((document.querySelector('.jp-OutputArea .bo-widget [data-role="control-verdict"]') || {}).textContent), null, { timeout: 60000 });
      assert.match(await widget.locator('[data-role="control-verdict"]').textContent(), /Spillover destabilises plant modes 4, 8 and 10 beyond the observer's N = 2/);
      assert.equal(await widget.locator('[data-role="closed-loop"] .bo-plot').getAttribute("data-state"), "drawn");
      await page.waitForFunction(() => document.querySelector(".jp-OutputArea .bo-widget").dataset.state === "ready");
      await widget.locator('[data-role="closed-loop"]').screenshot({ path: `${suite.artifacts}jupyterlab-spillover.png` });

      await run(5);
      await page.waitForFunction(() => document.querySelector(".jp-OutputArea .bo-widget").dataset.state === "refused", null, { timeout: 60000 });
      assert.match(await widget.locator('[data-error-for="beam.l0"]').textContent(), /^beam\.l0: must lie strictly between 0 and l/);
      assert.equal(await widget.locator('[data-role="mode-table"] tbody tr').count(), 2, "the last good figures stay");
      await run(6);
      await waitOutput(6, /ERROR/);
      assert.match(await output(6), /ERROR 'beam\.l0: must lie strictly between 0 and l .*' None/);
      await page.screenshot({ path: `${suite.artifacts}jupyterlab-refused.png` });
      assert.deepEqual(outside, [], "no request leaves the host");
      await page.close();
    });
  } finally {
    await server.stop();
  }
}
