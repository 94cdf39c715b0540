// The model's figures: the eigenvalues with the poles of D, the mode shapes
// with sensors and patches, and the mode table (rendered a screenful at a
// time). Each figure has a text alternative with its key numbers.

import { element } from "./dom.js";
import { COLORS, Plot } from "./plot.js";
import { formatValue } from "./scale.js";
import { bareMode, modeLabel, sine } from "./words.js";

/** lambda_j (points), lambda_n^0 (dashes) and kappa/m on a log axis. */
export class EigenvaluePlot {
  constructor(container, onExport) {
    this.plot = new Plot(container, {
      title: "Eigenvalues λⱼ and the poles of D", name: "eigenvalues", xLabel: "j (mode number)", yLabel: "λ (1/s²)",
      x: { symbol: "j", unit: "" }, y: { symbol: "λ", unit: "1/s²", scale: "log", toggle: true }, onExport,
    });
  }

  /** Mode j marked (a line at j), as the table and the shapes mark it. */
  highlight(j) {
    this.marked = j;
    if (this.analysis) this.show(this.analysis);
  }

  show(analysis) {
    this.analysis = analysis;
    const n = analysis.eigenvalues.length;
    const index = Array.from({ length: n }, (_, j) => j + 1);
    const hlines = analysis.body_eigenvalue ? [{ y: analysis.body_eigenvalue, label: "κ/m (body)", color: "body" }] : [];
    this.plot.set({
      series: [
        { label: "λⱼ (beam with body)", x: index, y: analysis.eigenvalues, names: index.map((j) => `mode ${j}`), mode: "points", color: COLORS[0] },
        { label: "λₙ⁰ (bare beam)", x: index, y: analysis.pinned_eigenvalues, names: index.map((j) => `n = ${j}`), mode: "points", marker: "dash", color: COLORS[1] },
      ],
      hlines,
      xRange: [0.5, n + 0.5],
      xIntegers: true,
      ...(this.marked && this.marked <= n ? { cursor: { x: this.marked } } : {}),
    });
    const e = analysis.eigenvalues;
    this.plot.describe(`Eigenvalues of ${n} modes from λ1 = ${formatValue(e[0])} to λ${n} = ${formatValue(e[n - 1])} 1/s², beside the bare beam's λn⁰` +
      (analysis.body_eigenvalue ? ` and the body's κ/m = ${formatValue(analysis.body_eigenvalue)} 1/s²` : "") + ".");
  }
}

/** The mode picker has a checkbox per mode up to this many modes. */
const CHECKBOXES = 60;

/** "1-3, 7" -> {1, 2, 3, 7}, modes 1..n only. */
export function parseModes(text, n) {
  const out = new Set();
  for (const part of String(text).split(/[,\s]+/).filter(Boolean)) {
    const [a, b] = part.split("-").map(Number);
    const hi = b === undefined ? a : b;
    for (let j = Math.max(1, a); j <= Math.min(n, hi) && j - a < 2000; j++) if (Number.isInteger(j)) out.add(j);
  }
  return out;
}

/** {1, 2, 3, 7} -> "1-3, 7". */
export function formatModes(modes) {
  const sorted = [...modes].sort((x, y) => x - y);
  const parts = [];
  for (let i = 0; i < sorted.length; i++) {
    let j = i;
    while (j + 1 < sorted.length && sorted[j + 1] === sorted[j] + 1) j++;
    parts.push(j > i ? `${sorted[i]}-${sorted[j]}` : String(sorted[i]));
    i = j;
  }
  return parts.join(", ");
}

/** W_j(x) of the chosen modes, with l0, sensors and patches marked. */
export class ShapePlot {
  constructor(container, onExport) {
    this.plot = new Plot(container, {
      title: "Mode shapes Wⱼ(x) (unit H-norm)", name: "mode-shapes", xLabel: "x (m)", yLabel: "W (1/√kg)",
      x: { symbol: "x", unit: "m" }, y: { symbol: "W", unit: "1/√kg" }, onExport,
    });
    this.box = element("fieldset", { class: "bo-shape-picker" }, element("legend", { text: "modes to show" }));
    container.append(this.box);
    this.selected = new Set([1, 2, 3]);
  }

  show(analysis, scenario) {
    this.analysis = analysis;
    this.scenario = scenario;
    const n = analysis.modes.length;
    for (const j of [...this.selected]) if (j > n) this.selected.delete(j);
    if (this.picked !== n) {
      this.picked = n;
      // a checkbox per mode up to CHECKBOXES, and a list for the rest
      const boxes = analysis.modes.slice(0, CHECKBOXES).map((m) => {
        const box = element("input", { type: "checkbox", "data-mode": String(m.index), "aria-label": `show mode ${m.index}${m.observed ? "" : " (not observed)"}` });
        box.addEventListener("change", () => {
          if (box.checked) this.selected.add(m.index);
          else this.selected.delete(m.index);
          this.syncList();
          this.draw();
        });
        return element("label", { class: m.observed ? "" : "bo-unobserved", title: m.observed ? "" : "not observed" }, box, `${m.index}`);
      });
      this.list = null;
      if (n > CHECKBOXES) {
        this.list = element("input", { type: "text", "data-role": "mode-list", "aria-label": `modes to show, from 1 to ${n} (a list such as 1-3, 1500)`, placeholder: `e.g. 1-3, ${n}` });
        this.list.addEventListener("change", () => {
          this.selected = parseModes(this.list.value, n);
          this.show(this.analysis, this.scenario);
        });
        boxes.push(element("label", { class: "bo-inline" }, `modes (1–${n}): `, this.list));
      }
      this.box.replaceChildren(element("legend", { text: `modes to show (${n})` }), ...boxes);
    }
    for (const box of this.box.querySelectorAll("input[data-mode]")) {
      const j = Number(box.dataset.mode);
      box.checked = this.selected.has(j);
      box.parentElement.className = analysis.modes[j - 1].observed ? "" : "bo-unobserved";
    }
    this.syncList();
    this.draw();
  }

  /** Mode j shown and drawn thicker, as the table and the eigenvalues mark it. */
  highlight(j) {
    this.marked = j;
    if (!this.analysis || j > this.analysis.modes.length) return;
    this.selected.add(j);
    const box = this.box.querySelector(`input[data-mode="${j}"]`);
    if (box) box.checked = true;
    this.syncList();
    this.draw();
  }

  syncList() {
    if (this.list && document.activeElement !== this.list) this.list.value = formatModes([...this.selected]);
  }

  draw() {
    const { analysis, scenario } = this;
    const shapes = analysis.shapes;
    const chosen = [...this.selected].sort((a, b) => a - b);
    if (chosen.length === 0) return this.plot.empty("no mode selected: tick one below");
    const series = chosen.map((j, k) => ({
      label: `W${j}${bareMode(analysis.modes[j - 1], scenario.beam) ? ` = ${sine(bareMode(analysis.modes[j - 1], scenario.beam))}` : ""}${analysis.modes[j - 1].observed ? "" : " (unobserved)"}`,
      symbol: `W${j}`,
      x: shapes.x,
      y: shapes.w[j - 1],
      color: COLORS[k % COLORS.length],
      ...(j === this.marked ? { width: 3.5 } : {}),
    }));
    const vlines = [{ x: scenario.beam.l0, color: "cursor" }];
    const spans = [];
    for (const s of scenario.sensors) {
      if (s.kind === "strain_patch") spans.push({ from: s.from, to: s.to, color: "fill:sensor" });
      else vlines.push({ x: s.at === undefined ? scenario.beam.l0 : s.at, color: s.kind === "strain" ? "strain" : "displacement" });
    }
    for (const a of scenario.actuators) spans.push({ from: a.from, to: a.to, color: "fill:actuator" });
    this.plot.set({ series, vlines, spans, xRange: [0, scenario.beam.l] });
    this.plot.describe(`Mode shapes ${chosen.map((j) => `W${j}`).join(", ")} on the beam from 0 to ${scenario.beam.l} m; the shaker at l0 = ${scenario.beam.l0} m.`);
  }
}

/** Rows of the mode table rendered at a time (the rest as they scroll into view). */
const TABLE_WINDOW = 40;
const ROW_HEIGHT = 21;

/** The mode table: lambda, Hz, c_sj, margin, decay rate, observed. */
export class ModeTable {
  constructor(container, onPick) {
    this.summary = element("p", { class: "bo-summary", "data-role": "summary" });
    this.table = element("table", { class: "bo-table", "data-role": "mode-table" });
    this.caption = element("caption", { class: "bo-alt" });
    this.wrap = element("div", { class: "bo-table-wrap", tabindex: "0", role: "region", "aria-label": "mode table (scrolls)" }, this.table);
    this.cue = element("p", { class: "bo-scroll-cue", "aria-hidden": "true", text: "⟷ the table scrolls" });
    container.append(this.summary, this.wrap, this.cue);
    this.wrap.addEventListener("scroll", () => this.window());
    // a row clicked highlights its mode in the table, the eigenvalues and the shapes
    this.table.addEventListener("click", (e) => {
      const row = e.target.closest("tr[data-mode]");
      if (row && onPick) onPick(Number(row.dataset.mode));
    });
    this.marked = null;
    new ResizeObserver(() => this.cueVisible()).observe(this.wrap);
  }

  show(analysis, scenario) {
    this.analysis = analysis;
    this.beam = scenario.beam;
    const o = analysis.observability;
    const sensors = analysis.modes.length ? analysis.modes[0].c.length : 0;
    const slowest = analysis.observer.slowest_mode;
    const weakest = o.weakest_mode;
    this.summary.textContent =
      `${o.observable ? "Observable" : "Not observable"}: rank ${o.rank} of ${o.dimension}` +
      (o.unobservable_modes.length ? `; no sensor sees mode${o.unobservable_modes.length > 1 ? "s" : ""} ${o.unobservable_modes.map((j) => modeLabel(analysis.modes[j - 1], scenario.beam)).join(", ")}` : "") +
      (o.distinct_eigenvalues ? "" : "; repeated eigenvalues") +
      `. Slowest error decay ${formatValue(analysis.observer.slowest_decay_rate)} 1/s (mode ${slowest}` +
      (slowest === weakest ? `, the one the sensors see least: margin ${formatValue(o.weakest_margin)}` : "") +
      ").";
    this.columns = ["j", "λⱼ (1/s²)", "f (Hz)", "kind", ...Array.from({ length: Math.min(sensors, 8) }, (_, s) => `c${s + 1}ⱼ`), ...(sensors > 8 ? [`c9ⱼ … c${sensors}ⱼ`] : []), "margin", "decay (1/s)", "ζⱼ", "observed"];
    this.caption.textContent = `Modes 1 to ${analysis.modes.length}: eigenvalue, frequency, kind, sensor coefficients, observability margin, error decay rate, damping ratio, observed.`;
    this.rendered = null;
    this.wrap.scrollTop = 0;
    this.window(true);
    this.cueVisible();
  }

  /** Renders the rows around the scroll position, spacers for the rest. */
  window(force = false) {
    const a = this.analysis;
    if (!a) return;
    const n = a.modes.length;
    const first = Math.max(0, Math.floor(this.wrap.scrollTop / ROW_HEIGHT) - 10);
    const start = n <= TABLE_WINDOW ? 0 : Math.min(first, n - TABLE_WINDOW);
    const end = Math.min(n, start + TABLE_WINDOW);
    if (!force && this.rendered && this.rendered[0] === start && this.rendered[1] === end) return;
    this.rendered = [start, end];
    const cells = (m) => {
      const c = m.c.length > 8 ? [...m.c.slice(0, 8).map(formatValue), "…"] : m.c.map(formatValue);
      const n = bareMode(m, this.beam);
      return [String(m.index), formatValue(m.lambda), formatValue(m.hz), n === null ? m.kind : `node: ${sine(n)}`, ...c, formatValue(m.margin), formatValue(m.decay_rate), formatValue(m.zeta), m.observed ? "yes" : "NO"];
    };
    const row = (m) => {
      const tr = element("tr", { class: `${m.observed ? "" : "bo-unobserved"}${m.index === this.marked ? " bo-highlight" : ""}`.trim(), "data-mode": String(m.index) });
      cells(m).forEach((text, i) => tr.append(element("td", { text, ...(i === 1 ? { "data-col": "lambda" } : {}), ...(i === cells(m).length - 1 ? { "data-col": "observed" } : {}) })));
      return tr;
    };
    const spacer = (rows) => element("tr", { class: "bo-spacer", "aria-hidden": "true", style: `height: ${rows * ROW_HEIGHT}px` });
    const body = element("tbody", {});
    if (start > 0) body.append(spacer(start));
    for (let j = start; j < end; j++) body.append(row(a.modes[j]));
    if (end < n) body.append(spacer(n - end));
    this.table.replaceChildren(this.caption, element("thead", {}, element("tr", {}, ...this.columns.map((t) => element("th", { text: t, scope: "col" })))), body);
  }

  /** Mode j's row highlighted and scrolled into the table's view. */
  highlight(j) {
    this.marked = j;
    if (!this.analysis) return;
    const top = (j - 1) * ROW_HEIGHT;
    if (top < this.wrap.scrollTop || top + 2 * ROW_HEIGHT > this.wrap.scrollTop + this.wrap.clientHeight) this.wrap.scrollTop = Math.max(0, top - ROW_HEIGHT);
    this.window(true);
  }

  cueVisible() {
    this.cue.hidden = !(this.wrap.scrollWidth > this.wrap.clientWidth + 1);
  }
}
