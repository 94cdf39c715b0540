"""The example notebook runs headless from top to bottom (nbclient, a real
kernel, no browser) and prints the paper's numbers: every number comes
from the kernel's core, so "Run All" sees them at once. The rendered
widgets are tested in JupyterLab itself (tests/hosts/jupyterlab.mjs in the
repository)."""

import re
import subprocess
import sys
from pathlib import Path

import nbformat
from conftest import PAPER
from nbclient import NotebookClient

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "paper.ipynb"


def test_example_notebook_is_valid_nbformat():
    """Every cell has its id (nbformat 4.5): a cell without one is a warning
    today and an error in nbformat's next versions."""
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        nb = nbformat.read(EXAMPLE, as_version=4)
        nbformat.validate(nb)
    ids = [cell.get("id") for cell in nb.cells]
    assert all(ids) and len(set(ids)) == len(ids), "every cell has its own id"


def test_example_notebook_prints_the_papers_numbers():
    nb = nbformat.read(EXAMPLE, as_version=4)
    NotebookClient(nb, timeout=300, kernel_name="python3", allow_errors=False).execute()
    outputs = [o for cell in nb.cells if cell.cell_type == "code" for o in cell.get("outputs", [])]
    assert not [o for o in outputs if o.output_type == "error"]
    widgets = [o for o in outputs if "application/vnd.jupyter.widget-view+json" in o.get("data", {})]
    assert len(widgets) == 7, "one widget per section, each with its own scenario"
    figures = [o for o in outputs if "image/png" in o.get("data", {})]
    assert len(figures) >= 2, "the sweep, the mode shape and the error series are plotted"
    printed = "".join(o.get("text", "") for o in outputs if o.output_type == "stream")
    # the notebook prints them rounded to 3 decimals (its own format)
    listed = re.search(r"eigenvalues \(1/s\^2\): \[([^\]]*)\]", printed).group(1)
    assert [float(x) for x in listed.split(",")] == [round(x, 3) for x in PAPER]
    assert "slowest error decay: 1.296e-07 1/s (mode 4)" in printed
    # the node of mode 4 next to the sensor explains it, and the sweep finds it
    node = float(re.search(r"its nearest node: ([\d.]+) m", printed).group(1))
    assert abs(node - 1.4066) < 5e-4
    swept = float(re.search(r"slowest observer is at l0 = ([\d.]+) m", printed).group(1))
    assert abs(swept - node) < 0.01, "within a step of the sweep's grid"
    assert "unobservable modes: [1, 4, 6] rank 6" in printed
    assert "their kinds: ['node', 'coupled', 'coupled', 'node', 'coupled', 'node']" in printed
    assert "observable: True rank 12" in printed
    assert re.search(r"best gamma [\d.e+]+: slowest decay [\d.]+ 1/s \(mode \d\), \d+x the paper's", printed)
    k, l = (float(x) for x in re.findall(r"max relative difference ([\d.e+-]+)", printed))
    assert k < 1e-8 and l < 1e-6, "python-control's LQR and LQE give the tool's gains"
    assert "N = 4: stable True" in printed
    assert "N = 2: stable False spillover modes [4, 8, 10]" in printed
    assert "'beam.l0: must lie strictly between 0 and l (got 2.5; l = 1.875)'" in printed
    assert "zeta_1 = 0.0100" in printed
    assert "resonances from 1 to 1e4 rad/s: the beam 28, the 6-mode model 6; the first it lacks: 608.6 rad/s" in printed


def test_nbconvert_execute_sees_the_kernels_numbers(tmp_path):
    # `jupyter nbconvert --execute`, as a user runs it: no front end, and the
    # cell after the widget's reads the numbers the kernel computed (at
    # l0 = l/2 mode 1 is the bare beam's mode 2, lambda = (2 pi / l)^4 EI / rho)
    source = tmp_path / "l0.ipynb"
    nb = nbformat.v4.new_notebook(cells=[
        nbformat.v4.new_code_cell("from beam_observer import BeamObserver\nw = BeamObserver(scenario={'beam': {'l0': 1.875 / 2}})\nw"),
        nbformat.v4.new_code_cell("print(w.summary['observability']['unobservable_modes'], repr(w.summary['eigenvalues'][0]))"),
    ])
    nbformat.write(nb, source)
    subprocess.run([sys.executable, "-m", "nbconvert", "--to", "notebook", "--execute", "--output", "done.ipynb", str(source)],
                   check=True, capture_output=True, cwd=tmp_path)
    done = nbformat.read(tmp_path / "done.ipynb", as_version=4)
    printed = "".join(o.get("text", "") for o in done.cells[1].outputs if o.output_type == "stream")
    unobservable, first = re.fullmatch(r"(\[.*\]) (\S+)\n", printed).groups()
    assert unobservable == "[1, 4, 6]"
    import math
    assert abs(float(first) - (2 * math.pi / 1.875) ** 4 * 7.1e10 * 1.6875e-10 / 0.5985) < 1e-9 * float(first)
