# The beam-observer widget in marimo: `marimo edit examples/marimo_app.py`
# (or `marimo run` for the app view). The second cell reads the widget's
# summary reactively: the kernel computes it (the same core as the
# browser) for every scenario, the one set here and every edit made in the
# widget, and the cell re-runs.
import marimo

app = marimo.App(width="full")


@app.cell
def _():
    import marimo as mo
    from beam_observer import BeamObserver

    beam = mo.ui.anywidget(BeamObserver(scenario={"modes": 6}))
    beam
    return beam, mo


@app.cell
def _(beam, mo):
    summary = beam.value.get("summary") or {}
    if summary.get("error"):
        text = f"Refused: {summary['error']}"
    else:
        eigenvalues = ", ".join(f"{x:.6g}" for x in summary["eigenvalues"])
        observable = summary["observability"]["observable"]
        text = (
            f"**Eigenvalues (1/s²):** <span data-role='marimo-eigenvalues'>{eigenvalues}</span>  \n"
            f"Observable: {observable}; slowest error decay "
            f"{summary['observer']['slowest_decay_rate']:.3g} 1/s (mode {summary['observer']['slowest_mode']})"
        )
    mo.md(text)
    return


if __name__ == "__main__":
    app.run()
