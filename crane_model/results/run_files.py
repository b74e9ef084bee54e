"""Files of one run, written into a run directory atomically (complete or absent).

A run directory holds:

* ``tire_forces.csv``: time (s) and every axle's tire force (N), one row per
  sample; a spreadsheet opens it. ``tire_forces.parquet``: the same, columnar.
* ``connection_forces.csv``: time and every boom connection (pin) force (N).
* ``road.csv``: time and the road elevation under every tire (m).
* ``summary.json``: the per-axle statistics, power shares, configuration.
* ``config.toml``: the configuration that produced it (when known): with
  ``crane-sim simulate``, the effective run (road, speed, duration, seed, dt,
  joints, tolerances, ``--set`` overrides), so ``crane-sim simulate
  RUN/config.toml`` repeats the run; files it references (a road profile)
  are copied beside it.

The directory is built under a temporary name beside the target and renamed
into place at the end, so a failed run leaves nothing behind.
"""

from __future__ import annotations

import json
import os
import shutil
import tempfile
from pathlib import Path

import numpy as np

from ..core.errors import InputError

RUN_MARKER = "summary.json"


def _csv(path: Path, header: list[str], columns: list[np.ndarray]) -> None:
    data = np.column_stack(columns)
    np.savetxt(path, data, delimiter=",", header=",".join(header), comments="", fmt="%.10g")


def write_run_dir(
    out_dir: str | os.PathLike,
    *,
    t: np.ndarray,
    axle_labels: list[str],
    tire_forces: np.ndarray,
    connection_labels: list[str],
    connection_forces: np.ndarray,
    road_elevations: np.ndarray,
    summary: dict,
    config_text: str | None = None,
    files: dict[str, os.PathLike | str] | None = None,
) -> Path:
    """Write a run directory atomically; replaces an existing run directory of the same name.

    ``files``: {name in the run directory: source file} copied into it (e.g. the road profile config.toml references).
    """
    out = Path(out_dir)
    if out.exists() and not (out / RUN_MARKER).exists() and any(out.iterdir()):
        raise InputError("--out", str(out), "a new directory or an earlier run directory (this one holds other files)")
    parent = out.parent if str(out.parent) else Path(".")
    try:
        parent.mkdir(parents=True, exist_ok=True)
        tmp = Path(tempfile.mkdtemp(dir=parent, prefix=f".{out.name}.tmp-"))
    except OSError as e:
        raise InputError("--out", str(out), f"a writable directory ({e.strerror})") from None
    try:
        _csv(tmp / "tire_forces.csv", ["t_s", *[f"{a}_N" for a in axle_labels]], [t, *tire_forces])
        try:
            import pyarrow as pa
            import pyarrow.parquet as pq

            table = pa.table({"t_s": t, **{f"{a}_N": f for a, f in zip(axle_labels, tire_forces)}})
            pq.write_table(table, tmp / "tire_forces.parquet")
            summary = {**summary, "parquet": True}
        except ImportError:
            summary = {**summary, "parquet": False, "parquet_note": "pyarrow not installed: no tire_forces.parquet"}
        if connection_labels:
            _csv(tmp / "connection_forces.csv", ["t_s", *[f"{c}_N" for c in connection_labels]], [t, *connection_forces])
        _csv(tmp / "road.csv", ["t_s", *[f"{a}_road_m" for a in axle_labels]], [t, *road_elevations])
        if config_text is not None:
            (tmp / "config.toml").write_text(config_text)
        for name, src in (files or {}).items():
            shutil.copyfile(src, tmp / name)
        (tmp / RUN_MARKER).write_text(json.dumps(summary, indent=2) + "\n")
        if out.exists():
            old = Path(tempfile.mkdtemp(dir=parent, prefix=f".{out.name}.old-"))
            os.replace(out, old / "run")
            os.replace(tmp, out)
            shutil.rmtree(old, ignore_errors=True)
        else:
            os.replace(tmp, out)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return out
