"""Start-up: importing the API and the CLI, and loading a preset, leave the heavy optional libraries unimported.

Each check runs in a fresh interpreter (this test process has imported everything already).
"""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
#: imported only by the commands that use them (symbolic derivation, plots, studies, UI, unit conversion)
HEAVY = ("sympy", "scipy.signal", "scipy.stats", "matplotlib", "pandas", "pyarrow", "flask", "dask", "SALib", "pint")


def _loaded_after(code: str) -> list[str]:
    env = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    out = subprocess.run(
        [sys.executable, "-c", code + f"\nimport json, sys\nprint(json.dumps([m for m in {HEAVY!r} if m in sys.modules]))"],
        capture_output=True, text=True, env=env, cwd=ROOT, check=True,
    ).stdout
    return json.loads(out.strip().splitlines()[-1])


@pytest.mark.parametrize("module", ["crane_model.api", "crane_model.cli"])
def test_import_leaves_heavy_libraries_alone(module):
    assert _loaded_after(f"import {module}") == []


def test_loading_a_preset_needs_neither_sympy_nor_pint():
    """The boom element matrices are closed-form and the preset's quantities are in their fields' own units."""
    loaded = _loaded_after("from crane_model.api import load_vehicle\nload_vehicle('lattice-8470')")
    assert loaded == []
