// The widget's figures in one registry, in the order the page shows them:
// each has an id (its panel's data-role), what it makes in its panel, how
// it draws an analysis, whether it shows only when the scenario asks for
// it (the feedback's, the Kalman comparison), and whether it reads the
// simulation (those wait for it where the loop's verdict comes first). The
// widget builds and draws from this list, the exports walk it, the tests
// address figures by its ids.

import { DESIGN_AIDS_MODES } from "./scenario.js";
import { PlacementMap, TuningPlot } from "./design-figures.js";
import { BeamAnimation, Diagnosis, ErrorPlot, KalmanPlot, ModeErrorPlot } from "./estimate-figures.js";
import { ClosedLoopPlot, ControlEnergyPlot } from "./feedback-figures.js";
import { BodeFigure } from "./frequency-figures.js";
import { HorizonNote } from "./horizon-note.js";
import { EigenvaluePlot, ModeTable, ShapePlot } from "./model-figures.js";
import { Schematic } from "./schematic.js";

/**
 * @typedef {{save: (name: string, blob: Blob) => void, useGamma: (gamma: number[]) => void,
 *   addSensor: (kind: string, at: number) => void, setHorizon: (horizon: number, samples: number) => void,
 *   highlightMode: (j: number) => void, move: (path: string, value: number) => void}} Actions
 *   what a figure may ask the widget to do
 */

/** Fig. 1 with the box that says why it decays as it does, and whether T shows it. */
class ErrorFigure {
  constructor(panel, actions) {
    this.error = new ErrorPlot(panel, actions.save);
    this.plot = this.error.plot;
    this.diagnosis = new Diagnosis(panel, actions.useGamma);
    this.note = new HorizonNote(panel, "error-slow", actions.setHorizon);
  }

  show(analysis, scenario) {
    this.diagnosis.show(analysis, DESIGN_AIDS_MODES, scenario);
    this.error.show(analysis);
    if (analysis.simulation && analysis.observability.observable) this.note.show("the error energy", analysis.observer.slowest_decay_rate, scenario);
    else this.note.hide();
  }
}

export const FIGURES = [
  { id: "schematic", simulated: true, make: (panel, actions) => new Schematic(panel, actions.move, actions.save), draw: (f, a, s) => f.show(a, s) },
  { id: "table", make: (panel, actions) => new ModeTable(panel, actions.highlightMode), draw: (f, a, s) => f.show(a, s) },
  { id: "error", simulated: true, make: (panel, actions) => new ErrorFigure(panel, actions), draw: (f, a, s) => f.show(a, s) },
  { id: "bode", make: (panel, actions) => new BodeFigure(panel, actions.save), draw: (f, a, s) => f.show(a, s) },
  { id: "closed-loop", make: (panel, actions) => new ClosedLoopPlot(panel, actions.save), draw: (f, a) => f.show(a) },
  { id: "control-energy", simulated: true, make: (panel, actions) => new ControlEnergyPlot(panel, actions.save, actions.setHorizon), draw: (f, a, s) => f.show(a, s) },
  { id: "mode-error", simulated: true, make: (panel, actions) => new ModeErrorPlot(panel, actions.save), draw: (f, a) => f.show(a) },
  { id: "eigenvalues", make: (panel, actions) => new EigenvaluePlot(panel, actions.save), draw: (f, a) => f.show(a) },
  { id: "shapes", make: (panel, actions) => new ShapePlot(panel, actions.save), draw: (f, a, s) => f.show(a, s) },
  { id: "beam", simulated: true, make: (panel, actions) => new BeamAnimation(panel, actions.save), draw: (f, a, s) => f.show(a, s) },
  { id: "tuning", make: (panel, actions) => new TuningPlot(panel, actions.save), draw: (f, a) => f.show(a, DESIGN_AIDS_MODES) },
  { id: "placement", make: (panel, actions) => new PlacementMap(panel, actions.addSensor, actions.save), draw: (f, a) => f.show(a, DESIGN_AIDS_MODES) },
  { id: "kalman", optional: true, simulated: true, make: (panel, actions) => new KalmanPlot(panel, actions.save), draw: (f, a) => f.show(a) },
];
