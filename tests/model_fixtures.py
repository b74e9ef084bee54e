"""Small quarter-truck systems used across the core tests."""

from __future__ import annotations

from crane_model.assembly import System, assemble
from crane_model.bodies.rigid_body import build_rigid_body
from crane_model.suspensions.leaf_spring import build_leaf_spring
from crane_model.suspensions.walking_beam import build_walking_beam


def quarter_car(name: str = "qc", mass: float = 4000.0, **leaf) -> System:
    """One body on one leaf-spring axle."""
    body = build_rigid_body("body", mass, None, {"a": 0.0})
    return assemble(name, [body, build_leaf_spring("axle", leaf or None)], [("axle.top", "body.a")])


def leaf_tandem(name: str = "qt_leaf_test", mass: float = 8880.0, **leaf) -> System:
    body = build_rigid_body("body", mass, None, {"front": 0.0, "rear": 1.52})
    a1 = build_leaf_spring("axle_1", leaf or None, tire_x=0.0)
    a2 = build_leaf_spring("axle_2", leaf or None, tire_x=1.52)
    return assemble(name, [body, a1, a2], [("axle_1.top", "body.front"), ("axle_2.top", "body.rear")])


def beam_tandem(name: str = "qt_wb_test", mass: float = 8880.0, **beam) -> System:
    body = build_rigid_body("body", mass, None, {"pin": 0.0})
    return assemble(name, [body, build_walking_beam("tandem", beam or None, tire_x=(0.0, 1.52))], [("tandem.top", "body.pin")])
