"""Executes a notebook top to bottom in a fresh kernel (nbclient), failing on any error:
how ./test.sh checks that examples/python/spsd1.ipynb runs.

    python examples/python/run_notebook.py examples/python/spsd1.ipynb
"""

import sys
import time
from pathlib import Path

import nbclient
import nbformat

path = Path(sys.argv[1]).resolve()
nb = nbformat.read(path, as_version=4)
t = time.perf_counter()
# Run in the notebook's folder, as Jupyter does; outputs are not written back.
nbclient.NotebookClient(nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(path.parent)}}).execute()
cells = sum(c.cell_type == "code" for c in nb.cells)
print(f"{path.name}: {cells} code cells executed in {time.perf_counter() - t:.1f} s")
