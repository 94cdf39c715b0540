// The note under a figure whose curve changes too slowly to see within the
// horizon T: by how much it changes, over which horizon it changes tenfold,
// and a button that simulates that horizon (with the samples the exact
// propagation needs), or why no simulation can show it.

import { element } from "./dom.js";
import { formatValue } from "./scale.js";
import { formatDuration, formatShort, horizonToSee, tooSlowToSee } from "./words.js";

export class HorizonNote {
  /** @param {(horizon: number, samples: number) => void} onHorizon */
  constructor(container, role, onHorizon) {
    this.text = element("span", {});
    this.button = element("button", { type: "button", "data-role": `${role}-horizon` });
    this.box = element("p", { class: "bo-note bo-horizon", "data-role": role, hidden: "" }, this.text, " ", this.button);
    this.button.addEventListener("click", () => this.offer && onHorizon(this.offer.horizon, this.offer.samples));
    container.append(this.box);
  }

  /**
   * `what` ("the error energy", "the plant's energy") decaying at `rate` >
   * 0 or growing at -rate; the scenario's horizon T. Hidden when the change
   * is visible.
   */
  show(what, rate, scenario) {
    const horizon = scenario.simulation && scenario.simulation.horizon;
    const slow = tooSlowToSee(rate, horizon);
    this.box.hidden = !slow;
    this.offer = null;
    if (!slow) return;
    const way = rate > 0 ? "falls" : "grows";
    const see = horizonToSee(rate, scenario);
    this.text.textContent = `At ${formatValue(Math.abs(rate))} 1/s ${what} ${way} by only ${formatShort(100 * slow.change)} % over T = ${formatValue(horizon)} s: too little to see here. ` +
      `It ${way} tenfold over T = ${formatDuration(see.horizon)}` + (see.feasible ? "." : ", longer than the simulation can sample exactly.");
    this.button.hidden = !see.feasible;
    if (see.feasible) {
      this.offer = see;
      this.button.textContent = `Simulate T = ${formatShort(see.horizon)} s`;
    }
  }

  hide() {
    this.box.hidden = true;
  }
}
