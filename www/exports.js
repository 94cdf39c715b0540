// What the widget exports: the scenario as JSON, the series, the mode table
// and the eigenvalues as CSV (each headed by its scenario), every figure
// shown on one PNG sheet drawn for print, at the PNG scale the toolbar's
// choice sets (data-png-scale on the widget's root, read by every export).

import { element } from "./dom.js";
import { seriesColumns, toCsv } from "./csv.js";
import { PNG_SCALE } from "./plot.js";
import { figureSheet } from "./sheet.js";

/** Saves `blob` as `name` through a link (inside a shadow root where the widget is one). */
export function download(root, name, blob) {
  const a = element("a", { href: URL.createObjectURL(blob), download: name });
  (root.getRootNode() instanceof ShadowRoot ? root : document.body).append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(a.href), 1000);
}

const NOT_CURRENT = "nothing to export: the figures do not show the current scenario (it is refused or computing)";

/** The scenario the fields hold, as JSON. */
export function scenarioFile(w) {
  download(w.root, `${w.name}-scenario.json`, new Blob([JSON.stringify(w.scenario, null, 2) + "\n"], { type: "application/json" }));
}

/** The simulated series as CSV, headed by their scenario. */
export function seriesFile(w) {
  if (!w.analysis || !w.current) return w.say(NOT_CURRENT);
  if (!w.analysis.simulation) return w.say("nothing to export: the current scenario is not simulated (switch the simulation on)");
  const header = `# beam-observer series; scenario: ${JSON.stringify(w.analysed)}\r\n`;
  download(w.root, `${w.name}-series.csv`, new Blob([header + toCsv(seriesColumns(w.analysis))], { type: "text/csv" }));
}

/** A table of the figures shown as CSV (the modes, the eigenvalues), headed by its scenario. */
export function tableFile(w, name, columnsOf) {
  if (!w.analysis || !w.current) return w.say(NOT_CURRENT);
  const header = `# beam-observer ${name}; scenario: ${JSON.stringify(w.analysed)}\r\n`;
  download(w.root, `${w.name}-${name}.csv`, new Blob([header + toCsv(columnsOf(w.analysis))], { type: "text/csv" }));
}

/** Every figure shown, on one PNG sheet, drawn for print (light theme, the chosen scale). */
export function sheetFile(w) {
  const shown = w.plots.filter((p) => p.shown);
  if (shown.length === 0) return w.say("nothing to export: no figure shows data");
  const a = w.analysis;
  const title = `beam-observer: N = ${a.modes.length} modes, l₀ = ${w.analysed.beam.l0} m, ${a.observability.observable ? "observable" : "not observable"}` +
    (a.control ? `, feedback ${a.control.verdict}` : "") + (w.current ? "" : " (an earlier scenario: the fields are refused)");
  const sheet = figureSheet(shown, title, Number(w.root.dataset.pngScale) || PNG_SCALE);
  sheet.toBlob((blob) => blob && download(w.root, `${w.name}-figures.png`, blob), "image/png");
}

/** The PNG exports' resolution: 1x, 2x or 3x the figure's CSS pixels, kept on `root`. */
export function scaleChoice(root) {
  const select = element("select", { "data-role": "png-scale", title: "pixels per screen pixel of every PNG export" },
    ...[1, 2, 3].map((k) => element("option", { value: String(k), text: `${k}×` })));
  select.value = String(PNG_SCALE);
  root.dataset.pngScale = select.value;
  select.addEventListener("change", () => (root.dataset.pngScale = select.value));
  return element("label", { class: "bo-inline bo-scale" }, "PNG ", select);
}
