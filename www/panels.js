// The widget's figures: one panel per figure of the registry (figures.js),
// made once with the widget's actions, and drawn from an analysis in slices
// of about half a frame, so that no task keeps the page busy and the first
// figures show at once.

import { element } from "./dom.js";
import { FIGURES } from "./figures.js";

/** The figures are drawn in tasks of about this long (half a frame at 60 Hz). */
const DRAW_SLICE_MS = 8;

export class Panels {
  /**
   * @param {HTMLElement} container where the panels go, in the registry's order
   * @param {object} actions what a figure may ask of the widget (figures.js)
   */
  constructor(container, actions) {
    this.figures = new Map();
    for (const f of FIGURES) {
      const panel = element("section", { class: "bo-panel", "data-role": f.id });
      container.append(panel);
      this.figures.set(f.id, f.make(panel, actions));
    }
    this.plots = [...this.figures.values()].flatMap((f) => f.plots || (f.plot ? [f.plot] : []));
    // how long each figure took to draw last time (ms), to slice the drawing
    this.times = new Map();
    this.token = 0;
    // the configuration's beam bends with the animation's frame
    this.get("beam").onFrame = (k) => this.get("schematic").frame(k);
  }

  /** The figure of the registry with this id. */
  get(id) {
    return this.figures.get(id);
  }

  /**
   * Draws the figures of `analysis` that `which` picks, in the registry's
   * order (the key ones first), in slices; each figure's last drawing time
   * tells whether it still fits in this task (a task holds at most about
   * one figure's drawing past the slice). `stopped()` true, or a newer
   * drawing, stops it: false then.
   */
  async draw(analysis, scenario, which, stopped) {
    this.token += 1;
    const token = this.token;
    const halted = () => stopped() || token !== this.token;
    let slice = performance.now();
    let worked = false;
    const pause = async () => {
      await new Promise((r) => setTimeout(r, 0));
      slice = performance.now();
      worked = false;
      return halted();
    };
    for (const f of FIGURES.filter(which)) {
      const expected = this.times.get(f.id) || 0;
      if (worked && performance.now() - slice + expected > 3 * DRAW_SLICE_MS && (await pause())) return false;
      const started = performance.now();
      f.draw(this.get(f.id), analysis, scenario);
      worked = true;
      this.times.set(f.id, performance.now() - started);
      if (performance.now() - slice >= DRAW_SLICE_MS && (await pause())) return false;
    }
    return !halted();
  }

  /** Draws every plot again as it is (a theme change: nothing recomputed). */
  redraw() {
    for (const plot of this.plots) plot.draw();
    this.get("schematic").draw();
  }

  /** Ends the plots' listeners, the configuration's observer and the animation. */
  destroy() {
    for (const plot of this.plots) plot.destroy();
    this.get("schematic").destroy();
    this.get("beam").stop();
  }
}
