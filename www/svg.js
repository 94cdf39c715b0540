// A drawing context with the part of CanvasRenderingContext2D that the
// plotter uses, which records SVG instead of pixels: the same draw code
// makes a figure's PNG (canvas) and its SVG (this), so the two never differ.

const escaped = (s) => String(s).replace(/&/g, "&amp;").replace(/</g, "&lt;").replace(/>/g, "&gt;").replace(/"/g, "&quot;");
const n = (v) => Number(v.toFixed(2));

let measurer = null;

export class SvgContext {
  constructor(width, height) {
    this.width = width;
    this.height = height;
    this.parts = [];
    this.path = "";
    this.clips = 0;
    this.state = { fillStyle: "#000", strokeStyle: "#000", lineWidth: 1, font: "11px sans-serif", textAlign: "start", textBaseline: "alphabetic", dash: [], transform: "", clip: null };
    this.stack = [];
    for (const key of ["fillStyle", "strokeStyle", "lineWidth", "font", "textAlign", "textBaseline"]) {
      Object.defineProperty(this, key, { get: () => this.state[key], set: (v) => (this.state[key] = v) });
    }
  }

  save() {
    this.stack.push({ ...this.state, dash: [...this.state.dash] });
  }

  restore() {
    if (this.stack.length) this.state = this.stack.pop();
  }

  setTransform() {}

  translate(x, y) {
    this.state.transform += ` translate(${n(x)} ${n(y)})`;
  }

  rotate(angle) {
    this.state.transform += ` rotate(${n((angle * 180) / Math.PI)})`;
  }

  setLineDash(dash) {
    this.state.dash = [...dash];
  }

  beginPath() {
    this.path = "";
  }

  moveTo(x, y) {
    this.path += `M${n(x)} ${n(y)}`;
  }

  lineTo(x, y) {
    this.path += `L${n(x)} ${n(y)}`;
  }

  rect(x, y, w, h) {
    this.path += `M${n(x)} ${n(y)}h${n(w)}v${n(h)}h${n(-w)}Z`;
  }

  arc(x, y, r, start, end) {
    // the plotter draws full circles only
    void start;
    void end;
    this.path += `M${n(x - r)} ${n(y)}a${n(r)} ${n(r)} 0 1 0 ${n(2 * r)} 0a${n(r)} ${n(r)} 0 1 0 ${n(-2 * r)} 0`;
  }

  clip() {
    const id = `c${++this.clips}`;
    this.parts.push(`<clipPath id="${id}"><path d="${this.path}"/></clipPath>`);
    this.state.clip = id;
  }

  attributes() {
    const s = this.state;
    return (s.transform ? ` transform="${s.transform.trim()}"` : "") + (s.clip ? ` clip-path="url(#${s.clip})"` : "");
  }

  stroke() {
    if (!this.path) return;
    const dash = this.state.dash.length ? ` stroke-dasharray="${this.state.dash.join(" ")}"` : "";
    this.parts.push(`<path d="${this.path}" fill="none" stroke="${escaped(this.state.strokeStyle)}" stroke-width="${this.state.lineWidth}"${dash}${this.attributes()}/>`);
  }

  fill() {
    if (this.path) this.parts.push(`<path d="${this.path}" fill="${escaped(this.state.fillStyle)}"${this.attributes()}/>`);
  }

  clearRect() {}

  fillRect(x, y, w, h) {
    this.parts.push(`<rect x="${n(x)}" y="${n(y)}" width="${n(w)}" height="${n(h)}" fill="${escaped(this.state.fillStyle)}"${this.attributes()}/>`);
  }

  strokeRect(x, y, w, h) {
    this.parts.push(`<rect x="${n(x)}" y="${n(y)}" width="${n(w)}" height="${n(h)}" fill="none" stroke="${escaped(this.state.strokeStyle)}" stroke-width="${this.state.lineWidth}"${this.attributes()}/>`);
  }

  measureText(text) {
    measurer = measurer || document.createElement("canvas").getContext("2d");
    measurer.font = this.state.font;
    return measurer.measureText(text);
  }

  fillText(text, x, y) {
    const anchor = { center: "middle", right: "end", end: "end" }[this.state.textAlign] || "start";
    const baseline = { top: "hanging", middle: "central", bottom: "text-after-edge" }[this.state.textBaseline] || "alphabetic";
    const [, weight, size, family] = /^(?:(\d+|bold)\s+)?(\d+(?:\.\d+)?)px\s+(.*)$/.exec(this.state.font) || [];
    this.parts.push(
      `<text x="${n(x)}" y="${n(y)}" font-size="${size || 11}" font-family="${escaped(family || "sans-serif")}"${weight ? ` font-weight="${weight}"` : ""} text-anchor="${anchor}" dominant-baseline="${baseline}" fill="${escaped(this.state.fillStyle)}"${this.attributes()}>${escaped(text)}</text>`,
    );
  }

  /** The SVG document. */
  toString() {
    return `<svg xmlns="http://www.w3.org/2000/svg" width="${this.width}" height="${this.height}" viewBox="0 0 ${this.width} ${this.height}">${this.parts.join("")}</svg>\n`;
  }
}
