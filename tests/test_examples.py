"""Every example in examples/ runs: notebooks through nbclient, scripts with this Python.

Outputs go to a temporary folder named by ``SCURVE_PTP_OUT`` (cwd is a temp dir too), never
into the repository. The committed notebooks carry no outputs. Notebook cells assert the key
numbers (e.g. the paper's 1.3461 s), so a changed result fails here.
"""

from __future__ import annotations

import os
import pathlib
import subprocess
import sys

import pytest

EXAMPLES = pathlib.Path(__file__).resolve().parent.parent / "examples"
NOTEBOOKS = sorted(EXAMPLES.glob("*.ipynb"))
SCRIPTS = sorted(EXAMPLES.glob("*.py"))
CELL_TIMEOUT = 600  # [s] per cell (the Cartesian notebook solves IK on a shared 2-core CI box)


def _repo_listing() -> set[pathlib.Path]:
    return {p for p in EXAMPLES.rglob("*") if "__pycache__" not in p.parts
            and ".ipynb_checkpoints" not in p.parts}


def test_examples_exist():
    names = {p.name for p in NOTEBOOKS}
    assert {"01_paper_case_study.ipynb", "02_linear_axes.ipynb", "04_moving_start.ipynb",
            "05_collisions.ipynb"} <= names


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_notebook_committed_without_outputs(path):
    nbformat = pytest.importorskip("nbformat")
    nb = nbformat.read(path, as_version=4)
    nbformat.validate(nb)
    for cell in nb.cells:
        if cell.cell_type == "code":
            assert cell.outputs == [], f"{path.name}: strip the outputs before committing"
            assert cell.execution_count is None


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_notebook_runs(path, tmp_path, monkeypatch):
    nbformat = pytest.importorskip("nbformat")
    nbclient = pytest.importorskip("nbclient")
    out = tmp_path / "out"
    monkeypatch.setenv("SCURVE_PTP_OUT", str(out))
    monkeypatch.setenv("MPLBACKEND", "Agg")
    monkeypatch.setenv("SCURVE_PTP_EXAMPLES", str(EXAMPLES))  # files beside the notebooks
    before = _repo_listing()
    nb = nbformat.read(path, as_version=4)
    client = nbclient.NotebookClient(nb, timeout=CELL_TIMEOUT, kernel_name="python3",
                                     resources={"metadata": {"path": str(tmp_path)}})
    client.execute()  # raises CellExecutionError (with the cell's traceback) on failure
    assert any(out.iterdir()), f"{path.name} wrote nothing to $SCURVE_PTP_OUT"
    assert _repo_listing() == before, "an example wrote into the repository"


@pytest.mark.parametrize("path", SCRIPTS, ids=lambda p: p.name)
def test_script_runs(path, tmp_path):
    env = dict(os.environ, SCURVE_PTP_OUT=str(tmp_path / "out"), MPLBACKEND="Agg")
    before = _repo_listing()
    res = subprocess.run([sys.executable, str(path)], cwd=tmp_path, env=env,
                         capture_output=True, text=True, timeout=CELL_TIMEOUT)
    assert res.returncode == 0, f"{path.name} failed:\n{res.stdout}\n{res.stderr}"
    assert _repo_listing() == before, "an example wrote into the repository"
