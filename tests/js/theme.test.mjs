// The themes' colours against WCAG's thresholds (text 4.5:1, graphics 3:1),
// the roles resolved per theme, and the print sheet's layout.
import { test } from "node:test";
import assert from "node:assert/strict";
import { THEMES, COLORS, ROLE, contrast, paint, parseColor } from "../../www/theme.js";
import { sheetLayout, SHEET_FIGURE_WIDTH } from "../../www/sheet.js";

test("WCAG's contrast of black on white is 21 and of #767676 on white 4.54", () => {
  assert.ok(Math.abs(contrast("#000000", "#ffffff") - 21) < 1e-12);
  assert.ok(Math.abs(contrast("#767676", "#ffffff") - 4.54) < 0.01);
  assert.deepEqual(parseColor("rgba(1, 2, 3, 0.5)"), [1, 2, 3, 0.5]);
  assert.deepEqual(parseColor("#abc"), [0xaa, 0xbb, 0xcc, 1]);
});

for (const theme of Object.values(THEMES)) {
  test(`${theme.name}: text at 4.5:1, every series colour and the frame at 3:1 against the background`, () => {
    for (const role of ["fg", "muted"]) assert.ok(contrast(theme[role], theme.bg) >= 4.5, `${role} ${theme[role]}`);
    for (const role of ["frame", "ref", "cursor"]) assert.ok(contrast(theme[role], theme.bg) >= 3, `${role} ${theme[role]}`);
    theme.palette.forEach((c, i) => assert.ok(contrast(c, theme.bg) >= 3, `c${i} ${c}: ${contrast(c, theme.bg).toFixed(2)}`));
    assert.equal(new Set(theme.palette).size, theme.palette.length, "distinct colours");
  });
}

test("roles resolve per theme; literal colours pass through", () => {
  assert.equal(COLORS.length, 10);
  assert.equal(paint(THEMES.light, COLORS[3]), THEMES.light.palette[3]);
  assert.equal(paint(THEMES.dark, COLORS[3]), THEMES.dark.palette[3]);
  assert.equal(paint(THEMES.dark, "spill"), THEMES.dark.palette[Number(ROLE.spill[1])]);
  assert.equal(paint(THEMES.dark, "muted"), THEMES.dark.muted);
  assert.equal(paint(THEMES.light, "fill:sensor"), THEMES.light.fills.sensor);
  assert.equal(paint(THEMES.light, "#123456"), "#123456");
});

test("the sheet: two figures a row, each row as tall as its tallest, nothing overlapping", () => {
  const heights = [240, 240, 260, 220, 240];
  const { cells, width, height } = sheetLayout(heights);
  assert.equal(cells.length, 5);
  assert.equal(width, 12 + 2 * (SHEET_FIGURE_WIDTH + 12));
  assert.equal(height, 30 + (240 + 12) + (260 + 12) + (240 + 12));
  for (const [i, a] of cells.entries()) {
    for (const b of cells.slice(i + 1)) {
      const apart = a.x + a.width <= b.x || b.x + b.width <= a.x || a.y + a.height <= b.y || b.y + b.height <= a.y;
      assert.ok(apart, `${JSON.stringify(a)} and ${JSON.stringify(b)}`);
    }
    assert.ok(a.x + a.width <= width && a.y + a.height <= height);
  }
});
