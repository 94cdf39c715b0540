"""The example notebook runs headless from top to bottom (nbclient, a real
kernel): no cell raises. Without a browser no widget computes, so the
summary cells print that they are waiting; the rendered widget is tested in
JupyterLab itself (tests/hosts/jupyterlab.mjs in the repository)."""

from pathlib import Path

import nbformat
from nbclient import NotebookClient

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "paper.ipynb"


def test_example_notebook_runs_without_errors():
    nb = nbformat.read(EXAMPLE, as_version=4)
    NotebookClient(nb, timeout=120, kernel_name="python3", allow_errors=False).execute()
    outputs = [o for cell in nb.cells if cell.cell_type == "code" for o in cell.get("outputs", [])]
    assert not [o for o in outputs if o.output_type == "error"]
    widgets = [o for o in outputs if "application/vnd.jupyter.widget-view+json" in o.get("data", {})]
    assert len(widgets) == 3, "the paper preset, the half-span beam and the loop are shown as widgets"
    printed = "".join(o.get("text", "") for o in outputs if o.output_type == "stream")
    assert "no summary yet" in printed
