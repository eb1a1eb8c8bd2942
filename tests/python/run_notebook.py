"""Executes a notebook top to bottom with nbclient (a cell that raises fails it), in a
scratch folder so that the notebook's output files never land in the source tree.
Usage: python3 run_notebook.py NOTEBOOK.ipynb"""

import os
import shutil
import sys
import tempfile
from pathlib import Path

import nbformat
from nbclient import NotebookClient


def main(path):
    path = Path(path).resolve()
    nb = nbformat.read(path, as_version=4)
    with tempfile.TemporaryDirectory() as work:
        # The notebooks find the shipped cases through RAGMOP_SOURCE_DIR.
        os.environ.setdefault("RAGMOP_SOURCE_DIR", str(path.parents[1]))
        NotebookClient(nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": work}}).execute()
    print(f"{path.name}: {len(nb.cells)} cells executed")


if __name__ == "__main__":
    main(sys.argv[1])
