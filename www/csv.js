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
