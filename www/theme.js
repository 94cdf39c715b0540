// Light and dark: the colours of the figures (their chrome and one
// colour-blind-safe palette per theme, after Okabe & Ito, every colour at
// least 3:1 against its background and text at least 4.5:1, tested), and
// which theme the host shows: the widget's own `theme` option, JupyterLab
// (`data-jp-theme-light`), VS Code (`body.vscode-dark`), marimo
// (`body.dark-theme`, `.dark`), the background the widget sits on, and last
// the system's `prefers-color-scheme`. Figures name colours by role ("c0"
// .. "c9", "fg", "muted", "ref", ...), resolved here when they are drawn,
// so that a theme change redraws them without recomputing anything.
// Exports are drawn in the light theme ("paper"), whatever the screen shows.

/** The palette's roles: series colours c0..c9 and the chrome. */
export const THEMES = {
  light: {
    name: "light",
    bg: "#ffffff",
    fg: "#111111",
    muted: "#555555",
    grid: "#e6e6e6",
    frame: "#444444",
    ref: "#767676",
    cursor: "#000000",
    palette: ["#0072B2", "#D55E00", "#117733", "#946C00", "#7B3294", "#8C510A", "#B0307A", "#00748A", "#6E6E6E", "#6B6B00"],
    fills: { sensor: "rgba(0,114,178,0.15)", actuator: "rgba(178,95,0,0.18)", span: "rgba(178,95,0,0.18)" },
  },
  dark: {
    name: "dark",
    bg: "#1b1b1f",
    fg: "#ececec",
    muted: "#b5b5b5",
    grid: "#3a3a40",
    frame: "#b0b0b0",
    ref: "#9a9a9a",
    cursor: "#ffffff",
    palette: ["#56B4E9", "#FF7A7A", "#2BC38F", "#E6A800", "#C18FE0", "#D9A066", "#EE88C4", "#5FD7E8", "#A0A0A0", "#CFCF55"],
    fills: { sensor: "rgba(86,180,233,0.22)", actuator: "rgba(230,159,0,0.22)", span: "rgba(230,159,0,0.22)" },
  },
};

/** The series colours, in order, as roles ("c0".."c9"). */
export const COLORS = THEMES.light.palette.map((_, i) => `c${i}`);

/** Semantic roles of the figures, each one of the palette's. */
export const ROLE = { spill: "c1", open: "c8", body: "c2", strain: "c4", displacement: "c0", unmodelled: "c1" };

/**
 * The colour of `color` in `theme`: a role ("c3", "fg", "muted", "ref",
 * "grid", "frame", "cursor", "bg", a ROLE name, "fill:sensor") or a literal
 * CSS colour, passed through.
 */
export function paint(theme, color) {
  if (typeof color !== "string") return color;
  if (/^c\d$/.test(color)) return theme.palette[Number(color[1])];
  if (ROLE[color]) return paint(theme, ROLE[color]);
  if (color.startsWith("fill:")) return theme.fills[color.slice(5)] || color;
  if (color in theme && typeof theme[color] === "string") return theme[color];
  return color;
}

/** The relative luminance of an sRGB colour "#rrggbb" or "rgb(r, g, b)". */
export function luminance(color) {
  const rgb = parseColor(color);
  if (!rgb) return null;
  const [r, g, b] = rgb.slice(0, 3).map((v) => v / 255).map((c) => (c <= 0.03928 ? c / 12.92 : ((c + 0.055) / 1.055) ** 2.4));
  return 0.2126 * r + 0.7152 * g + 0.0722 * b;
}

/** [r, g, b, alpha] of "#rgb", "#rrggbb", "rgb()" or "rgba()"; null otherwise. */
export function parseColor(color) {
  const s = String(color).trim();
  let m = /^#([0-9a-f]{3})$/i.exec(s);
  if (m) return [...m[1]].map((h) => parseInt(h + h, 16)).concat(1);
  m = /^#([0-9a-f]{6})$/i.exec(s);
  if (m) return [0, 2, 4].map((i) => parseInt(m[1].slice(i, i + 2), 16)).concat(1);
  m = /^rgba?\(\s*([\d.]+)[ ,]+([\d.]+)[ ,]+([\d.]+)(?:\s*[,/]\s*([\d.]+%?))?\s*\)$/i.exec(s);
  if (m) {
    const alpha = m[4] === undefined ? 1 : m[4].endsWith("%") ? parseFloat(m[4]) / 100 : Number(m[4]);
    return [Number(m[1]), Number(m[2]), Number(m[3]), alpha];
  }
  return null;
}

/** WCAG's contrast ratio of two opaque colours. */
export function contrast(a, b) {
  const [x, y] = [luminance(a), luminance(b)].sort((p, q) => q - p);
  return (x + 0.05) / (y + 0.05);
}

/**
 * The theme the host shows around `root`: "light" or "dark".
 * `preference`: the widget's option ("light", "dark", or "auto"/absent).
 */
export function detectTheme(root, preference) {
  if (preference === "light" || preference === "dark") return preference;
  const body = document.body;
  if (body) {
    const jupyter = body.dataset.jpThemeLight;
    if (jupyter === "false") return "dark";
    if (jupyter === "true") return "light";
    const classes = body.classList;
    if (classes.contains("vscode-dark") || classes.contains("vscode-high-contrast")) return classes.contains("vscode-high-contrast-light") ? "light" : "dark";
    if (classes.contains("vscode-light")) return "light";
    if (classes.contains("dark-theme") || classes.contains("dark")) return "dark";
    if (classes.contains("light-theme")) return "light";
  }
  const html = document.documentElement;
  if (html.classList.contains("dark") || html.dataset.theme === "dark") return "dark";
  if (html.classList.contains("light") || html.dataset.theme === "light") return "light";
  // the background the widget sits on, where a host paints one
  const behind = backgroundBehind(root);
  if (behind !== null) return behind < 0.2 ? "dark" : "light";
  return window.matchMedia && window.matchMedia("(prefers-color-scheme: dark)").matches ? "dark" : "light";
}

/** The luminance of the first opaque background behind `node` (through shadow roots), or null. */
function backgroundBehind(node) {
  let at = node.parentNode;
  while (at) {
    if (at.nodeType === 11) at = at.host;
    else if (at.nodeType === 1) {
      const rgb = parseColor(getComputedStyle(at).backgroundColor);
      if (rgb && rgb[3] > 0.5) return luminance(`rgb(${rgb[0]}, ${rgb[1]}, ${rgb[2]})`);
      at = at.parentNode;
    } else break;
  }
  return null;
}

/**
 * Keeps `root.dataset.theme` on the host's theme and calls `onChange` when
 * it changes (a JupyterLab theme switch, the system's dark mode); returns
 * the function that stops watching.
 */
export function watchTheme(root, preference, onChange) {
  const update = () => {
    const theme = detectTheme(root, preference);
    if (root.dataset.theme === theme) return;
    root.dataset.theme = theme;
    onChange(theme);
  };
  root.dataset.theme = detectTheme(root, preference);
  const observer = new MutationObserver(update);
  const attributes = ["class", "data-jp-theme-light", "data-theme", "style"];
  if (document.body) observer.observe(document.body, { attributes: true, attributeFilter: attributes });
  observer.observe(document.documentElement, { attributes: true, attributeFilter: attributes });
  const media = window.matchMedia ? window.matchMedia("(prefers-color-scheme: dark)") : null;
  if (media) media.addEventListener("change", update);
  // a host may paint its background only after the widget is placed
  const late = setTimeout(update, 0);
  return () => {
    observer.disconnect();
    if (media) media.removeEventListener("change", update);
    clearTimeout(late);
  };
}

/** The theme of the figure `node` is drawn in, from its widget's root. */
export function themeOf(node) {
  const root = node && node.closest ? node.closest(".bo-widget") : null;
  return THEMES[(root && root.dataset.theme) || "light"] || THEMES.light;
}
