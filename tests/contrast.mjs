// A contrast audit that runs in the page (page.evaluate(auditContrast,
// selector)): for every visible text of the widget (in its shadow root too)
// the WCAG contrast of its computed colour against the first opaque
// background behind it; for every field and button, its border against
// that background (non-text contrast). Disabled controls are exempt, as in
// WCAG. Returns the failures, each with its text, colours and ratio, and
// the canvas backgrounds' colours.

export function auditContrast(selector) {
  const parse = (c) => {
    const m = /rgba?\(([\d.]+)[ ,]+([\d.]+)[ ,]+([\d.]+)(?:[ ,/]+([\d.]+))?\)/.exec(c);
    return m ? [Number(m[1]), Number(m[2]), Number(m[3]), m[4] === undefined ? 1 : Number(m[4])] : null;
  };
  const lum = ([r, g, b]) => {
    const f = (c) => {
      const v = c / 255;
      return v <= 0.03928 ? v / 12.92 : ((v + 0.055) / 1.055) ** 2.4;
    };
    return 0.2126 * f(r) + 0.7152 * f(g) + 0.0722 * f(b);
  };
  const ratio = (a, b) => {
    const [x, y] = [lum(a), lum(b)].sort((p, q) => q - p);
    return (x + 0.05) / (y + 0.05);
  };
  const parent = (n) => (n.parentNode && n.parentNode.nodeType === 11 ? n.parentNode.host : n.parentElement);
  const background = (el) => {
    // composite the translucent layers over the first opaque one (white at the end)
    const layers = [];
    for (let at = el; at; at = parent(at)) {
      const c = parse(getComputedStyle(at).backgroundColor);
      if (c && c[3] > 0) layers.push(c);
      if (c && c[3] >= 0.99) break;
    }
    let out = canvasColour;
    for (const c of layers.reverse()) out = out.map((v, i) => c[3] * c[i] + (1 - c[3]) * v);
    return out;
  };
  const visible = (el) => {
    if (!el.getClientRects().length) return false;
    for (let at = el; at; at = parent(at)) {
      const s = getComputedStyle(at);
      if (s.visibility === "hidden" || s.display === "none") return false;
      if (at.classList && at.classList.contains("bo-alt")) return false;
    }
    return true;
  };
  // the page's own background where nothing behind is opaque (the
  // "Canvas" system colour: dark under a dark color-scheme)
  const probe = document.createElement("div");
  probe.style.background = "Canvas";
  document.body.append(probe);
  const canvasColour = parse(getComputedStyle(probe).backgroundColor).slice(0, 3);
  probe.remove();
  const roots = [...document.querySelectorAll(selector)];
  // widgets inside shadow roots (marimo, anywidget hosts)
  const walk = (node) => {
    for (const el of node.querySelectorAll("*")) {
      if (el.shadowRoot) {
        roots.push(...el.shadowRoot.querySelectorAll(selector));
        walk(el.shadowRoot);
      }
    }
  };
  walk(document);
  const failures = [];
  let texts = 0;
  let controls = 0;
  const canvases = [];
  for (const root of roots) {
    for (const el of root.querySelectorAll("*")) {
      if (!visible(el)) continue;
      const style = getComputedStyle(el);
      const disabled = el.closest(":disabled") || el.matches(":disabled") || el.closest('[aria-disabled="true"]');
      const own = [...el.childNodes].some((n) => n.nodeType === 3 && n.textContent.trim());
      if (own && !disabled) {
        const fg = parse(style.color);
        const bg = background(el);
        const r = ratio(fg, bg);
        texts += 1;
        // large text (>= 24 px, or 18.66 px bold) needs 3:1
        const size = parseFloat(style.fontSize);
        const large = size >= 24 || (size >= 18.66 && Number(style.fontWeight) >= 700);
        if (r < (large ? 3 : 4.5)) failures.push({ kind: "text", text: el.textContent.trim().slice(0, 40), color: style.color, background: `rgb(${bg.map(Math.round)})`, ratio: Number(r.toFixed(2)) });
      }
      const field = el.matches("button, select, textarea, input:not([type=checkbox]):not([type=radio]):not([type=range]):not([type=file]):not([type=hidden])");
      if (field && !disabled) {
        controls += 1;
        const width = parseFloat(style.borderTopWidth);
        const border = parse(style.borderTopColor);
        const bg = background(parent(el));
        const r = border ? ratio(border, bg) : 0;
        const fill = parse(style.backgroundColor);
        const filled = fill && fill[3] > 0.5 ? ratio(fill, bg) : 1;
        if (!(width >= 1 && r >= 3) && filled < 3) failures.push({ kind: "control", text: (el.textContent || el.getAttribute("aria-label") || el.tagName).trim().slice(0, 40), border: `${style.borderTopWidth} ${style.borderTopColor}`, background: `rgb(${bg.map(Math.round)})`, ratio: Number(r.toFixed(2)) });
      }
      if (el.tagName === "CANVAS" && el.width > 0) {
        const px = el.getContext("2d").getImageData(1, 1, 1, 1).data;
        canvases.push([px[0], px[1], px[2]]);
      }
    }
  }
  return { failures, texts, controls, canvases, widgets: roots.length, themes: roots.map((r) => r.dataset.theme) };
}
