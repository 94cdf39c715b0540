// The custom element <beam-observer-widget> and the Observable view built
// on it (see the class's doc), for pages, course notes and notebooks.

import { mount } from "./widget.js";

/**
 * <beam-observer-widget scenario='{"modes": 8}' hash></beam-observer-widget>
 *
 * - `scenario` (attribute, JSON; or the property) may change at any time:
 *   the widget recomputes.
 * - `hash` keeps the scenario in the URL under the attribute's value, the
 *   element's id, or "scenario" (one key per widget).
 * - `theme`: "light", "dark", or "auto" (the default: the host's theme,
 *   followed as it changes).
 * - `.value` is `{scenario, summary}` (contract.md, "Notebook hosts"); an
 *   `input` event fires on the element after every computation, so that
 *   an Observable view or any page script can follow it. The controls' own
 *   input events stay inside.
 * - Removing the element ends its worker; putting it back starts a new one
 *   on the last scenario.
 */
export class BeamObserverElement extends HTMLElement {
  static get observedAttributes() {
    return ["scenario"];
  }

  constructor() {
    super();
    this.value = { scenario: null, summary: null };
    this.addEventListener("input", (e) => {
      if (e.target !== this) e.stopImmediatePropagation();
    });
    this.addEventListener("summary", (e) => {
      this.value = { scenario: this.widget ? this.widget.getScenario() : null, summary: e.detail };
      this.dispatchEvent(new Event("input", { bubbles: true }));
    });
  }

  /** The scenario to show: the attribute's JSON, or what was set as the property. */
  get scenario() {
    return this.widget ? this.widget.getScenario() : this.pending || this.parsed().scenario;
  }

  set scenario(value) {
    if (this.widget) this.widget.load(value || {});
    else this.pending = value || {};
  }

  parsed() {
    const attribute = this.getAttribute("scenario");
    if (!attribute) return { scenario: {} };
    try {
      const value = JSON.parse(attribute);
      if (typeof value !== "object" || value === null || Array.isArray(value)) throw new Error("not a JSON object");
      return { scenario: value };
    } catch (e) {
      return { scenario: {}, error: `beam-observer-widget: the scenario attribute is not a valid JSON object (${e.message})` };
    }
  }

  /** Mounts the widget (on connection, or at once for a view). */
  start() {
    clearTimeout(this.ending);
    if (this.widget) return;
    const { scenario, error } = this.parsed();
    const hash = this.hasAttribute("hash") ? this.getAttribute("hash") || this.id || "scenario" : false;
    this.widget = mount(this, this.kept || this.pending || scenario, { hash, theme: this.getAttribute("theme") || "auto" });
    this.pending = null;
    this.value = { scenario: this.widget.getScenario(), summary: null };
    if (error) this.widget.banner(error);
  }

  connectedCallback() {
    this.start();
  }

  attributeChangedCallback(_name, old, value) {
    if (!this.widget || old === value) return;
    const { scenario, error } = this.parsed();
    if (error) this.widget.banner(error);
    else this.widget.load(scenario);
  }

  disconnectedCallback() {
    // a move within the page reconnects at once: end the worker only when
    // the element stays out of the document
    clearTimeout(this.ending);
    this.ending = setTimeout(() => {
      if (this.isConnected) return;
      this.destroy();
    }, 0);
  }

  /** Ends the widget now (its worker, timers, listeners). */
  destroy() {
    clearTimeout(this.ending);
    if (!this.widget) return;
    this.kept = this.widget.getScenario();
    this.widget.destroy();
    this.widget = null;
  }
}

if (typeof customElements !== "undefined" && !customElements.get("beam-observer-widget")) customElements.define("beam-observer-widget", BeamObserverElement);

/**
 * An Observable view: a live widget whose `.value` is `{scenario, summary}`,
 * firing `input` after every computation (`const beam = view(beamView({modes:
 * 8}))` in a notebook). Its worker ends when the element leaves the page
 * (a re-run cell) or when `invalidation` resolves.
 */
export function view(scenario = {}, { invalidation } = {}) {
  const el = document.createElement("beam-observer-widget");
  el.scenario = scenario;
  el.start();
  if (invalidation) invalidation.then(() => el.destroy());
  return el;
}
