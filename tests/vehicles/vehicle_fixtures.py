"""Shared, cached vehicles for the vehicle tests (assembly is the slow part, not the physics)."""

from __future__ import annotations

import functools

from crane_model.vehicles import VehicleConfig, build_vehicle, load_config

CRANE_CARRIERS = ("4-AC-WB", "5-AC-WB-IF", "6-AC-WB", "4-AC-HG", "6-AC-HG", "4-AC-WBM")
CRANE_DOLLIES = ("1-AD-IF", "2-AD-WB", "3-AD-WB-IR", "3-AD-AR", "3-AD-HG", "3-AD-LS-I")
CRANE_BOOMS = ("lattice", "telescoping", "rigid:lattice", "rigid:telescoping", None)


@functools.cache
def vehicle(carrier: str, dolly: str | None, boom: str | None):
    """Catalogue defaults of one combination (cached per test session)."""
    name = "_".join(str(c) for c in (carrier, dolly, boom))
    return build_vehicle(VehicleConfig(name, carrier, dolly, boom))


@functools.cache
def preset(name: str):
    return build_vehicle(load_config(name))


def precompile(vehicles) -> None:
    """Compile the systems of ``vehicles`` into the session's C cache, two compilers at a time.

    C generation changes the working directory, so it runs here one by one;
    the compiler runs are independent subprocesses and overlap. Later
    ``compile_system`` calls then load from the cache.
    """
    import os
    from concurrent.futures import ThreadPoolExecutor

    from codegen.build import build
    from codegen.generate import generate

    sources = [generate(v.system) for v in vehicles]
    with ThreadPoolExecutor(max_workers=max(2, os.cpu_count() or 2)) as pool:
        list(pool.map(build, sources))
