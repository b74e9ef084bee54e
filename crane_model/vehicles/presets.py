"""Shipped vehicle presets (report Appendix F): names and a summary for listings."""

from __future__ import annotations

from .config import PRESET_DIR, load_config


def preset_names() -> list[str]:
    """Names of the shipped vehicle presets (file stems in ``crane_model/data/vehicles``)."""
    return sorted(p.stem for p in PRESET_DIR.glob("*.toml"))


def preset_summary() -> list[dict]:
    """One dict per preset: ``name``, ``carrier``, ``dolly``, ``boom`` (codes, "none" if absent), ``description``."""
    out = []
    for name in preset_names():
        c = load_config(name)
        out.append({"name": c.name, "carrier": c.carrier, "dolly": c.dolly or "none", "boom": c.boom or "none", "description": c.description})
    return out
