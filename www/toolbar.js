// The widget's toolbar: undo and reset, the scenario's import and export,
// the series, the tables and the figures' sheet (exports.js), the PNG
// scale. Each button's visible text is its name, its title a description.

import { eigenvalueColumns, modeColumns } from "./csv.js";
import { element } from "./dom.js";
import * as exports from "./exports.js";

function tool(text, description, onClick, role) {
  const b = element("button", { type: "button", text, "data-role": role, title: description });
  b.addEventListener("click", onClick);
  return b;
}

/** The toolbar of widget `w`; `file` is its hidden file input for imports. */
export function toolbar(w, file) {
  return element("div", { class: "bo-tools", role: "toolbar", "aria-label": "scenario and exports" },
    tool("Undo", "undo the last change", () => w.undo(), "undo"),
    tool("Reset", "reset to the starting scenario", () => w.reset(), "reset"),
    tool("Export JSON", "export the scenario as JSON", () => exports.scenarioFile(w), "export-json"),
    tool("Import JSON…", "import a scenario from a JSON file", () => file.click(), "import-json"),
    tool("Series CSV", "export the simulated series as CSV", () => exports.seriesFile(w), "export-csv"),
    tool("Modes CSV", "export the mode table as CSV", () => exports.tableFile(w, "modes", modeColumns), "export-modes"),
    tool("Eigenvalues CSV", "export every eigenvalue (model, observer error, loop) as CSV", () => exports.tableFile(w, "eigenvalues", eigenvalueColumns), "export-eigenvalues"),
    tool("Figures PNG", "export every figure shown on one sheet, as PNG", () => exports.sheetFile(w), "export-png"),
    exports.scaleChoice(w.root),
    file);
}
