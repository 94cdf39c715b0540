// "Try this": the guided path (story.js) at the top of the controls. One
// click per step sets its scenario; when its analysis is shown, one
// sentence says what to look at, and that figure is brought into view and
// outlined. A step's sentence is only shown while the figures are of its
// scenario.

import { element } from "./dom.js";
import { completeScenario } from "./scenario.js";
import { STEPS } from "./story.js";

export class Guide {
  /**
   * @param {HTMLElement} container
   * @param {{go: (scenario: object) => void, look: (figure: string, mode?: number) => void}} actions
   */
  constructor(container, actions) {
    this.actions = actions;
    this.buttons = STEPS.map((step, i) => {
      const b = element("button", { type: "button", "data-step": step.id, text: `${i + 1}. ${step.title}` });
      b.addEventListener("click", () => this.go(step));
      return element("li", {}, b);
    });
    this.say = element("p", { class: "bo-guide-say", "data-role": "guide-say", "aria-live": "polite" });
    this.box = element("section", { class: "bo-guide", "data-role": "guide", "aria-label": "Try this: from the paper to spillover" },
      element("h2", { class: "bo-guide-title", text: "Try this: from the paper to spillover" }),
      element("ol", { class: "bo-guide-steps" }, ...this.buttons),
      this.say);
    container.append(this.box);
    this.step = null;
  }

  go(step) {
    this.step = step;
    this.pending = true;
    for (const li of this.buttons) {
      const b = li.firstChild;
      if (b.dataset.step === step.id) b.setAttribute("aria-current", "step");
      else b.removeAttribute("aria-current");
    }
    this.say.textContent = "computing…";
    this.actions.go(step.make());
  }

  /** An analysis is shown: the step's sentence if it is of the step's scenario. */
  shown(analysis, scenario) {
    if (!this.step) return;
    if (JSON.stringify(completeScenario(this.step.make())) !== JSON.stringify(scenario)) {
      // the user went on from the step: its sentence no longer describes the figures
      if (!this.pending) {
        this.say.dataset.stale = "true";
        this.say.textContent = `You changed step ${STEPS.indexOf(this.step) + 1}'s scenario: click a step to go back to the path.`;
      }
      return;
    }
    delete this.say.dataset.stale;
    this.say.textContent = this.step.say(analysis, scenario);
    if (this.pending) this.actions.look(this.step.look, this.step.highlight && this.step.highlight(analysis));
    this.pending = false;
  }
}
