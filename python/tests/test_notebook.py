"""The example notebook (examples/paper_case.ipynb: the paper case, its Campbell diagram
with matplotlib, a small study) executes without error, with the kernel of this
environment, from its own folder as Jupyter would run it."""

import nbformat
from nbclient import NotebookClient


def test_example_notebook_executes(root):
    path = root / "examples" / "paper_case.ipynb"
    nb = nbformat.read(path, as_version=4)
    NotebookClient(nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(path.parent)}}).execute()
    outputs = [o for cell in nb.cells if cell.cell_type == "code" for o in cell.get("outputs", [])]
    assert not [o for o in outputs if o.get("output_type") == "error"]
    # The Campbell figure was drawn (matplotlib's inline PNG) and the study table shown.
    assert any("image/png" in o.get("data", {}) for o in outputs)
    assert any("hook_load" in o.get("data", {}).get("text/plain", "") for o in outputs)
