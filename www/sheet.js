// Every figure shown, on one sheet for a paper or a slide: the plots in two
// columns, each drawn for print (the light theme, one width for all) at the
// export scale, under a title line.

import { printCanvas } from "./plot.js";
import { THEMES } from "./theme.js";

/** The width in CSS pixels each figure is drawn at on the sheet. */
export const SHEET_FIGURE_WIDTH = 560;
const GAP = 12;
const HEAD = 30;

/**
 * The sheet's layout for figures of these heights: where each goes and the
 * sheet's size, in CSS pixels (pure; tested in node).
 */
export function sheetLayout(heights, columns = 2, width = SHEET_FIGURE_WIDTH) {
  const cells = [];
  let y = HEAD;
  for (let i = 0; i < heights.length; i += columns) {
    const row = heights.slice(i, i + columns);
    row.forEach((h, k) => cells.push({ x: GAP + k * (width + GAP), y, width, height: h }));
    y += Math.max(...row) + GAP;
  }
  return { cells, width: GAP + Math.min(columns, Math.max(1, heights.length)) * (width + GAP), height: y };
}

/** One canvas with `plots` (Plot objects) laid out under `title`, `scale` pixels per CSS pixel. */
export function figureSheet(plots, title, scale) {
  const layout = sheetLayout(plots.map((p) => p.options.height));
  return printCanvas(layout.width, layout.height, scale, (ctx) => {
    const paper = THEMES.light;
    ctx.fillStyle = paper.bg;
    ctx.fillRect(0, 0, layout.width, layout.height);
    ctx.fillStyle = paper.fg;
    ctx.font = "600 14px system-ui, sans-serif";
    ctx.textBaseline = "middle";
    ctx.fillText(title, GAP, HEAD / 2);
    plots.forEach((plot, i) => {
      const cell = layout.cells[i];
      ctx.save();
      ctx.setTransform(scale, 0, 0, scale, cell.x * scale, cell.y * scale);
      plot.render(ctx, cell.width, cell.height);
      ctx.restore();
    });
  });
}
