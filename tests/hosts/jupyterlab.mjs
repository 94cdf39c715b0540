// Real JupyterLab on 127.0.0.1 (no token), notebooks run through
// JupyterLab's own commands, in named steps that share one server and one
// page: "Run All" on a notebook whose second cell reads `summary` right
// after the widget cell (the kernel computed it: no waiting for the
// browser); then cell by cell: the widget renders with the paper's
// eigenvalues, a scenario set from Python changes the figures, an edit in
// the widget comes back to Python as the scenario set with the edited
// field, the feedback set from Python shows its verdict (spillover names
// the plant modes it destabilises), and a refused scenario shows its
// message in the widget and in `error`.

import assert from "node:assert/strict";
import { mkdtempSync, writeFileSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";
import { PAPER, port as pickPort } from "../browser.mjs";
import { isLocal, start, venv } from "./servers.mjs";
import { auditContrast } from "../contrast.mjs";

const RUN_ALL = [
  "from beam_observer import BeamObserver\nfirst = BeamObserver(scenario={'modes': 4})\nfirst",
  "print('RUNALL', first.summary['eigenvalues'], first.summary['observability']['rank'])",
];

const CELLS = [
  "from beam_observer import BeamObserver\nw = BeamObserver()\nw",
  "print('EIG', w.summary['eigenvalues'])",
  "w.scenario = {'modes': 3, 'simulation': {'horizon': 5, 'samples': 501}}",
  "print('COUNT', len(w.summary['eigenvalues']), w.summary['observability']['rank'])",
  "print('EDITED', w.scenario, len(w.summary['eigenvalues']))",
  "w.scenario = {'modes': 2, 'actuators': [{'kind': 'piezo_patch', 'from': 0.2, 'to': 0.9}], 'input': {'torques': [{'kind': 'zero'}]},"
    + " 'observer': {'gamma': [3e5]}, 'control': {'kind': 'lqr', 'state_weight': 1e4, 'input_weight': 1e-4}, 'simulation': {'plant_modes': 12}}",
  "w.scenario = {'beam': {'l0': 2.5}}",
  "print('ERROR', repr(w.error), w.summary['eigenvalues'])",
];

function notebook(cells) {
  return {
    cells: cells.map((source, i) => ({ cell_type: "code", execution_count: null, id: `cell-${i}`, metadata: {}, outputs: [], source })),
    metadata: { kernelspec: { name: "python3", display_name: "Python 3", language: "python" } },
    nbformat: 4,
    nbformat_minor: 5,
  };
}

export async function jupyterlabTests(suite, browser) {
  const dir = mkdtempSync(join(tmpdir(), "beam-observer-lab-"));
  writeFileSync(join(dir, "run-all.ipynb"), JSON.stringify(notebook(RUN_ALL)));
  writeFileSync(join(dir, "widget.ipynb"), JSON.stringify(notebook(CELLS)));
  const port = pickPort(19000);
  const origin = `http://127.0.0.1:${port}`;
  const server = await start(`${venv}jupyter`, [
    "lab", "--no-browser", "--ServerApp.ip=127.0.0.1", `--ServerApp.port=${port}`, "--ServerApp.token=", "--ServerApp.password=",
    "--ServerApp.allow_root=True", "--LabApp.expose_app_in_browser=True", "--LabApp.extension_manager=readonly",
    `--ServerApp.root_dir=${dir}`, "--LabApp.news_url=", "--ServerApp.open_browser=False",
    // settings and workspaces of its own: a theme switched or a notebook left open by an earlier run does not carry over
    `--LabApp.user_settings_dir=${join(dir, ".settings")}`, `--LabApp.workspaces_dir=${join(dir, ".workspaces")}`,
  ], { cwd: dir, url: `${origin}/api/status` });
  const outside = [];
  let page = null;
  // what a step needs of the page, once a notebook is open
  const lab = {
    async open(name) {
      await page.goto(`${origin}/lab/tree/${name}`);
      await page.waitForFunction((file) => {
        const w = window.jupyterapp && window.jupyterapp.shell.currentWidget;
        return w && w.sessionContext && w.context && w.context.path.endsWith(file);
      }, name, { timeout: 90000 });
      await page.evaluate(async () => {
        const panel = window.jupyterapp.shell.currentWidget;
        await panel.context.ready;
        await panel.sessionContext.ready;
        const kernel = panel.sessionContext.session.kernel;
        for (let i = 0; i < 600 && kernel.status !== "idle"; i++) await new Promise((r) => setTimeout(r, 100));
      });
    },
    run: (i) => page.evaluate(async (index) => {
      const app = window.jupyterapp;
      app.shell.currentWidget.content.activeCellIndex = index;
      await app.commands.execute("notebook:run-cell");
    }, i),
    runAll: () => page.evaluate(() => window.jupyterapp.commands.execute("notebook:run-all-cells")),
    // biome-ignore lint/performance/useDomNodeTextContent: the output as it is rendered, hidden text left out
    output: (i) => page.evaluate((index) => window.jupyterapp.shell.currentWidget.content.widgets[index].outputArea.node.innerText, i),
    // biome-ignore lint/performance/useDomNodeTextContent: the output as it is rendered, hidden text left out
    waitOutput: (i, pattern) => page.waitForFunction(([index, source]) => new RegExp(source).test(window.jupyterapp.shell.currentWidget.content.widgets[index].outputArea.node.innerText), [i, pattern.source], { timeout: 60000 }),
    ready: () => page.waitForFunction(() => {
      const w = document.querySelector(".jp-OutputArea .bo-widget");
      return w && w.dataset.state === "ready";
    }, null, { timeout: 60000 }),
    widget: () => page.locator(".jp-OutputArea .bo-widget").first(),
  };
  const step = (name, body) => suite.test(`JupyterLab: ${name}`, async () => {
    assert.ok(page, "the page opened (an earlier step failed before it)");
    await body();
  });
  try {
    page = suite.watch(await browser.newPage({ viewport: { width: 1400, height: 1600 } }), {
      // JupyterLab itself asks its server for optional things it may not have
      allowed: (text) => /\/api\/(workspaces|lab\/api\/news|settings)|Failed to load resource/.test(text),
    });
    page.on("request", (r) => {
      if (!isLocal(r.url(), origin)) outside.push(r.url());
    });

    await step("under Run All, a cell reads summary right after the widget cell (the kernel computed it)", async () => {
      await lab.open("run-all.ipynb");
      await lab.runAll();
      await lab.waitOutput(1, /RUNALL/);
      const [, list, rank] = (await lab.output(1)).match(/RUNALL (\[.*\]) (\d+)/);
      const read = JSON.parse(list);
      assert.equal(read.length, 4);
      read.forEach((l, j) => assert.ok(Math.abs(l - PAPER[j]) / PAPER[j] < 1e-12, `lambda_${j + 1} = ${l}`));
      assert.equal(rank, "8");
      await lab.ready();
    });

    await step("the widget renders the paper's eigenvalues, styled", async () => {
      await lab.open("widget.ipynb");
      await lab.run(0);
      await lab.ready();
      const lambdas = (await lab.widget().locator('[data-role="mode-table"] td[data-col="lambda"]').allTextContents()).map(Number);
      assert.equal(lambdas.length, 6);
      lambdas.forEach((l, j) => assert.ok(Math.abs(l - PAPER[j]) / PAPER[j] < 1e-5, `lambda_${j + 1} = ${l}`));
      assert.equal(await lab.widget().evaluate((w) => getComputedStyle(w.querySelector(".bo-layout")).display), "grid", "styled");
      await page.screenshot({ path: `${suite.artifacts}jupyterlab-paper.png` });
      await lab.run(1);
      await lab.waitOutput(1, /EIG \[/);
      const printed = JSON.parse((await lab.output(1)).match(/EIG (\[.*\])/)[1]);
      printed.forEach((l, j) => assert.ok(Math.abs(l - PAPER[j]) / PAPER[j] < 1e-12, `Python reads lambda_${j + 1} = ${l}`));
    });

    await step("a scenario set from Python changes the figures", async () => {
      await lab.run(2);
      await page.waitForFunction(() => document.querySelectorAll('.jp-OutputArea .bo-widget [data-role="mode-table"] tbody tr').length === 3, null, { timeout: 60000 });
      await lab.ready();
      await lab.run(3);
      await lab.waitOutput(3, /COUNT/);
      assert.match(await lab.output(3), /COUNT 3 6/);
    });

    await step("an edit in the widget comes back as the scenario set, with the edited field", async () => {
      await lab.widget().locator('[data-path="modes"]').fill("4");
      await page.waitForFunction(() => document.querySelectorAll('.jp-OutputArea .bo-widget [data-role="mode-table"] tbody tr').length === 4, null, { timeout: 60000 });
      // the kernel hears the edit (debounced) and computes its summary
      for (let i = 0; i < 50; i++) {
        await lab.run(4);
        await lab.waitOutput(4, /EDITED/);
        if (/'modes': 4/.test(await lab.output(4))) break;
        await new Promise((r) => setTimeout(r, 200));
      }
      assert.match(await lab.output(4), /EDITED \{'modes': 4, 'simulation': \{'horizon': 5, 'samples': 501\}\} 4/);
    });

    await step("feedback set from Python shows its verdict: spillover names the modes it destabilises", async () => {
      await lab.run(5);
      await page.waitForFunction(() => /^Unstable/.test((document.querySelector('.jp-OutputArea .bo-widget [data-role="control-verdict"]') || {}).textContent), null, { timeout: 60000 });
      assert.match(await lab.widget().locator('[data-role="control-verdict"]').textContent(), /Spillover destabilises plant modes 4, 8 and 10 beyond the observer's N = 2/);
      assert.equal(await lab.widget().locator('[data-role="closed-loop"] .bo-plot').getAttribute("data-state"), "drawn");
      await lab.ready();
      await lab.widget().locator('[data-role="closed-loop"]').screenshot({ path: `${suite.artifacts}jupyterlab-spillover.png` });
    });

    await step("JupyterLab Dark: the widget follows the theme switch, every text 4.5:1 and every field 3:1, figures drawn dark; and back", async () => {
      const audit = () => page.evaluate(auditContrast, ".jp-OutputArea .bo-widget");
      await page.evaluate(() => window.jupyterapp.commands.execute("apputils:change-theme", { theme: "JupyterLab Dark" }));
      await page.waitForFunction(() => document.body.dataset.jpThemeLight === "false" && document.querySelector(".jp-OutputArea .bo-widget").dataset.theme === "dark", null, { timeout: 60000 });
      await page.waitForTimeout(500);
      const dark = await audit();
      assert.ok(dark.texts > 100 && dark.controls > 30, `${dark.texts} texts, ${dark.controls} controls`);
      assert.deepEqual(dark.failures, [], "in contrast on JupyterLab's dark background");
      assert.ok(dark.canvases.every(([r, g, b]) => r + g + b < 180), `dark canvases ${JSON.stringify(dark.canvases)}`);
      await page.screenshot({ path: `${suite.artifacts}jupyterlab-dark.png` });
      await page.evaluate(() => window.jupyterapp.commands.execute("apputils:change-theme", { theme: "JupyterLab Light" }));
      await page.waitForFunction(() => document.querySelector(".jp-OutputArea .bo-widget").dataset.theme === "light", null, { timeout: 60000 });
      assert.deepEqual((await audit()).failures, [], "and in the light theme again");
    });

    await step("a refused scenario shows its message in the widget and in error", async () => {
      await lab.run(6);
      await page.waitForFunction(() => document.querySelector(".jp-OutputArea .bo-widget").dataset.state === "refused", null, { timeout: 60000 });
      assert.match(await lab.widget().locator('[data-error-for="beam.l0"]').textContent(), /^beam\.l0: must lie strictly between 0 and l/);
      assert.equal(await lab.widget().locator('[data-role="mode-table"] tbody tr').count(), 2, "the last good figures stay");
      await lab.run(7);
      await lab.waitOutput(7, /ERROR/);
      assert.match(await lab.output(7), /ERROR 'beam\.l0: must lie strictly between 0 and l .*' None/);
      await page.screenshot({ path: `${suite.artifacts}jupyterlab-refused.png` });
    });

    await step("no request leaves the host", async () => {
      assert.deepEqual(outside, []);
    });
  } finally {
    if (page) await page.close();
    await server.stop();
  }
}
