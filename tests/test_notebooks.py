"""The notebooks (jupytext percent scripts, notebooks/NN_name.py) run headless with small settings.

Each script is converted with jupytext and executed by nbclient on a python3 kernel of the
interpreter running the tests, with MHC_NOTEBOOK_SMALL=1; a cell that raises fails the test. The
notebooks read the controller from MHC_CHECKPOINT, default checkpoints/mhc_policy.pt (this test
sets nothing: unset, the default is used). The executed notebooks are kept in out/notebooks/ for
inspection.
"""
from __future__ import annotations

import importlib.util
import json
import os
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOK_DIR = ROOT / "notebooks"
NOTEBOOKS = sorted(NOTEBOOK_DIR.glob("[0-9][0-9]_*.py"))
NEEDS_CHECKPOINT = {"02_controller", "03_fsm", "04_planning"}
CELL_TIMEOUT = 240  # s; a whole small-settings notebook takes well under a minute of CPU
REQUIRED = ("jupytext", "nbclient", "nbformat", "ipykernel")


def test_every_notebook_is_listed():
    names = {p.stem for p in NOTEBOOKS}
    assert {"01_data_and_directives", "02_controller", "03_fsm", "04_planning",
            "05_training_and_eval"} <= names, names


@pytest.fixture(scope="module")
def kernel_dir(tmp_path_factory):
    """A python3 kernelspec for this interpreter (JUPYTER_PATH is searched first), so that the
    notebooks run in the test's environment whatever kernels the machine has installed."""
    missing = [m for m in REQUIRED if importlib.util.find_spec(m) is None]
    if missing:
        pytest.fail(f"the notebook test needs {', '.join(missing)}: pip install -e '.[test]'")
    root = tmp_path_factory.mktemp("jupyter")
    spec = root / "kernels" / "python3"
    spec.mkdir(parents=True)
    (spec / "kernel.json").write_text(json.dumps({
        "argv": [sys.executable, "-m", "ipykernel_launcher", "-f", "{connection_file}"],
        "display_name": "Python 3 (tests)", "language": "python"}))
    return root


@pytest.mark.parametrize("script", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_notebook_runs(script, kernel_dir, monkeypatch):
    import jupytext
    import nbformat
    from nbclient import NotebookClient

    checkpoint = Path(os.environ.get("MHC_CHECKPOINT", "checkpoints/mhc_policy.pt"))
    checkpoint = checkpoint if checkpoint.is_absolute() else ROOT / checkpoint
    if script.stem in NEEDS_CHECKPOINT and not checkpoint.is_file():
        pytest.fail(f"{script.name} needs the controller checkpoint {checkpoint} (or MHC_CHECKPOINT)")
    monkeypatch.setenv("MHC_NOTEBOOK_SMALL", "1")
    monkeypatch.setenv("JUPYTER_PATH", str(kernel_dir))
    monkeypatch.setenv("JUPYTER_PLATFORM_DIRS", "1")
    monkeypatch.setenv("PYDEVD_DISABLE_FILE_VALIDATION", "1")
    monkeypatch.setenv("MUJOCO_GL", os.environ.get("MUJOCO_GL", "egl"))

    notebook = jupytext.read(script)
    assert any(c.cell_type == "markdown" for c in notebook.cells), f"{script.name} has no markdown cells"
    client = NotebookClient(notebook, kernel_name="python3", timeout=CELL_TIMEOUT,
                            resources={"metadata": {"path": str(NOTEBOOK_DIR)}})
    started = time.perf_counter()
    try:
        client.execute()
    finally:
        out = ROOT / "out" / "notebooks"
        out.mkdir(parents=True, exist_ok=True)
        nbformat.write(notebook, out / f"{script.stem}.ipynb")
    seconds = time.perf_counter() - started
    print(f"{script.name}: {seconds:.1f} s")
    errors = [o for c in notebook.cells if c.cell_type == "code" for o in c.get("outputs", [])
              if o.get("output_type") == "error"]
    assert not errors, errors
