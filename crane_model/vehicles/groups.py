"""Suspension groups: build the sub-model of one group from its template and say where it mounts.

A group is one sub-model carrying one or more axles of a carrier or dolly
(catalogue :class:`~crane_model.vehicles.catalogue.Group`). Every kind is a
template of ``crane_model.suspensions`` (:mod:`crane_model.suspensions.registry`):
its ``group`` function builds the component with its declared defaults and
returns the group's values as parameter overrides, its mounts (port, x behind
the part's first axle, m), axle positions and mass terms.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from ..suspensions.registry import template
from ..suspensions.template import Group


def build_group(
    name: str, kind: str, axle_x: Sequence[float], params: Mapping[str, object], x_offset: float, *, joints: str = "stiff"
) -> Group:
    """Build group ``name`` of ``kind`` over axles at ``axle_x`` (m behind the part's first axle).

    ``params`` are the group's SI values (sub-model parameters, options such
    as ``gas_charge``, extras such as ``pressure``); ``x_offset`` is the
    part's first axle behind the vehicle's front axle (m), used for the tires'
    road delays. ``joints`` (``"stiff"`` or ``"exact"``) is how walking-beam
    pins and hydro-pneumatic plungers are modelled. The values come back as
    ``Group.overrides`` {full parameter name: value}; the component keeps its
    declared defaults.
    """
    return template(kind, f"{name}.kind").group(name, axle_x, params, x_offset, joints)
