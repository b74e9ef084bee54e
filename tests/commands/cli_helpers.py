"""Running the tree's console script (``python -m crane_model.cli``) from any folder."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]


def cli_env(**extra: str | None) -> dict[str, str]:
    """The environment of a console-script run: the tree first on the path (whatever the cwd); None removes a variable."""
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(REPO), *filter(None, [os.environ.get("PYTHONPATH")])])}
    for k, v in extra.items():
        if v is None:
            env.pop(k, None)
        else:
            env[k] = v
    return env


def cli(*args: str, cwd: Path | None = None, env: dict | None = None, umask: int | None = None,
        timeout: float = 900) -> subprocess.CompletedProcess:
    """Run ``crane-sim ARGS`` (the tree's) and return the finished process (text output)."""
    pre = (lambda: os.umask(umask)) if umask is not None else None
    return subprocess.run([sys.executable, "-m", "crane_model.cli", *args], cwd=cwd, env=env or cli_env(), capture_output=True,
                          text=True, timeout=timeout, preexec_fn=pre, check=False)


def one_error_line(proc: subprocess.CompletedProcess) -> str:
    """The single stderr line of a run that failed on bad input (exit 2); asserts there is exactly one and no traceback."""
    assert proc.returncode == 2, (proc.returncode, proc.stdout[-2000:], proc.stderr[-3000:])
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in proc.stderr, proc.stderr
    assert lines[0].startswith("error: ")
    return lines[0]
