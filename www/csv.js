// CSV export of the simulated series. Pure, tested in node.

function column(name, values) {
  return { name, values };
}

/** The columns of the series CSV: time, the error measures, then per mode and per sensor. */
export function seriesColumns(analysis) {
  const s = analysis.simulation;
  if (!s) return [];
  const columns = [
    column("t_s", s.t),
    column("error_norm2", s.error_norm2),
    column("lyapunov", s.lyapunov),
    column("deflection_error2", s.deflection_error2),
  ];
  s.mode_error_energy.forEach((v, j) => columns.push(column(`mode_error_energy_${j + 1}`, v)));
  s.q.forEach((v, j) => columns.push(column(`q_${j + 1}`, v)));
  s.q_hat.forEach((v, j) => columns.push(column(`q_hat_${j + 1}`, v)));
  s.y.forEach((v, k) => columns.push(column(`y_${k + 1}`, v)));
  s.y_hat.forEach((v, k) => columns.push(column(`y_hat_${k + 1}`, v)));
  // with feedback: the applied inputs and the plant's energy with and without it
  if (s.energy) {
    s.u.forEach((v, i) => columns.push(column(`u_${i}`, v)));
    columns.push(column("energy", s.energy), column("open_loop_energy", s.open_loop_energy));
  }
  return columns;
}

/** RFC 4180 CSV text of the columns (full double precision). */
export function toCsv(columns) {
  if (columns.length === 0) return "";
  const rows = [columns.map((c) => c.name).join(",")];
  const n = Math.min(...columns.map((c) => c.values.length));
  for (let i = 0; i < n; i++) rows.push(columns.map((c) => String(c.values[i])).join(","));
  return rows.join("\r\n") + "\r\n";
}

/** The columns of the mode table's CSV: every mode's numbers, every sensor's c and every input's b. */
export function modeColumns(analysis) {
  const modes = analysis.modes;
  if (!modes.length) return [];
  const columns = [
    column("mode", modes.map((m) => m.index)),
    column("lambda_1_per_s2", modes.map((m) => m.lambda)),
    column("omega_rad_per_s", modes.map((m) => m.omega)),
    column("f_hz", modes.map((m) => m.hz)),
    column("kind", modes.map((m) => m.kind)),
    column("w_l0", modes.map((m) => m.w_l0)),
  ];
  modes[0].c.forEach((_, s) => columns.push(column(`c_${s + 1}`, modes.map((m) => m.c[s]))));
  modes[0].b.forEach((_, i) => columns.push(column(`b_${i}`, modes.map((m) => m.b[i]))));
  columns.push(
    column("margin", modes.map((m) => m.margin)),
    column("decay_rate_1_per_s", modes.map((m) => m.decay_rate)),
    column("zeta", modes.map((m) => m.zeta)),
    column("observed", modes.map((m) => (m.observed ? "yes" : "no"))),
  );
  return columns;
}

/**
 * The eigenvalues' CSV columns, one row per eigenvalue: which set it
 * belongs to (the model's lambda_j, the observer's error, the loop's open
 * and closed), its real and imaginary parts.
 */
export function eigenvalueColumns(analysis) {
  const rows = [];
  analysis.eigenvalues.forEach((v, j) => rows.push(["lambda", j + 1, v, 0]));
  analysis.observer.error_eigenvalues.forEach(([re, im], k) => rows.push(["observer_error", k + 1, re, im]));
  if (analysis.control) {
    analysis.control.open_loop_eigenvalues.forEach(([re, im], k) => rows.push(["loop_open", k + 1, re, im]));
    analysis.control.closed_loop_eigenvalues.forEach(([re, im], k) => rows.push(["loop_closed", k + 1, re, im]));
  }
  return [
    column("set", rows.map((r) => r[0])),
    column("index", rows.map((r) => r[1])),
    column("re", rows.map((r) => r[2])),
    column("im", rows.map((r) => r[3])),
  ];
}
