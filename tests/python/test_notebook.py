"""docs/examples/lab_loop.ipynb executed as a user would run it (so it never rots).

The notebook is copied to a temporary folder and run there by nbconvert on
the Python under test (its runs land in that folder); VRTHS_EXAMPLE_SHORT=1
shortens its records and budgets. The notebook checks its own physics (the
identified plant against the simulated table's Tab. 2 values, the tuned
controller against the untuned one); here a failed cell fails the test.
"""
import json
import os
import shutil
import subprocess
import sys

import pytest


def test_lab_loop_notebook_executes(root, tmp_path):
    pytest.importorskip("nbconvert", reason="the notebook needs Debian's jupyter-nbconvert "
                        "(scripts/install-deps.sh installs it)")
    nb = tmp_path / "lab_loop.ipynb"
    shutil.copy(root / "docs" / "examples" / "lab_loop.ipynb", nb)
    env = dict(os.environ, VRTHS_EXAMPLE_SHORT="1", MPLBACKEND="Agg")
    # The kernel is this Python (the one the module was built for), with its path.
    env["PYTHONPATH"] = os.pathsep.join(p for p in sys.path if p)
    done = subprocess.run(
        [sys.executable, "-m", "nbconvert", "--to", "notebook", "--execute",
         "--ExecutePreprocessor.timeout=600", "--ExecutePreprocessor.kernel_name=python3",
         "--output", "executed.ipynb", str(nb)],
        cwd=tmp_path, env=env, capture_output=True, text=True, timeout=900)
    assert done.returncode == 0, done.stderr[-3000:]
    cells = json.loads((tmp_path / "executed.ipynb").read_text())["cells"]
    outputs = [o for c in cells if c["cell_type"] == "code" for o in c.get("outputs", [])]
    assert not [o for o in outputs if o.get("output_type") == "error"]
    # Its figures were drawn (matplotlib's inline PNGs).
    assert sum("image/png" in o.get("data", {}) for o in outputs) >= 3
