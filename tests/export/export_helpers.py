"""Shared helpers of the export tests: a seeded road and the Python reference path."""

from __future__ import annotations

import functools

import numpy as np
import pytest

from codegen.export_c import sundials_available
from codegen.model import compile_system
from crane_model.roads import make_road
from crane_model.simulate import simulate
from crane_model.studies.quarter_truck import build_quarter_truck

DT = 1e-3
DURATION = 2.0
SPEED = 20.0  # tire delay 1.52 m / 20 m/s = 76 samples: the road samples line up for every tire

SKIP_NO_SUNDIALS = sundials_available()
needs_sundials = pytest.mark.skipif(SKIP_NO_SUNDIALS is not None, reason=f"C export build: {SKIP_NO_SUNDIALS}")


def seeded_road(seed: int = 7, duration: float = DURATION) -> tuple[np.ndarray, np.ndarray]:
    """Front-axle elevation samples (t, z) of a seeded average random road on the DT grid."""
    road = make_road("average", speed=SPEED, duration=duration, seed=seed, start_time=0.2)
    t = np.linspace(0.0, duration, round(duration / DT) + 1)
    return t, road.elevation(t)


@functools.cache
def _model(suspension: str, joints: str = "stiff"):
    return compile_system(build_quarter_truck(suspension, joints))


def python_path(suspension: str, t: np.ndarray, z: np.ndarray, p: np.ndarray | None = None, rtol: float = 1e-10, atol: float = 1e-12,
                speed: float = SPEED, dt: float = DT, engine: str = "casadi", joints: str = "stiff"):
    """crane_model.simulate on the same road (piecewise linear through the samples) with ``engine`` ("casadi" or "c")."""
    return simulate(_model(suspension, joints), lambda tt: np.interp(tt, t, z), speed=speed, duration=float(t[-1] - t[0]), dt=dt, p=p,
                    rtol=rtol, atol=atol, engine=engine)


def engine_available() -> str | None:
    """Why the in-process C engine cannot be built here (None when it can)."""
    from codegen.engine import unavailable

    return unavailable()


#: The in-process engine ("c") beside the CasADi engine when it can be built here.
ENGINES = ["casadi", pytest.param("c", marks=pytest.mark.skipif(engine_available() is not None, reason=f"C engine: {engine_available()}"))]
